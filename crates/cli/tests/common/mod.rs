//! Shared helpers of the end-to-end CLI tests: run the built binary, parse its JSON, check a
//! refusal. Each test file uses a subset (hence `dead_code` allowed here).
#![allow(dead_code)]

use std::process::{Command, Output};

/// Runs `dualspin args…`.
pub fn dualspin(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dualspin"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// The JSON document printed by a successful `dualspin args…`.
pub fn json(args: &[&str]) -> serde_json::Value {
    let out = dualspin(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON document")
}

/// `dualspin args…` exits with code 2 and its message contains `names`.
pub fn refused(args: &[&str], names: &str) {
    let out = dualspin(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(
        err.contains(names),
        "{args:?}: message {err:?} should name {names}"
    );
}
