//! `syncfmu simulate`: one scenario co-simulated by the Rust master, written as CSV; and the FMU log on stderr
//! that `batch` and `reproduce` show too.

use super::{interfaces, step_policies};
use anyhow::{Context, Result};
use clap::Args;
use std::path::PathBuf;
use syncfmu::cosim::case::Overrides;
use syncfmu::cosim::continuous;
use syncfmu::cosim::hold::Hold;
use syncfmu::cosim::master::{self, Fmus};
use syncfmu::cosim::scenario::{ms_label, Interface, Scenario};
use syncfmu::cosim::step_policy::{StepPolicy, StepRule};
use syncfmu::cosim::trajectory::CsvStream;
use syncfmu::design::gain_file::GainFile;
use syncfmu::models::Fmi;

/// FMU log messages on stderr, with the instance name (the `fmi` crate logs through the `log` crate).
struct StderrLogger {
    level: log::LevelFilter,
}

impl log::Log for StderrLogger {
    fn enabled(&self, metadata: &log::Metadata) -> bool {
        metadata.level() <= self.level
    }
    fn log(&self, record: &log::Record) {
        if self.enabled(record.metadata()) {
            eprintln!("[{}] {}: {}", record.level(), record.target(), record.args());
        }
    }
    fn flush(&self) {}
}

pub fn install_logger(verbose: bool) {
    let level = if verbose { log::LevelFilter::Trace } else { log::LevelFilter::Warn };
    if log::set_boxed_logger(Box::new(StderrLogger { level })).is_ok() {
        log::set_max_level(level);
    }
}

#[derive(Args)]
pub struct SimulateArgs {
    /// A scenario name (a file of tests/scenarios/, e.g. s1) or a scenario file.
    scenario: String,
    /// The gain: a name of tools/gains/ (paper, default) or a gain file; default: the scenario's.
    #[arg(long)]
    gains: Option<String>,
    /// Communication step (s); default: the scenario's.
    #[arg(long, allow_hyphen_values = true)]
    comm_step: Option<f64>,
    /// fixed (the scenario's step), certified (the largest step the gain's h*(c) table proves at the
    /// current error, at most the scenario's), adaptive (certified while ||e|| is above attractor scale,
    /// then the scenario's step); default: the scenario's `step_policy`, else fixed.
    #[arg(long, value_parser = step_policies())]
    step_policy: Option<StepPolicy>,
    /// Output folder for the CSV.
    #[arg(long, default_value = "out")]
    out: PathBuf,
    /// Where the packaged FMUs are (FMI 3.0's in its fmi3/, as `package` writes them).
    #[arg(long, default_value = "dist")]
    fmus: PathBuf,
    /// Show every FMU log message, not only warnings and errors.
    #[arg(long)]
    verbose: bool,
    /// Stop the run once e_norm passes this (it has diverged; as the batch mode does).
    #[arg(long)]
    stop_above: Option<f64>,
    /// How u is passed over each step (cs only): 0 held (zero-order hold); p = 1..6 the Taylor polynomial of
    /// the controller's output derivatives of orders 1..p (fmi2GetRealOutputDerivatives to the slave's
    /// fmi2SetRealInputDerivatives, docs/taylor-hold.md); omsimulator: as OMSimulator's --inputExtrapolation,
    /// the controller's declared maxOutputDerivativeOrder-th derivative alone. The CSV name ends in -p<p> or
    /// -omsimulator.
    #[arg(long, value_name = "P|omsimulator", value_parser = Hold::parse, default_value = "0")]
    hold_order: Hold,
    /// What replaces the scenario's values (a case of a batch).
    #[command(flatten)]
    overrides: OverrideArgs,
    /// cs: co-simulation, u held over each communication step; me: model exchange, the loop integrated
    /// continuously (error-controlled, rel and abs tolerance 1e-12), rows every --comm-step.
    #[arg(long, value_parser = interfaces(), default_value = "cs")]
    interface: Interface,
    /// The FMI version of the FMUs to run: 2 (DIR/<model>.fmu) or 3 (DIR/fmi3/<model>.fmu).
    #[arg(long, value_name = "2|3", default_value = "2", value_parser = Fmi::parse)]
    fmi: Fmi,
}

/// `simulate`'s options that replace the scenario's values, as a batch case does ([`Overrides`]).
#[derive(Args)]
struct OverrideArgs {
    /// The master plant's initial state (replaces the scenario's master_ic).
    #[arg(long, value_name = "X,Y,Z", value_delimiter = ',', allow_hyphen_values = true)]
    master_ic: Option<Vec<f64>>,
    /// The slave plant's initial state (replaces the scenario's slave_ic).
    #[arg(long, value_name = "X,Y,Z", value_delimiter = ',', allow_hyphen_values = true)]
    slave_ic: Option<Vec<f64>>,
    /// A SwitchingLaw start value NAME=VALUE, replacing or adding to the scenario's `[law]` (repeatable; an
    /// integer without a point sets an Integer, true/false a Boolean, any other number a Real).
    #[arg(long = "law", value_name = "NAME=VALUE", value_parser = parse_law_value)]
    law: Vec<(String, toml::Value)>,
    /// Duration of the run (s; replaces the scenario's).
    #[arg(long, allow_hyphen_values = true)]
    duration: Option<f64>,
}

impl From<OverrideArgs> for Overrides {
    fn from(OverrideArgs { master_ic, slave_ic, law, duration }: OverrideArgs) -> Self {
        Overrides { master_ic, slave_ic, law, duration }
    }
}

fn parse_law_value(text: &str) -> std::result::Result<(String, toml::Value), String> {
    let (name, value) = text.split_once('=').ok_or_else(|| format!("{text:?} is not NAME=VALUE"))?;
    let value = match value {
        "true" => toml::Value::Boolean(true),
        "false" => toml::Value::Boolean(false),
        v => match v.parse::<i64>() {
            Ok(i) => toml::Value::Integer(i),
            Err(_) => toml::Value::Float(v.parse::<f64>().map_err(|_| format!("{name}: {v:?} is not a number"))?),
        },
    };
    Ok((name.to_string(), value))
}

pub fn simulate(args: SimulateArgs) -> Result<()> {
    install_logger(args.verbose);
    let scenario = Overrides::from(args.overrides).apply(&Scenario::find(&args.scenario)?, "simulate")?;
    let (label, gain) = GainFile::find(args.gains.as_deref().unwrap_or(&scenario.gains))?;
    let h = args.comm_step.unwrap_or(scenario.comm_step);
    if !(h.is_finite() && h > 0.0) {
        anyhow::bail!("--comm-step = {h} must be a positive number");
    }
    let loading = std::time::Instant::now();
    let fmus = Fmus::load_version(&args.fmus, args.fmi)?;
    let policy = args.step_policy.unwrap_or(scenario.step_policy);
    let rule = StepRule::new(policy, h, gain.sampled_certificate.as_ref())
        .map_err(|e| anyhow::anyhow!("gain file {label}: {e}"))?;
    let started = std::time::Instant::now();
    if let Some(limit) = args.stop_above.filter(|v| v.is_nan() || *v <= 0.0) {
        anyhow::bail!("--stop-above = {limit} must be a positive number");
    }
    // Co-simulated rows are formatted on a second thread while the run goes on (CsvStream).
    let mut stream = None;
    let trajectory = match args.interface {
        Interface::Cs => {
            let csv = stream.insert(CsvStream::default());
            let stop = args.stop_above;
            master::run_observed(&fmus, &scenario, &gain.k, &rule, args.hold_order, stop, &mut |row| csv.push(row))?
        }
        Interface::Me if args.hold_order != Hold::default() => anyhow::bail!("--hold-order applies to --interface cs"),
        Interface::Me if args.stop_above.is_some() => anyhow::bail!("--stop-above applies to --interface cs"),
        Interface::Me if policy != StepPolicy::Fixed => anyhow::bail!("--step-policy applies to --interface cs"),
        Interface::Me => continuous::run(&fmus, &scenario, &gain.k, h, continuous::TOLERANCES)?,
    };
    let elapsed = started.elapsed();
    std::fs::create_dir_all(&args.out).with_context(|| format!("creating {}", args.out.display()))?;
    let mut suffix = if policy == StepPolicy::Fixed { String::new() } else { format!("-{}", policy.name()) };
    suffix.push_str(&args.hold_order.suffix());
    if args.fmi == Fmi::V3 {
        suffix.push_str("-fmi3");
    }
    let csv =
        args.out.join(format!("{}-{label}-{}ms{}{suffix}.csv", scenario.id, ms_label(h), args.interface.suffix()));
    let writing = std::time::Instant::now();
    match stream {
        Some(stream) => stream.finish(&csv)?,
        None => trajectory.write_csv(&csv)?,
    }
    let written = writing.elapsed();
    let s = trajectory.summary(&gain.k, &gain.p_matrix(), gain.certificate.decay_rate, scenario.switches_controller());
    let t = |x: Option<f64>| x.map_or("never".into(), |t| format!("{t:.3} s"));
    println!(
        "{} ({}), gain {label} K = {:?}, h = {} ms: {} steps in {:.1} ms",
        scenario.name,
        scenario.description,
        gain.k,
        ms_label(h),
        trajectory.rows.len() - 1,
        elapsed.as_secs_f64() * 1e3
    );
    if args.hold_order != Hold::default() {
        let declared = fmus.declared_order();
        let passed = match args.hold_order {
            Hold::Order(p) => format!("u's derivatives of orders 1..{p}"),
            Hold::DeclaredOrderAlone => format!("u's order-{declared} derivative alone (the declared maximum)"),
        };
        println!("  hold {}: {passed} passed to the slave at each step", args.hold_order.name());
    }
    let steps: Vec<f64> = trajectory.rows.windows(2).map(|w| w[1].time - w[0].time).collect();
    if let (Some(lo), Some(hi)) = (steps.iter().copied().reduce(f64::min), steps.iter().copied().reduce(f64::max)) {
        println!(
            "  step policy {}: {} steps, from {:.4} ms to {:.4} ms",
            policy.name(),
            steps.len(),
            lo * 1e3,
            hi * 1e3
        );
    }
    println!(
        "  e_norm < 1e-3 from {}, < 1e-6 from {}; final e_norm {:.3e}",
        t(s.first_below_1e3),
        t(s.first_below_1e6),
        s.final_e_norm
    );
    println!("  certified envelope: {}", s.envelope.describe());
    if let Some(why) = &trajectory.stopped {
        println!("  stopped early: {why}");
    }
    println!("wrote {}", csv.display());
    if args.verbose {
        let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3;
        let since_main = PROCESS_MAIN.get().map_or(f64::NAN, |t| ms(t.elapsed()));
        println!(
            "  time: loading the FMUs {:.1} ms, stepping {:.1} ms, writing the CSV {:.1} ms; {since_main:.1} ms since main \
             (the rest of the wall time: the process start and its exit; co-simulated rows are formatted during the \
             stepping, what is left after it counts as writing)",
            ms(started - loading),
            ms(elapsed),
            ms(written),
        );
    }
    Ok(())
}

/// When `main` began: the time split of `simulate --verbose` counts from there.
pub static PROCESS_MAIN: std::sync::OnceLock<std::time::Instant> = std::sync::OnceLock::new();

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn law_values_keep_their_type() {
        assert_eq!(parse_law_value("seed=12").unwrap(), ("seed".into(), toml::Value::Integer(12)));
        assert_eq!(parse_law_value("alpha0=1e-3").unwrap(), ("alpha0".into(), toml::Value::Float(1e-3)));
        assert_eq!(parse_law_value("alpha0=0.1").unwrap().1, toml::Value::Float(0.1));
        assert_eq!(parse_law_value("enable_constant=false").unwrap().1, toml::Value::Boolean(false));
        assert!(parse_law_value("seed").unwrap_err().contains("NAME=VALUE"));
        assert!(parse_law_value("seed=x").unwrap_err().contains("seed: \"x\" is not a number"));
    }
}
