//! The three FMUs of a run, unpacked once, in the FMI version asked for: FMI 2.0 from `DIR/<model>.fmu`,
//! FMI 3.0 from `DIR/fmi3/<model>.fmu` (where `syncfmu package` writes them), through the `fmi` crate's
//! import of that version. [`Import`] is what the masters ask of either: an instance of each interface
//! (slave.rs) and the value references by name.

use super::instance::CsInstance;
use super::slave::{CoSimulation, ModelExchange};
use crate::models::{fmu_path, Fmi, ALL};
use anyhow::{anyhow, bail, Result};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::Fmi3Model as _;
use fmi::traits::FmiImport;
use std::collections::BTreeMap;
use std::path::Path;

/// What the masters ask of an unpacked FMU of either version.
pub trait Import: FmiImport {
    type Cs: CoSimulation;
    type Me: ModelExchange;
    /// A co-simulation instance (FMI 3.0: no Event Mode, no early return, no intermediate update).
    fn co_simulation(&self, name: &str) -> Result<Self::Cs>;
    fn model_exchange(&self, name: &str) -> Result<Self::Me>;
    /// Every variable's value reference by name.
    fn value_references(&self) -> BTreeMap<String, u32>;
    fn model_name(&self) -> &str;
    /// The maxOutputDerivativeOrder its co-simulation interface declares.
    fn declared_order(&self) -> usize;
    /// Whether it takes input derivatives (FMI 2.0's canInterpolateInputs; FMI 3.0 has none).
    fn interpolates_inputs(&self) -> bool;
}

impl Import for Fmi2Import {
    /// instance.rs's, which has the input and output derivatives the crate's instance lacks.
    type Cs = CsInstance;
    type Me = fmi::fmi2::instance::InstanceME;
    fn co_simulation(&self, name: &str) -> Result<Self::Cs> {
        CsInstance::new(self, name)
    }
    fn model_exchange(&self, name: &str) -> Result<Self::Me> {
        self.instantiate_me(name, false, false).map_err(|e| anyhow!("instantiating {name}: {e}"))
    }
    fn value_references(&self) -> BTreeMap<String, u32> {
        let md = self.model_description();
        md.model_variables.variables.iter().map(|v| (v.name.clone(), v.value_reference)).collect()
    }
    fn model_name(&self) -> &str {
        &self.model_description().model_name
    }
    fn declared_order(&self) -> usize {
        let cs = self.model_description().co_simulation.as_ref();
        cs.and_then(|cs| cs.max_output_derivative_order).unwrap_or(0) as usize
    }
    fn interpolates_inputs(&self) -> bool {
        let cs = self.model_description().co_simulation.as_ref();
        cs.and_then(|cs| cs.can_interpolate_inputs).unwrap_or(false)
    }
}

impl Import for Fmi3Import {
    type Cs = fmi::fmi3::instance::InstanceCS;
    type Me = fmi::fmi3::instance::InstanceME;
    fn co_simulation(&self, name: &str) -> Result<Self::Cs> {
        self.instantiate_cs(name, false, false, false, false, &[]).map_err(|e| anyhow!("instantiating {name}: {e}"))
    }
    fn model_exchange(&self, name: &str) -> Result<Self::Me> {
        self.instantiate_me(name, false, false).map_err(|e| anyhow!("instantiating {name}: {e}"))
    }
    fn value_references(&self) -> BTreeMap<String, u32> {
        let md = self.model_description();
        md.model_variables.iter_abstract().map(|v| (v.name().to_string(), v.value_reference())).collect()
    }
    fn model_name(&self) -> &str {
        &self.model_description().model_name
    }
    fn declared_order(&self) -> usize {
        let cs = self.model_description().co_simulation.as_ref();
        cs.and_then(|cs| cs.max_output_derivative_order).unwrap_or(0) as usize
    }
    fn interpolates_inputs(&self) -> bool {
        false
    }
}

/// One unpacked FMU and its value references by name.
pub struct Loaded<I> {
    pub import: I,
    pub vrs: BTreeMap<String, u32>,
}

impl<I: Import> Loaded<I> {
    fn open(path: &Path) -> Result<Self> {
        let import = fmi::import::from_path::<I>(path).map_err(|e| anyhow!("loading {}: {e}", path.display()))?;
        let vrs = import.value_references();
        Ok(Loaded { import, vrs })
    }
}

/// The three FMUs in one version.
pub struct Set<I> {
    pub plant: Loaded<I>,
    pub controller: Loaded<I>,
    pub law: Loaded<I>,
}

impl<I: Import> Set<I> {
    fn load(dir: &Path, fmi: Fmi) -> Result<Self> {
        let open = |identifier: &str| -> Result<Loaded<I>> {
            let fmu = ALL.iter().find(|f| f.identifier == identifier).expect("one of the models");
            let path = fmu_path(dir, fmu, fmi);
            if !path.exists() {
                bail!(
                    "{} is missing: run `cargo syncfmu package --out {}` first (it writes FMI 2.0 and 3.0)",
                    path.display(),
                    dir.display()
                );
            }
            Loaded::open(&path)
        };
        Ok(Set {
            plant: open("UnifiedChaoticSystem")?,
            controller: open("SyncController")?,
            law: open("SwitchingLaw")?,
        })
    }
}

/// The three FMUs, unpacked once and instantiated per run, in the version they were loaded as.
pub enum Fmus {
    Fmi2(Box<Set<Fmi2Import>>),
    Fmi3(Box<Set<Fmi3Import>>),
}

impl Fmus {
    /// The FMI 2.0 FMUs of a packaging folder.
    pub fn load(dir: &Path) -> Result<Self> {
        Self::load_version(dir, Fmi::V2)
    }

    /// The FMUs of a packaging folder in this version (FMI 3.0's in its `fmi3/`).
    pub fn load_version(dir: &Path, fmi: Fmi) -> Result<Self> {
        Ok(match fmi {
            Fmi::V2 => Fmus::Fmi2(Box::new(Set::load(dir, fmi)?)),
            Fmi::V3 => Fmus::Fmi3(Box::new(Set::load(dir, fmi)?)),
        })
    }

    /// The controller's maxOutputDerivativeOrder, as its modelDescription.xml declares it.
    pub fn declared_order(&self) -> usize {
        match self {
            Fmus::Fmi2(set) => set.controller.import.declared_order(),
            Fmus::Fmi3(set) => set.controller.import.declared_order(),
        }
    }

    pub fn version(&self) -> Fmi {
        match self {
            Fmus::Fmi2(_) => Fmi::V2,
            Fmus::Fmi3(_) => Fmi::V3,
        }
    }
}

/// The FMUs of each version a batch runs, each loaded once.
#[derive(Default)]
pub struct Versions {
    v2: Option<Fmus>,
    v3: Option<Fmus>,
}

impl Versions {
    /// The FMUs of the packaging folder `dir` in each version named (none: nothing loaded).
    pub fn load(dir: &Path, needed: impl IntoIterator<Item = Fmi>) -> Result<Self> {
        let mut versions = Versions::default();
        for fmi in needed {
            let slot = match fmi {
                Fmi::V2 => &mut versions.v2,
                Fmi::V3 => &mut versions.v3,
            };
            if slot.is_none() {
                *slot = Some(Fmus::load_version(dir, fmi)?);
            }
        }
        Ok(versions)
    }

    pub fn get(&self, fmi: Fmi) -> Option<&Fmus> {
        match fmi {
            Fmi::V2 => self.v2.as_ref(),
            Fmi::V3 => self.v3.as_ref(),
        }
    }
}
