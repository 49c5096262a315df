//! Finding 8 of issue 14: a panic inside the FMU reaches the importer's logger, not the host's stderr.
//! The panic hook is process-wide, so this test runs the panicking part in a child process (this same
//! test binary, selected by an environment variable) and looks at what the child wrote to stderr.
//! (The child runs this one test by its full name, so it runs nothing else of tests/all.rs.)

use crate::toy;

use fmu_runtime::fmi2::fmi2Status::*;
use fmu_testing::Harness;
use toy::{vr, Toy, Var};

const CHILD: &str = "SYNCFMU_PANIC_HOOK_CHILD";
const NAME: &str = "a_panic_goes_to_the_logger_and_not_to_stderr";

/// The test's name as the harness knows it: its module path without the crate's name (`panic_hook::...`
/// in tests/all.rs).
fn full_name() -> String {
    match module_path!().split_once("::") {
        Some((_crate, module)) => format!("{module}::{NAME}"),
        None => NAME.to_string(),
    }
}

#[test]
fn a_panic_goes_to_the_logger_and_not_to_stderr() {
    if std::env::var_os(CHILD).is_some() {
        fmu_runtime::ffi::install_panic_hook();
        let h = Harness::<Toy>::new("toy");
        h.initialize();
        h.set_integer(&[vr(Var::Mode)], &[2]);
        assert_eq!(h.step(0.0, 0.1), fmi2Fatal);
        for line in h.take_log() {
            println!("logged {:?}: {}", line.status, line.message);
        }
        return;
    }
    let out = std::process::Command::new(std::env::current_exe().unwrap())
        .args(["--exact", &full_name(), "--nocapture", "--test-threads=1"])
        .env(CHILD, "1")
        .output()
        .unwrap();
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "child failed: {stdout}\n{stderr}");
    assert!(!stderr.contains("panicked"), "the panic reached stderr: {stderr:?}");
    assert!(stderr.trim().is_empty(), "the child wrote to stderr: {stderr:?}");
    let fatal = stdout.lines().find(|l| l.contains("logged fmi2Fatal")).unwrap_or_else(|| panic!("{stdout}"));
    // The logger gets the panic's text and where it happened.
    assert!(fatal.contains("fmi2DoStep: internal error: toy model asked to panic"), "{fatal}");
    assert!(fatal.contains("tests/toy/mod.rs:"), "{fatal}");
}
