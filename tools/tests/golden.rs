//! The checked-in modelDescription files are what the variable tables produce: the contract users wire
//! stays reviewable, and a change to it shows up in the diff.

#[test]
fn golden_model_descriptions_are_current() {
    for fmu in syncfmu::models::ALL {
        let path = syncfmu::models::golden_path(fmu);
        let golden = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(
            golden == (fmu.describe)().model_description,
            "{} differs from the variable table of {}: review the change, then `cargo syncfmu describe --write`",
            path.display(),
            fmu.identifier
        );
    }
}

#[test]
fn guid_is_a_hash_of_the_description() {
    use fmu_plant::{UnifiedChaoticSystem as Plant, Var};
    use fmu_runtime::description::{guid, guid_with};
    let xml = (syncfmu::models::ALL[0].describe)().model_description;
    let named = xml.split("guid=\"").nth(1).and_then(|s| s.split('"').next()).unwrap();
    assert_eq!(named, guid::<Plant>(), "the XML names its own GUID");
    assert_eq!(named.len(), 38, "{named}");
    // One start value different, another description, another GUID; the same one again, the same GUID.
    assert_ne!(guid_with::<Plant>(&[(Var::X0, 16.0)]), guid::<Plant>());
    assert_eq!(guid_with::<Plant>(&[(Var::X0, 15.0)]), guid::<Plant>(), "x0 starts at 15");
}

#[test]
fn every_model_declares_the_paper_run_as_its_default_experiment() {
    use fmu_runtime::model::{PAPER_STEP_SIZE, PAPER_STOP_TIME};
    let s1 = syncfmu::cosim::scenario::Scenario::find("s1").unwrap();
    assert_eq!((s1.duration, s1.comm_step), (PAPER_STOP_TIME, PAPER_STEP_SIZE), "tests/scenarios/s1.toml");
    let expected =
        format!(r#"<DefaultExperiment startTime="0" stopTime="{PAPER_STOP_TIME}" stepSize="{PAPER_STEP_SIZE}""#);
    for fmu in syncfmu::models::ALL {
        let xml = (fmu.describe)().model_description;
        assert!(xml.contains(&expected), "{}: no {expected}", fmu.identifier);
    }
}
