//! The `dualspin analyze` and `dualspin scenario` commands, end to end on the built binary.

use std::process::{Command, Output};

fn dualspin(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dualspin"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn temp_file(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("dualspin-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn analyze_json_has_the_documented_keys() {
    let out = dualspin(&["analyze", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON document");
    for model in ["paper_eq2", "paper_eq6", "physical"] {
        assert!(v["models"][model]["eigenvalues"].is_array(), "{model}");
    }
    let lon = &v["loops"]["longitudinal"];
    assert_eq!(lon["model"], "paper_eq2");
    assert_eq!(lon["sensed"], "theta");
    assert_eq!(lon["feedback"], "negative");
    assert_eq!(v["loops"]["lateral"]["feedback"], "positive");
    assert_eq!(lon["stable"], false);
    assert_eq!(lon["closed_loop_poles"].as_array().unwrap().len(), 7);
    let p = &lon["closed_loop_poles"][0];
    assert!(
        p[0].is_f64() && p[1].is_f64(),
        "complex numbers as [re, im]"
    );
}

#[test]
fn analyze_tables_name_unstable_poles() {
    let out = dualspin(&["analyze"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("unstable 0.0011721"), "{text}");
    assert!(text.contains("== Loop longitudinal"));
}

#[test]
fn scenario_show_round_trips() {
    let out = dualspin(&["scenario", "show"]);
    assert!(out.status.success());
    let path = temp_file("default.toml", &String::from_utf8(out.stdout).unwrap());
    let out = dualspin(&["analyze", "--scenario", path.to_str().unwrap(), "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn bad_scenario_is_refused_with_exit_code_2() {
    let text =
        scenario::DEFAULT_TOML.replacen("poles = [-25.9, -2.63]", "poles = [-25.9, \"abc\"]", 1);
    let path = temp_file("bad.toml", &text);
    let out = dualspin(&["analyze", "--scenario", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("loops.lateral.poles[1]: expected a finite number, found \"abc\""),
        "{err}"
    );
    assert!(
        !err.contains("panicked") && !err.contains("backtrace"),
        "{err}"
    );
}

#[test]
fn missing_scenario_file_and_bad_arguments_exit_with_2() {
    let out = dualspin(&["analyze", "--scenario", "/nonexistent/file.toml"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("cannot read scenario file /nonexistent/file.toml"),
        "{err}"
    );
    let out = dualspin(&["analyse"]);
    assert_eq!(out.status.code(), Some(2));
}
