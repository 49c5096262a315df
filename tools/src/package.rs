//! `syncfmu package`: build each model's binary in release mode and zip it into an .fmu of each FMI version
//! asked for. One binary exports both APIs (fmi2* and fmi3* symbols, docs/fmi3.md), so one build serves the
//! FMI 2.0 archive and the FMI 3.0 one.

use crate::models::{fmu_path, workspace_root, Description, Fmi, Fmu, Packaging};
use crate::platform::Platform;
use anyhow::{bail, Context, Result};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Code generation options for the model crate of a packaged binary (the crate where the runtime's
/// generic FMI functions and the model's equations are compiled together). LLVM's SLP vectorizer packs
/// the models' 3-vectors into SSE pairs that cost more in shuffles, and in loads of values just stored
/// as scalars, than they save: without it the Dormand-Prince step is 10% faster and nothing is slower
/// (tools/bench/fmu_vs_c.sh, docs/speed.md). It changes no result: no floating-point operation is
/// reordered or fused, which the benchmark checks bit for bit.
const MODEL_CODEGEN: &[&str] = &["-C", "llvm-args=-vectorize-slp=false"];

/// Builds the model's cdylib with its FMI exports for the platform and returns the library's path.
fn build_binary(fmu: &Fmu, packaging: &Packaging, platform: Platform) -> Result<PathBuf> {
    let mut command = platform.cargo_rustc();
    command.current_dir(workspace_root()).env("SYNCFMU_GAINS", &packaging.gains_path);
    match packaging.max_output_derivative_order {
        Some(p) => command.env("SYNCFMU_MAX_OUTPUT_DERIVATIVE_ORDER", p.to_string()),
        None => command.env_remove("SYNCFMU_MAX_OUTPUT_DERIVATIVE_ORDER"),
    };
    let output = command
        .args(["--release", "--lib", "--crate-type", "cdylib", "--features", "fmi-export"])
        .args(["-p", fmu.package, "--message-format", "json-render-diagnostics", "--"])
        .args(MODEL_CODEGEN)
        .args(platform.codegen())
        .stderr(std::process::Stdio::inherit())
        .output()
        .with_context(|| format!("running cargo to build {}", fmu.package))?;
    if !output.status.success() {
        bail!("building {} for {} failed (cargo's messages are above)", fmu.package, platform.folder());
    }
    let suffix = platform.suffix();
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

/// What a built FMU binary says of itself in one FMI version (the `syncfmuModelDescription` and
/// `syncfmuDocumentation` symbols of `export_fmi2!`, `syncfmuModelDescription3` and `syncfmuDocumentation3`
/// of `export_fmi3!`): the XML and the page that go into the .fmu beside it, so that neither comes from a
/// second compilation of the model.
pub fn describe_binary(library: &Path, fmi: Fmi) -> Result<Description> {
    let context = || format!("asking {} for its model description", library.display());
    // SAFETY: the library is the cdylib cargo just built from this workspace's model crate; loading it runs
    // no code of ours but Rust's own initializers.
    let lib = unsafe { libloading::Library::new(library) }.with_context(context)?;
    let text = |symbol: &[u8]| -> Result<String> {
        // SAFETY: export_fmi2! and export_fmi3! define these symbols as `extern "C" fn() -> *const c_char`.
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
    let (xml, html): (&[u8], &[u8]) = match fmi {
        Fmi::V2 => (b"syncfmuModelDescription", b"syncfmuDocumentation"),
        Fmi::V3 => (b"syncfmuModelDescription3", b"syncfmuDocumentation3"),
    };
    Ok(Description { model_description: text(xml)?, documentation: text(html)?, extra: vec![] })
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
/// it has read every platform's binary, or one would zip (or fail to load) a binary the other just linked.
fn lock_target_dir() -> Result<Locked> {
    let target = std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| workspace_root().join("target"), PathBuf::from);
    std::fs::create_dir_all(&target).with_context(|| format!("creating {}", target.display()))?;
    Locked::open(&target.join("syncfmu-package.lock"))
}

/// Writes `<out>/<identifier>.fmu` (FMI 2.0) and `<out>/fmi3/<identifier>.fmu` (FMI 3.0), each as `fmis`
/// asks, with a binary for every platform this machine can build for ([`crate::platform::installed`]),
/// and returns their paths.
pub fn package(fmu: &Fmu, packaging: &Packaging, out: &Path, fmis: &[Fmi]) -> Result<Vec<PathBuf>> {
    static DEFAULT: std::sync::OnceLock<Vec<Platform>> = std::sync::OnceLock::new();
    package_for(fmu, packaging, out, fmis, DEFAULT.get_or_init(crate::platform::installed))
}

/// Writes the .fmu of each of `fmis` with a binary for each of `platforms`, all from one build per
/// platform, and returns their paths. The descriptions come from the linux64 binary, loaded here (built
/// even when linux64 is not shipped): every platform's binary is compiled from the same source and gain,
/// so it carries the same descriptions, GUID and token (tests/test_windows.py asks the win64 one under
/// Wine).
pub fn package_for(
    fmu: &Fmu,
    packaging: &Packaging,
    out: &Path,
    fmis: &[Fmi],
    platforms: &[Platform],
) -> Result<Vec<PathBuf>> {
    crate::platform::checked(platforms)?;
    let lock = lock_target_dir()?;
    let (host, others) = build_side_by_side(fmu, packaging, platforms)?;
    let descriptions = fmis.iter().map(|&fmi| describe_binary(&host, fmi)).collect::<Result<Vec<_>>>()?;
    let mut binaries = vec![];
    for &platform in platforms {
        let library = match platform {
            Platform::Linux64 => host.clone(),
            _ => others.iter().find(|(p, _)| *p == platform).map(|(_, built)| built.clone()).expect("built above"),
        };
        binaries.push((platform, std::fs::read(&library).with_context(|| format!("reading {}", library.display()))?));
    }
    drop(lock);
    let mut written = vec![];
    for (&fmi, description) in fmis.iter().zip(descriptions) {
        let mut entries: Vec<(String, Vec<u8>)> =
            vec![("modelDescription.xml".into(), description.model_description.into_bytes())];
        for (platform, binary) in &binaries {
            let folder = match fmi {
                Fmi::V2 => platform.folder(),
                Fmi::V3 => platform.fmi3_folder(),
            };
            entries.push((format!("binaries/{folder}/{}.{}", fmu.identifier, platform.suffix()), binary.clone()));
        }
        entries.push(("documentation/index.html".into(), description.documentation.into_bytes()));
        entries.extend((fmu.extra_files)(packaging)?);
        let path = fmu_path(out, fmu, fmi);
        write_archive(&path, entries)?;
        written.push(path);
    }
    Ok(written)
}

/// The linux64 binary and every other platform's, built at once: each platform has a target directory of
/// its own (and cargo's lock on it), and one build alone leaves a core idle for much of its time (a chain of
/// small crates, the standard library's build for win64, the final link). Side by side, a cold `syncfmu
/// package` of the three models took 264 s instead of 304 s on 2 cores (BENCHMARKS.md, issue 22).
fn build_side_by_side(
    fmu: &Fmu,
    packaging: &Packaging,
    platforms: &[Platform],
) -> Result<(PathBuf, Vec<(Platform, PathBuf)>)> {
    std::thread::scope(|scope| {
        let others: Vec<_> = platforms
            .iter()
            .copied()
            .filter(|&p| p != Platform::Linux64)
            .map(|p| (p, scope.spawn(move || build_binary(fmu, packaging, p))))
            .collect();
        let host = build_binary(fmu, packaging, Platform::Linux64);
        // Every build is waited for before an error is returned: none is left running behind the lock.
        let others = others
            .into_iter()
            .map(|(p, build)| match build.join() {
                Ok(built) => built.map(|library| (p, library)),
                Err(_) => Err(anyhow::anyhow!("building {} for {} panicked", fmu.package, p.folder())),
            })
            .collect::<Vec<_>>();
        Ok((host?, others.into_iter().collect::<Result<_>>()?))
    })
}

/// Zips the entries into an .fmu at `path` (its folder made if need be).
fn write_archive(path: &Path, entries: Vec<(String, Vec<u8>)>) -> Result<()> {
    let dir = path.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let file = std::fs::File::create(path).with_context(|| format!("creating {}", path.display()))?;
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
    Ok(())
}
