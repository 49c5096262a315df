//! A scenario as an SSP 1.0 archive (System Structure and Parameterization, Modelica Association), so an
//! FMI tool that reads SSP (OMSimulator, fmpy) gets the four-instance experiment without rewiring it by
//! hand: `SystemStructure.ssd` with the four components, every connection, the scenario's values as
//! parameter bindings and the default experiment, and the three FMUs under `resources/`. docs/ssp.md
//! explains the choices.
//!
//! Every value comes from its one source: the initial states and the law's parameters from the scenario
//! file, K from the gain file, the plant's tolerances from the plant's variable table, connector kinds
//! and types from the models' variable tables. `bindings` holds the components and their values,
//! `ssd` the SSP elements, `oms` OMSimulator's annotations (the step, the tolerance, the result file).

mod bindings;
mod oms;
mod ssd;

use crate::cosim::scenario::Scenario;
use anyhow::{Context, Result};
use fmu_runtime::{Model, VariableSet};
use serde::Serialize;
use ssd::{fmu_resource, real, Connection, Connections, DefaultExperiment, Elements, Ssd, System};
use std::io::Write;
use std::path::{Path, PathBuf};

const NS_SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
const NS_SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
const NS_SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";

/// The connections of the experiment, (from component, connector, to component, connector): the law
/// drives alpha of both plants and of the controller (its output derivatives follow the loop at that
/// alpha) and the controller's enable, the controller reads both plants' states,
/// the slave takes u from the controller. The masters (syncfmu.cosim, cosim::master) step this wiring.
pub const CONNECTIONS: &[(&str, &str, &str, &str)] = &[
    ("law", "alpha", "master", "alpha"),
    ("law", "alpha", "slave", "alpha"),
    ("law", "alpha", "controller", "alpha"),
    ("law", "enable", "controller", "enable"),
    ("master", "x", "controller", "xm"),
    ("master", "y", "controller", "ym"),
    ("master", "z", "controller", "zm"),
    ("slave", "x", "controller", "xs"),
    ("slave", "y", "controller", "ys"),
    ("slave", "z", "controller", "zs"),
    ("controller", "u1", "slave", "u1"),
    ("controller", "u2", "slave", "u2"),
    ("controller", "u3", "slave", "u3"),
];

/// SystemStructure.ssd of a scenario with gain `k` (`gains_label` names the gain file).
pub fn system_structure(scenario: &Scenario, k: &[f64; 3], gains_label: &str) -> Result<String> {
    let instances = bindings::instances(scenario, k, gains_label)?;
    let plant_rel_tol = fmu_plant::Var::RelTol.spec().start.expect("rel_tol has a start value");
    let (system_annotations, experiment_annotations) =
        oms::annotations(&scenario.id, scenario.comm_step, plant_rel_tol);
    let doc = Ssd {
        ns_ssd: NS_SSD,
        ns_ssc: NS_SSC,
        ns_ssv: NS_SSV,
        ns_oms: oms::NS_OMS,
        version: "1.0",
        name: scenario.id.clone(),
        description: format!("{}: {}", scenario.name, scenario.description),
        generation_tool: format!("syncfmu {} (cargo syncfmu ssp)", env!("CARGO_PKG_VERSION")),
        system: System {
            // OMSimulator names the model after the SSD and its top system "root" by convention.
            name: "root".into(),
            description: format!(
                "Synchronization of a master and a slave unified chaotic system by the SyncController; \
                 alpha (and the controller's enable) from the SwitchingLaw; communication step {} s",
                real(scenario.comm_step)
            ),
            elements: Elements { components: instances.iter().map(ssd::component).collect::<Result<_>>()? },
            connections: Connections {
                connections: CONNECTIONS
                    .iter()
                    .map(|&(start_element, start_connector, end_element, end_connector)| Connection {
                        start_element,
                        start_connector,
                        end_element,
                        end_connector,
                    })
                    .collect(),
            },
            annotations: system_annotations,
        },
        default_experiment: DefaultExperiment {
            start: real(0.0),
            stop: real(scenario.duration),
            annotations: experiment_annotations,
        },
    };
    let mut xml = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let mut serializer = quick_xml::se::Serializer::new(&mut xml);
    serializer.indent(' ', 2);
    doc.serialize(serializer).context("writing SystemStructure.ssd")?;
    xml.push('\n');
    Ok(xml)
}

/// Writes the archive `out`: SystemStructure.ssd and the three FMUs of `fmus` (a folder of packaged
/// FMUs) under resources/.
pub fn write_archive(scenario: &Scenario, k: &[f64; 3], gains_label: &str, fmus: &Path, out: &Path) -> Result<PathBuf> {
    let ssd = system_structure(scenario, k, gains_label)?;
    let identifiers = [
        fmu_switching::SwitchingLaw::INFO.identifier,
        fmu_plant::UnifiedChaoticSystem::INFO.identifier,
        fmu_controller::SyncController::INFO.identifier,
    ];
    let mut resources = vec![];
    for identifier in identifiers {
        let path = fmus.join(format!("{identifier}.fmu"));
        let bytes = std::fs::read(&path).with_context(|| {
            format!("reading {}: run `cargo syncfmu package --out {}` first", path.display(), fmus.display())
        })?;
        resources.push((fmu_resource(identifier), bytes));
    }
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    let file = std::fs::File::create(out).with_context(|| format!("creating {}", out.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let deflated = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644);
    // An FMU is a zip already: stored as it is.
    let stored = deflated.compression_method(zip::CompressionMethod::Stored);
    zip.start_file("SystemStructure.ssd", deflated)?;
    zip.write_all(ssd.as_bytes())?;
    for (name, bytes) in resources {
        zip.start_file(name.as_str(), stored).with_context(|| format!("adding {name} to {}", out.display()))?;
        zip.write_all(&bytes)?;
    }
    zip.finish().with_context(|| format!("finishing {}", out.display()))?;
    Ok(out.to_path_buf())
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmu_runtime::model::Causality;

    fn s1() -> Scenario {
        Scenario::find("s1").expect("tests/scenarios/s1.toml")
    }

    #[test]
    fn every_connection_joins_an_output_to_an_input_of_the_same_type() {
        let instances = bindings::instances(&s1(), &[1.0, 2.0, 3.0], "test").unwrap();
        let find = |element: &str, connector: &str| {
            let i = instances.iter().find(|i| i.name == element).unwrap_or_else(|| panic!("no {element}"));
            i.variable(connector).unwrap_or_else(|| panic!("{element} has no {connector}"))
        };
        for &(from, out, to, inp) in CONNECTIONS {
            let (a, b) = (find(from, out), find(to, inp));
            assert_eq!(a.causality, Causality::Output, "{from}.{out}");
            assert_eq!(b.causality, Causality::Input, "{to}.{inp}");
            assert_eq!(a.ty, b.ty, "{from}.{out} -> {to}.{inp}");
        }
        // Every input of the slave and the controller, and alpha of the master, is driven exactly once.
        let inputs = [
            ("master", "alpha"),
            ("slave", "alpha"),
            ("slave", "u1"),
            ("controller", "enable"),
            ("controller", "alpha"),
        ];
        for (element, input) in inputs {
            let n = CONNECTIONS.iter().filter(|c| c.2 == element && c.3 == input).count();
            assert_eq!(n, 1, "{element}.{input}");
        }
    }

    #[test]
    fn a_law_field_that_is_no_parameter_is_refused_naming_it() {
        let mut s = s1();
        s.law.insert("alpha".into(), toml::Value::Float(0.5));
        let e = system_structure(&s, &[1.0, 2.0, 3.0], "test").unwrap_err().to_string();
        assert!(e.contains("scenario s1: [law] alpha") && e.contains("output"), "{e}");
        let mut s = s1();
        s.law.insert("step_cuont".into(), toml::Value::Integer(2));
        let e = system_structure(&s, &[1.0, 2.0, 3.0], "test").unwrap_err().to_string();
        assert!(e.contains("step_cuont"), "{e}");
        let mut s = s1();
        s.law.insert("law".into(), toml::Value::Float(1.5));
        let e = system_structure(&s, &[1.0, 2.0, 3.0], "test").unwrap_err().to_string();
        assert!(e.contains("law") && e.contains("Integer"), "{e}");
    }

    #[test]
    fn reals_are_written_so_they_read_back_exactly() {
        for x in [0.001, 1e-11, -543.0217, 0.1 + 0.2, 18.986472, 30.0] {
            assert_eq!(real(x).parse::<f64>().unwrap().to_bits(), x.to_bits(), "{x}");
        }
    }
}
