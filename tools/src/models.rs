//! The FMUs this project builds: one entry per model crate.

use crate::design::gain_file::GainFile;
use fmu_runtime::description::{index_html, index_html3, model_description, model_description3};
use fmu_runtime::Model;
use std::path::{Path, PathBuf};

/// What a packaging run puts into the FMUs beyond the models themselves: the controller's gain, and the
/// order of output derivatives it declares if not its jet's (the packaging for OMSimulator).
pub struct Packaging {
    pub gains_path: PathBuf,
    pub gains: GainFile,
    pub max_output_derivative_order: Option<usize>,
}

impl Packaging {
    /// With the gain file at `path` (checked: format, three finite numbers).
    pub fn with_gains(path: &Path) -> anyhow::Result<Self> {
        let gains = GainFile::read(path)?;
        let gains_path = path.canonicalize().map_err(|e| anyhow::anyhow!("gain file {}: {e}", path.display()))?;
        Ok(Packaging { gains_path, gains, max_output_derivative_order: None })
    }

    /// With the shipped default gain.
    pub fn default_gains() -> anyhow::Result<Self> {
        Self::with_gains(&default_gains_path())
    }
}

pub fn default_gains_path() -> PathBuf {
    workspace_root().join("tools/gains/default.json")
}

/// Files of an FMU as (path inside the archive, contents).
pub type Files = Vec<(String, Vec<u8>)>;

/// The files that describe an FMU: modelDescription.xml, documentation/index.html, and any others.
pub struct Description {
    pub model_description: String,
    pub documentation: String,
    pub extra: Files,
}

/// The FMI versions every model is packaged as: one binary exports both APIs (docs/fmi3.md).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fmi {
    V2,
    V3,
}

impl Fmi {
    pub const ALL: [Fmi; 2] = [Fmi::V2, Fmi::V3];

    /// The version as `--fmi` and a campaign's `fmi` name it.
    pub fn number(self) -> u8 {
        match self {
            Fmi::V2 => 2,
            Fmi::V3 => 3,
        }
    }

    /// `2`, `3` or `all` (`--fmi` of package and describe).
    pub fn parse_list(text: &str) -> Result<Vec<Fmi>, String> {
        match text {
            "all" => Ok(Fmi::ALL.to_vec()),
            _ => Fmi::parse(text).map(|fmi| vec![fmi]),
        }
    }

    /// `2` or `3`.
    pub fn parse(text: &str) -> Result<Fmi, String> {
        match text {
            "2" => Ok(Fmi::V2),
            "3" => Ok(Fmi::V3),
            other => Err(format!("{other:?} is not an FMI version this project exports (2 or 3)")),
        }
    }

    /// Where an FMU of this version goes below a packaging folder, and its golden copy below
    /// modelDescription/: FMI 2.0 at the top, as it always was; FMI 3.0 in `fmi3/`.
    pub fn folder(self) -> &'static str {
        match self {
            Fmi::V2 => "",
            Fmi::V3 => "fmi3",
        }
    }
}

pub struct Fmu {
    /// modelIdentifier: the name of the .fmu, of its binary and of the golden XML.
    pub identifier: &'static str,
    /// The Cargo package that holds the model.
    pub package: &'static str,
    /// The model's description in one FMI version as the tools' own build of the model gives it (with the
    /// default gain): what `describe` prints and the golden copies hold. A packaged FMU takes its description
    /// from its binary.
    pub describe: fn(Fmi) -> Description,
    /// Files the packager adds beside the description and the binary.
    pub extra_files: fn(&Packaging) -> anyhow::Result<Files>,
}

fn described<M: Model>(fmi: Fmi) -> Description {
    let (model_description, documentation) = match fmi {
        Fmi::V2 => (model_description::<M>(), index_html::<M>()),
        Fmi::V3 => (model_description3::<M>(), index_html3::<M>()),
    };
    Description { model_description, documentation, extra: vec![] }
}

fn no_extra_files(_: &Packaging) -> anyhow::Result<Files> {
    Ok(vec![])
}

/// The controller carries the gain file it was built with, for the record.
fn gain_file(p: &Packaging) -> anyhow::Result<Files> {
    let json =
        std::fs::read(&p.gains_path).map_err(|e| anyhow::anyhow!("gain file {}: {e}", p.gains_path.display()))?;
    Ok(vec![("documentation/gains.json".into(), json)])
}

pub const ALL: &[Fmu] = &[
    Fmu {
        identifier: "UnifiedChaoticSystem",
        package: "fmu-plant",
        describe: described::<fmu_plant::UnifiedChaoticSystem>,
        extra_files: no_extra_files,
    },
    Fmu {
        identifier: "SyncController",
        package: "fmu-controller",
        describe: described::<fmu_controller::SyncController>,
        extra_files: gain_file,
    },
    Fmu {
        identifier: "SwitchingLaw",
        package: "fmu-switching",
        describe: described::<fmu_switching::SwitchingLaw>,
        extra_files: no_extra_files,
    },
];

/// The workspace root: `SYNCFMU_ROOT` if set, else the nearest folder at or above the current directory that
/// holds this workspace, else the one the tools were compiled in (a moved or copied checkout still finds its
/// own gain files and scenarios when run from inside it).
pub fn workspace_root() -> PathBuf {
    if let Some(root) = std::env::var_os("SYNCFMU_ROOT") {
        return root.into();
    }
    let is_root = |dir: &Path| dir.join("Cargo.toml").is_file() && dir.join("tools/gains").is_dir();
    if let Some(dir) =
        std::env::current_dir().ok().and_then(|cwd| cwd.ancestors().find(|d| is_root(d)).map(Path::to_path_buf))
    {
        return dir;
    }
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("tools/ has a parent").to_path_buf()
}

/// The checked-in copy of an FMU's modelDescription.xml in one FMI version (with the default gain).
pub fn golden_path(fmu: &Fmu, fmi: Fmi) -> PathBuf {
    workspace_root().join("modelDescription").join(fmi.folder()).join(format!("{}.xml", fmu.identifier))
}

/// Where `package` writes an FMU of this version below its output folder.
pub fn fmu_path(out: &Path, fmu: &Fmu, fmi: Fmi) -> PathBuf {
    out.join(fmi.folder()).join(format!("{}.fmu", fmu.identifier))
}
