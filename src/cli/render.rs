//! `rubble render`: off-screen images of a recording, one instant or a series.

use std::collections::BTreeSet;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, bail};
use clap::Args;
use engine::record::MemberKind;
use viewer::camera::CameraSpec;
use viewer::filter::{BlockFilter, SectionPlane};
use viewer::{ColourMode, RenderOptions};

/// What to hide, as the window's "show" panel does; `rubble render` and
/// `rubble view` take the same flags.
#[derive(Args, Clone, Debug, Default)]
pub struct FilterArgs {
    /// Hide these member kinds, comma-separated: column, beam, joint, slab,
    /// foundation.
    #[arg(long, value_name = "KIND,...", value_delimiter = ',', value_parser = viewer::filter::parse_kind)]
    pub hide_kind: Vec<MemberKind>,
    /// Draw only these storeys: "1,3", "2-4" or both ("0,2-3"; 0 = foundations,
    /// floor blocks of level k belong to storey k).
    #[arg(long, value_name = "LIST", value_parser = viewer::filter::parse_storeys)]
    pub storeys: Option<BTreeSet<u32>>,
    /// Section plane: "x=3.5" hides the blocks whose centre lies beyond x = 3.5 m,
    /// "-x=3.5" those before it; axes x, y, z.
    #[arg(long, value_name = "AXIS=POS", allow_hyphen_values = true)]
    pub section: Option<SectionPlane>,
}

impl FilterArgs {
    pub fn filter(&self) -> BlockFilter {
        let mut f = BlockFilter {
            storeys: self.storeys.clone(),
            section: self.section,
            ..BlockFilter::default()
        };
        for &k in &self.hide_kind {
            f.set_kind_shown(k, false);
        }
        f
    }

    /// The filter, checked against the model of `store`.
    pub fn filter_for(&self, store: &viewer::FrameStore) -> anyhow::Result<BlockFilter> {
        let f = self.filter();
        f.check(&store.header().model)
            .map_err(|e| anyhow::anyhow!("--storeys: {e}"))?;
        Ok(f)
    }
}

#[derive(Args, Debug)]
pub struct RenderArgs {
    /// Recording to draw (`rubble run` output, .h5).
    #[arg(required_unless_present = "bench")]
    pub file: Option<PathBuf>,
    /// Instant to draw [s]; defaults to the last frame (negative: settling,
    /// `--time -0.5`).
    #[arg(long, conflicts_with = "every", allow_negative_numbers = true)]
    pub time: Option<f64>,
    /// PNG to write for a single instant.
    #[arg(short, long = "output", alias = "out", default_value = "snap.png")]
    pub out: PathBuf,
    /// Draw a series, one image every DT seconds of the recording.
    #[arg(long, value_name = "DT", requires = "out_dir")]
    pub every: Option<f64>,
    /// Folder for the series' images (frame_00000.png, ...).
    #[arg(long = "output-dir", alias = "out-dir", value_name = "DIR")]
    pub out_dir: Option<PathBuf>,
    /// No progress for a series (bar on a terminal, plain lines otherwise).
    #[arg(short, long)]
    pub quiet: bool,
    /// With --every: also write an animated DIR/series.gif.
    #[arg(long, requires = "every")]
    pub gif: bool,
    /// With --every: also write DIR/series.mp4 (needs ffmpeg on PATH; skipped
    /// with a warning when it is missing).
    #[arg(long, requires = "every")]
    pub mp4: bool,
    /// Leave out the title, time, legend, scale bar and axis triad.
    #[arg(long)]
    pub clean: bool,
    #[arg(long, default_value_t = 1280, value_parser = clap::value_parser!(u32).range(1..))]
    pub width: u32,
    #[arg(long, default_value_t = 720, value_parser = clap::value_parser!(u32).range(1..))]
    pub height: u32,
    /// iso, front, side, top, or "eye=x,y,z;target=x,y,z".
    #[arg(long, default_value = "iso")]
    pub camera: CameraSpec,
    /// Parallel projection (no perspective): with front, side or top, a drawing-like
    /// view in which the scale bar holds everywhere.
    #[arg(long)]
    pub orthographic: bool,
    /// damage (index of lost spring capacity), state (worst spring state), kind,
    /// storey or speed.
    #[arg(long, default_value = "damage")]
    pub colour: ColourMode,
    /// Do not outline block faces.
    #[arg(long)]
    pub no_edges: bool,
    /// Time off-screen frames of a synthetic building instead (no FILE needed).
    #[arg(long)]
    pub bench: bool,
    /// With --bench: number of blocks.
    #[arg(long, default_value_t = 10_000)]
    pub blocks: usize,
    /// Replace existing pictures (each once the new one is complete).
    #[arg(long)]
    pub force: bool,
    #[command(flatten)]
    pub show: FilterArgs,
}

pub fn run(args: RenderArgs) -> anyhow::Result<ExitCode> {
    let mut options = RenderOptions {
        width: args.width,
        height: args.height,
        camera: args.camera,
        colour: args.colour,
        edges: !args.no_edges,
        annotate: !args.clean,
        orthographic: args.orthographic,
        filter: BlockFilter::default(),
    };
    if args.bench {
        let r = viewer::offscreen::bench(args.blocks, args.width, args.height, 5)?;
        println!(
            "{} blocks at {}x{} on {}: {:.3} s per frame (mean of {})",
            r.blocks, r.width, r.height, r.adapter, r.seconds_per_frame, r.frames
        );
        return Ok(ExitCode::SUCCESS);
    }
    let Some(file) = args.file else {
        bail!("a recording file is required");
    };
    let mut store = super::inputs::open_store(&file, false)?;
    options.filter = args.show.filter_for(&store)?;
    let overwrite = super::outputs::overwrite(args.force);
    if let Some(every) = args.every {
        let dir = args
            .out_dir
            .expect("clap requires --output-dir with --every");
        let range = store
            .time_range()
            .context("the recording holds no frames")?;
        let interval = store.header().output_interval;
        let n = super::outputs::series_length(range, every, store.frame_count(), interval)?;
        let mut names: Vec<String> = (0..n).map(|k| format!("frame_{k:05}.png")).collect();
        if args.gif {
            names.push("series.gif".into());
        }
        let decimals =
            viewer::annotate::time_decimals(interval).max(viewer::annotate::time_decimals(every));
        let mut progress = super::progress::Progress::new("render", args.quiet);
        let written = super::outputs::write_series(&dir, &names, overwrite, |staging| {
            let drawn = viewer::offscreen::render_series_reporting(
                &mut store,
                every,
                staging,
                args.gif,
                &options,
                &mut |done, total, t| {
                    progress.update(
                        done as f64 / total as f64,
                        &format!(
                            "frame {done}/{total}  {}",
                            viewer::annotate::format_time(t, decimals)
                        ),
                    )
                },
            )?;
            Ok(drawn)
        })?;
        progress.finish();
        println!("wrote {} files to {}", written.len(), dir.display());
        if args.mp4 {
            // Real time where the interval allows, like the GIF.
            match viewer::movie::encode_series(&dir, (1.0 / every).clamp(1.0, 50.0))? {
                viewer::movie::MovieOutcome::Written(p) => println!("wrote {}", p.display()),
                viewer::movie::MovieOutcome::NoEncoder => eprintln!(
                    "warning: ffmpeg is not installed (not found on PATH): skipped {}",
                    dir.join("series.mp4").display()
                ),
            }
        }
    } else {
        let time = match args.time {
            Some(t) => t,
            None => store
                .time_range()
                .map(|r| r.1)
                .context("the recording holds no frames")?,
        };
        warn_if_all_hidden(&mut store, time, &options.filter);
        super::outputs::check(&[&args.out], std::slice::from_ref(&file), overwrite)?;
        super::outputs::write_atomically(&args.out, overwrite, |partial| {
            Ok(viewer::offscreen::render_png(
                &mut store, time, partial, &options,
            )?)
        })?;
        let decimals = viewer::annotate::time_decimals(store.header().output_interval);
        println!(
            "wrote {} ({})",
            args.out.display(),
            viewer::annotate::format_time(time, decimals)
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// A warning when the filters leave nothing to draw at `time` (the picture would
/// show the ground alone).
fn warn_if_all_hidden(store: &mut viewer::FrameStore, time: f64, filter: &BlockFilter) {
    if !filter.is_active() {
        return;
    }
    let Ok(snapshot) = store.snapshot(time) else {
        return;
    };
    let model = &store.header().model;
    if viewer::filter::visible_blocks(model, &snapshot, filter)
        .next()
        .is_none()
    {
        eprintln!("warning: --hide-kind, --storeys and --section hide every block");
    }
}
