//! `rubble bench`: throughput of the engine on frames of growing size, as a
//! table or (`--json`) as a record for `scripts/perf-table.sh` and for
//! comparing runs.

use std::process::ExitCode;

use serde::Serialize;

#[derive(clap::Args, Debug)]
pub struct BenchArgs {
    /// Storey counts to measure.
    #[arg(long, value_delimiter = ',', default_value = "3,10,20")]
    pub storeys: Vec<usize>,
    /// Bays in each direction.
    #[arg(long, default_value_t = 3)]
    pub bays: usize,
    /// Steps per measurement.
    #[arg(long, default_value_t = 2000)]
    pub steps: u64,
    /// Print one JSON document (machine, then one record per frame with every
    /// stage's time) instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// The machine a record was taken on.
#[derive(Serialize)]
struct Machine {
    threads: usize,
    cpu: String,
    cores: usize,
    /// 1-minute load average before the first measurement (other work running).
    load_average: Option<f64>,
}

#[derive(Serialize)]
struct Stage {
    name: String,
    seconds: f64,
    /// Share of the step loop's wall time.
    share: f64,
}

#[derive(Serialize)]
struct Frame {
    storeys: usize,
    bays: usize,
    blocks: usize,
    springs: usize,
    steps: u64,
    time_step_s: f64,
    wall_s: f64,
    bond_wall_s: f64,
    updates_per_s: f64,
    bond_updates_per_s: f64,
    wall_per_simulated_s: f64,
    /// Bytes the bond stage moves per spring and step (from the layout).
    bond_bytes_per_spring: f64,
    /// Those bytes at the measured bond rate [bytes/s].
    bond_bandwidth: f64,
    stages: Vec<Stage>,
}

#[derive(Serialize)]
struct Record {
    machine: Machine,
    frames: Vec<Frame>,
}

/// The machine's processor name and 1-minute load average, where Linux says.
fn machine() -> Machine {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| "unknown".to_string());
    let load_average = std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|s| s.split_whitespace().next().and_then(|v| v.parse().ok()));
    Machine {
        threads: rayon::current_num_threads(),
        cpu,
        cores: std::thread::available_parallelism().map_or(1, |n| n.get()),
        load_average,
    }
}

fn frame(t: &engine::bench::Throughput, bays: usize) -> Frame {
    Frame {
        storeys: t.storeys,
        bays,
        blocks: t.blocks,
        springs: t.springs,
        steps: t.steps,
        time_step_s: t.time_step,
        wall_s: t.wall,
        bond_wall_s: t.bond_wall,
        updates_per_s: t.updates_per_second(),
        bond_updates_per_s: t.bond_updates_per_second(),
        wall_per_simulated_s: t.wall_per_simulated_second(),
        bond_bytes_per_spring: t.bond_bytes_per_spring(),
        bond_bandwidth: t.bond_bandwidth(),
        stages: t
            .stages
            .iter()
            .map(|s| Stage {
                name: s.name.clone(),
                seconds: s.seconds,
                share: s.seconds / t.wall,
            })
            .collect(),
    }
}

pub fn run(args: BenchArgs) -> anyhow::Result<ExitCode> {
    if args.json {
        let machine = machine();
        let frames = args
            .storeys
            .iter()
            .map(|&s| frame(&engine::bench::measure(s, args.bays, args.steps), args.bays))
            .collect();
        let record = Record { machine, frames };
        println!("{}", serde_json::to_string_pretty(&record)?);
        return Ok(ExitCode::SUCCESS);
    }
    println!(
        "threads {}  (a {}x{}-bay RC frame, beam-column-joint, 4 blocks/column, 6/beam)",
        rayon::current_num_threads(),
        args.bays,
        args.bays
    );
    println!(
        "{:>7} {:>7} {:>8} {:>10} {:>16} {:>16} {:>14} {:>12}",
        "storeys",
        "blocks",
        "springs",
        "step [s]",
        "updates/s (all)",
        "updates/s (bond)",
        "wall/sim s",
        "bond GB/s"
    );
    for &s in &args.storeys {
        let t = engine::bench::measure(s, args.bays, args.steps);
        println!(
            "{:>7} {:>7} {:>8} {:>10.2e} {:>14.1} M {:>14.1} M {:>12.1} s {:>12.2}",
            t.storeys,
            t.blocks,
            t.springs,
            t.time_step,
            t.updates_per_second() / 1e6,
            t.bond_updates_per_second() / 1e6,
            t.wall_per_simulated_second(),
            t.bond_bandwidth() / 1e9
        );
    }
    Ok(ExitCode::SUCCESS)
}
