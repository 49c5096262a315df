//! The checked-in modelDescription files are what the variable tables produce, in both FMI versions: the
//! contract users wire stays reviewable, a change to it shows up in the diff, and a change of a table
//! changes both versions' descriptions (they are written from the one table).

use quick_xml::events::Event;
use std::collections::BTreeMap;
use syncfmu::models::{golden_path, Fmi, ALL};

#[test]
fn golden_model_descriptions_are_current() {
    for fmi in Fmi::ALL {
        for fmu in ALL {
            let path = golden_path(fmu, fmi);
            let golden = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            assert!(
                golden == (fmu.describe)(fmi).model_description,
                "{} differs from the variable table of {}: review the change, then `cargo syncfmu describe --write`",
                path.display(),
                fmu.identifier
            );
        }
    }
}

#[test]
fn guid_and_token_are_hashes_of_their_descriptions() {
    use fmu_plant::{UnifiedChaoticSystem as Plant, Var};
    use fmu_runtime::description::{guid, guid_with, token, token_with};
    for (fmi, attribute, own) in
        [(Fmi::V2, "guid=\"", guid::<Plant>()), (Fmi::V3, "instantiationToken=\"", token::<Plant>())]
    {
        let xml = (ALL[0].describe)(fmi).model_description;
        let named = xml.split(attribute).nth(1).and_then(|s| s.split('"').next()).unwrap();
        assert_eq!(named, own, "the XML names its own {attribute}");
        assert_eq!(named.len(), 38, "{named}");
    }
    assert_ne!(guid::<Plant>(), token::<Plant>(), "two descriptions, two tokens");
    // One start value different: another description and another token in both versions; the same one
    // again, the same tokens.
    assert_ne!(guid_with::<Plant>(&[(Var::X0, 16.0)]), guid::<Plant>());
    assert_ne!(token_with::<Plant>(&[(Var::X0, 16.0)]), token::<Plant>());
    assert_eq!(guid_with::<Plant>(&[(Var::X0, 15.0)]), guid::<Plant>(), "x0 starts at 15");
    assert_eq!(token_with::<Plant>(&[(Var::X0, 15.0)]), token::<Plant>());
}

/// Every element of a description with the given tag, as its attributes.
fn elements(xml: &str, tags: &[&str]) -> Vec<(String, BTreeMap<String, String>)> {
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut out = vec![];
    loop {
        match reader.read_event().unwrap() {
            Event::Eof => return out,
            Event::Start(e) | Event::Empty(e) => {
                let tag = String::from_utf8(e.name().as_ref().to_vec()).unwrap();
                if tags.contains(&tag.as_str()) {
                    let attributes = e
                        .attributes()
                        .map(|a| {
                            let a = a.unwrap();
                            (
                                String::from_utf8(a.key.as_ref().to_vec()).unwrap(),
                                a.unescape_value().unwrap().into_owned(),
                            )
                        })
                        .collect();
                    out.push((tag, attributes));
                }
            }
            _ => {}
        }
    }
}

/// The two versions declare the same variables (name, value reference, causality, variability, initial,
/// start, range, unit (FMI 3.0's through its declared type); FMI 3.0 adds `time`) and the same dependencies (FMI 2.0 by index, FMI 3.0 by value
/// reference): the one table, twice.
#[test]
fn both_versions_describe_the_same_table() {
    for fmu in ALL {
        let two = (fmu.describe)(Fmi::V2).model_description;
        let three = (fmu.describe)(Fmi::V3).model_description;
        let variables2 = elements(&two, &["ScalarVariable", "Real", "Integer", "Boolean"]);
        let mut variables3 = elements(&three, &["Float64", "Int32", "Boolean"]);
        let time = variables3.pop().expect("time, last");
        assert_eq!(time.1["causality"], "independent", "{}", fmu.identifier);
        // FMI 3.0's variables name their unit through a type (fmi3_xml.rs says why).
        let units: BTreeMap<String, String> = elements(&three, &["Float64Type"])
            .into_iter()
            .map(|(_, a)| (a["name"].clone(), a["unit"].clone()))
            .collect();
        for (_, attributes) in &mut variables3 {
            if let Some(ty) = attributes.remove("declaredType") {
                attributes.insert("unit".into(), units[&ty].clone());
            }
        }
        let vr_of_index: Vec<String> = variables2
            .iter()
            .filter(|(t, _)| t == "ScalarVariable")
            .map(|(_, a)| a["valueReference"].clone())
            .collect();
        let mut merged2 = vec![];
        for pair in variables2.chunks(2) {
            let (mut attributes, (ty, typed)) = (pair[0].1.clone(), pair[1].clone());
            attributes.extend(typed);
            if let Some(index) = attributes.get_mut("derivative") {
                *index = vr_of_index[index.parse::<usize>().unwrap() - 1].clone();
            }
            let ty = match ty.as_str() {
                "Real" => "Float64",
                "Integer" => "Int32",
                other => other,
            };
            merged2.push((ty.to_string(), attributes));
        }
        assert_eq!(merged2, variables3, "{}: the variables", fmu.identifier);
        let structure2 = elements(&two, &["Unknown"]);
        let structure3 = elements(&three, &["Output", "ContinuousStateDerivative", "InitialUnknown"]);
        assert_eq!(structure2.len(), structure3.len(), "{}", fmu.identifier);
        let as_vrs = |indices: &str| -> Vec<String> {
            indices.split_whitespace().map(|i| vr_of_index[i.parse::<usize>().unwrap() - 1].clone()).collect()
        };
        for ((_, u2), (tag, u3)) in structure2.iter().zip(&structure3) {
            assert_eq!(as_vrs(&u2["index"]), vec![u3["valueReference"].clone()], "{}: {tag}", fmu.identifier);
            let deps3: Vec<String> = u3["dependencies"].split_whitespace().map(str::to_string).collect();
            assert_eq!(as_vrs(&u2["dependencies"]), deps3, "{}: {tag} {}", fmu.identifier, u3["valueReference"]);
        }
    }
}

#[test]
fn every_model_declares_the_paper_run_as_its_default_experiment() {
    use fmu_runtime::model::{PAPER_STEP_SIZE, PAPER_STOP_TIME};
    let s1 = syncfmu::cosim::scenario::Scenario::find("s1").unwrap();
    assert_eq!((s1.duration, s1.comm_step), (PAPER_STOP_TIME, PAPER_STEP_SIZE), "tests/scenarios/s1.toml");
    let expected =
        format!(r#"<DefaultExperiment startTime="0" stopTime="{PAPER_STOP_TIME}" stepSize="{PAPER_STEP_SIZE}""#);
    for fmi in Fmi::ALL {
        for fmu in ALL {
            let xml = (fmu.describe)(fmi).model_description;
            assert!(xml.contains(&expected), "{} FMI {}: no {expected}", fmu.identifier, fmi.number());
        }
    }
}
