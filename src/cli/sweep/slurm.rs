//! `rubble sweep slurm`: the sweep as a Slurm job array. Each array task runs
//! `[slurm] runs_per_task` of the sweep's tasks with `rubble sweep run
//! --array-index`, writing into the same output folder (a file system the
//! nodes share), so a resubmitted array skips what finished; `rubble sweep
//! collect` then gathers the results.

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use anyhow::Context;
use engine::sweep::Sweep;

use super::SlurmArgs;

pub fn run(args: SlurmArgs) -> anyhow::Result<ExitCode> {
    let sweep = super::load(&args.sweep)?;
    let plan = sweep.plan();
    // Every run's scene is checked here, before anything is queued.
    sweep.estimate(&plan)?;
    let per = sweep.slurm.runs_per_task as usize;
    let array = plan.len().div_ceil(per);
    let rubble = match &args.rubble {
        Some(p) => p.clone(),
        None => std::env::current_exe().context("cannot find this executable")?,
    };
    let sweep_file = std::path::absolute(&args.sweep)?;
    let dir = sweep.output.join("slurm");
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let script = dir.join("sweep.sbatch");
    std::fs::write(
        &script,
        script_text(&sweep, array, &rubble, &sweep_file, &dir),
    )
    .with_context(|| format!("cannot write {}", script.display()))?;
    println!(
        "wrote      {} ({array} array task(s) for {} task(s), {per} each)",
        script.display(),
        plan.len()
    );
    if args.dry_run {
        println!("submit     sbatch {}", script.display());
        return Ok(ExitCode::SUCCESS);
    }
    let mut cmd = Command::new("sbatch");
    cmd.arg("--parsable");
    if args.wait {
        cmd.arg("--wait");
    }
    let out = cmd
        .arg(&script)
        .output()
        .context("cannot run sbatch (is Slurm installed and on PATH?)")?;
    let stdout = String::from_utf8_lossy(&out.stdout);
    let id = stdout.trim().split(';').next().unwrap_or("").to_string();
    if !out.status.success() && id.is_empty() {
        anyhow::bail!(
            "sbatch refused the job ({}): {}",
            out.status,
            String::from_utf8_lossy(&out.stderr).trim()
        );
    }
    println!("submitted  job {id}");
    if !args.wait {
        println!(
            "collect    rubble sweep collect {} (once `squeue -j {id}` is empty)",
            args.sweep.display()
        );
        return Ok(ExitCode::SUCCESS);
    }
    if !out.status.success() {
        println!(
            "warning    job {id} ended with {}: see {}",
            out.status,
            dir.join("task-*.out").display()
        );
    }
    super::collect::run(&args.sweep)
}

fn quoted(p: &Path) -> String {
    format!("'{}'", p.display().to_string().replace('\'', r"'\''"))
}

/// The batch script of the array.
pub fn script_text(
    sweep: &Sweep,
    array: usize,
    rubble: &Path,
    sweep_file: &Path,
    dir: &Path,
) -> String {
    let s = &sweep.slurm;
    let name: String = engine::sweep::plan::folder_name(&sweep.name)
        .chars()
        .take(40)
        .collect();
    let mut lines = vec![
        "#!/bin/bash".to_string(),
        format!("#SBATCH --job-name={name}"),
        format!("#SBATCH --array=0-{}", array.saturating_sub(1)),
        format!("#SBATCH --output={}", dir.join("task-%a.out").display()),
        format!("#SBATCH --cpus-per-task={}", s.cpus_per_task),
        format!("#SBATCH --time={}", s.time),
    ];
    if let Some(p) = &s.partition {
        lines.push(format!("#SBATCH --partition={p}"));
    }
    if let Some(m) = &s.mem {
        lines.push(format!("#SBATCH --mem={m}"));
    }
    lines.extend(s.extra.iter().map(|e| format!("#SBATCH {e}")));
    let workdir: PathBuf = sweep_file
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default();
    lines.push(format!("#SBATCH --chdir={}", workdir.display()));
    lines.push(String::new());
    lines.push(
        "# One array task: its share of the sweep, run over the cores Slurm gave it.".to_string(),
    );
    lines.push("set -euo pipefail".to_string());
    lines.push(format!(
        "exec {} sweep run {} --array-index \"$SLURM_ARRAY_TASK_ID\" --jobs \"${{SLURM_CPUS_PER_TASK:-1}}\" --no-report",
        quoted(rubble),
        quoted(sweep_file)
    ));
    lines.push(String::new());
    lines.join("\n")
}
