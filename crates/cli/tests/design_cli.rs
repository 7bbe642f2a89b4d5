//! `dualspin design`, end to end on the built binary: JSON keys, the paper's numbers
//! (docs/physics.md §4.10 and tests/oracles/design_paper.json), the tuner's output and exit codes.

mod common;
use common::{dualspin, json};

#[test]
fn longitudinal_json_has_the_paper_design_and_the_sweep() {
    let v = json(&["design", "--loop", "longitudinal", "--json"]);
    assert_eq!(v["loop_name"], "longitudinal");
    assert_eq!(v["model"], "paper_eq2");
    assert_eq!(v["feedback"], "negative");
    let printed = &v["printed"];
    assert_eq!(printed["compensator"]["gain"], -29800.0);
    // −29800 (s+0.498)/(s+1) on Eq. 2: ζ = 0.030974 (design_paper.json).
    let zeta = printed["nutation_damping"].as_f64().unwrap();
    assert!((zeta - 0.030974).abs() < 1e-6, "{zeta}");
    assert_eq!(printed["verdict"]["kind"], "marginal");
    assert_eq!(printed["closed_loop_poles"].as_array().unwrap().len(), 7);
    assert!(printed["modes"][0]["stability"].is_string());
    let sweep = v["zero_sweep"].as_array().unwrap();
    assert_eq!(sweep.len(), 5);
    assert_eq!(sweep[4]["zero"], -0.498);
    let best = sweep[4]["best"]["gain"].as_f64().unwrap();
    assert!((best + 29830.6).abs() < 0.1, "{best}");
    assert!(v["best_gain"]["value"].as_f64().unwrap() > zeta);
    assert!(v["tuned"].as_array().unwrap().is_empty());
}

#[test]
fn tune_reports_every_pole_and_a_verdict() {
    let v = json(&[
        "design",
        "--loop",
        "lateral",
        "--tune",
        "--criterion",
        "nutation_damping",
        "--json",
    ]);
    let tuned = v["tuned"].as_array().unwrap();
    assert_eq!(tuned.len(), 1);
    let t = &tuned[0];
    assert_eq!(t["criterion"], "nutation_damping");
    let ev = &t["evaluation"];
    // Eq. 6 with p-feedback: 6 plant states + 2 compensator states.
    assert_eq!(ev["closed_loop_poles"].as_array().unwrap().len(), 8);
    assert_eq!(ev["modes"].as_array().unwrap().len(), 8);
    // The paper's criterion ignores the slow pitch divergence: still unstable, and said so.
    assert_eq!(ev["verdict"]["kind"], "unstable");
    assert!(
        t["value"].as_f64().unwrap() >= v["printed"]["nutation_damping"].as_f64().unwrap(),
        "the tuner matches or beats the paper on its own criterion"
    );
    assert!(t["structural_modes"].is_array());
}

#[test]
fn physical_model_is_selectable() {
    let v = json(&[
        "design",
        "--loop",
        "directional",
        "--model",
        "physical",
        "--json",
    ]);
    assert_eq!(v["model"], "physical");
    // 7 states, pure gain: 7 poles.
    assert_eq!(
        v["printed"]["closed_loop_poles"].as_array().unwrap().len(),
        7
    );
}

#[test]
fn tables_by_default() {
    let out = dualspin(&["design", "--loop", "directional"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("paper's design: K = 300000,"), "{text}");
    assert!(text.contains("unstable: "), "{text}");
}

#[test]
fn unknown_names_exit_with_2() {
    for args in [
        &["design", "--loop", "roll"][..],
        &["design", "--loop", "lateral", "--model", "eq7"][..],
        &[
            "design",
            "--loop",
            "lateral",
            "--tune",
            "--criterion",
            "best",
        ][..],
        &["design", "--loop", "lateral", "--tune", "--max-gain", "-1"][..],
    ] {
        let out = dualspin(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(String::from_utf8_lossy(&out.stderr).contains("error"));
    }
}
