//! Off-screen rendering through the same renderer as the window: one instant or a
//! series to PNG, optionally an animated GIF. No window and no display needed.

use std::collections::HashSet;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use crate::camera::{Camera, CameraSpec, NamedView};
use crate::colour::ColourMode;
use crate::filter::BlockFilter;
use crate::render::{Gpu, OffscreenTarget, RenderError, SceneRenderer, View};
use crate::scene;
use crate::store::{FrameStore, StoreError};

#[derive(Debug, thiserror::Error)]
pub enum OffscreenError {
    #[error(transparent)]
    Store(#[from] StoreError),
    #[error(transparent)]
    Render(#[from] RenderError),
    #[error("cannot write {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("encoding {path}: {message}")]
    Encode { path: PathBuf, message: String },
    #[error("series interval {0} s must be positive and finite")]
    Interval(f64),
}

/// What to draw and how big.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderOptions {
    pub width: u32,
    pub height: u32,
    pub camera: CameraSpec,
    pub colour: ColourMode,
    pub edges: bool,
    /// Title, time, legend, scale bar and axis triad over the picture
    /// ([`crate::annotate`]); off for `--clean`.
    pub annotate: bool,
    /// Parallel projection instead of perspective.
    pub orthographic: bool,
    /// Member kinds, storeys and section plane hidden, as in the window.
    pub filter: BlockFilter,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            width: 1280,
            height: 720,
            camera: CameraSpec::Named(NamedView::Iso),
            colour: ColourMode::Damage,
            edges: true,
            annotate: true,
            orthographic: false,
            filter: BlockFilter::default(),
        }
    }
}

/// Tightly packed sRGB RGBA8 pixels, rows top to bottom.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<u8>,
}

impl Image {
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        let i = ((y * self.width + x) * 4) as usize;
        [
            self.pixels[i],
            self.pixels[i + 1],
            self.pixels[i + 2],
            self.pixels[i + 3],
        ]
    }
}

/// A device, a target of one size and the scene pipeline, reused across frames.
pub struct OffscreenRenderer {
    gpu: Gpu,
    target: OffscreenTarget,
    scene: SceneRenderer,
}

/// Gives the process a private `XDG_RUNTIME_DIR` when it has none (or one
/// that is not an absolute path), as in a shell without a login session, a
/// container or CI. Call it first thing in `main`, before any thread exists.
///
/// Why: Mesa's Vulkan device-selection layer asks the Wayland compositor which
/// GPU it uses whenever a program enables the Wayland surface extension, as
/// wgpu does on Linux even off-screen; libwayland then prints "error:
/// XDG_RUNTIME_DIR is invalid or not set in the environment" on every render
/// that otherwise succeeds. With a private, empty runtime directory the probe
/// finds no compositor and fails quietly, while real errors still print. An
/// existing valid `XDG_RUNTIME_DIR` is left as it is. The directory is
/// `<temp dir>/rubble-runtime-<uid>`, mode 0700, as the XDG base-directory
/// specification asks; if it cannot be made (or belongs to someone else),
/// nothing is changed.
///
/// # Safety
///
/// It may set an environment variable: no other thread may exist (or read or
/// write the environment) while it runs.
pub unsafe fn ensure_runtime_dir() {
    use std::os::unix::fs::{DirBuilderExt as _, MetadataExt as _, PermissionsExt as _};
    let valid = std::env::var_os("XDG_RUNTIME_DIR")
        .is_some_and(|d| Path::new(&d).is_absolute() && Path::new(&d).is_dir());
    if valid {
        return;
    }
    let Ok(uid) = std::fs::metadata("/proc/self").map(|m| m.uid()) else {
        return;
    };
    let dir = std::env::temp_dir().join(format!("rubble-runtime-{uid}"));
    let _ = std::fs::DirBuilder::new().mode(0o700).create(&dir);
    let private = std::fs::symlink_metadata(&dir)
        .is_ok_and(|m| m.is_dir() && m.uid() == uid && m.permissions().mode() & 0o077 == 0);
    if private {
        // SAFETY: the caller guarantees that no other thread exists.
        unsafe { std::env::set_var("XDG_RUNTIME_DIR", &dir) };
    }
}

impl OffscreenRenderer {
    pub fn new(width: u32, height: u32) -> Result<Self, RenderError> {
        let gpu = Gpu::headless()?;
        let target = OffscreenTarget::new(&gpu, width, height)?;
        let scene = SceneRenderer::new(&gpu.device, crate::render::target_format());
        Ok(OffscreenRenderer { gpu, target, scene })
    }

    /// The adapter in use, e.g. "llvmpipe (LLVM 19.1.7, 256 bits) via Gl".
    pub fn adapter(&self) -> String {
        self.gpu.describe()
    }

    /// The camera `options` describe, framing the whole recording (standing frame and
    /// debris field) so a series does not jump.
    pub fn camera_for(
        store: &mut FrameStore,
        options: &RenderOptions,
    ) -> Result<Camera, StoreError> {
        let bounds = recording_bounds(store)?;
        let aspect = options.width as f32 / options.height as f32;
        let mut camera = Camera::from_spec(options.camera, &bounds, aspect);
        camera.orthographic = options.orthographic;
        Ok(camera)
    }

    /// Renders the state at `time`, annotated unless `options` say not, the time
    /// printed to the recording's output interval.
    pub fn render_time(
        &mut self,
        store: &mut FrameStore,
        time: f64,
        camera: &Camera,
        options: &RenderOptions,
    ) -> Result<Image, OffscreenError> {
        let decimals = crate::annotate::time_decimals(store.header().output_interval);
        self.render_time_captioned(store, time, camera, options, decimals)
    }

    /// [`Self::render_time`] with the time printed to `time_decimals` decimals.
    pub fn render_time_captioned(
        &mut self,
        store: &mut FrameStore,
        time: f64,
        camera: &Camera,
        options: &RenderOptions,
        time_decimals: usize,
    ) -> Result<Image, OffscreenError> {
        let snapshot = store.snapshot(time)?;
        let model = &store.header().model;
        let blocks = scene::block_instances(
            model,
            &snapshot,
            options.colour,
            &HashSet::new(),
            &options.filter,
        );
        let bounds = recording_bounds(store)?;
        let mut image = self.render_instances(&blocks, camera, &bounds, options)?;
        if options.annotate {
            let header = store.header();
            let caption = crate::annotate::Caption {
                title: &header.scene_name,
                time,
                time_decimals,
                colour: options.colour,
                max_storey: header
                    .model
                    .blocks
                    .iter()
                    .map(|b| b.storey)
                    .max()
                    .unwrap_or(0),
                camera,
                note: options.filter.describe(),
            };
            crate::annotate::annotate(&mut image, &caption);
        }
        Ok(image)
    }

    /// Renders given instances (also used for an empty scene).
    pub fn render_instances(
        &mut self,
        blocks: &[crate::render::BlockInstance],
        camera: &Camera,
        bounds: &crate::camera::Bounds,
        options: &RenderOptions,
    ) -> Result<Image, OffscreenError> {
        let (width, height) = self.target.size();
        let view = View {
            view_projection: camera.view_projection(width as f32 / height as f32),
            eye: camera.eye(),
            edges: options.edges,
            ground: Some(scene::ground_for(bounds)),
        };
        self.scene
            .prepare(&self.gpu.device, &self.gpu.queue, &view, blocks);
        let pixels = self.target.render(&self.gpu, &self.scene)?;
        Ok(Image {
            width,
            height,
            pixels,
        })
    }
}

/// Bounds over the first and last frames of the store.
pub fn recording_bounds(store: &mut FrameStore) -> Result<crate::camera::Bounds, StoreError> {
    let count = store.frame_count();
    if count == 0 {
        return Err(StoreError::NoFrames);
    }
    let first = store.frame(0)?;
    let last = store.frame(count - 1)?;
    let model = &store.header().model;
    Ok(scene::union(
        scene::bounds(model, &first.positions),
        scene::bounds(model, &last.positions),
    ))
}

/// Creates (truncates) `path`, so an unwritable destination fails before rendering.
fn create(path: &Path) -> Result<File, OffscreenError> {
    File::create(path).map_err(|source| OffscreenError::Io {
        path: path.to_owned(),
        source,
    })
}

pub fn write_png(path: &Path, image: &Image) -> Result<(), OffscreenError> {
    write_png_to(create(path)?, path, image)
}

fn write_png_to(file: File, path: &Path, image: &Image) -> Result<(), OffscreenError> {
    let encode = |e: png::EncodingError| OffscreenError::Encode {
        path: path.to_owned(),
        message: e.to_string(),
    };
    let mut encoder = png::Encoder::new(BufWriter::new(file), image.width, image.height);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
    let mut writer = encoder.write_header().map_err(encode)?;
    writer.write_image_data(&image.pixels).map_err(encode)?;
    writer.finish().map_err(encode)
}

/// Reads an RGBA8 or RGB8 PNG (reference images in tests).
pub fn read_png(path: &Path) -> Result<Image, OffscreenError> {
    let bad = |message: String| OffscreenError::Encode {
        path: path.to_owned(),
        message,
    };
    let file = File::open(path).map_err(|source| OffscreenError::Io {
        path: path.to_owned(),
        source,
    })?;
    let decoder = png::Decoder::new(std::io::BufReader::new(file));
    let mut reader = decoder.read_info().map_err(|e| bad(e.to_string()))?;
    let mut buf = vec![
        0;
        reader
            .output_buffer_size()
            .ok_or_else(|| bad("too large".into()))?
    ];
    let info = reader
        .next_frame(&mut buf)
        .map_err(|e| bad(e.to_string()))?;
    let pixels = match (info.color_type, info.bit_depth) {
        (png::ColorType::Rgba, png::BitDepth::Eight) => buf[..info.buffer_size()].to_vec(),
        (png::ColorType::Rgb, png::BitDepth::Eight) => buf[..info.buffer_size()]
            .chunks(3)
            .flat_map(|c| [c[0], c[1], c[2], 255])
            .collect(),
        other => return Err(bad(format!("unsupported PNG layout {other:?}"))),
    };
    Ok(Image {
        width: info.width,
        height: info.height,
        pixels,
    })
}

/// Renders the state at `time` to a PNG at `out`.
pub fn render_png(
    store: &mut FrameStore,
    time: f64,
    out: &Path,
    options: &RenderOptions,
) -> Result<(), OffscreenError> {
    // Check the time and the destination before starting the device.
    store.snapshot(time)?;
    let file = create(out)?;
    let mut renderer = OffscreenRenderer::new(options.width, options.height)?;
    let camera = OffscreenRenderer::camera_for(store, options)?;
    let image = renderer.render_time(store, time, &camera, options)?;
    write_png_to(file, out, &image)
}

/// Times of a series: every `every` seconds from the first frame to the last, the
/// last frame included.
pub fn series_times(range: (f64, f64), every: f64) -> Result<Vec<f64>, OffscreenError> {
    if !(every.is_finite() && every > 0.0) {
        return Err(OffscreenError::Interval(every));
    }
    let (start, end) = range;
    let n = ((end - start) / every + 1e-9).floor() as usize;
    let mut times: Vec<f64> = (0..=n).map(|k| start + k as f64 * every).collect();
    if times.last().is_some_and(|&t| end - t > 1e-9 * every) {
        times.push(end);
    }
    Ok(times)
}

/// Renders a series to `out_dir/frame_00000.png`, ... and, with `gif`, also
/// `out_dir/series.gif` (played at `gif_speed` simulated seconds per second).
/// Returns the files written.
pub fn render_series(
    store: &mut FrameStore,
    every: f64,
    out_dir: &Path,
    gif: bool,
    options: &RenderOptions,
) -> Result<Vec<PathBuf>, OffscreenError> {
    render_series_reporting(store, every, out_dir, gif, options, &mut |_, _, _| {})
}

/// [`render_series`], calling `on_frame(done, total, time)` after each image
/// is written (for a progress report).
pub fn render_series_reporting(
    store: &mut FrameStore,
    every: f64,
    out_dir: &Path,
    gif: bool,
    options: &RenderOptions,
    on_frame: &mut dyn FnMut(usize, usize, f64),
) -> Result<Vec<PathBuf>, OffscreenError> {
    let range = store.time_range().ok_or(StoreError::NoFrames)?;
    let times = series_times(range, every)?;
    std::fs::create_dir_all(out_dir).map_err(|source| OffscreenError::Io {
        path: out_dir.to_owned(),
        source,
    })?;
    let mut renderer = OffscreenRenderer::new(options.width, options.height)?;
    let camera = OffscreenRenderer::camera_for(store, options)?;
    let mut written = Vec::new();
    let mut gif_writer = if gif {
        let path = out_dir.join("series.gif");
        Some((
            GifWriter::new(&path, options.width, options.height, every)?,
            path,
        ))
    } else {
        None
    };
    // The time to the finer of the output and the series intervals.
    let decimals = crate::annotate::time_decimals(store.header().output_interval)
        .max(crate::annotate::time_decimals(every));
    for (k, &t) in times.iter().enumerate() {
        let image = renderer.render_time_captioned(store, t, &camera, options, decimals)?;
        let path = out_dir.join(format!("frame_{k:05}.png"));
        write_png(&path, &image)?;
        written.push(path);
        if let Some((w, _)) = gif_writer.as_mut() {
            w.push(&image)?;
        }
        on_frame(k + 1, times.len(), t);
    }
    if let Some((_, path)) = gif_writer {
        written.push(path);
    }
    Ok(written)
}

/// Animated GIF output; frames are quantised to 256 colours each.
struct GifWriter {
    encoder: gif::Encoder<BufWriter<File>>,
    path: PathBuf,
    /// Hundredths of a second per frame.
    delay: u16,
}

impl GifWriter {
    fn new(path: &Path, width: u32, height: u32, every: f64) -> Result<Self, OffscreenError> {
        let encode = |e: gif::EncodingError| OffscreenError::Encode {
            path: path.to_owned(),
            message: e.to_string(),
        };
        let (w, h) = (
            u16::try_from(width).map_err(|_| OffscreenError::Encode {
                path: path.to_owned(),
                message: "GIF images are at most 65535 pixels wide".into(),
            })?,
            u16::try_from(height).map_err(|_| OffscreenError::Encode {
                path: path.to_owned(),
                message: "GIF images are at most 65535 pixels high".into(),
            })?,
        );
        let mut encoder =
            gif::Encoder::new(BufWriter::new(create(path)?), w, h, &[]).map_err(encode)?;
        encoder.set_repeat(gif::Repeat::Infinite).map_err(encode)?;
        // Real time when the interval allows; at least 4 cs (players clamp lower).
        let delay = ((every * 100.0).round() as u16).clamp(4, 500);
        Ok(GifWriter {
            encoder,
            path: path.to_owned(),
            delay,
        })
    }

    fn push(&mut self, image: &Image) -> Result<(), OffscreenError> {
        let mut rgba = image.pixels.clone();
        let mut frame =
            gif::Frame::from_rgba_speed(image.width as u16, image.height as u16, &mut rgba, 10);
        frame.delay = self.delay;
        self.encoder
            .write_frame(&frame)
            .map_err(|e| OffscreenError::Encode {
                path: self.path.clone(),
                message: e.to_string(),
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_covers_the_range_and_ends_on_the_last_frame() {
        assert_eq!(series_times((0.0, 1.0), 0.5).unwrap(), vec![0.0, 0.5, 1.0]);
        assert_eq!(
            series_times((0.0, 1.0), 0.4).unwrap(),
            vec![0.0, 0.4, 0.8, 1.0]
        );
        assert_eq!(series_times((2.0, 2.0), 0.1).unwrap(), vec![2.0]);
        assert!(series_times((0.0, 1.0), 0.0).is_err());
        assert!(series_times((0.0, 1.0), f64::NAN).is_err());
    }
}

/// Figures of [`bench()`].
#[derive(Clone, Debug)]
pub struct BenchReport {
    pub adapter: String,
    pub blocks: usize,
    pub width: u32,
    pub height: u32,
    pub frames: usize,
    /// Mean wall time per frame, draw and read-back included \[s\].
    pub seconds_per_frame: f64,
}

/// Times off-screen frames of a synthetic building of about `blocks` blocks (the
/// first frame, which compiles shaders, is not counted).
pub fn bench(
    blocks: usize,
    width: u32,
    height: u32,
    frames: usize,
) -> Result<BenchReport, OffscreenError> {
    // 6×6 bays, columns in 4 pieces, slab panels in 4×4: 772 blocks a storey.
    let storeys = (blocks as f64 / 772.0).ceil().max(1.0) as u32;
    let header = crate::synthetic::building(6, storeys, 4);
    let recorded = crate::synthetic::collapse(&header, 3, 1.0);
    let mut store = FrameStore::new(Box::new(crate::store::MemorySource::new(header, recorded)));
    let options = RenderOptions {
        width,
        height,
        ..RenderOptions::default()
    };
    let mut renderer = OffscreenRenderer::new(width, height)?;
    let camera = OffscreenRenderer::camera_for(&mut store, &options)?;
    renderer.render_time(&mut store, 0.0, &camera, &options)?;
    let frames = frames.max(1);
    let start = std::time::Instant::now();
    for k in 0..frames {
        renderer.render_time(
            &mut store,
            0.5 * k as f64 / frames as f64,
            &camera,
            &options,
        )?;
    }
    Ok(BenchReport {
        adapter: renderer.adapter(),
        blocks: store.header().model.blocks.len(),
        width,
        height,
        frames,
        seconds_per_frame: start.elapsed().as_secs_f64() / frames as f64,
    })
}
