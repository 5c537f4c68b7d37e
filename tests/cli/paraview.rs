//! `rubble export FILE.h5 --paraview DIR` end to end: a portal frame that loses
//! a column and falls, exported, then opened by VTK's own XML reader (Debian's
//! python3-vtk9, the VTK generation of ParaView 5.11) and checked against the
//! recording read with h5py (tests/paraview/check_series.py).

use std::path::Path;
use std::process::Command;

use crate::common::{rubble, run_to, succeed};
use engine::record::Recording;

/// The portal frame, short, with its left column removed at t = 0.
fn falling_portal(dir: &Path) -> std::path::PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("models/portal-frame.toml"))
        .unwrap()
        .replace("end_time_s = 1.0", "end_time_s = 0.3")
        .replace("output_interval_s = 0.02", "output_interval_s = 0.05")
        .replace("duration_s = 1.0", "duration_s = 0.1")
        .replace("ramp_s = 0.4", "ramp_s = 0.05")
        + "\n[[events]]\nat_s = 0.0\naction = \"remove\"\nselect = { kind = \"column\", line_x = 0 }\n";
    let scene = dir.join("portal.toml");
    std::fs::write(&scene, text).unwrap();
    scene
}

#[test]
fn paraview_series_opens_in_vtk_with_the_recorded_blocks_and_times() {
    let dir = tempfile::tempdir().unwrap();
    let scene = falling_portal(dir.path());
    let h5 = dir.path().join("portal.h5");
    succeed(&mut run_to(&scene, &h5));
    let out = dir.path().join("pv");
    let said = succeed(rubble().arg("export").arg(&h5).arg("--paraview").arg(&out));
    let rec = Recording::open(&h5).unwrap();
    let (frames, blocks) = (rec.frame_count(), rec.header().model.blocks.len());
    assert!(
        said.contains(&format!("{frames} time steps, {blocks} blocks each")),
        "{said}"
    );
    let pvd = out.join("portal.pvd");
    assert!(pvd.is_file(), "{said}");
    assert_eq!(
        std::fs::read_dir(&out).unwrap().count(),
        frames + 1,
        "one .vtu per frame and the .pvd"
    );

    let check = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/paraview/check_series.py");
    let res = Command::new("/usr/bin/python3")
        .arg(&check)
        .arg(&pvd)
        .arg(&h5)
        .output()
        .unwrap();
    let report = String::from_utf8_lossy(&res.stdout);
    assert!(
        res.status.success(),
        "{report}\n{}",
        String::from_utf8_lossy(&res.stderr)
    );
    assert!(report.contains(&format!("steps {frames}\n")), "{report}");
    assert!(report.contains(&format!("cells {blocks}\n")), "{report}");
    assert!(report.contains("cell_types [12]\n"), "{report}");
    assert!(
        report.contains("arrays damage_index,state,member_kind,storey,speed,block\n"),
        "{report}"
    );
    // The falling beam has turned: the corner check is not of a block at rest.
    let turned: f64 = report
        .split(" turned ")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("{report}"));
    assert!(turned > 1.0, "{report}");
}

#[test]
fn export_needs_a_format() {
    let res = rubble().args(["export", "nothing.h5"]).output().unwrap();
    assert!(!res.status.success());
    let err = String::from_utf8_lossy(&res.stderr);
    assert!(err.contains("required") && err.contains("--csv"), "{err}");
    let help = succeed(rubble().args(["export", "--help"]));
    assert!(
        help.contains("--paraview <DIR>") && help.contains("[alias: --vtk]"),
        "{help}"
    );
}
