//! The LMI solver's exact version for the gain files' solver record, read from Cargo.lock: the one place
//! that says which clarabel the tools were built with. And the BLAS and LAPACK clarabel's SDP cone calls
//! (dsyevr_, dpotrf_, dgemm_, ...): Debian's libopenblas, which holds both (the workspace Cargo.toml says why
//! no -src crate links it).

fn main() {
    let lock = std::path::Path::new(&std::env::var("CARGO_MANIFEST_DIR").unwrap()).join("../Cargo.lock");
    println!("cargo:rerun-if-changed={}", lock.display());
    let text = std::fs::read_to_string(&lock).unwrap_or_default();
    let version = text
        .split("[[package]]")
        .find(|p| p.lines().any(|l| l.trim() == "name = \"clarabel\""))
        .and_then(|p| p.lines().find_map(|l| l.trim().strip_prefix("version = \"")?.strip_suffix('"')))
        .unwrap_or("(version unknown: no Cargo.lock)");
    println!("cargo:rustc-env=SYNCFMU_CLARABEL_VERSION={version}");
    println!("cargo:rustc-link-lib=dylib=openblas");
}
