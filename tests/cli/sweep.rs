//! `rubble sweep plan | run | collect` end to end on a tiny frame: the runs a
//! sweep file implies, errors that name the file, line and field, a local
//! parallel sweep with its tables, fragility and plots, resumption, and an
//! IDA's hunt and bisection.

use std::path::{Path, PathBuf};

use crate::common::{rubble, succeed};

const ASSETS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/ground-motions");

/// A one-bay portal frame on coarse blocks, a fraction of a second long.
fn scene(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/models/portal-frame.toml"
    ))
    .unwrap()
    .replace("end_time_s = 1.0", "end_time_s = 0.6")
    .replace("output_interval_s = 0.02", "output_interval_s = 0.05")
    .replace("duration_s = 1.0", "duration_s = 0.2")
    .replace("ramp_s = 0.4", "ramp_s = 0.1")
    .replace("blocks_per_column = 4", "blocks_per_column = 2")
    .replace("blocks_per_beam = 6", "blocks_per_beam = 2")
    .replace(
        "damping = { mass_proportional_per_s = 0.5 }",
        "contacts = true\ndamping = { mass_proportional_per_s = 0.5 }",
    );
    let text = format!(
        "{text}\n[ground_motion]\nx = \"{ASSETS}/RSN6_IMPVALL.I_I-ELC180.AT2\"\ntarget_pga_g = 0.3\n"
    );
    let p = dir.join("portal.toml");
    std::fs::write(&p, text).unwrap();
    p
}

/// Two records (an AT2 file and a column record with its time file), and two
/// removal patterns: none, or both ground-storey columns blown at the start.
fn sweep_text(intensity: &str) -> String {
    format!(
        r#"[sweep]
name = "portal sweep"
scene = "portal.toml"
output = "out"

[set]
"ground_motion.duration_s" = 2.0

[records]
folder = "{ASSETS}/oq-vmtk-cloud"
pattern = "acc_1*.csv"
time_pattern = "time_1*.csv"
units = "g"

[intensity]
{intensity}

[[vary]]
key = "events"
name = "removal"
values = [[], [{{ at_s = 0.0, action = "remove", select = {{ kind = "column", storey = 1 }} }}]]
labels = ["none", "columns"]
"#
    )
}

fn setup(intensity: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    scene(dir.path());
    let sweep = dir.path().join("sweep.toml");
    std::fs::write(&sweep, sweep_text(intensity)).unwrap();
    (dir, sweep)
}

fn fails(cmd: &mut std::process::Command) -> String {
    let out = cmd.output().unwrap();
    assert!(
        !out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn plan_lists_the_runs_and_their_cost() {
    let (_dir, sweep) = setup("pga_g = [0.1, 0.2]");
    let out = succeed(rubble().args(["sweep", "plan"]).arg(&sweep));
    // acc_1, acc_10, acc_11, acc_12 match `acc_1*`: 4 records x 2 patterns x 2 levels.
    assert!(out.contains("16 task(s), 16 run(s)"), "{out}");
    for want in [
        "acc_1 / removal=none / pga-0.1000g",
        "acc_12 / removal=columns / pga-0.2000g",
    ] {
        assert!(out.contains(want), "missing {want:?} in\n{out}");
    }
    // Natural order: acc_1 before acc_10.
    assert!(out.find("acc_1 /").unwrap() < out.find("acc_10 /").unwrap());
}

#[test]
fn bad_sweep_files_name_file_line_and_field() {
    let cases = [
        (
            "pga_g = [0.1, -0.2]",
            "intensity.pga_g[1]",
            "must be a positive number",
        ),
        (
            "pga_g = [0.1]\nscale = [1.0]",
            "intensity",
            "exactly one of",
        ),
        (
            "ida = { start_g = 0.1, step_g = 0.1, max_g = 1.0, tolerance_g = 0.2 }",
            "intensity.ida.tolerance_g",
            "not finer than step_g",
        ),
    ];
    for (intensity, field, reason) in cases {
        let (_dir, sweep) = setup(intensity);
        let err = fails(rubble().args(["sweep", "plan"]).arg(&sweep));
        assert!(err.contains("sweep.toml:"), "{err}");
        assert!(err.contains(&format!("field `{field}`")), "{err}");
        assert!(err.contains(reason), "{err}");
    }
    // A collapse drift that is not a drift ratio.
    let (_dir, sweep) = setup("pga_g = [0.1]");
    let text = std::fs::read_to_string(&sweep).unwrap().replace(
        "output = \"out\"\n",
        "output = \"out\"\ncollapse_drift = 10.0\n",
    );
    std::fs::write(&sweep, text).unwrap();
    let err = fails(rubble().args(["sweep", "plan"]).arg(&sweep));
    assert!(err.contains("sweep.toml:5:"), "{err}");
    assert!(err.contains("field `sweep.collapse_drift`"), "{err}");
    assert!(err.contains("between 0 and 1"), "{err}");
    // A key that the base scene cannot take is refused with the run, the
    // sweep's line and the scene's own reason.
    let (dir, sweep) = setup("pga_g = [0.1]");
    let text = std::fs::read_to_string(&sweep)
        .unwrap()
        .replace("[set]\n", "[set]\n\"frame.blocks_per_column\" = 0\n");
    std::fs::write(&sweep, text).unwrap();
    let err = fails(rubble().args(["sweep", "plan"]).arg(&sweep));
    assert!(err.contains("sweep.toml:3:"), "{err}");
    assert!(err.contains("field `sweep.scene`"), "{err}");
    assert!(err.contains("blocks_per_column"), "{err}");
    // An index past the end of the base scene's array.
    let text = sweep_text("pga_g = [0.1]").replace("key = \"events\"", "key = \"events[2].at_s\"");
    std::fs::write(&sweep, text).unwrap();
    let err = fails(rubble().args(["sweep", "plan"]).arg(&sweep));
    assert!(err.contains("field `vary[0].key`"), "{err}");
    drop(dir);
}

/// Reads results.csv as rows of named cells.
fn table(out: &Path) -> Vec<std::collections::HashMap<String, String>> {
    let text = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let mut lines = text.lines();
    let head: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    lines
        .map(|l| {
            head.iter()
                .cloned()
                .zip(l.split(',').map(String::from))
                .collect()
        })
        .collect()
}

fn png(path: &Path) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{}", path.display());
    assert!(bytes.len() > 10_000, "{} is a real picture", path.display());
}

#[test]
fn a_local_sweep_runs_in_parallel_writes_results_and_resumes() {
    let (dir, sweep) = setup("pga_g = [0.1, 0.2]");
    let out = succeed(rubble().args(["sweep", "run", "--jobs", "2"]).arg(&sweep));
    assert!(out.contains("16 run(s)"), "{out}");
    assert_eq!(
        out.matches("ETA").count(),
        16,
        "one progress line per run:\n{out}"
    );
    let dir_out = dir.path().join("out");
    let rows = table(&dir_out);
    assert_eq!(rows.len(), 16);
    for r in &rows {
        // Blown columns bring the frame down; the tiny PGAs leave it standing.
        let blown = r["removal"] == "columns";
        assert_eq!(r["collapsed"], blown.to_string(), "{r:?}");
        assert_eq!(!r["collapse_time_s"].is_empty(), blown, "{r:?}");
    }
    // The applied peak (of the baseline-corrected motion) scales with the level.
    let pga = |record: &str, level: &str| -> f64 {
        rows.iter()
            .find(|r| r["record"] == record && r["removal"] == "none" && r["level"] == level)
            .unwrap()["pga_g"]
            .parse()
            .unwrap()
    };
    for record in ["acc_1", "acc_10", "acc_11", "acc_12"] {
        let (a, b) = (pga(record, "pga-0.1000g"), pga(record, "pga-0.2000g"));
        assert!(
            (b / a - 2.0).abs() < 2e-3 && (a / 0.1 - 1.0).abs() < 0.3,
            "{record}: {a} {b}"
        );
    }
    let md = std::fs::read_to_string(dir_out.join("results.md")).unwrap();
    assert!(md.contains("| acc_1 | none | pga-0.1000g |"), "{md}");
    assert!(md.contains("## Collapse fragility"), "{md}");
    png(&dir_out.join("fragility.png"));
    let run = dir_out.join("runs/acc_1/removal=none/pga-0.1000g");
    for f in ["scene.toml", "result.toml", "histories.csv"] {
        assert!(run.join(f).is_file(), "{f}");
    }
    let histories = std::fs::read_to_string(run.join("histories.csv")).unwrap();
    assert!(
        histories.starts_with("time_s,ground_acc_x_m_s2"),
        "{histories}"
    );
    assert!(histories.lines().count() > 10);

    // Resumed: nothing runs again, the results stay as they were.
    let result = std::fs::read_to_string(run.join("result.toml")).unwrap();
    let again = succeed(rubble().args(["sweep", "run"]).arg(&sweep));
    assert!(
        again.contains("0 ran") && again.contains("16 finished before"),
        "{again}"
    );
    assert_eq!(
        std::fs::read_to_string(run.join("result.toml")).unwrap(),
        result
    );

    // A run whose result is lost (an interrupted sweep) is the only one redone;
    // a new level adds only its own runs.
    std::fs::remove_file(run.join("result.toml")).unwrap();
    let text = std::fs::read_to_string(&sweep)
        .unwrap()
        .replace("pga_g = [0.1, 0.2]", "pga_g = [0.1, 0.2, 0.15]");
    std::fs::write(&sweep, text).unwrap();
    let third = succeed(rubble().args(["sweep", "run"]).arg(&sweep));
    assert!(
        third.contains("9 ran") && third.contains("15 finished before"),
        "{third}"
    );
    assert_eq!(table(&dir_out).len(), 24);
}

#[test]
fn an_ida_hunts_up_to_collapse_then_bisects() {
    let (dir, sweep) =
        setup("ida = { start_g = 0.1, step_g = 0.1, max_g = 0.3, tolerance_g = 0.05 }");
    let plan = succeed(rubble().args(["sweep", "plan"]).arg(&sweep));
    assert!(plan.contains("IDA 0.100..0.300 g"), "{plan}");
    succeed(rubble().args(["sweep", "run"]).arg(&sweep));
    let out = dir.path().join("out");
    let rows = table(&out);
    for record in ["acc_1", "acc_10", "acc_11", "acc_12"] {
        let levels = |removal: &str| -> Vec<String> {
            rows.iter()
                .filter(|r| r["record"] == record && r["removal"] == removal)
                .map(|r| r["level"].clone())
                .collect()
        };
        // Standing: the hunt to the highest level. Blown: collapse at the
        // first level, then a bisection to within 0.05 g of zero.
        assert_eq!(
            levels("none"),
            ["pga-0.1000g", "pga-0.2000g", "pga-0.3000g"]
        );
        assert_eq!(levels("columns"), ["pga-0.1000g", "pga-0.0500g"]);
    }
    png(&out.join("ida.png"));
    let fr = std::fs::read_to_string(out.join("fragility.md")).unwrap();
    assert!(fr.contains("removal = none"), "{fr}");
    assert!(fr.contains("4 censored"), "{fr}");
}
