//! `syncfmu reproduce`: the paper end to end. Design both gains, package the FMUs, write each scenario as an
//! SSP archive, co-simulate every scenario under both gains with the Rust master, sweep the communication
//! step, write the report.

use super::cosim::install_logger;
use super::gains::{self, DesignArgs, VerifyArgs};
use anyhow::{Context, Result};
use campaign::{finish_campaign, start_campaign};
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;
use syncfmu::cosim::case::DIVERGED_ABOVE;
use syncfmu::cosim::continuous;
use syncfmu::cosim::hold::Hold;
use syncfmu::cosim::master::{self, Fmus};
use syncfmu::cosim::scenario::{ms_label, paper_runs, Interface, PaperRun, Scenario};
use syncfmu::cosim::step_policy::{StepPolicy, StepRule};
use syncfmu::cosim::survey;
use syncfmu::design::gain_file::GainFile;
use syncfmu::design::paper;
use syncfmu::design::sampled_lkf::SampledCertificate;
use syncfmu::models::{self, Fmi, Packaging};
use syncfmu::report::taylor::{HoldRow, TaylorHold};
use syncfmu::report::{self, plots::thin, PolicyRun, Report, RunRecord, SweepPoint};

mod campaign;

/// The step policies' base step (the default gain's design step) and how far the far start puts the slave.
const POLICY_STEP: f64 = 0.02;
const POLICY_DISTANCE: f64 = 1000.0;

/// The hold of u (docs/taylor-hold.md): S1's step grid per hold (10 to 80 ms in steps of 2.5 ms), the far
/// starts' fixed step, radii and number per radius.
const HOLD_GRID: (f64, f64, usize) = (10e-3, 2.5e-3, 29);
const HOLD_STEP: f64 = 0.02;
const HOLD_RADII: [f64; 3] = [1e2, 1e3, 1e4];
const HOLD_STARTS: usize = 20;

/// The communication steps of the sweep (s), on S1: around each gain's limit.
const SWEEP_PAPER: [f64; 9] = [0.5e-3, 1e-3, 2e-3, 3e-3, 3.25e-3, 3.5e-3, 3.75e-3, 4e-3, 5e-3];
const SWEEP_DEFAULT: [f64; 9] = [1e-3, 5e-3, 10e-3, 20e-3, 30e-3, 35e-3, 40e-3, 45e-3, 50e-3];

#[derive(Args)]
pub struct ReproduceArgs {
    /// Output folder: report.html, gains/, fmus/, ssp/ (and csv/ with --csv).
    #[arg(long, default_value = "out")]
    out: PathBuf,
    /// Also write every run as CSV (about 300 MB).
    #[arg(long)]
    csv: bool,
    /// Show every FMU log message, not only warnings and errors.
    #[arg(long)]
    verbose: bool,
    /// Skip the small Monte-Carlo campaign (`python -m syncfmu.campaign reproduce` in the workspace's .venv, into
    /// DIR/campaign/, linked from the report).
    #[arg(long)]
    no_campaign: bool,
}

fn designed_gains(out: &std::path::Path) -> Result<Vec<(String, GainFile)>> {
    let mut paper = gains::verify_file(&VerifyArgs::of_gain(paper::K))?;
    paper.command = paper::verify_command();
    // The shipped default is designed again by the command its gain file records.
    let shipped_path = models::default_gains_path();
    let shipped = GainFile::read(&shipped_path)?;
    let design = DesignArgs::from_command(&shipped.command)
        .with_context(|| format!("gain file {}: field \"command\"", shipped_path.display()))?;
    let mut default = gains::design_file(&design)?;
    default.command = shipped.command.clone();
    // The FMUs ship with tools/gains/default.json: say so if the design no longer gives that gain.
    let differs = shipped.k.iter().zip(&default.k).any(|(a, b)| (a - b).abs() > 1e-6 * a.abs().max(1.0));
    if differs {
        eprintln!("warning: the design gives K = {:?}, tools/gains/default.json holds {:?}", default.k, shipped.k);
    }
    let mut gains = vec![("paper".to_string(), paper), ("default".to_string(), default)];
    for (name, g) in &mut gains {
        if g.predicted_limit.is_none() {
            g.predicted_limit = Some(syncfmu::design::transverse_exponent::Prediction::of(&g.k, g.h_max_s));
        }
        // The held loop's h*(c) table takes minutes of solves: taken from the shipped gain file (`cargo syncfmu
        // certify-sampled` writes it there) when its certificates prove their steps for this K too. A design
        // run again agrees with the shipped K to the solver's tolerances only (the last digits move with the
        // build and the CPU's BLAS kernels), so the certificates are checked again, not the digits compared.
        // Otherwise the table is found again for this K.
        let shipped = GainFile::read(&models::workspace_root().join("tools/gains").join(format!("{name}.json")));
        let Some(table) = shipped.ok().and_then(|s| s.sampled_certificate) else { continue };
        if table.holds_for(&g.k) {
            g.sampled_certificate = Some(table);
        } else {
            eprintln!(
                "the shipped h*(c) table of the {name} gain does not hold for K = {:?}: finding it again ...",
                g.k
            );
            g.sampled_certificate = Some(SampledCertificate::of(&g.k, table.decay_rate));
        }
    }
    for (name, g) in &gains {
        g.write(&out.join("gains").join(format!("{name}.json")))?;
    }
    Ok(gains)
}

/// Each stage's wall time, listed on stderr at the end: where reproduce's time goes (BENCHMARKS.md).
#[derive(Default)]
struct Stages {
    current: Option<(String, std::time::Instant)>,
    done: Vec<(String, f64)>,
    /// While the progress bar draws, a stage's start is not printed (it would break the bar's line).
    quiet: bool,
}

impl Stages {
    /// Ends the current stage and starts `what`, saying so on stderr.
    fn start(&mut self, what: impl Into<String>) {
        self.end();
        let what = what.into();
        if !self.quiet {
            eprintln!("{what} ...");
        }
        self.current = Some((what, std::time::Instant::now()));
    }

    fn quiet(&mut self) {
        self.quiet = true;
    }

    fn loud(&mut self) {
        self.quiet = false;
    }

    fn end(&mut self) {
        if let Some((what, since)) = self.current.take() {
            self.done.push((what, since.elapsed().as_secs_f64()));
        }
    }

    fn print(mut self) {
        self.end();
        eprintln!("reproduce's stages (wall time):");
        let width = self.done.iter().map(|(what, _)| what.chars().count()).max().unwrap_or(0);
        for (what, seconds) in &self.done {
            eprintln!("  {what:<width$} {seconds:7.1} s");
        }
    }
}

/// Per hold of u: S1's step limit and the far starts at HOLD_STEP, through this run's FMUs, and OMSimulator's
/// hold with them and with the controller packaged for it (order 1, into DIR/fmus-omsimulator/).
fn hold_survey(out: &std::path::Path, fmus: &Fmus, s1: &Scenario, gain: &GainFile) -> Result<TaylorHold> {
    let oms_dir = out.join("fmus-omsimulator");
    let mut packaging = Packaging::with_gains(&out.join("gains/default.json"))?;
    packaging.max_output_derivative_order = Some(1);
    for fmu in models::ALL {
        if fmu.identifier == "SyncController" {
            syncfmu::package::package(fmu, &packaging, &oms_dir, &[Fmi::V2])?;
        } else {
            let name = format!("{}.fmu", fmu.identifier);
            std::fs::create_dir_all(&oms_dir)?;
            std::fs::copy(out.join("fmus").join(&name), oms_dir.join(&name))?;
        }
    }
    let oms_fmus = Fmus::load(&oms_dir)?;
    let (first, spacing, count) = HOLD_GRID;
    let grid: Vec<f64> = (0..count).map(|i| first + spacing * i as f64).collect();
    let mut holds: Vec<(String, &Fmus, Hold)> = (0..=fmu_controller::jet::MAX_ORDER)
        .map(|p| (if p == 0 { "order 0 (held)".to_string() } else { format!("order {p}") }, fmus, Hold::Order(p)))
        .collect();
    let declared = |f: &Fmus| format!("OMSimulator's (order {} alone)", f.declared_order());
    holds.push((format!("{}, FMUs as shipped", declared(fmus)), fmus, Hold::DeclaredOrderAlone));
    holds.push((format!("{}, fmus-omsimulator/", declared(&oms_fmus)), &oms_fmus, Hold::DeclaredOrderAlone));
    let mut rows = vec![];
    for (label, fmus, hold) in holds {
        let s1_limit = survey::step_limit(fmus, s1, gain, hold, &grid)?;
        let far = HOLD_RADII
            .iter()
            .map(|&r| Ok((r, survey::far_starts(fmus, s1, gain, hold, HOLD_STEP, r, HOLD_STARTS)?)))
            .collect::<Result<Vec<_>>>()?;
        rows.push(HoldRow { label, s1_limit, far });
    }
    Ok(TaylorHold {
        gain: "default".into(),
        comm_step: HOLD_STEP,
        starts: HOLD_STARTS,
        grid: format!("{} to {} ms in steps of {} ms", ms_label(first), ms_label(grid[count - 1]), ms_label(spacing)),
        rows,
    })
}

pub fn reproduce(args: ReproduceArgs) -> Result<()> {
    install_logger(args.verbose);
    let started = std::time::Instant::now();
    let out = &args.out;
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;

    let mut stages = Stages::default();
    stages.start("designing the gains");
    let gains = designed_gains(out)?;
    stages.start(format!("packaging the FMUs into {}", out.join("fmus").display()));
    let packaging = Packaging::with_gains(&out.join("gains/default.json"))?;
    for fmu in models::ALL {
        syncfmu::package::package(fmu, &packaging, &out.join("fmus"), &Fmi::ALL)?;
    }
    // The campaign (Python and Dask) runs beside the Rust master's runs below, which use one core.
    let campaign_run = (!args.no_campaign).then(|| start_campaign(out));
    let fmus = Fmus::load(&out.join("fmus"))?;
    let scenarios = Scenario::all()?;
    let gain = |name: &str| &gains.iter().find(|(n, _)| n == name).expect("both gains designed").1;
    stages.start(format!("writing each scenario as an SSP archive into {}", out.join("ssp").display()));
    for scenario in &scenarios {
        let Some((label, g)) = gains.iter().find(|(n, _)| *n == scenario.gains) else {
            anyhow::bail!(
                "scenario {}: field \"gains\" = {:?} is neither paper nor default",
                scenario.id,
                scenario.gains
            );
        };
        let archive = out.join("ssp").join(format!("{}.ssp", scenario.id));
        syncfmu::ssp::write_archive(
            scenario,
            &g.k,
            &format!("{label} (out/gains/{label}.json)"),
            &out.join("fmus"),
            &archive,
        )?;
    }

    // Every scenario under each run of tests/runs.toml, as the fmpy tests.
    let paper_runs = paper_runs()?;
    let total = scenarios.len() * paper_runs.len() + SWEEP_PAPER.len() + SWEEP_DEFAULT.len() + gains.len() * 2 * 3;
    let bar = ProgressBar::new(total as u64);
    bar.set_style(
        ProgressStyle::with_template("{elapsed:>4} [{bar:40}] {pos}/{len} {msg}")
            .expect("a valid template")
            .progress_chars("=> "),
    );
    stages.start(format!(
        "every scenario under each run of tests/runs.toml ({} runs)",
        scenarios.len() * paper_runs.len()
    ));
    stages.quiet();
    let mut runs = vec![];
    if args.csv {
        std::fs::create_dir_all(out.join("csv"))?;
    }
    for scenario in &scenarios {
        for PaperRun { gains: name, comm_step: h, interface } in &paper_runs {
            let (name, h) = (name.as_str(), *h);
            bar.set_message(format!("{} {name} {} ms{}", scenario.id, ms_label(h), interface.suffix()));
            let g = gain(name);
            let trajectory = match interface {
                Interface::Cs => master::run_until(&fmus, scenario, &g.k, h, Some(DIVERGED_ABOVE))?,
                Interface::Me => continuous::run(&fmus, scenario, &g.k, h, continuous::TOLERANCES)?,
            };
            let csv = format!("csv/{}-{name}-{}ms{}.csv", scenario.id, ms_label(h), interface.suffix());
            if args.csv {
                trajectory.write_csv(&out.join(&csv))?;
            }
            runs.push(RunRecord {
                scenario_id: scenario.id.clone(),
                scenario_name: scenario.name.clone(),
                description: scenario.description.clone(),
                gains: name.into(),
                comm_step: h,
                interface: *interface,
                summary: trajectory.summary(
                    &g.k,
                    &g.p_matrix(),
                    g.certificate.decay_rate,
                    scenario.switches_controller(),
                ),
                stopped: trajectory.stopped.clone(),
                rows: thin(&trajectory.rows, 3000),
                csv: if args.csv { csv } else { String::new() },
                switches_controller: scenario.switches_controller(),
            });
            bar.inc(1);
        }
    }
    stages.start("the sweep of the step on S1");
    let s1 = Scenario::find("s1")?;
    let mut sweep = vec![];
    for (name, steps) in [("paper", &SWEEP_PAPER[..]), ("default", &SWEEP_DEFAULT[..])] {
        for &h in steps {
            bar.set_message(format!("sweep {name} {} ms", ms_label(h)));
            let trajectory = master::run_until(&fmus, &s1, &gain(name).k, h, Some(DIVERGED_ABOVE))?;
            let last = trajectory.rows.last().map_or(f64::NAN, |r| r.e_norm);
            sweep.push(SweepPoint {
                gains: name.into(),
                comm_step: h,
                first_below_1e6: trajectory.first_below(1e-6),
                final_e_norm: last,
                diverged: trajectory.stopped.is_some() || last.is_nan() || last >= 1.0,
            });
            bar.inc(1);
        }
    }
    // The step policies on S1 at 20 ms, from S1's start and with the slave 1000 from the master.
    stages.start("the step policies");
    let mut policies = vec![];
    let mut far = s1.clone();
    far.slave_ic = std::array::from_fn(|i| s1.master_ic[i] + POLICY_DISTANCE / 3f64.sqrt());
    for (name, g) in &gains {
        for (start, scenario) in [("S1's", &s1), ("slave 1000 from the master", &far)] {
            for policy in [StepPolicy::Fixed, StepPolicy::Certified, StepPolicy::Adaptive] {
                bar.set_message(format!("step policy {} {name}", policy.name()));
                let rule = StepRule::new(policy, POLICY_STEP, g.sampled_certificate.as_ref())?;
                let trajectory = master::run_with(&fmus, scenario, &g.k, &rule, Hold::default(), Some(DIVERGED_ABOVE))?;
                let steps: Vec<f64> = trajectory.rows.windows(2).map(|w| w[1].time - w[0].time).collect();
                let last = trajectory.rows.last().map_or(f64::NAN, |r| r.e_norm);
                policies.push(PolicyRun {
                    gains: name.clone(),
                    start: start.into(),
                    policy: policy.name(),
                    steps: steps.len(),
                    shortest: steps.iter().copied().fold(f64::INFINITY, f64::min),
                    longest: steps.iter().copied().fold(0.0, f64::max),
                    first_below_1e6: trajectory.first_below(1e-6),
                    final_e_norm: last,
                    diverged: trajectory.stopped.is_some() || last.is_nan() || last >= 1.0,
                });
                bar.inc(1);
            }
        }
    }
    stages.start("the hold of u, per order");
    bar.set_message("the hold of u, per order");
    let taylor = hold_survey(out, &fmus, &s1, gain("default"))?;
    bar.finish_and_clear();
    stages.loud();
    let campaign = campaign_run.map(|started| {
        stages.start("waiting for the small Monte-Carlo campaign (Dask)");
        started.and_then(finish_campaign)
    });
    if let Some(Err(why)) = &campaign {
        eprintln!("warning: the small campaign did not run: {why}");
    }
    stages.start("writing the report");
    let report = Report {
        campaign,
        gains,
        runs,
        sweep,
        sweep_scenario: format!("{} ({})", s1.name, s1.description),
        sweep_scenario_id: s1.id.clone(),
        policies,
        policy_scenario: format!("{} at {} ms", s1.name, ms_label(POLICY_STEP)),
        taylor: Some(taylor),
        command: format!("cargo syncfmu reproduce --out {}", out.display()),
        elapsed_s: started.elapsed().as_secs_f64(),
    };
    let path = out.join("report.html");
    std::fs::write(&path, report::html(&report)).with_context(|| format!("writing {}", path.display()))?;
    let synchronized = report.runs.iter().filter(|r| report::verdict::synchronized(r)).count();
    println!(
        "{} runs ({} synchronized to {:e}), {} sweep points, in {:.1} s; wrote {}",
        report.runs.len(),
        synchronized,
        report::format::SYNCHRONIZED_BELOW,
        report.sweep.len(),
        report.elapsed_s,
        path.display()
    );
    stages.print();
    Ok(())
}
