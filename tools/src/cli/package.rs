//! `syncfmu package` and `syncfmu describe`.

use anyhow::{bail, Context, Result};
use clap::Args;
use std::path::PathBuf;
use syncfmu::models::{self, Fmi};
use syncfmu::platform::Platform;

#[derive(Args)]
pub struct PackageArgs {
    /// Output folder.
    #[arg(long, default_value = "dist")]
    out: PathBuf,
    /// The gain file the controller is packaged with (the start values of k1..k3).
    #[arg(long)]
    gains: Option<PathBuf>,
    /// The platforms to build binaries for, e.g. `linux64,win64` (default: every one whose toolchain
    /// is installed; each one that is not is named on stderr with what it lacks).
    #[arg(long, value_name = "LIST")]
    platforms: Option<String>,
    /// The controller's declared maxOutputDerivativeOrder, below its jet's 6: 1 for an importer that
    /// passes the declared order alone (OMSimulator's --inputExtrapolation, docs/taylor-hold.md).
    #[arg(long, value_name = "P", value_parser = clap::value_parser!(u8).range(0..=fmu_controller::jet::MAX_ORDER as i64))]
    max_output_derivative_order: Option<u8>,
    /// The FMI versions to package: 2 (OUT/<model>.fmu), 3 (OUT/fmi3/<model>.fmu) or all. One binary
    /// exports both APIs.
    #[arg(long, value_name = "2|3|all", default_value = "all", value_parser = versions)]
    fmi: Versions,
}

/// The FMI versions of `--fmi`.
#[derive(Clone)]
struct Versions(Vec<Fmi>);

fn versions(text: &str) -> Result<Versions, String> {
    Fmi::parse_list(text).map(Versions)
}

#[derive(Args)]
pub struct DescribeArgs {
    /// Fail if a golden copy differs from what the variable tables produce.
    #[arg(long, conflicts_with = "write")]
    check: bool,
    /// Rewrite the golden copies.
    #[arg(long)]
    write: bool,
    /// The FMI versions to describe: 2 (modelDescription/<model>.xml), 3 (modelDescription/fmi3/) or all.
    #[arg(long, value_name = "2|3|all", default_value = "all", value_parser = versions)]
    fmi: Versions,
}

pub fn package(args: PackageArgs) -> Result<()> {
    let mut packaging = match args.gains {
        Some(path) => models::Packaging::with_gains(&path)?,
        None => models::Packaging::default_gains()?,
    };
    let platforms = args.platforms.map(|list| Platform::parse_list(&list)).transpose().context("--platforms")?;
    packaging.max_output_derivative_order = args.max_output_derivative_order.map(usize::from);
    for fmu in models::ALL {
        let paths = match &platforms {
            Some(platforms) => syncfmu::package::package_for(fmu, &packaging, &args.out, &args.fmi.0, platforms)?,
            None => syncfmu::package::package(fmu, &packaging, &args.out, &args.fmi.0)?,
        };
        for path in paths {
            println!("wrote {}", path.display());
        }
    }
    Ok(())
}

pub fn describe(DescribeArgs { check, write, fmi }: DescribeArgs) -> Result<()> {
    for fmi in fmi.0 {
        for fmu in models::ALL {
            let xml = (fmu.describe)(fmi).model_description;
            let golden = models::golden_path(fmu, fmi);
            if write {
                if let Some(dir) = golden.parent() {
                    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
                }
                std::fs::write(&golden, &xml).with_context(|| format!("writing {}", golden.display()))?;
                println!("wrote {}", golden.display());
            } else if check {
                let old = std::fs::read_to_string(&golden).with_context(|| format!("reading {}", golden.display()))?;
                if old != xml {
                    bail!("{} differs from the variable table: run `cargo syncfmu describe --write`", golden.display());
                }
                println!("{} is up to date", golden.display());
            } else {
                print!("{xml}");
            }
        }
    }
    Ok(())
}
