//! `rubble sweep slurm` through a real Slurm: a single-node cluster on
//! localhost (munged, slurmctld and slurmd started here, as root, on private
//! ports, socket and state folders), a tiny sweep submitted as a job array
//! with sbatch, its results collected, and the daemons stopped. Slurm that
//! cannot be started fails the test: scripts/setup.sh installs slurm-wlm and
//! munge.

use std::net::TcpListener;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use crate::common::{rubble, succeed};

const ASSETS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/ground-motions");

/// Daemons started by the test, stopped (by their ids) when it ends.
struct Daemons(Vec<(&'static str, Child)>);

impl Drop for Daemons {
    fn drop(&mut self) {
        for (_, c) in self.0.iter_mut().rev() {
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

fn free_port() -> u16 {
    TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

fn start(d: &mut Daemons, name: &'static str, cmd: &mut Command, log: &Path) {
    let log = std::fs::File::create(log).unwrap();
    let child = cmd
        .stdout(log.try_clone().unwrap())
        .stderr(log)
        .spawn()
        .unwrap_or_else(|e| panic!("cannot start {name} ({e}): run scripts/setup.sh"));
    d.0.push((name, child));
}

/// Waits until `check` passes, failing with the logs after a minute.
fn wait_for(what: &str, dir: &Path, mut check: impl FnMut() -> bool) {
    let t = Instant::now();
    while !check() {
        if t.elapsed() > Duration::from_secs(60) {
            let logs: Vec<String> = ["munged.log", "slurmctld.log", "slurmd.log"]
                .iter()
                .map(|f| {
                    format!(
                        "--- {f}\n{}",
                        std::fs::read_to_string(dir.join(f)).unwrap_or_default()
                    )
                })
                .collect();
            panic!("{what} did not come up:\n{}", logs.join("\n"));
        }
        std::thread::sleep(Duration::from_millis(200));
    }
}

/// Brings up munge and a one-node Slurm in `dir`; returns its slurm.conf.
fn cluster(dir: &Path, d: &mut Daemons) -> PathBuf {
    assert!(
        is_root(),
        "the Slurm test starts slurmctld and slurmd as root"
    );
    let key_dir = dir.join("munge-key");
    let sock_dir = dir.join("munge");
    for sub in ["state", "spool"] {
        std::fs::create_dir_all(dir.join(sub)).unwrap();
    }
    std::fs::create_dir_all(&key_dir).unwrap();
    std::fs::create_dir_all(&sock_dir).unwrap();
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&key_dir, std::fs::Permissions::from_mode(0o700)).unwrap();
    std::fs::set_permissions(&sock_dir, std::fs::Permissions::from_mode(0o755)).unwrap();
    let key: Vec<u8> = (0..1024u32)
        .map(|i| (i.wrapping_mul(2_654_435_761) >> 13) as u8)
        .collect();
    let key_file = key_dir.join("munge.key");
    std::fs::write(&key_file, key).unwrap();
    std::fs::set_permissions(&key_file, std::fs::Permissions::from_mode(0o600)).unwrap();
    let socket = sock_dir.join("munge.socket");
    start(
        d,
        "munged",
        Command::new("munged")
            .args(["--foreground", "--force", "--socket"])
            .arg(&socket)
            .arg("--key-file")
            .arg(&key_file)
            .arg("--pid-file")
            .arg(key_dir.join("munged.pid"))
            .arg("--seed-file")
            .arg(key_dir.join("munged.seed"))
            .arg("--log-file")
            .arg(dir.join("munged.log")),
        &dir.join("munged.out"),
    );
    wait_for("munged", dir, || socket.exists());
    let cpus = std::thread::available_parallelism().map_or(1, |n| n.get());
    let p = |f: &str| dir.join(f).display().to_string();
    let conf = format!(
        "ClusterName=rubbletest
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket={socket}
StateSaveLocation={state}
SlurmdSpoolDir={spool}
SlurmctldPidFile={ctld_pid}
SlurmdPidFile={d_pid}
SlurmctldLogFile={ctld_log}
SlurmdLogFile={d_log}
SlurmctldPort={ctld_port}
SlurmdPort={d_port}
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=localhost CPUs={cpus} State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
",
        socket = socket.display(),
        state = p("state"),
        spool = p("spool"),
        ctld_pid = p("slurmctld.pid"),
        d_pid = p("slurmd.pid"),
        ctld_log = p("slurmctld.log"),
        d_log = p("slurmd.log"),
        ctld_port = free_port(),
        d_port = free_port(),
    );
    let conf_file = dir.join("slurm.conf");
    std::fs::write(&conf_file, conf).unwrap();
    start(
        d,
        "slurmctld",
        Command::new("slurmctld")
            .args(["-D", "-i", "-f"])
            .arg(&conf_file),
        &dir.join("slurmctld.out"),
    );
    start(
        d,
        "slurmd",
        Command::new("slurmd")
            .args(["-D", "-N", "localhost", "-f"])
            .arg(&conf_file),
        &dir.join("slurmd.out"),
    );
    wait_for("the Slurm node", dir, || {
        Command::new("sinfo")
            .args(["-h", "-o", "%T"])
            .env("SLURM_CONF", &conf_file)
            .stderr(Stdio::null())
            .output()
            .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "idle")
    });
    conf_file
}

fn is_root() -> bool {
    Command::new("id")
        .arg("-u")
        .output()
        .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "0")
}

#[test]
fn a_sweep_runs_as_a_slurm_job_array_end_to_end() {
    let dir = tempfile::tempdir().unwrap();
    let mut daemons = Daemons(Vec::new());
    let conf = cluster(&dir.path().join("slurm"), &mut daemons);

    let scene = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/models/portal-frame.toml"
    ))
    .unwrap()
    .replace("end_time_s = 1.0", "end_time_s = 0.3")
    .replace("output_interval_s = 0.02", "output_interval_s = 0.05")
    .replace("duration_s = 1.0", "duration_s = 0.2")
    .replace("ramp_s = 0.4", "ramp_s = 0.1")
    .replace("blocks_per_column = 4", "blocks_per_column = 2")
    .replace("blocks_per_beam = 6", "blocks_per_beam = 2");
    let scene = format!(
        "{scene}\n[ground_motion]\nx = \"{ASSETS}/RSN6_IMPVALL.I_I-ELC180.AT2\"\nduration_s = 2.0\n"
    );
    std::fs::write(dir.path().join("portal.toml"), scene).unwrap();
    let sweep = dir.path().join("sweep.toml");
    std::fs::write(
        &sweep,
        format!(
            r#"[sweep]
name = "portal on slurm"
scene = "portal.toml"
output = "out"

[records]
files = ["{ASSETS}/RSN6_IMPVALL.I_I-ELC180.AT2", "{ASSETS}/RSN6_IMPVALL.I_I-ELC270.AT2"]

[intensity]
pga_g = [0.1, 0.2]

[slurm]
partition = "debug"
time = "00:05:00"
cpus_per_task = 1
runs_per_task = 2
"#
        ),
    )
    .unwrap();

    // --dry-run writes the script and submits nothing.
    let dry = succeed(rubble().args(["sweep", "slurm", "--dry-run"]).arg(&sweep));
    let script_file = dir.path().join("out/slurm/sweep.sbatch");
    let script = std::fs::read_to_string(&script_file).unwrap();
    assert!(dry.contains("2 array task(s) for 4 task(s)"), "{dry}");
    for want in [
        "#SBATCH --array=0-1",
        "#SBATCH --partition=debug",
        "#SBATCH --time=00:05:00",
        "#SBATCH --cpus-per-task=1",
        "--array-index \"$SLURM_ARRAY_TASK_ID\"",
    ] {
        assert!(script.contains(want), "missing {want:?} in\n{script}");
    }
    assert!(
        !dir.path().join("out/runs").exists(),
        "a dry run runs nothing"
    );

    let out = succeed(
        rubble()
            .args(["sweep", "slurm", "--wait"])
            .arg(&sweep)
            .env("SLURM_CONF", &conf),
    );
    assert!(out.contains("submitted  job "), "{out}");
    // Both array tasks ran, each its two runs.
    for a in 0..2 {
        let log = std::fs::read_to_string(dir.path().join(format!("out/slurm/task-{a}.out")))
            .unwrap_or_else(|e| panic!("array task {a} left no output ({e}):\n{out}"));
        assert!(log.contains("2 task(s)"), "{log}");
        assert!(log.contains("2 ran"), "{log}");
    }
    let csv = std::fs::read_to_string(dir.path().join("out/results.csv")).unwrap();
    assert_eq!(csv.lines().count(), 5, "{csv}");
    for record in ["RSN6_IMPVALL.I_I-ELC180", "RSN6_IMPVALL.I_I-ELC270"] {
        assert_eq!(csv.matches(&format!(",{record},")).count(), 2, "{csv}");
    }
    // Collecting again reads the same results.
    let again = succeed(rubble().args(["sweep", "collect"]).arg(&sweep));
    assert!(again.contains("results.csv"), "{again}");
    assert_eq!(
        std::fs::read_to_string(dir.path().join("out/results.csv")).unwrap(),
        csv
    );
    drop(daemons);
}
