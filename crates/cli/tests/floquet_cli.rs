//! `dualspin floquet` on the built binary: the documented JSON, exponents at e = 0 equal to
//! `analyze`'s closed-loop poles and at e = 0.2 to the independent oracle
//! (`tests/oracles/floquet_paper.json`), the chart, and bad input refused with exit code 2 and
//! the flag named.

mod common;
use common::{dualspin, json, refused};

fn complex_list(v: &serde_json::Value) -> Vec<(f64, f64)> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|z| {
            let z = z.as_array().expect("[re, im]");
            (z[0].as_f64().expect("re"), z[1].as_f64().expect("im"))
        })
        .collect()
}

/// The accuracy: 1e-6 relative or 1e-10 1/s absolute, whichever is larger.
fn close(a: (f64, f64), b: (f64, f64)) -> bool {
    let d = (a.0 - b.0).hypot(a.1 - b.1);
    d <= (1e-6 * b.0.hypot(b.1)).max(1e-10)
}

#[test]
fn bad_arguments_exit_with_code_2_and_name_the_flag() {
    refused(&["floquet", "--loop", "lateral", "--e", "1.0"], "--e");
    refused(&["floquet", "--loop", "lateral", "--e", "0:1.2:0.3"], "--e");
    refused(&["floquet", "--loop", "lateral", "--e", "0:0.2"], "--e");
    refused(&["floquet", "--loop", "lateral", "--e", "x"], "--e");
    refused(
        &["floquet", "--loop", "lateral", "--e", "0:0.5:0.00001"],
        "--e",
    );
    refused(&["floquet", "--loop", "sideways"], "--loop");
    refused(
        &["floquet", "--loop", "lateral", "--model", "toy"],
        "--model",
    );
    refused(
        &[
            "floquet", "--loop", "lateral", "--model", "physical", "--frame", "polar",
        ],
        "--frame",
    );
    refused(
        &["floquet", "--loop", "lateral", "--i-deg", "200"],
        "--i-deg",
    );
}

#[test]
fn json_has_the_documented_keys_and_zero_eccentricity_gives_analyze_poles() {
    let analyze = json(&["analyze", "--json"]);
    for name in ["longitudinal", "lateral", "directional"] {
        let a = &analyze["loops"][name];
        let model = a["model"].as_str().expect("model");
        let model = if model == "paper_eq6" { "paper" } else { model };
        let v = json(&[
            "floquet", "--loop", name, "--model", model, "--e", "0", "--json",
        ]);
        let case = &v["cases"][0];
        for key in [
            "loop",
            "model",
            "e",
            "i_deg",
            "period_s",
            "multipliers",
            "exponents",
            "stable",
        ] {
            assert!(!case[key].is_null(), "{name}: missing {key}");
        }
        assert_eq!(case["loop"], name);
        assert_eq!(case["e"], 0.0);
        let exps = complex_list(&case["exponents"]);
        let mult = complex_list(&case["multipliers"]);
        let mut poles = complex_list(&a["closed_loop_poles"]);
        assert_eq!(exps.len(), poles.len(), "{name}");
        assert_eq!(mult.len(), poles.len(), "{name}");
        for x in &exps {
            let k = poles
                .iter()
                .position(|p| close(*x, *p))
                .unwrap_or_else(|| panic!("{name}: exponent {x:?} is no pole of {poles:?}"));
            poles.remove(k);
        }
        assert_eq!(case["stable"], a["stable"], "{name}");
    }
}

/// At e = 0.2 the exponents agree with the independent scipy computation
/// (`tests/oracles/floquet_paper.py`) to the accuracy, the imaginary parts modulo
/// 2π/T (the oracle gives the principal branch); the three loops are all there.
#[test]
fn eccentric_orbit_exponents_match_the_oracle() {
    let oracle: serde_json::Value =
        serde_json::from_str(include_str!("../../../tests/oracles/floquet_paper.json"))
            .expect("oracle JSON");
    let w = std::f64::consts::TAU / oracle["period_s"].as_f64().expect("period");
    for case in oracle["cases"].as_array().expect("cases") {
        let name = case["loop"].as_str().expect("loop");
        let model = case["model"].as_str().expect("model");
        let e = case["e"].as_f64().expect("e").to_string();
        let v = json(&[
            "floquet", "--loop", name, "--model", model, "--e", &e, "--json",
        ]);
        let ours = complex_list(&v["cases"][0]["exponents"]);
        let mut theirs = complex_list(&case["exponents"]);
        for x in &ours {
            let k = theirs
                .iter()
                .position(|p| {
                    let im = p.1 + w * ((x.1 - p.1) / w).round();
                    close(*x, (p.0, im))
                })
                .unwrap_or_else(|| panic!("{name}/{model}: {x:?} not in the oracle's {theirs:?}"));
            theirs.remove(k);
        }
    }
}

/// At e = 0 (time invariant) the exponents agree with the oracle's circular-orbit poles: numpy's
/// eigenvalues of the loops rebuilt independently in `tests/oracles/floquet_paper.py` (not
/// `analyze`'s), for each of the paper's three loops (the longitudinal one on Eq. 2 and Eq. 6),
/// to the accuracy. With the test above this covers issue 10's "Done when": the three
/// loops at e = 0 and e = 0.2 against the independent oracle.
#[test]
fn zero_eccentricity_exponents_match_the_oracle_poles() {
    let oracle: serde_json::Value =
        serde_json::from_str(include_str!("../../../tests/oracles/floquet_paper.json"))
            .expect("oracle JSON");
    let mut loops = Vec::new();
    for case in oracle["cases"].as_array().expect("cases") {
        let name = case["loop"].as_str().expect("loop");
        let model = case["model"].as_str().expect("model");
        let v = json(&[
            "floquet", "--loop", name, "--model", model, "--e", "0", "--json",
        ]);
        let ours = complex_list(&v["cases"][0]["exponents"]);
        let mut theirs = complex_list(&case["circular_poles"]);
        for x in &ours {
            let k = theirs
                .iter()
                .position(|p| close(*x, *p))
                .unwrap_or_else(|| panic!("{name}/{model}: {x:?} not in the oracle's {theirs:?}"));
            theirs.remove(k);
        }
        // Left over: only the decoupled zero-pole state scipy's tf2ss gives a static gain (the
        // directional loop's compensator), which the loop does not have.
        assert!(
            theirs.iter().all(|p| *p == (0.0, 0.0)) && theirs.len() <= 1,
            "{name}/{model}: oracle poles {theirs:?} not in ours"
        );
        loops.push(name);
    }
    for name in ["longitudinal", "lateral", "directional"] {
        assert!(loops.contains(&name), "the oracle covers the {name} loop");
    }
}

#[test]
fn a_range_gives_one_case_per_eccentricity_and_a_chart() {
    let dir = std::env::temp_dir().join(format!("dualspin-floquet-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let svg = dir.join("chart.svg");
    let v = json(&[
        "floquet",
        "--loop",
        "directional",
        "--e",
        "0:0.1:0.05",
        "--svg",
        svg.to_str().expect("utf-8"),
        "--json",
    ]);
    let cases = v["cases"].as_array().expect("cases");
    assert_eq!(cases.len(), 3);
    assert!(cases.iter().all(|c| c["stable"] == false));
    let text = std::fs::read_to_string(&svg).expect("svg written");
    assert!(text.starts_with("<svg") || text.contains("<svg"));
    std::fs::remove_dir_all(&dir).ok();
    // The table form names the divergence and its doubling time.
    let out = dualspin(&["floquet", "--loop", "lateral", "--e", "0.2"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    assert!(
        text.contains("unstable") && text.contains("doubling time"),
        "{text}"
    );
}
