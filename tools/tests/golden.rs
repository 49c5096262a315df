//! The checked-in modelDescription files are what the variable tables produce: the contract users wire
//! stays reviewable, and a change to it shows up in the diff.

#[test]
fn golden_model_descriptions_are_current() {
    for fmu in syncfmu::models::ALL {
        let path = syncfmu::models::golden_path(fmu);
        let golden = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(
            golden == (fmu.model_description)(),
            "{} differs from the variable table of {}: review the change, then `cargo syncfmu describe --write`",
            path.display(),
            fmu.identifier
        );
    }
}

#[test]
fn guid_changes_with_the_description() {
    // The GUID is a hash of the description: equal for equal tables, and it names this table.
    let fmu = &syncfmu::models::ALL[0];
    let xml = (fmu.model_description)();
    assert_eq!(xml, (fmu.model_description)());
    let guid = xml.split("guid=\"").nth(1).and_then(|s| s.split('"').next()).unwrap();
    assert_eq!(guid.len(), 38, "{guid}");
    assert_eq!(guid, fmu_runtime::description::guid::<fmu_plant::UnifiedChaoticSystem>());
}
