//! Bakes the gain K into the controller: the start values of k1..k3 come from a gain file, the one named
//! by SYNCFMU_GAINS (set by `cargo syncfmu package --gains FILE`) or the shipped default. The packager then
//! asks the built binary for its modelDescription.xml, so the XML and its GUID carry this very K.
//! SYNCFMU_MAX_OUTPUT_DERIVATIVE_ORDER (`package --max-output-derivative-order P`) sets the declared
//! maxOutputDerivativeOrder below the jet's (the packaging for OMSimulator, docs/taylor-hold.md).

use std::io::Write;

fn main() {
    println!("cargo:rerun-if-env-changed=SYNCFMU_GAINS");
    let manifest = std::env::var("CARGO_MANIFEST_DIR").unwrap();
    let path = std::env::var("SYNCFMU_GAINS").unwrap_or_else(|_| format!("{manifest}/../tools/gains/default.json"));
    println!("cargo:rerun-if-changed={path}");
    // Outside this workspace there is no shipped default beside the crate: name a gain file.
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("gain file {path}: {e} (set SYNCFMU_GAINS to the gain file to build with)"));
    let json: serde_json::Value = serde_json::from_str(&text).unwrap_or_else(|e| panic!("gain file {path}: {e}"));
    let k: Vec<f64> = json["k"]
        .as_array()
        .filter(|k| k.len() == 3)
        .and_then(|k| k.iter().map(|x| x.as_f64().filter(|x| x.is_finite())).collect())
        .unwrap_or_else(|| panic!("gain file {path}: field \"k\" must hold three finite numbers"));
    let out = std::path::Path::new(&std::env::var("OUT_DIR").unwrap()).join("gains.rs");
    let mut f = std::fs::File::create(out).unwrap();
    // {:?} writes the shortest text that reads back to the same f64.
    writeln!(f, "/// The gain this binary was built with (from {path:?}).").unwrap();
    writeln!(f, "pub const K: [f64; 3] = [{:?}, {:?}, {:?}];", k[0], k[1], k[2]).unwrap();

    println!("cargo:rerun-if-env-changed=SYNCFMU_MAX_OUTPUT_DERIVATIVE_ORDER");
    let order = match std::env::var("SYNCFMU_MAX_OUTPUT_DERIVATIVE_ORDER") {
        Ok(text) => {
            let p: usize = text.trim().parse().unwrap_or_else(|_| {
                panic!("SYNCFMU_MAX_OUTPUT_DERIVATIVE_ORDER = {text:?} is not an order (0, 1, 2, ...)")
            });
            format!("Some({p})")
        }
        Err(_) => "None".to_string(),
    };
    writeln!(f, "/// The declared maxOutputDerivativeOrder, if the packager chose one (None: the jet's own).").unwrap();
    writeln!(f, "pub const DECLARED_OUTPUT_DERIVATIVE_ORDER: Option<usize> = {order};").unwrap();
}
