//! The command line: one module per command group, each parsing its options, calling the library
//! (`syncfmu::design`, `syncfmu::cosim`, ...) and printing what it did. The library modules neither parse
//! arguments nor print results.

mod batch;
mod cosim;
mod gains;
mod package;
mod reproduce;
mod ssp;

use anyhow::{bail, Result};
use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use clap::{Parser, Subcommand};
use std::path::PathBuf;
use syncfmu::cosim::scenario::Interface;
use syncfmu::cosim::step_policy::StepPolicy;
use syncfmu::design::error_dynamics::Polytope;
use syncfmu::design::gain_file::GainFile;

#[derive(Parser)]
#[command(
    name = "syncfmu",
    version,
    about = "Synchronizing controller for switched unified chaotic systems, as FMI 2.0 FMUs"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Build every FMU in release mode and write DIR/<model>.fmu (FMI 2.0) and DIR/fmi3/<model>.fmu (FMI 3.0).
    Package(package::PackageArgs),
    /// Print each model's modelDescription.xml (FMI 2.0 and 3.0), or check or rewrite the golden copies in
    /// modelDescription/ (FMI 3.0's in modelDescription/fmi3/).
    Describe(package::DescribeArgs),
    /// Design the controller gain K by LMIs (clarabel) and check its certificate independently.
    /// Exit codes: 3 infeasible, 4 certificate check failed (nothing written in either case).
    Design(gains::DesignArgs),
    /// Find the best Lyapunov certificate of a given gain on the box and the segment, and its h_max.
    /// Exit code 4 if the chosen polytope does not certify it.
    VerifyGains(gains::VerifyArgs),
    /// The held loop's sampled-data certificate: the largest certified communication step h*(c) for
    /// error levels c = 1e-6 .. 1e4, printed and written into the gain file.
    CertifySampled(gains::CertifySampledArgs),
    /// Co-simulate a scenario with the packaged FMUs (a Rust master on the fmi crate); write a CSV.
    Simulate(cosim::SimulateArgs),
    /// Run many cases (a JSON case file) in one process and write one summary row per case as Parquet.
    Batch(batch::BatchArgs),
    /// The paper end to end: design both gains, package, co-simulate every scenario, sweep the
    /// communication step, and write DIR/report.html.
    Reproduce(reproduce::ReproduceArgs),
    /// Write a scenario as an SSP 1.0 archive: the four components, their connections, the scenario's
    /// values as parameter bindings and the default experiment, with the packaged FMUs.
    Ssp(ssp::SspArgs),
}

/// The command line given, run: the process's exit code.
pub fn main(started: std::time::Instant) -> std::process::ExitCode {
    cosim::PROCESS_MAIN.get_or_init(|| started);
    match run(Cli::parse()) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("syncfmu: error: {e:#}");
            let code = e.downcast_ref::<Exit>().map_or(1, |exit| exit.code);
            std::process::ExitCode::from(code)
        }
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Design(args) => gains::design(args)?,
        Command::VerifyGains(args) => gains::verify(args)?,
        Command::CertifySampled(args) => gains::certify_sampled(args)?,
        Command::Simulate(args) => cosim::simulate(args)?,
        Command::Batch(args) => batch::batch(args)?,
        Command::Reproduce(args) => reproduce::reproduce(args)?,
        Command::Ssp(args) => ssp::ssp(args)?,
        Command::Package(args) => package::package(args)?,
        Command::Describe(args) => package::describe(args)?,
    }
    Ok(())
}

/// A failure with its own exit code.
#[derive(Debug)]
pub struct Exit {
    pub code: u8,
    pub message: String,
}

impl std::fmt::Display for Exit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Exit {}

/// The LMIs have no solution.
pub const EXIT_INFEASIBLE: u8 = 3;
/// A solution was found but the independent check refused it.
pub const EXIT_CHECK_FAILED: u8 = 4;

/// A gain file's summary printed, and the file written to `out` if given.
fn finish(file: &GainFile, out: &Option<PathBuf>) -> Result<()> {
    print!("{}", file.summary());
    if let Some(path) = out {
        file.write(path)?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// This process's command line, as a gain file records it.
fn command_line() -> String {
    let args: Vec<String> = std::env::args().skip(1).collect();
    format!("cargo syncfmu {}", args.join(" "))
}

fn positive(name: &str, value: f64) -> Result<()> {
    if !(value.is_finite() && value > 0.0) {
        bail!("--{name} = {value} must be a positive number");
    }
    Ok(())
}

/// An option's value parser for one of a library enum's `values`, named on the command line as the enum names
/// itself (the names of the scenario and gain files too), with each value's help: the library needs no
/// clap derive.
fn one_of<T: Copy + PartialEq + Send + Sync + 'static>(
    values: &'static [T],
    name: fn(T) -> &'static str,
    help: fn(T) -> Option<&'static str>,
) -> impl TypedValueParser<Value = T> {
    let possible = values.iter().map(move |&v| {
        let value = PossibleValue::new(name(v));
        match help(v) {
            Some(text) => value.help(text),
            None => value,
        }
    });
    PossibleValuesParser::new(possible)
        .map(move |text| *values.iter().find(|&&v| name(v) == text).expect("the parser admits only these names"))
}

/// `--polytope`'s values.
fn polytopes() -> impl TypedValueParser<Value = Polytope> {
    one_of(&Polytope::ALL, Polytope::name, |p| Some(p.description()))
}

/// `--step-policy`'s values.
fn step_policies() -> impl TypedValueParser<Value = StepPolicy> {
    one_of(&StepPolicy::ALL, StepPolicy::name, |_| None)
}

/// `--interface`'s values.
fn interfaces() -> impl TypedValueParser<Value = Interface> {
    one_of(&Interface::ALL, Interface::name, |_| None)
}
