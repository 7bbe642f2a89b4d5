//! The CLI reference stays true: the manual pages committed in docs/cli/ are exactly what the
//! binary generates, every choice flag lists its values in `--help`, and the completion
//! scripts are generated for each shell.

use std::path::Path;
use std::process::{Command, Output};

fn dualspin(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dualspin"))
        .args(args)
        .output()
        .expect("the binary runs")
}

#[test]
fn committed_manual_pages_are_the_generated_ones() {
    let dir = std::env::temp_dir().join(format!("dualspin-man-{}", std::process::id()));
    let o = dualspin(&["manpages", dir.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let committed = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/cli");
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert!(names.len() >= 13, "{names:?}");
    for name in &names {
        let fresh = std::fs::read_to_string(dir.join(name)).unwrap();
        let kept = std::fs::read_to_string(committed.join(name)).unwrap_or_default();
        assert!(
            fresh == kept,
            "docs/cli/{name} is stale: run `cargo run -- manpages docs/cli`"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn every_choice_flag_lists_its_values() {
    let help = |args: &[&str]| String::from_utf8(dualspin(args).stdout).unwrap();
    let sim = help(&["simulate", "--help"]);
    for values in [
        "[possible values: longitudinal, lateral, directional]",
        "[possible values: paper_eq2, paper_eq6, physical, nonlinear]",
        "[possible values: lvlh, equatorial]",
        "[possible values: auto, exact, dop853, magnus4, rk4, periodic]",
        "[possible values: equilibrium, zero]",
        "[possible values: none, impulse, step, doublet, FILE.csv]",
    ] {
        assert!(sim.contains(values), "simulate --help lacks {values}");
    }
    let rl = help(&["rlocus", "--help"]);
    assert!(
        rl.contains("[possible values: positive, negative, both]"),
        "{rl}"
    );
    let design = help(&["design", "--help"]);
    assert!(
        design.contains(
            "[possible values: nutation_damping, stable_nutation_damping, all_modes_damping, decay_rate]"
        ),
        "{design}"
    );
}

#[test]
fn completions_are_generated_for_each_shell_and_bad_shells_are_refused() {
    for shell in ["bash", "zsh", "fish", "elvish", "powershell"] {
        let o = dualspin(&["completions", shell]);
        assert!(o.status.success(), "{shell}");
        let text = String::from_utf8(o.stdout).unwrap();
        assert!(
            text.contains("dualspin") && text.contains("simulate"),
            "{shell}"
        );
    }
    let o = dualspin(&["completions", "tcsh"]);
    assert_eq!(o.status.code(), Some(2));
}
