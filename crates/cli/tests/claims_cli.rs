//! The `dualspin claims` command, end to end on the built binary: the JSON schema, a known
//! verdict, every claim of the report's claims table, and a bad argument.

use std::process::{Command, Output};

fn dualspin(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dualspin"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn claims_json() -> Vec<serde_json::Value> {
    let out = dualspin(&["claims", "--json", "--quick"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON document");
    v["claims"].as_array().expect("a claims array").clone()
}

#[test]
fn claims_json_has_the_documented_schema_and_verdicts() {
    let claims = claims_json();
    assert!(claims.len() >= 20, "{} claims", claims.len());
    for c in &claims {
        let o = c.as_object().expect("a claim is an object");
        for key in ["id", "section", "claim", "paper", "measured", "method"] {
            assert!(o[key].is_string(), "{key} in {c}");
        }
        let verdict = o["verdict"].as_str().expect("verdict is a string");
        assert!(
            ["reproduced", "differs", "contradicted", "not_measured"].contains(&verdict),
            "{verdict}"
        );
        assert!(o.contains_key("reason"), "{c}");
        assert_eq!(o["reason"].is_null(), verdict == "reproduced", "{c}");
    }
    // The lateral design (Eq. 8) keeps +1.17e-3 1/s: contradicted (physics.md §4.10).
    let lateral = claims
        .iter()
        .find(|c| c["section"].as_str().unwrap().starts_with("5.2 (Eq. 8"))
        .expect("the lateral design claim");
    assert_eq!(lateral["verdict"], "contradicted");
    assert!(lateral["reason"].as_str().unwrap().contains("0.001172"));
}

#[test]
fn claims_are_those_of_the_reports_table() {
    let dir = std::env::temp_dir().join(format!("dualspin-claims-test-{}", std::process::id()));
    let out = dualspin(&["report", "--quick", "--out", dir.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let table = std::fs::read_to_string(dir.join("data/claims.csv")).expect("the claims table");
    let claims = claims_json();
    // One line per claim after the header (no field spans lines).
    assert_eq!(table.lines().count(), claims.len() + 1);
    for c in &claims {
        let text = c["claim"].as_str().unwrap();
        assert!(table.contains(text), "{text} is not in the report's table");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn claims_text_is_a_table_with_every_id() {
    let out = dualspin(&["claims", "--quick"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    for c in claims_json() {
        assert!(text.contains(c["id"].as_str().unwrap()), "{c}");
    }
    assert!(text.contains(" claims: "), "{text}");
}

#[test]
fn a_bad_argument_exits_with_2_and_names_it() {
    let out = dualspin(&["claims", "--scenario", "/no/such/scenario.toml"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--scenario"), "{err}");
    let out = dualspin(&["claims", "--no-such-flag"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--no-such-flag"));
}
