//! `rlocus --zeros/--poles/--gain/--feedback` (a design without editing a file) and the exact
//! gain queries `--at-zeta`, `--at-point`, `--at-settling`, end to end.

mod common;
use common::{dualspin, json, refused};
use serde_json::Value;

fn pairs(v: &Value) -> Vec<(f64, f64)> {
    v.as_array()
        .expect("a list of [re, im]")
        .iter()
        .map(|p| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
        .collect()
}

fn close(a: &[(f64, f64)], b: &[(f64, f64)], rel: f64) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|(x, y)| {
            let d = ((x.0 - y.0).powi(2) + (x.1 - y.1).powi(2)).sqrt();
            d <= rel * (1.0 + (y.0 * y.0 + y.1 * y.1).sqrt())
        })
}

#[test]
fn command_line_design_equals_the_same_design_in_a_scenario_file() {
    let dir = std::env::temp_dir().join(format!("dualspin-rlocus-design-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("s.toml");
    let text = scenario::DEFAULT_TOML.replace(
        "gain = 1.5e6\nzeros = [-4.1]\npoles = [-25.9, -2.63]\nfeedback = \"positive\"",
        "gain = 9.0e5\nzeros = [-3.0]\npoles = [-20.0, -2.0]\nfeedback = \"negative\"",
    );
    assert_ne!(
        text,
        scenario::DEFAULT_TOML,
        "the lateral loop's section was replaced"
    );
    std::fs::write(&path, text).unwrap();
    let from_file = json(&[
        "rlocus",
        "--loop",
        "lateral",
        "--json",
        "--scenario",
        path.to_str().unwrap(),
    ]);
    let from_flags = json(&[
        "rlocus",
        "--loop",
        "lateral",
        "--json",
        "--zeros=-3",
        "--poles=-20,-2",
        "--gain",
        "9e5",
        "--feedback",
        "negative",
    ]);
    let a = pairs(&from_file["design"]["closed_loop_poles"]);
    let b = pairs(&from_flags["design"]["closed_loop_poles"]);
    assert!(close(&a, &b, 1e-12), "{a:?} vs {b:?}");
    assert_eq!(from_flags["design"]["gain"].as_f64(), Some(9e5));
    // And it differs from the paper's design: the flags did change something.
    let paper = json(&["rlocus", "--loop", "lateral", "--json"]);
    assert!(!close(
        &pairs(&paper["design"]["closed_loop_poles"]),
        &b,
        1e-6
    ));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn complex_pairs_are_given_once_and_expanded() {
    let v = json(&[
        "rlocus",
        "--loop",
        "longitudinal",
        "--json",
        "--zeros=-0.5+0.2j",
        "--poles=-1,-2",
    ]);
    let z = pairs(&v["design"]["compensator"]["zeros"]);
    assert_eq!(z, vec![(-0.5, 0.2), (-0.5, -0.2)]);
}

#[test]
fn at_zeta_answers_lie_on_the_ray_and_are_closed_loop_poles_at_their_gain() {
    let v = json(&[
        "rlocus",
        "--loop",
        "longitudinal",
        "--json",
        "--at-zeta",
        "0.1",
    ]);
    let q = &v["queries"][0];
    assert_eq!(q["query"], "at_zeta");
    let answers = q["answers"].as_array().unwrap();
    assert!(!answers.is_empty(), "the paper's θ-loop crosses ζ = 0.1");
    for a in answers {
        let (re, im) = (a["s"][0].as_f64().unwrap(), a["s"][1].as_f64().unwrap());
        let zeta = -re / (re * re + im * im).sqrt();
        assert!((zeta - 0.1).abs() < 1e-9, "ζ = {zeta}");
        let poles = pairs(&a["closed_loop_poles"]);
        let nearest = poles
            .iter()
            .map(|p| ((p.0 - re).powi(2) + (p.1 - im).powi(2)).sqrt())
            .fold(f64::INFINITY, f64::min);
        assert!(nearest < 1e-7 * (1.0 + im.abs()), "{nearest}");
        // rlocfind at the crossing returns the same gain, on the locus.
        let k = a["gain"].as_f64().unwrap();
        let p = json(&[
            "rlocus",
            "--loop",
            "longitudinal",
            "--json",
            &format!("--at-point={re},{im}"),
        ]);
        let b = &p["queries"][0]["answers"][0];
        assert!((b["gain"].as_f64().unwrap() - k).abs() < 1e-7 * k.abs());
        assert!(b["imaginary_residual"].as_f64().unwrap().abs() < 1e-6 * k.abs());
    }
}

#[test]
fn at_point_on_a_design_pole_returns_the_papers_gain() {
    // Eq. 5 sits at k = K = −29800 (negative feedback): rlocfind at any of its closed-loop
    // poles off the real axis returns that gain.
    let v = json(&["rlocus", "--loop", "longitudinal", "--json"]);
    let poles = pairs(&v["design"]["closed_loop_poles"]);
    let p = poles.iter().find(|p| p.1 > 1.0).expect("the nutation pair");
    let q = json(&[
        "rlocus",
        "--loop",
        "longitudinal",
        "--json",
        &format!("--at-point={},{}", p.0, p.1),
    ]);
    let a = &q["queries"][0]["answers"][0];
    assert!((a["gain"].as_f64().unwrap() + 29800.0).abs() < 1e-4, "{a}");
    assert!((a["compensator_gain"].as_f64().unwrap() + 29800.0).abs() < 1e-4);
    let text = String::from_utf8(
        dualspin(&[
            "rlocus",
            "--loop",
            "longitudinal",
            &format!("--at-point={},{}", p.0, p.1),
        ])
        .stdout,
    )
    .unwrap();
    assert!(text.contains("k = -29800"), "{text}");
}

#[test]
fn at_settling_answers_lie_on_the_line() {
    let v = json(&[
        "rlocus",
        "--loop",
        "lateral",
        "--json",
        "--at-settling",
        "100",
    ]);
    assert!(!v["queries"][0]["answers"].as_array().unwrap().is_empty());
    for a in v["queries"][0]["answers"].as_array().unwrap() {
        assert!((a["s"][0].as_f64().unwrap() + 0.04).abs() < 1e-12);
        // The lateral loop is positive feedback: K = −k.
        assert_eq!(
            a["compensator_gain"].as_f64().unwrap(),
            -a["gain"].as_f64().unwrap()
        );
    }
}

#[test]
fn bad_design_and_query_flags_name_the_flag() {
    refused(&["rlocus", "--loop", "lateral", "--zeros", "x"], "--zeros");
    refused(&["rlocus", "--loop", "lateral", "--poles=1,nan"], "--poles");
    refused(
        &["rlocus", "--loop", "lateral", "--zeros=-1,-2,-3"],
        "--zeros/--poles",
    );
    refused(
        &["rlocus", "--loop", "lateral", "--gain", "1e300"],
        "--gain",
    );
    refused(
        &[
            "rlocus",
            "--loop",
            "lateral",
            "--poles",
            &["-1"; 11].join(","),
        ],
        "--poles",
    );
    refused(
        &["rlocus", "--loop", "lateral", "--at-zeta", "1.5"],
        "--at-zeta",
    );
    refused(
        &["rlocus", "--loop", "lateral", "--at-point", "1"],
        "--at-point",
    );
    refused(
        &["rlocus", "--loop", "lateral", "--at-settling", "-3"],
        "--at-settling",
    );
    refused(
        &["rlocus", "--loop", "lateral", "--feedback", "sideways"],
        "--feedback",
    );
}
