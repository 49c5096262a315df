//! The FMUs this project builds: one entry per model crate.

use fmu_runtime::{description, documentation, Model};

pub struct Fmu {
    /// modelIdentifier: the name of the .fmu, of its binary and of the golden XML.
    pub identifier: &'static str,
    /// The Cargo package that holds the model.
    pub package: &'static str,
    pub model_description: fn() -> String,
    pub documentation: fn() -> String,
}

const fn fmu<M: Model>(package: &'static str) -> Fmu {
    Fmu {
        identifier: M::INFO.identifier,
        package,
        model_description: description::model_description::<M>,
        documentation: documentation::index_html::<M>,
    }
}

pub const ALL: &[Fmu] = &[fmu::<fmu_plant::UnifiedChaoticSystem>("fmu-plant")];

/// The workspace root (tools/ lives directly below it).
pub fn workspace_root() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("tools/ has a parent").to_path_buf()
}

/// The checked-in copy of an FMU's modelDescription.xml.
pub fn golden_path(fmu: &Fmu) -> std::path::PathBuf {
    workspace_root().join("modelDescription").join(format!("{}.xml", fmu.identifier))
}
