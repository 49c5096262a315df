//! `syncfmu batch`: a bad case file is refused before anything runs, naming the file and the field.

use crate::common;

/// Runs `syncfmu batch` on a case file of `text`, which it must refuse (exit 1): its stderr and the output
/// path it was given.
fn batch(name: &str, text: &str) -> (String, std::path::PathBuf) {
    let dir = std::env::temp_dir().join(format!("syncfmu-batch-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cases = dir.join("cases.json");
    std::fs::write(&cases, text).unwrap();
    let out = dir.join("rows.parquet");
    // No FMUs in this folder: a case file that passes the checks fails on the missing FMUs instead.
    let args = ["batch", cases.to_str().unwrap(), "--out", out.to_str().unwrap(), "--fmus", dir.to_str().unwrap()];
    (common::run_syncfmu(1, &args).stderr, out)
}

#[test]
fn bad_case_files_name_the_field() {
    let cases = [
        (
            r#"{"cases": [{"scenario": "s1"}, {"scenario": "s1", "slave_ics": [1, 2, 3]}]}"#,
            "field \"cases[1].slave_ics\": unknown field `slave_ics`",
        ),
        (
            r#"{"cases": [{"scenario": "s1", "comm_step": -0.01}]}"#,
            "field \"cases[0].comm_step\" = -0.01 must be a positive number",
        ),
        (r#"{"cases": [{"scenario": "s1", "slave_ic": [1, "x", 3]}]}"#, "field \"cases[0].slave_ic"),
        (
            r#"{"cases": [{"scenario": "s1", "slave_ic": [1, 2]}]}"#,
            "cases[0]: slave_ic = [1.0, 2.0] must be three finite numbers",
        ),
        (
            r#"{"cases": [{"scenario": "s1", "step_policy": "largest"}]}"#,
            "unknown variant `largest`, expected one of `fixed`, `certified`, `adaptive`",
        ),
        (
            r#"{"cases": [{"scenario": "s1", "recorded": {"points": "x.f64"}}]}"#,
            "field \"cases[0].recorded\": missing field `wall_time_s`",
        ),
        (r#"{"cases": [{"scenario": "s99"}]}"#, "cases[0].scenario: no scenario \"s99\""),
        (r#"{"cases": [{"scenario": "s1", "gains": "nonesuch"}]}"#, "cases[0].gains: reading gain file"),
        (r#"{"cases": [{"scenario": "s1", "law": {"seed": "one"}}]}"#, "cases[0]: law.seed = \"one\": only integers"),
        (r#"{"case": []}"#, "unknown field `case`"),
    ];
    for (text, expected) in cases {
        let (err, out) = batch("bad", text);
        assert!(err.contains("cases.json") && err.contains(expected), "{text}:\n{err}\nexpected {expected:?}");
        assert!(!out.exists(), "{text}: nothing is written");
    }
}

#[test]
fn a_good_case_file_gets_as_far_as_the_fmus() {
    let (err, _) = batch("good", r#"{"cases": [{"scenario": "s1", "comm_step": 0.02, "law": {"alpha0": 0.5}}]}"#);
    assert!(err.contains("UnifiedChaoticSystem.fmu is missing"), "{err}");
}

#[test]
fn a_step_policy_that_needs_the_h_star_table_names_the_gain_file_and_field() {
    let dir = std::env::temp_dir().join(format!("syncfmu-batch-{}-nocert", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("gains/default.json");
    let mut gain: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(root).unwrap()).unwrap();
    gain.as_object_mut().unwrap().remove("sampled_certificate");
    let path = dir.join("uncertified.json");
    std::fs::write(&path, gain.to_string()).unwrap();
    let p = path.to_str().unwrap();
    // The fixed policy needs no table; certified and adaptive do.
    let fixed = format!(r#"{{"cases": [{{"scenario": "s1", "gains": "{p}", "step_policy": "fixed"}}]}}"#);
    let (err, _) = batch("nocert", &fixed);
    assert!(err.contains("UnifiedChaoticSystem.fmu is missing"), "{err}");
    for policy in ["certified", "adaptive"] {
        let text = format!(
            r#"{{"cases": [{{"scenario": "s1"}}, {{"scenario": "s1", "gains": "{p}", "step_policy": "{policy}"}}]}}"#
        );
        let (err, out) = batch("nocert", &text);
        let expected = format!("cases[1].step_policy = \"{policy}\": gain file {p}: field \"sampled_certificate\"");
        assert!(err.contains(&expected), "{err}\nexpected {expected:?}");
        assert!(!out.exists());
    }
}

#[test]
fn a_recorded_run_that_is_not_whole_rows_is_refused_naming_the_file() {
    let points = std::env::temp_dir().join(format!("syncfmu-batch-{}-points.f64", std::process::id()));
    // One row and a half of the 16 columns.
    std::fs::write(&points, vec![0u8; 8 * 24]).unwrap();
    let p = points.to_str().unwrap();
    let text = format!(r#"{{"cases": [{{"scenario": "s1", "recorded": {{"points": "{p}", "wall_time_s": 0.1}}}}]}}"#);
    // No FMUs in the batch's folder: a batch of recorded runs needs none, so the file itself is refused.
    let (err, out) = batch("recorded", &text);
    assert!(err.contains(&format!("{p}: 192 bytes is not a whole number of rows of 16 f64")), "{err}");
    assert!(!out.exists());
}
