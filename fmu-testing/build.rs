//! The importer's FMI 2.0 logger is a C shim: only C can define the variadic fmi2CallbackLogger the
//! standard prescribes.

fn main() {
    println!("cargo:rerun-if-changed=src/logger.c");
    cc::Build::new().file("src/logger.c").warnings(true).compile("syncfmu_test_logger");
}
