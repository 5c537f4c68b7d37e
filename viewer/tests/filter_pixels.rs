//! The "show" filters in real pixels from the software rasteriser: a section plane
//! hides the blocks beyond it, a hidden member kind or storey disappears, and the
//! window's screenshot writes what `rubble render` writes, filters and caption
//! included.

use std::collections::BTreeSet;
use std::sync::Mutex;

use engine::record::{BlockRecord, BlockState, Frame, MemberKind, ModelRecord, RecordingHeader};
use glam::Vec3;
use viewer::app::ViewerState;
use viewer::camera::{Camera, CameraSpec, NamedView};
use viewer::colour::KIND_SRGB;
use viewer::filter::{BlockFilter, SectionPlane};
use viewer::offscreen::{self, Image, OffscreenRenderer};
use viewer::store::{FrameStore, MemorySource};
use viewer::{ColourMode, RenderOptions};

/// One device at a time: the GL driver does not like being opened from many threads.
static GPU: Mutex<()> = Mutex::new(());

fn gpu_lock() -> std::sync::MutexGuard<'static, ()> {
    GPU.lock().unwrap_or_else(|e| e.into_inner())
}

/// Kinds and storeys of the six blocks of [`row`], left to right.
const BLOCKS: [(MemberKind, u32); 6] = [
    (MemberKind::Column, 1),
    (MemberKind::Beam, 1),
    (MemberKind::Slab, 1),
    (MemberKind::Column, 2),
    (MemberKind::Beam, 2),
    (MemberKind::Slab, 2),
];

/// Six 2 m cubes on the ground along x, centres at x = −10, −6, …, 10.
fn row() -> FrameStore {
    let blocks = BLOCKS
        .iter()
        .enumerate()
        .map(|(i, &(kind, storey))| BlockRecord {
            half_extents: [1.0; 3],
            mass: 1.0,
            kind,
            member: i as u32,
            storey,
            grid: [i as u32, 0],
            kinematic: false,
        })
        .collect();
    let header = RecordingHeader {
        scene_name: "six blocks".into(),
        scene_text: String::new(),
        model: ModelRecord {
            blocks,
            ..ModelRecord::default()
        },
        output_interval: 0.1,
        ground_motion: None,
    };
    let frame = Frame {
        time: 0.0,
        positions: (0..6).map(|i| [-10.0 + 4.0 * i as f64, 0.0, 1.0]).collect(),
        orientations: vec![[0.0, 0.0, 0.0, 1.0]; 6],
        velocities: vec![[0.0; 3]; 6],
        block_damage: vec![0.0; 6],
        block_state: vec![BlockState::Intact as u8; 6],
        ..Frame::default()
    };
    FrameStore::new(Box::new(MemorySource::new(header, vec![frame])))
}

/// Straight down, parallel projection, coloured by kind, no annotations.
fn options(filter: BlockFilter) -> RenderOptions {
    RenderOptions {
        width: 320,
        height: 120,
        camera: CameraSpec::Named(NamedView::Top),
        colour: ColourMode::Kind,
        edges: true,
        annotate: false,
        orthographic: true,
        filter,
    }
}

fn render(store: &mut FrameStore, o: &RenderOptions) -> (Image, Camera) {
    let mut r = OffscreenRenderer::new(o.width, o.height).expect("a software adapter");
    let camera = OffscreenRenderer::camera_for(store, o).unwrap();
    (r.render_time(store, 0.0, &camera, o).unwrap(), camera)
}

/// The shade of a top face (n = +z) in `srgb`, as render/shader.wgsl lights it.
fn top_shade(srgb: [u8; 3]) -> [f32; 3] {
    let light = Vec3::new(0.45, -0.75, 1.0).normalize();
    let factor = 0.30 + 0.62 * light.z + 0.12;
    srgb.map(|v| ((v as f32 / 255.0).powf(2.2) * factor).powf(1.0 / 2.2) * 255.0)
}

fn is_kind(p: &[u8], kind: MemberKind) -> bool {
    let want = top_shade(KIND_SRGB[kind as usize]);
    (0..3).all(|k| (p[k] as f32 - want[k]).abs() <= 12.0)
}

/// Whether block `i`'s top centre shows its kind's colour.
fn drawn(img: &Image, camera: &Camera, i: usize) -> bool {
    let centre = Vec3::new(-10.0 + 4.0 * i as f32, 0.0, 2.0);
    let (x, y) = camera
        .project(centre, img.width as f32, img.height as f32)
        .unwrap();
    is_kind(&img.pixel(x as u32, y as u32), BLOCKS[i].0)
}

/// Pixels where `img` differs from `other` (in any channel by more than 8).
fn differing(img: &Image, other: &Image) -> usize {
    img.pixels
        .chunks(4)
        .zip(other.pixels.chunks(4))
        .filter(|(a, b)| (0..3).any(|k| a[k].abs_diff(b[k]) > 8))
        .count()
}

/// The picture with every block hidden: ground and sky only.
fn empty(store: &mut FrameStore) -> Image {
    let mut none = BlockFilter::default();
    for k in MemberKind::ALL {
        none.set_kind_shown(k, false);
    }
    render(store, &options(none)).0
}

#[test]
fn a_section_plane_hides_the_blocks_beyond_it() {
    let _g = gpu_lock();
    let mut store = row();
    let (full, camera) = render(&mut store, &options(BlockFilter::default()));
    assert!(
        (0..6).all(|i| drawn(&full, &camera, i)),
        "a block is missing"
    );
    let section = |s: &str| BlockFilter {
        section: Some(s.parse::<SectionPlane>().unwrap()),
        ..BlockFilter::default()
    };
    let (cut, _) = render(&mut store, &options(section("x=0")));
    for i in 0..6 {
        assert_eq!(drawn(&cut, &camera, i), i < 3, "block {i} with x=0");
    }
    // Half the blocks, half the block pixels (equal cubes seen straight down).
    let ground = empty(&mut store);
    let ratio = differing(&cut, &ground) as f64 / differing(&full, &ground) as f64;
    assert!((0.45..=0.55).contains(&ratio), "{ratio}");
    let (flipped, _) = render(&mut store, &options(section("-x=0")));
    for i in 0..6 {
        assert_eq!(drawn(&flipped, &camera, i), i >= 3, "block {i} with -x=0");
    }
    // A plane beyond every block hides nothing: the picture is unchanged.
    let (beyond, _) = render(&mut store, &options(section("x=50")));
    assert_eq!(beyond.pixels, full.pixels);
}

#[test]
fn a_hidden_member_kind_disappears_and_the_others_stay() {
    let _g = gpu_lock();
    let mut store = row();
    let (full, camera) = render(&mut store, &options(BlockFilter::default()));
    let mut filter = BlockFilter::default();
    filter.set_kind_shown(MemberKind::Beam, false);
    let (hidden, _) = render(&mut store, &options(filter));
    for i in 0..6 {
        assert_eq!(drawn(&hidden, &camera, i), i != 1 && i != 4, "block {i}");
    }
    // Two equal blocks of six are gone: a third of the block pixels.
    let ground = empty(&mut store);
    let share = differing(&hidden, &full) as f64 / differing(&full, &ground) as f64;
    assert!((0.28..=0.39).contains(&share), "{share}");
}

#[test]
fn storeys_not_ticked_are_not_drawn() {
    let _g = gpu_lock();
    let mut store = row();
    let filter = BlockFilter {
        storeys: Some(BTreeSet::from([2])),
        ..BlockFilter::default()
    };
    let (img, camera) = render(&mut store, &options(filter));
    for (i, block) in BLOCKS.iter().enumerate() {
        assert_eq!(drawn(&img, &camera, i), block.1 == 2, "block {i}");
    }
}

#[test]
fn the_screenshot_is_the_annotated_render_with_the_filters() {
    let _g = gpu_lock();
    let mut filter = BlockFilter::default();
    filter.set_kind_shown(MemberKind::Slab, false);
    let annotated = RenderOptions {
        annotate: true,
        orthographic: false,
        camera: CameraSpec::Named(NamedView::Iso),
        ..options(filter.clone())
    };
    // `rubble render`'s path.
    let mut store = row();
    let (rendered, camera) = render(&mut store, &annotated);
    // The window's: the same camera and filter, written by the screenshot button.
    let mut state = ViewerState::new(row(), None, false);
    state.update(0.0, 320.0 / 120.0);
    state.camera = camera;
    state.colour = ColourMode::Kind;
    state.filter = filter;
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("shots/screenshot.png");
    state.screenshot(&path, 320, 120).unwrap();
    let shot = offscreen::read_png(&path).unwrap();
    assert_eq!((shot.width, shot.height), (320, 120));
    assert!(shot.pixels == rendered.pixels, "the screenshot differs");
    // The caption says what is hidden: against the same picture filtered by a
    // plane that hides nothing, only the title panel (top left) differs.
    let (unfiltered, _) = render(
        &mut store,
        &RenderOptions {
            filter: BlockFilter::default(),
            ..annotated.clone()
        },
    );
    let (other_note, _) = render(
        &mut store,
        &RenderOptions {
            filter: BlockFilter {
                section: Some("z=99".parse().unwrap()),
                ..BlockFilter::default()
            },
            ..annotated
        },
    );
    let mut differing = Vec::new();
    for (k, (a, b)) in unfiltered
        .pixels
        .chunks(4)
        .zip(other_note.pixels.chunks(4))
        .enumerate()
    {
        if a != b {
            differing.push(((k % 320) as u32, (k / 320) as u32));
        }
    }
    assert!(differing.len() > 50, "no note under the time");
    assert!(
        differing.iter().all(|&(x, y)| x < 240 && y < 80),
        "pixels outside the title panel differ: {:?}",
        differing.iter().find(|&&(x, y)| x >= 240 || y >= 80)
    );
}
