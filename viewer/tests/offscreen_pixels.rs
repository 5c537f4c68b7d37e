//! Real pixels from the software rasteriser: blocks land where their poses put them,
//! in the colours their damage states give, and match reference images.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use engine::record::{BlockRecord, BlockState, Frame, MemberKind, ModelRecord, RecordingHeader};
use glam::Vec3;
use viewer::camera::{Bounds, Camera, CameraSpec, NamedView};
use viewer::colour::DAMAGE_SRGB;
use viewer::offscreen::{self, Image, OffscreenError, OffscreenRenderer};
use viewer::store::{FrameStore, MemorySource, StoreError};
use viewer::{ColourMode, RenderOptions};

/// One device at a time: the GL driver does not like being opened from many threads.
static GPU: Mutex<()> = Mutex::new(());

fn gpu_lock() -> std::sync::MutexGuard<'static, ()> {
    GPU.lock().unwrap_or_else(|e| e.into_inner())
}

fn block(h: [f64; 3]) -> BlockRecord {
    BlockRecord {
        half_extents: h,
        mass: 1.0,
        kind: MemberKind::Column,
        member: 0,
        storey: 1,
        grid: [0, 0],
        kinematic: false,
    }
}

/// Three 2 m cubes on the ground along x, intact / yielded / crushed, the middle one
/// turned 30° about z.
fn three_blocks() -> (RecordingHeader, Frame) {
    let header = RecordingHeader {
        scene_name: "three blocks".into(),
        scene_text: String::new(),
        model: ModelRecord {
            blocks: vec![block([1.0; 3]); 3],
            ..ModelRecord::default()
        },
        output_interval: 0.1,
        ground_motion: None,
    };
    let (s, c) = (15f64.to_radians().sin(), 15f64.to_radians().cos());
    let frame = Frame {
        time: 0.0,
        positions: vec![[-4.0, 0.0, 1.0], [0.0, 0.0, 1.0], [4.0, 0.0, 1.0]],
        orientations: vec![[0.0, 0.0, 0.0, 1.0], [0.0, 0.0, s, c], [0.0, 0.0, 0.0, 1.0]],
        velocities: vec![[0.0; 3]; 3],
        block_damage: vec![0.0, 0.3, 0.8],
        block_state: vec![
            BlockState::Intact as u8,
            BlockState::Yielded as u8,
            BlockState::Broken as u8,
        ],
        ..Frame::default()
    };
    (header, frame)
}

fn store_of(header: RecordingHeader, frames: Vec<Frame>) -> FrameStore {
    FrameStore::new(Box::new(MemorySource::new(header, frames)))
}

/// Worst-spring-state colours, no annotations: the geometry tests read block pixels.
fn options(width: u32, height: u32, camera: CameraSpec) -> RenderOptions {
    RenderOptions {
        width,
        height,
        camera,
        colour: ColourMode::State,
        edges: true,
        annotate: false,
        orthographic: false,
        filter: Default::default(),
    }
}

fn render(store: &mut FrameStore, time: f64, o: &RenderOptions) -> (Image, Camera) {
    let mut r = OffscreenRenderer::new(o.width, o.height).expect("a software adapter");
    let camera = OffscreenRenderer::camera_for(store, o).unwrap();
    (r.render_time(store, time, &camera, o).unwrap(), camera)
}

/// The shade the top face of a block gets in a straight-down view: the shader's
/// key + hemisphere + fill terms for n = +z (render/shader.wgsl).
fn expected_top(srgb: [u8; 3]) -> [f32; 3] {
    let light = Vec3::new(0.45, -0.75, 1.0).normalize();
    let factor = 0.30 * 1.0 + 0.62 * light.z + 0.12 * 1.0;
    srgb.map(|v| {
        let l = (v as f32 / 255.0).powf(2.2) * factor;
        l.powf(1.0 / 2.2) * 255.0
    })
}

fn close(p: [u8; 4], want: [f32; 3], tol: f32) -> bool {
    (0..3).all(|k| (p[k] as f32 - want[k]).abs() <= tol)
}

#[test]
fn blocks_appear_where_their_poses_put_them_in_their_state_colours() {
    let _g = gpu_lock();
    let (header, frame) = three_blocks();
    let positions = frame.positions.clone();
    let mut store = store_of(header, vec![frame]);
    let o = options(240, 160, CameraSpec::Named(NamedView::Top));
    let (img, camera) = render(&mut store, 0.0, &o);
    let states = [BlockState::Intact, BlockState::Yielded, BlockState::Broken];
    for (p, state) in positions.iter().zip(states) {
        let top = Vec3::new(p[0] as f32, p[1] as f32, 2.0);
        let (x, y) = camera.project(top, 240.0, 160.0).unwrap();
        let px = img.pixel(x as u32, y as u32);
        let want = expected_top(DAMAGE_SRGB[state as usize]);
        assert!(
            close(px, want, 14.0),
            "{state:?} at ({x}, {y}): got {px:?}, want {want:?}"
        );
    }
    // Between the blocks: ground, none of the block colours.
    let (x, y) = camera
        .project(Vec3::new(-2.0, 0.0, 0.0), 240.0, 160.0)
        .unwrap();
    let px = img.pixel(x as u32, y as u32);
    for c in DAMAGE_SRGB {
        assert!(
            !close(px, expected_top(c), 14.0),
            "ground looks like a block: {px:?}"
        );
    }
}

#[test]
fn rotated_block_covers_its_turned_corners() {
    let _g = gpu_lock();
    let (header, frame) = three_blocks();
    let mut store = store_of(header, vec![frame]);
    let o = options(240, 160, CameraSpec::Named(NamedView::Top));
    let (img, camera) = render(&mut store, 0.0, &o);
    // Orange of a yielded block, whatever its shade near the outlined border.
    let orange = |p: [u8; 4]| p[0] > 130 && (50..160).contains(&p[1]) && p[2] < 50;
    // The middle cube is turned 30°: a point just inside its rotated corner is covered,
    // the same offset along the unrotated diagonal beyond its edge is not.
    let a = 30f32.to_radians();
    let corner = Vec3::new(0.85 * (a.cos() - a.sin()), 0.85 * (a.sin() + a.cos()), 2.0);
    let (x, y) = camera.project(corner, 240.0, 160.0).unwrap();
    assert!(
        orange(img.pixel(x as u32, y as u32)),
        "{:?} at {x},{y}",
        img.pixel(x as u32, y as u32)
    );
    let (x, y) = camera
        .project(Vec3::new(0.97, 0.97, 2.0), 240.0, 160.0)
        .unwrap();
    assert!(!orange(img.pixel(x as u32, y as u32)));
}

/// Compares with a reference PNG in tests/data; on failure writes `-actual.png` and
/// `-difference.png` beside a copy in a temporary folder and names them.
fn check_reference(name: &str, img: &Image) {
    let reference = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(format!("{name}.png"));
    if std::env::var_os("RUBBLE_UPDATE_REFERENCES").is_some() {
        offscreen::write_png(&reference, img).unwrap();
        return;
    }
    let want = offscreen::read_png(&reference)
        .unwrap_or_else(|e| panic!("{e} (set RUBBLE_UPDATE_REFERENCES=1 to create it)"));
    assert_eq!((want.width, want.height), (img.width, img.height));
    let mut differing = 0usize;
    let mut diff = Vec::with_capacity(img.pixels.len());
    for (a, b) in img.pixels.chunks(4).zip(want.pixels.chunks(4)) {
        let d = (0..3).map(|k| a[k].abs_diff(b[k])).max().unwrap();
        if d > 24 {
            differing += 1;
        }
        let v = (d as u32 * 8).min(255) as u8;
        diff.extend_from_slice(&[v, v, v, 255]);
    }
    let total = (img.width * img.height) as usize;
    // Up to 2 % may differ: rasterisers disagree by a pixel along outlines.
    if differing * 50 > total {
        let dir: PathBuf = std::env::temp_dir().join("rubble-image-tests");
        std::fs::create_dir_all(&dir).unwrap();
        let actual = dir.join(format!("{name}-actual.png"));
        let difference = dir.join(format!("{name}-difference.png"));
        offscreen::write_png(&actual, img).unwrap();
        offscreen::write_png(
            &difference,
            &Image {
                width: img.width,
                height: img.height,
                pixels: diff,
            },
        )
        .unwrap();
        panic!(
            "{name}: {differing} of {total} pixels differ from {}; see {} and {}",
            reference.display(),
            actual.display(),
            difference.display()
        );
    }
}

#[test]
fn iso_view_matches_the_reference_image() {
    let _g = gpu_lock();
    let (header, frame) = three_blocks();
    let mut store = store_of(header, vec![frame]);
    let (img, _) = render(
        &mut store,
        0.0,
        &options(200, 120, CameraSpec::Named(NamedView::Iso)),
    );
    check_reference("three_blocks_iso", &img);
}

#[test]
fn odd_width_images_are_not_sheared() {
    let _g = gpu_lock();
    let header = RecordingHeader {
        scene_name: "one".into(),
        scene_text: String::new(),
        model: ModelRecord {
            blocks: vec![block([1.0, 1.0, 1.0])],
            ..ModelRecord::default()
        },
        output_interval: 0.1,
        ground_motion: None,
    };
    let frame = Frame {
        positions: vec![[0.0, 0.0, 1.0]],
        orientations: vec![[0.0, 0.0, 0.0, 1.0]],
        block_state: vec![BlockState::Broken as u8],
        ..Frame::default()
    };
    let mut store = store_of(header, vec![frame]);
    let (img, _) = render(
        &mut store,
        0.0,
        &options(333, 101, CameraSpec::Named(NamedView::Top)),
    );
    assert_eq!(img.pixels.len(), 333 * 101 * 4);
    let red = |p: [u8; 4]| p[0] > 120 && p[1] < 60 && p[2] < 60;
    // Each row crossing the block has its red run centred on the image's middle
    // column; rows read with the wrong stride would drift sideways.
    let mut rows = 0;
    for y in 0..101 {
        let xs: Vec<u32> = (0..333).filter(|&x| red(img.pixel(x, y))).collect();
        if let (Some(&a), Some(&b)) = (xs.first(), xs.last()) {
            let mid = (a + b) as f32 / 2.0;
            assert!((mid - 166.0).abs() <= 2.0, "row {y}: red from {a} to {b}");
            rows += 1;
        }
    }
    assert!(rows > 20, "block covers only {rows} rows");
}

#[test]
fn empty_scene_draws_only_ground_and_sky() {
    let _g = gpu_lock();
    let header = RecordingHeader {
        scene_name: "empty".into(),
        scene_text: String::new(),
        model: ModelRecord::default(),
        output_interval: 0.1,
        ground_motion: None,
    };
    let mut store = store_of(header, vec![Frame::default()]);
    let (img, _) = render(
        &mut store,
        0.0,
        &options(64, 48, CameraSpec::Named(NamedView::Iso)),
    );
    for p in img.pixels.chunks(4) {
        let spread = p[..3].iter().max().unwrap() - p[..3].iter().min().unwrap();
        assert!(spread < 40, "a saturated pixel in an empty scene: {p:?}");
    }
    let _ = Bounds::of_spheres([]);
}

#[test]
fn one_frame_recording_renders_to_a_png_file() {
    let _g = gpu_lock();
    let (header, frame) = three_blocks();
    let mut store = store_of(header, vec![frame]);
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("snap.png");
    offscreen::render_png(
        &mut store,
        0.0,
        &out,
        &options(96, 64, CameraSpec::Named(NamedView::Front)),
    )
    .unwrap();
    let img = offscreen::read_png(&out).unwrap();
    assert_eq!((img.width, img.height), (96, 64));
    // The crushed block is red somewhere in the picture.
    assert!(
        img.pixels
            .chunks(4)
            .any(|p| p[0] > 120 && p[1] < 50 && p[2] < 50)
    );
}

#[test]
fn series_writes_pngs_and_a_gif() {
    let _g = gpu_lock();
    let header = viewer::synthetic::building(1, 2, 1);
    let frames = viewer::synthetic::collapse(&header, 4, 0.6);
    let mut store = store_of(header, frames);
    let dir = tempfile::tempdir().unwrap();
    let written = offscreen::render_series(
        &mut store,
        0.25,
        dir.path(),
        true,
        &options(80, 60, CameraSpec::Named(NamedView::Iso)),
    )
    .unwrap();
    // 0, 0.25, 0.5 and the last frame at 0.6, plus the GIF.
    assert_eq!(written.len(), 5);
    assert!(
        written
            .iter()
            .all(|p| std::fs::metadata(p).unwrap().len() > 0)
    );
    assert!(written.last().unwrap().ends_with("series.gif"));
}

#[test]
fn bad_requests_are_errors_not_panics() {
    let _g = gpu_lock();
    let (header, frame) = three_blocks();
    let mut store = store_of(header, vec![frame]);
    let dir = tempfile::tempdir().unwrap();
    let o = options(32, 32, CameraSpec::Named(NamedView::Iso));
    let err = offscreen::render_png(&mut store, 5.0, &dir.path().join("a.png"), &o).unwrap_err();
    assert!(
        matches!(
            err,
            OffscreenError::Store(StoreError::TimeOutOfRange { .. })
        ),
        "{err}"
    );
    let err = offscreen::render_png(&mut store, 0.0, Path::new("/nonexistent-dir/a.png"), &o)
        .unwrap_err();
    assert!(matches!(err, OffscreenError::Io { .. }), "{err}");
    assert!(err.to_string().contains("/nonexistent-dir/a.png"));
    let err = OffscreenRenderer::new(0, 10).err().unwrap();
    assert!(err.to_string().contains("0x10"), "{err}");
}

/// Three stacks of two 2 m cubes along x, each pair joined by ten equal springs:
/// none, one and six of them crushed. The worst state of both damaged stacks is
/// "crushed/fractured"; their damage indices are 0.1 and 0.6.
fn three_stacks() -> (RecordingHeader, Frame) {
    use engine::record::{InterfaceRecord, SpringKind, SpringRecord};
    let mut interfaces = Vec::new();
    let mut springs = Vec::new();
    let mut positions = Vec::new();
    for k in 0..3u32 {
        let x = -4.0 + 4.0 * k as f64;
        positions.push([x, 0.0, 1.0]);
        positions.push([x, 0.0, 3.0]);
        interfaces.push(InterfaceRecord {
            block_a: 2 * k,
            block_b: 2 * k + 1,
            spring_start: 10 * k,
            spring_count: 10,
        });
        springs.extend((0..10).map(|_| SpringRecord {
            interface: k,
            kind: SpringKind::ConcreteCore,
            local: [0.0, 0.0],
            area: 0.04,
        }));
    }
    let mut spring_states = vec![0u8; 30];
    spring_states[10] = 3;
    spring_states[20..26].fill(3);
    let header = RecordingHeader {
        scene_name: "three stacks".into(),
        scene_text: String::new(),
        model: ModelRecord {
            blocks: vec![block([1.0; 3]); 6],
            interfaces,
            springs,
            ..ModelRecord::default()
        },
        output_interval: 0.1,
        ground_motion: None,
    };
    let b = BlockState::Broken as u8;
    let frame = Frame {
        time: 0.0,
        positions,
        orientations: vec![[0.0, 0.0, 0.0, 1.0]; 6],
        velocities: vec![[0.0; 3]; 6],
        block_damage: vec![0.0, 0.0, 0.1, 0.1, 0.6, 0.6],
        block_state: vec![0, 0, b, b, b, b],
        spring_states,
        ..Frame::default()
    };
    (header, frame)
}

#[test]
fn damage_index_colours_blocks_by_their_lost_capacity() {
    let _g = gpu_lock();
    let (header, frame) = three_stacks();
    let tops: Vec<Vec3> = [-4.0f32, 0.0, 4.0]
        .into_iter()
        .map(|x| Vec3::new(x, 0.0, 4.0))
        .collect();
    let mut store = store_of(header, vec![frame]);
    let mut o = options(240, 160, CameraSpec::Named(NamedView::Top));
    o.colour = ColourMode::Damage;
    let (img, camera) = render(&mut store, 0.0, &o);
    for (top, d) in tops.iter().zip([0.0f32, 0.1, 0.6]) {
        let (x, y) = camera.project(*top, 240.0, 160.0).unwrap();
        let px = img.pixel(x as u32, y as u32);
        let want = expected_top(viewer::colour::damage_index_srgb(d));
        assert!(
            close(px, want, 14.0),
            "index {d} at ({x}, {y}): got {px:?}, want {want:?}"
        );
    }
    // The one-crushed-spring stack is yellow, not the red of a crushed block;
    // the worst-state mode keeps painting it red.
    let (x, y) = camera.project(tops[1], 240.0, 160.0).unwrap();
    let red = expected_top(DAMAGE_SRGB[BlockState::Broken as usize]);
    assert!(!close(img.pixel(x as u32, y as u32), red, 30.0));
    o.colour = ColourMode::State;
    let (img, _) = render(&mut store, 0.0, &o);
    assert!(close(img.pixel(x as u32, y as u32), red, 14.0));
}

/// Pixels of `img` inside the rectangle, as (x, y, rgba).
fn region(img: &Image, x0: u32, y0: u32, x1: u32, y1: u32) -> Vec<[u8; 4]> {
    let mut out = Vec::new();
    for y in y0..y1.min(img.height) {
        for x in x0..x1.min(img.width) {
            out.push(img.pixel(x, y));
        }
    }
    out
}

fn near(p: [u8; 4], c: [u8; 3], tol: u8) -> bool {
    (0..3).all(|k| p[k].abs_diff(c[k]) <= tol)
}

#[test]
fn annotations_are_drawn_by_default_and_absent_when_clean() {
    let _g = gpu_lock();
    let (header, frame) = three_stacks();
    let mut store = store_of(header, vec![frame]);
    let mut o = options(640, 400, CameraSpec::Named(NamedView::Iso));
    o.colour = ColourMode::Damage;
    o.annotate = true;
    let (annotated, _) = render(&mut store, 0.0, &o);
    o.annotate = false;
    let (clean, _) = render(&mut store, 0.0, &o);
    let (w, h) = (640, 400);
    let ink = |p: &[u8; 4]| p[0] < 80 && p[1] < 80 && p[2] < 80;
    // Title and time: dark text on a light panel at the top left.
    let title = region(&annotated, 0, 0, w / 3, h / 6);
    assert!(
        title.iter().filter(|p| ink(p)).count() > 40,
        "no title text"
    );
    assert!(!region(&clean, 0, 0, w / 3, h / 6).iter().any(ink));
    // The colour bar at the top right holds both ends of the damage ramp.
    let bar = region(&annotated, w * 3 / 4, 0, w, h / 2);
    for d in [0.0f32, 0.3, 1.0] {
        let c = viewer::colour::damage_index_srgb(d);
        assert!(bar.iter().any(|p| near(*p, c, 3)), "bar lacks {c:?}");
    }
    let clean_bar = region(&clean, w * 3 / 4, 0, w, h / 2);
    let top = viewer::colour::damage_index_srgb(1.0);
    assert!(!clean_bar.iter().any(|p| near(*p, top, 3)));
    // The axis triad at the bottom left: red x, green y, blue z.
    let corner = region(&annotated, 0, h * 2 / 3, w / 5, h);
    for c in viewer::annotate::AXIS_SRGB {
        assert!(corner.iter().any(|p| near(*p, c, 10)), "triad lacks {c:?}");
    }
    // Nothing else changes: the middle of the picture is the same.
    assert_eq!(
        region(&annotated, w / 3, h / 3, w * 2 / 3, h * 2 / 3),
        region(&clean, w / 3, h / 3, w * 2 / 3, h * 2 / 3)
    );
}

#[test]
fn discrete_modes_get_swatches_in_the_legend() {
    let _g = gpu_lock();
    let (header, frame) = three_stacks();
    let mut store = store_of(header, vec![frame]);
    let mut o = options(640, 400, CameraSpec::Named(NamedView::Iso));
    o.annotate = true;
    o.colour = ColourMode::State;
    let (img, _) = render(&mut store, 0.0, &o);
    let legend = region(&img, img.width * 3 / 5, 0, img.width, img.height / 2);
    for s in [
        BlockState::Intact,
        BlockState::Cracked,
        BlockState::FreeDebris,
    ] {
        let c = DAMAGE_SRGB[s as usize];
        assert!(
            legend.iter().filter(|p| near(**p, c, 2)).count() > 20,
            "no swatch for {s:?}"
        );
    }
}
