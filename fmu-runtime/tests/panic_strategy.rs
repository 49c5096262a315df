//! Issue 24, item 4: the export macros refuse to compile in a downstream crate built with
//! `panic = "abort"`, where every `catch_unwind` of the runtime would do nothing and a model's panic would
//! kill the host. A model crate (tests/fixtures/panic_strategy.rs) is type-checked by rustc against the
//! runtime this test was built with, once per strategy: the same source passes with unwinding and fails,
//! naming the fix, without. (Not under Windows: the check needs the host's rustc.)
#![cfg(not(windows))]

use std::path::{Path, PathBuf};
use std::process::Command;

/// The newest build of the runtime's rlib beside this test (target/<profile>/deps).
fn runtime_rlib(deps: &Path) -> PathBuf {
    let mut rlibs: Vec<_> = std::fs::read_dir(deps)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            let name = p.file_name().unwrap().to_string_lossy();
            name.starts_with("libfmu_runtime-") && name.ends_with(".rlib")
        })
        .collect();
    rlibs.sort_by_key(|p| std::fs::metadata(p).and_then(|m| m.modified()).ok());
    rlibs.pop().unwrap_or_else(|| panic!("no libfmu_runtime-*.rlib in {}", deps.display()))
}

/// rustc's verdict on the fixture with this panic strategy: (success, stderr).
fn check(strategy: &str) -> (bool, String) {
    let deps = std::env::current_exe().unwrap().parent().unwrap().to_path_buf();
    let rlib = runtime_rlib(&deps);
    let out_dir = std::env::temp_dir().join(format!("syncfmu-panic-strategy-{}-{strategy}", std::process::id()));
    let fixture = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/panic_strategy.rs");
    let output = Command::new(std::env::var_os("RUSTC").unwrap_or_else(|| "rustc".into()))
        .args(["--edition", "2021", "--crate-type", "lib", "--crate-name", "fixture", "--emit", "metadata"])
        .arg("-C")
        .arg(format!("panic={strategy}"))
        .arg("--extern")
        .arg(format!("fmu_runtime={}", rlib.display()))
        .arg("-L")
        .arg(format!("dependency={}", deps.display()))
        .arg("--out-dir")
        .arg(&out_dir)
        .arg(&fixture)
        .output()
        .expect("running rustc");
    let _ = std::fs::remove_dir_all(&out_dir);
    (output.status.success(), format!("{}\n(rlib: {})", String::from_utf8_lossy(&output.stderr), rlib.display()))
}

#[test]
fn the_exports_compile_with_unwinding() {
    let (ok, stderr) = check("unwind");
    assert!(ok, "the fixture must compile with panic=unwind:\n{stderr}");
}

#[test]
fn the_exports_refuse_panic_abort() {
    let (ok, stderr) = check("abort");
    assert!(!ok, "with panic=abort the export macro must not compile:\n{stderr}");
    assert!(stderr.contains("this FMU must be built with panic = \"unwind\""), "{stderr}");
    let errors = stderr.lines().filter(|l| l.starts_with("error")).count();
    assert_eq!(errors, 2, "only the guard's error (and rustc's summary):\n{stderr}");
}
