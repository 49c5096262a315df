//! The co-simulation commands answer bad requests with the file and field at fault and a non-zero exit.

use crate::common;
use common::run_syncfmu;

fn temp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("syncfmu-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn unknown_scenario_lists_the_known_ones() {
    let err = run_syncfmu(1, &["simulate", "s99"]).stderr;
    assert!(err.contains("no scenario \"s99\""), "{err}");
    assert!(err.contains("s1"), "{err}");
}

#[test]
fn missing_fmus_say_how_to_make_them() {
    let dir = temp("nofmus");
    let err = run_syncfmu(1, &["simulate", "s1", "--fmus", dir.to_str().unwrap()]).stderr;
    assert!(err.contains("UnifiedChaoticSystem.fmu is missing: run `cargo syncfmu package"), "{err}");
}

#[test]
fn bad_scenario_file_names_file_and_field() {
    let dir = temp("badscenario");
    let path = dir.join("bad.toml");
    let good = std::fs::read_to_string(syncfmu::cosim::scenario::scenario_dir().join("s1.toml")).unwrap();
    std::fs::write(&path, good.replace("comm_step = 0.001", "comm_step = -0.001")).unwrap();
    let err = run_syncfmu(1, &["simulate", path.to_str().unwrap()]).stderr;
    assert!(
        err.contains("bad.toml") && err.contains("field \"comm_step\" = -0.001 must be a positive number"),
        "{err}"
    );
    std::fs::write(&path, good.replace("duration = 30.0\n", "")).unwrap();
    let err = run_syncfmu(1, &["simulate", path.to_str().unwrap()]).stderr;
    assert!(err.contains("bad.toml") && err.contains("duration"), "{err}");
}

#[test]
fn bad_gain_file_names_file_and_field() {
    let dir = temp("badgains");
    let path = dir.join("gains.json");
    std::fs::write(&path, r#"{"format": "something-else"}"#).unwrap();
    let err = run_syncfmu(1, &["verify-gains", path.to_str().unwrap()]).stderr;
    assert!(err.contains("gains.json"), "{err}");
    assert!(err.contains("missing field `k`"), "{err}");
    std::fs::write(&path, r#"{"format": "syncfmu-gains/1", "k": [1, "x", 3]}"#).unwrap();
    let err = run_syncfmu(1, &["package", "--gains", path.to_str().unwrap(), "--out", dir.to_str().unwrap()]).stderr;
    assert!(err.contains("gains.json: field \"k[1]\": invalid type: string \"x\""), "{err}");
}

#[test]
fn every_command_has_help() {
    for command in ["package", "describe", "design", "verify-gains", "simulate", "batch", "reproduce"] {
        let out = run_syncfmu(0, &[command, "--help"]).stdout;
        assert!(out.contains("Usage: syncfmu"), "{command}: {out}");
    }
}

#[test]
fn option_values_are_the_names_the_library_enums_give_themselves() {
    let help = |command: &str| run_syncfmu(0, &[command, "--help"]).stdout;
    let simulate = help("simulate");
    assert!(simulate.contains("[possible values: fixed, certified, adaptive]"), "{simulate}");
    assert!(simulate.contains("[default: cs] [possible values: cs, me]"), "{simulate}");
    // Each polytope with its description (Polytope::description) under `--help`.
    let design = help("design");
    assert!(design.contains("- box:     The paper's: the 2^5 = 32 min/max combinations"), "{design}");
    assert!(design.contains("- segment: Exact: A is affine in alpha"), "{design}");
    let err = run_syncfmu(2, &["verify-gains", "--k", "1,2,3", "--polytope", "cube"]).stderr;
    assert!(
        err.contains("invalid value 'cube' for '--polytope <POLYTOPE>'\n  [possible values: box, segment]"),
        "{err}"
    );
}

/// The library's domain modules leave the command line to tools/src/cli/: no clap, no printing of results.
#[test]
fn domain_modules_neither_parse_arguments_nor_print() {
    let src = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    // Every file of the folders and of their subfolders (design/sampled_lkf/).
    let mut files = vec![];
    let mut folders: Vec<_> = ["design", "cosim"].iter().map(|f| src.join(f)).collect();
    while let Some(folder) = folders.pop() {
        for entry in std::fs::read_dir(&folder).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                folders.push(path);
            } else {
                files.push(path);
            }
        }
    }
    for path in files {
        let text = std::fs::read_to_string(&path).unwrap();
        for (n, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            for word in ["clap", "println!", "print!", "eprintln!", "eprint!"] {
                assert!(!code.contains(word), "{}:{}: {word} belongs in tools/src/cli/: {line}", path.display(), n + 1);
            }
        }
    }
}

#[test]
fn certify_sampled_with_a_hold_order_writes_its_table_and_refuses_orders_above_the_controllers() {
    let dir = temp("taylor");
    let path = dir.join("default.json");
    std::fs::copy(syncfmu::models::workspace_root().join("tools/gains/default.json"), &path).unwrap();
    run_syncfmu(0, &["certify-sampled", "--hold-order", "4", path.to_str().unwrap()]);
    let file: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    // One table per order: the shipped file's order-4 table replaced, not a second one added.
    let tables: Vec<&serde_json::Value> =
        file["taylor_certificates"].as_array().unwrap().iter().filter(|t| t["hold_order"] == 4).collect();
    assert_eq!(tables.len(), 1);
    assert_eq!(tables[0]["levels"].as_array().unwrap().len(), 11);
    // The zero-order hold's table is left as it was.
    assert!(file["sampled_certificate"]["levels"].is_array());
    let most = fmu_controller::jet::MAX_ORDER.to_string();
    let above = (fmu_controller::jet::MAX_ORDER + 1).to_string();
    let err = run_syncfmu(1, &["certify-sampled", "--hold-order", &above, path.to_str().unwrap()]).stderr;
    assert!(
        err.contains(&format!("--hold-order = {above}: the controller gives derivatives up to order {most}")),
        "{err}"
    );
}
