//! `rubble bench`: throughput of the engine on frames of growing size.

use std::process::ExitCode;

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
}

pub fn run(args: BenchArgs) -> anyhow::Result<ExitCode> {
    println!(
        "threads {}  (a {}x{}-bay RC frame, beam-column-joint, 4 blocks/column, 6/beam)",
        rayon::current_num_threads(),
        args.bays,
        args.bays
    );
    println!(
        "{:>7} {:>7} {:>8} {:>10} {:>16} {:>16} {:>14}",
        "storeys",
        "blocks",
        "springs",
        "step [s]",
        "updates/s (all)",
        "updates/s (bond)",
        "wall/sim s"
    );
    for &s in &args.storeys {
        let t = engine::bench::measure(s, args.bays, args.steps);
        println!(
            "{:>7} {:>7} {:>8} {:>10.2e} {:>14.1} M {:>14.1} M {:>12.1} s",
            t.storeys,
            t.blocks,
            t.springs,
            t.time_step,
            t.updates_per_second() / 1e6,
            t.bond_updates_per_second() / 1e6,
            t.wall_per_simulated_second()
        );
    }
    Ok(ExitCode::SUCCESS)
}
