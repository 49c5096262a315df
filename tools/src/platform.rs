//! The FMI 2.0 platforms the packager builds binaries for (linux64 and win64, both on an x86-64 Linux
//! host), and the toolchain each one needs (docs/windows.md).

use crate::models::workspace_root;
use anyhow::{bail, Result};
use std::path::{Path, PathBuf};
use std::process::Command;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Platform {
    Linux64,
    Win64,
}

/// linux64 binaries link against glibc 2.17, the manylinux2014 baseline, so they load on older hosts than
/// the build machine (docs/ssp.md, "glibc 2.17"): cargo-zigbuild with zig as the linker, both installed
/// into .venv by tools/scripts/setup.sh. Without them the build links against this machine's glibc.
const LINUX_GLIBC_TARGET: &str = "x86_64-unknown-linux-gnu.2.17";

/// win64: cargo through tools/scripts/win64-cargo, the one place that knows the toolchain (Debian's
/// rustc-web and cargo-web, the standard library built from rust-web-src, MinGW-w64; docs/windows.md).
/// Rustup's own toolchain would need `rustup target add x86_64-pc-windows-gnu`, which downloads from
/// static.rust-lang.org, not a package registry.
fn win64_cargo() -> PathBuf {
    workspace_root().join("tools/scripts/win64-cargo")
}

fn runs(program: &Path, args: &[&str], path: Option<&std::ffi::OsStr>) -> Option<String> {
    let mut command = Command::new(program);
    command.args(args);
    if let Some(path) = path {
        command.env("PATH", path);
    }
    let output = command.output().ok().filter(|o| o.status.success())?;
    Some(String::from_utf8_lossy(&output.stdout).trim().to_string())
}

impl Platform {
    pub const ALL: [Platform; 2] = [Platform::Linux64, Platform::Win64];

    /// The folder under binaries/ (FMI 2.0 §2.3).
    pub fn folder(self) -> &'static str {
        match self {
            Platform::Linux64 => "linux64",
            Platform::Win64 => "win64",
        }
    }

    /// FMI 3.0's name of the same folder (§2.5.1.3: architecture-os).
    pub fn fmi3_folder(self) -> &'static str {
        match self {
            Platform::Linux64 => "x86_64-linux",
            Platform::Win64 => "x86_64-windows",
        }
    }

    pub fn suffix(self) -> &'static str {
        match self {
            Platform::Linux64 => "so",
            Platform::Win64 => "dll",
        }
    }

    pub fn parse(name: &str) -> Result<Platform> {
        match name.trim() {
            "linux64" => Ok(Platform::Linux64),
            "win64" => Ok(Platform::Win64),
            "darwin64" => bail!(
                "darwin64 is not built: no macOS linker, SDK or host is reachable here to build and test it \
                 (README, \"Using the FMUs on Windows\")"
            ),
            other => bail!("unknown platform {other:?}: the platforms are linux64 and win64"),
        }
    }

    /// `linux64,win64` as platforms, in that order, each once.
    pub fn parse_list(list: &str) -> Result<Vec<Platform>> {
        let named = list.split(',').map(Platform::parse).collect::<Result<Vec<_>>>()?;
        Ok(Platform::ALL.into_iter().filter(|p| named.contains(p)).collect())
    }

    /// What this machine lacks to build for the platform, or None when it can.
    pub fn missing(self) -> Option<String> {
        if (std::env::consts::OS, std::env::consts::ARCH) != ("linux", "x86_64") {
            return Some(format!("{}: the packager builds on an x86-64 Linux host only", self.folder()));
        }
        match self {
            Platform::Linux64 => None,
            Platform::Win64 => win64_missing(),
        }
    }

    /// Code generation options of this platform's model crate, after the common ones.
    pub fn codegen(self) -> &'static [&'static str] {
        match self {
            Platform::Linux64 => &[],
            // The COFF symbol table (a third of the DLL) serves no importer: a DLL's exports are a table of
            // their own (.edata), which stays. GNU ld writes the link's time into a DLL's PE header: without
            // it, two builds of one source give the same bytes, as the linux64 ones do.
            Platform::Win64 => &["-C", "strip=symbols", "-C", "link-arg=-Wl,--no-insert-timestamp"],
        }
    }

    /// `cargo rustc` for this platform, with the environment it needs.
    pub fn cargo_rustc(self) -> Command {
        match self {
            Platform::Linux64 => linux_cargo_rustc(),
            Platform::Win64 => {
                let mut command = Command::new(win64_cargo());
                command.arg("rustc");
                command
            }
        }
    }
}

/// The default: every platform this machine can build for. Each one it cannot is named on stderr with what
/// it lacks.
pub fn installed() -> Vec<Platform> {
    Platform::ALL
        .into_iter()
        .filter(|p| match p.missing() {
            None => true,
            Some(why) => {
                eprintln!("warning: no {} binaries in the FMUs: {why}", p.folder());
                false
            }
        })
        .collect()
}

/// The platforms asked for, each checked: an error names what is missing.
pub fn checked(platforms: &[Platform]) -> Result<()> {
    if platforms.is_empty() {
        bail!("--platforms: name at least one of linux64, win64");
    }
    for p in platforms {
        if let Some(why) = p.missing() {
            bail!("cannot build {} binaries: {why}", p.folder());
        }
    }
    Ok(())
}

fn win64_missing() -> Option<String> {
    if std::env::var_os("SYNCFMU_NO_WIN64").is_some_and(|v| !v.is_empty()) {
        return Some("SYNCFMU_NO_WIN64 is set (tools/scripts/setup.sh then installs no win64 toolchain)".into());
    }
    let script = win64_cargo();
    match Command::new(&script).arg("--missing").output() {
        Ok(out) if out.status.success() => None,
        Ok(out) => Some(String::from_utf8_lossy(&out.stdout).trim().to_string()),
        Err(e) => Some(format!("cannot run {}: {e}", script.display())),
    }
}

/// `cargo rustc`, through cargo-zigbuild for the glibc 2.17 baseline when it and zig are there.
fn linux_cargo_rustc() -> Command {
    let venv_bin = workspace_root().join(".venv/bin");
    // cargo-zigbuild finds zig on PATH or as `python3 -m ziglang`: the .venv's python has it.
    let path = std::env::join_paths(
        std::iter::once(venv_bin.clone()).chain(std::env::split_paths(&std::env::var_os("PATH").unwrap_or_default())),
    )
    .unwrap_or_default();
    let zigbuild = venv_bin.join("cargo-zigbuild");
    let zigbuild = if zigbuild.exists() { zigbuild } else { PathBuf::from("cargo-zigbuild") };
    let zig_there = runs(Path::new("zig"), &["version"], Some(&path)).is_some()
        || runs(&venv_bin.join("python3"), &["-m", "ziglang", "version"], Some(&path)).is_some();
    if zig_there && runs(&zigbuild, &["--version"], Some(&path)).is_some() {
        let mut command = Command::new(zigbuild);
        command.env("PATH", &path).args(["rustc", "--target", LINUX_GLIBC_TARGET]);
        return command;
    }
    static WARNED: std::sync::Once = std::sync::Once::new();
    WARNED.call_once(|| {
        eprintln!(
            "warning: cargo-zigbuild or zig not found (tools/scripts/setup.sh installs both into .venv): \
             the binaries link against this machine's glibc and need at least its version"
        )
    });
    let mut command = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    command.arg("rustc");
    command
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn platforms_parse_in_order_and_unknown_ones_are_named() {
        assert_eq!(Platform::parse_list("win64,linux64").unwrap(), vec![Platform::Linux64, Platform::Win64]);
        assert_eq!(Platform::parse_list("win64").unwrap(), vec![Platform::Win64]);
        let e = Platform::parse_list("linux64,win32").unwrap_err().to_string();
        assert!(e.contains("\"win32\""), "{e}");
        assert!(Platform::parse("darwin64").unwrap_err().to_string().contains("not built"));
    }
}
