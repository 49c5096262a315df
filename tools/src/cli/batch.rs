//! `syncfmu batch`: many cases in one process, one summary row per case, as Parquet.

use super::cosim::install_logger;
use anyhow::{Context, Result};
use clap::Args;
use std::path::PathBuf;
use syncfmu::cosim::batch::{self, CaseFile};
use syncfmu::cosim::fmus::Versions;

#[derive(Args)]
pub struct BatchArgs {
    /// The case file (JSON: {"cases": [{"scenario": "s1", "comm_step": 0.02, "slave_ic": [..], "fmi": 3, ...}]}).
    cases: PathBuf,
    /// The Parquet file of the rows.
    #[arg(long, default_value = "batch.parquet")]
    out: PathBuf,
    /// Where the packaged FMUs are (FMI 3.0's in its fmi3/, as `package` writes them).
    #[arg(long, default_value = "dist")]
    fmus: PathBuf,
    /// Show every FMU log message, not only warnings and errors.
    #[arg(long)]
    verbose: bool,
    /// Run nothing: write the cases as the master would run them, every value resolved (JSON), for
    /// another master to run (a campaign's fmpy engine).
    #[arg(long, value_name = "FILE")]
    plan: Option<PathBuf>,
}

pub fn batch(args: BatchArgs) -> Result<()> {
    install_logger(args.verbose);
    let started = std::time::Instant::now();
    let file = CaseFile::read(&args.cases)?;
    let cases = batch::resolve(&file).with_context(|| format!("case file {}", args.cases.display()))?;
    if let Some(path) = &args.plan {
        let planned: Vec<_> = cases.iter().map(|c| c.plan()).collect();
        let text = serde_json::to_string(&serde_json::json!({ "cases": planned }))?;
        return std::fs::write(path, text).with_context(|| format!("writing {}", path.display()));
    }
    // The FMUs of each version the cases run, once each; a batch of recorded runs only (the fmpy
    // engine's) needs none.
    let fmus = Versions::load(&args.fmus, cases.iter().filter(|c| c.recorded.is_none()).map(|c| c.fmi))?;
    let rows = cases
        .iter()
        .map(|case| batch::run_case(&fmus, case).with_context(|| format!("case {} (seed {})", case.id, case.seed)))
        .collect::<Result<Vec<_>>>()?;
    batch::write_parquet(&rows, &args.out)?;
    let synchronized = rows.iter().filter(|r| r.outcome.synchronized).count();
    let diverged = rows.iter().filter(|r| r.outcome.diverged).count();
    let elapsed = started.elapsed().as_secs_f64();
    println!(
        "{} cases ({synchronized} synchronized, {diverged} diverged) in {elapsed:.2} s ({:.1} cases/s); wrote {}",
        rows.len(),
        rows.len() as f64 / elapsed,
        args.out.display()
    );
    Ok(())
}
