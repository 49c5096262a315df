//! `syncfmu package`: build each model's binary in release mode and zip it into an .fmu.

use crate::models::{workspace_root, Description, Fmu, Packaging};
use anyhow::{bail, Context, Result};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The FMI platform folder and shared-library suffix of the machine we build on.
fn platform() -> Result<(&'static str, &'static str)> {
    match (std::env::consts::OS, std::env::consts::ARCH) {
        ("linux", "x86_64") => Ok(("linux64", "so")),
        ("windows", "x86_64") => Ok(("win64", "dll")),
        ("macos", "x86_64") => Ok(("darwin64", "dylib")),
        (os, arch) => bail!("no FMI 2.0 platform folder for {os}/{arch}"),
    }
}

/// linux64 binaries link against glibc 2.17, the manylinux2014 baseline, so they load on older hosts than
/// the build machine (docs/ssp.md, "glibc 2.17"): cargo-zigbuild with zig as the linker, both installed
/// into .venv by tools/scripts/setup.sh. Without them the build links against this machine's glibc.
const LINUX_GLIBC_TARGET: &str = "x86_64-unknown-linux-gnu.2.17";

/// `cargo rustc`, through cargo-zigbuild for linux64 when it and zig are there.
fn cargo_rustc() -> Command {
    let venv_bin = workspace_root().join(".venv/bin");
    // cargo-zigbuild finds zig on PATH or as `python3 -m ziglang`: the .venv's python has it.
    let path = std::env::join_paths(
        std::iter::once(venv_bin.clone()).chain(std::env::split_paths(&std::env::var_os("PATH").unwrap_or_default())),
    )
    .unwrap_or_default();
    let runs = |program: &Path, args: &[&str]| {
        Command::new(program).args(args).env("PATH", &path).output().is_ok_and(|o| o.status.success())
    };
    let zigbuild = venv_bin.join("cargo-zigbuild");
    let zigbuild = if zigbuild.exists() { zigbuild } else { PathBuf::from("cargo-zigbuild") };
    let zig_there =
        runs(Path::new("zig"), &["version"]) || runs(&venv_bin.join("python3"), &["-m", "ziglang", "version"]);
    if platform().is_ok_and(|(p, _)| p == "linux64") && zig_there && runs(&zigbuild, &["--version"]) {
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

/// Code generation options for the model crate of a packaged binary (the crate where the runtime's
/// generic FMI functions and the model's equations are compiled together). LLVM's SLP vectorizer packs
/// the models' 3-vectors into SSE pairs that cost more in shuffles, and in loads of values just stored
/// as scalars, than they save: without it the Dormand-Prince step is 10% faster and nothing is slower
/// (tools/bench/fmu_vs_c.sh, docs/speed.md). It changes no result: no floating-point operation is
/// reordered or fused, which the benchmark checks bit for bit.
const MODEL_CODEGEN: &[&str] = &["-C", "llvm-args=-vectorize-slp=false"];

/// Builds the model's cdylib with its FMI exports and returns the library's path.
fn build_binary(fmu: &Fmu, packaging: &Packaging) -> Result<PathBuf> {
    let output = cargo_rustc()
        .current_dir(workspace_root())
        .env("SYNCFMU_GAINS", &packaging.gains_path)
        .args(["--release", "--lib", "--crate-type", "cdylib", "--features", "fmi-export"])
        .args(["-p", fmu.package, "--message-format", "json-render-diagnostics", "--"])
        .args(MODEL_CODEGEN)
        .stderr(std::process::Stdio::inherit())
        .output()
        .with_context(|| format!("running cargo to build {}", fmu.package))?;
    if !output.status.success() {
        bail!("building {} failed (cargo's messages are above)", fmu.package);
    }
    let (_, suffix) = platform()?;
    let lib_name = fmu.package.replace('-', "_");
    for message in cargo_metadata::Message::parse_stream(output.stdout.as_slice()) {
        let message = message.with_context(|| format!("reading cargo's messages for {}", fmu.package))?;
        // Proc-macro dependencies are shared libraries too: take the cdylib of the model's own package.
        let cargo_metadata::Message::CompilerArtifact(artifact) = message else { continue };
        if artifact.target.name != lib_name || !artifact.target.crate_types.contains(&cargo_metadata::CrateType::CDyLib)
        {
            continue;
        }
        if let Some(lib) = artifact.filenames.iter().find(|f| f.extension() == Some(suffix)) {
            return Ok(lib.clone().into_std_path_buf());
        }
    }
    bail!("cargo built {} but reported no .{suffix} library", fmu.package)
}

/// What a built FMU binary says of itself (the `syncfmuModelDescription` and `syncfmuDocumentation`
/// symbols of `export_fmi2!`): the XML and the page that go into the .fmu beside it, so that neither comes
/// from a second compilation of the model.
pub fn describe_binary(library: &Path) -> Result<Description> {
    let context = || format!("asking {} for its model description", library.display());
    // SAFETY: the library is the cdylib cargo just built from this workspace's model crate; loading it runs
    // no code of ours but Rust's own initializers.
    let lib = unsafe { libloading::Library::new(library) }.with_context(context)?;
    let text = |symbol: &[u8]| -> Result<String> {
        // SAFETY: export_fmi2! defines both symbols as `extern "C" fn() -> *const c_char`.
        let f =
            unsafe { lib.get::<unsafe extern "C" fn() -> *const std::ffi::c_char>(symbol) }.with_context(context)?;
        // SAFETY: the function takes no arguments and returns NULL or a NUL-terminated string it keeps alive for
        // the library's lifetime; it is copied before the library is unloaded.
        let ptr = unsafe { f() };
        if ptr.is_null() {
            bail!("{}: {} returned NULL", library.display(), String::from_utf8_lossy(symbol));
        }
        // SAFETY: non-NULL, NUL-terminated (above).
        Ok(unsafe { std::ffi::CStr::from_ptr(ptr) }.to_str().with_context(context)?.to_owned())
    };
    Ok(Description {
        model_description: text(b"syncfmuModelDescription")?,
        documentation: text(b"syncfmuDocumentation")?,
        extra: vec![],
    })
}

/// An exclusive flock(2) on a file, held until dropped (closing the file releases it).
struct Locked {
    _file: std::fs::File,
}

impl Locked {
    fn open(path: &Path) -> Result<Self> {
        use std::os::fd::AsRawFd;
        let file = std::fs::OpenOptions::new()
            .create(true)
            .truncate(false)
            .write(true)
            .open(path)
            .with_context(|| format!("opening the lock file {}", path.display()))?;
        // SAFETY: flock on a descriptor this File owns and keeps open for the lock's lifetime.
        if unsafe { libc::flock(file.as_raw_fd(), libc::LOCK_EX) } != 0 {
            bail!("locking {}: {}", path.display(), std::io::Error::last_os_error());
        }
        Ok(Locked { _file: file })
    }
}

/// Two packagers of one workspace at once (`reproduce` beside `package`, or two test processes) build the
/// same model into the same file of target/ with their own gains: each holds this lock from its build until
/// it has read the binary, or one would zip (or fail to load) the binary the other just linked.
fn lock_target_dir() -> Result<Locked> {
    let target = std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| workspace_root().join("target"), PathBuf::from);
    std::fs::create_dir_all(&target).with_context(|| format!("creating {}", target.display()))?;
    Locked::open(&target.join("syncfmu-package.lock"))
}

/// Writes `<out>/<identifier>.fmu` and returns its path.
pub fn package(fmu: &Fmu, packaging: &Packaging, out: &Path) -> Result<PathBuf> {
    let lock = lock_target_dir()?;
    let library = build_binary(fmu, packaging)?;
    let mut description = describe_binary(&library)?;
    let binary = std::fs::read(&library).with_context(|| format!("reading {}", library.display()))?;
    drop(lock);
    description.extra = (fmu.extra_files)(packaging)?;
    let (platform, suffix) = platform()?;
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let path = out.join(format!("{}.fmu", fmu.identifier));
    let mut entries: Vec<(String, Vec<u8>)> = vec![
        ("modelDescription.xml".into(), description.model_description.into_bytes()),
        (format!("binaries/{platform}/{}.{suffix}", fmu.identifier), binary),
        ("documentation/index.html".into(), description.documentation.into_bytes()),
    ];
    entries.extend(description.extra);
    let file = std::fs::File::create(&path).with_context(|| format!("creating {}", path.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let deflated = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644);
    // The binary is stored, not deflated: every importer unpacks the FMU before it loads it, and inflating
    // 700 KB of machine code was most of the Rust master's time to load three FMUs (about 20 of 23 ms on a
    // loaded machine). The FMU grows from about 325 to 710 KB.
    let stored = deflated.compression_method(zip::CompressionMethod::Stored);
    for (name, bytes) in entries {
        let options = if name.starts_with("binaries/") { stored } else { deflated };
        zip.start_file(name.as_str(), options).with_context(|| format!("adding {name} to {}", path.display()))?;
        zip.write_all(&bytes)?;
    }
    zip.finish().with_context(|| format!("finishing {}", path.display()))?;
    Ok(path)
}
