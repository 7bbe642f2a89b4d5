//! Fuzz harness of the two readers of user files (proptest, deterministic seed, bounded case
//! count so that it runs in CI in seconds): the scenario reader and the input-CSV reader.
//!
//! Scenario files are the embedded default with random edits: a value replaced by a hostile one
//! (1e308, NaN, infinities, denormals, huge arrays, wrong types, control characters), a line
//! deleted or duplicated, random bytes inserted. Properties:
//! * the reader never panics; a refusal names a field (`section.key`) or a TOML line;
//! * **a scenario the reader accepts is analysed by every model and loop without error**
//!   (`Scenario::analyze`, what `dualspin analyze` runs), and its orbit builds: `scenario
//!   check` rejects everything a later command would fail on. (The reader now ends with that
//!   analysis; the harness found the case that made it do so: `a13 = 0` leaves δe unable to
//!   reach p, and the lateral loop's analysis failed after the file had been accepted.)
//!
//! CSV inputs are random lines of numbers, garbage and separators: the reader never panics and
//! an accepted signal has finite, strictly increasing times.
//!
//! Failing cases are kept under `tests/fuzz-regressions/` (proptest's failure persistence) and
//! replayed first on every run.

use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence, RngSeed};
use scenario::{DEFAULT_TOML, ReferenceInput, Scenario};

fn config(file: &'static str, cases: u32) -> Config {
    Config {
        cases,
        rng_seed: RngSeed::Fixed(0x5eed_f022),
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(file))),
        ..Config::default()
    }
}

/// Values a hostile file puts in place of a number.
fn hostile_value() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("1e308".to_string()),
        Just("-1e308".to_string()),
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("0.0".to_string()),
        Just("-0.0".to_string()),
        Just("5e-324".to_string()),
        Just("1e-300".to_string()),
        Just("\"\\u001b[31mx\\r\"".to_string()),
        Just("true".to_string()),
        Just("[]".to_string()),
        Just("{}".to_string()),
        Just("[1e308, -1e308, nan]".to_string()),
        (1usize..60).prop_map(|n| format!("[{}]", vec!["-1.0"; n].join(", "))),
        (-1e6f64..1e6).prop_map(|x| format!("{x:e}")),
        (-30i32..30).prop_map(|k| format!("{}e{k}", if k % 2 == 0 { "-3" } else { "7" })),
        "[a-z]{1,8}".prop_map(|s| format!("\"{s}\"")),
    ]
}

#[derive(Debug, Clone)]
enum Edit {
    Replace(usize, String),
    /// Multiplies the i-th number by the factor (a plausible but unusual vehicle or orbit).
    Scale(usize, f64),
    Delete(usize),
    Duplicate(usize),
    Insert(usize, String),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        6 => (any::<usize>(), hostile_value()).prop_map(|(i, v)| Edit::Replace(i, v)),
        6 => (any::<usize>(), prop_oneof![-2f64..2.0, 0.01f64..100.0]).prop_map(|(i, f)| Edit::Scale(i, f)),
        1 => any::<usize>().prop_map(Edit::Delete),
        1 => any::<usize>().prop_map(Edit::Duplicate),
        1 => (any::<usize>(), "[ -~\u{1b}\u{7f}]{0,20}").prop_map(|(i, s)| Edit::Insert(i, s)),
    ]
}

/// The number assigned on a `key = value  # comment` line, if it is one.
fn number_of(line: &str) -> Option<f64> {
    let v = line.split(" = ").nth(1)?.split('#').next()?.trim();
    v.parse().ok()
}

/// The default scenario with `edits` applied (`Replace` acts on the i-th `key = value` line).
fn apply(edits: &[Edit]) -> String {
    let mut lines: Vec<String> = DEFAULT_TOML.lines().map(str::to_string).collect();
    for e in edits {
        let assignments: Vec<usize> = lines
            .iter()
            .enumerate()
            .filter(|(_, l)| !l.trim_start().starts_with('#') && l.contains(" = "))
            .map(|(i, _)| i)
            .collect();
        match e {
            Edit::Replace(i, v) if !assignments.is_empty() => {
                let k = assignments[i % assignments.len()];
                let key = lines[k].split(" = ").next().unwrap_or("").to_string();
                lines[k] = format!("{key} = {v}");
            }
            Edit::Scale(i, f) => {
                let numeric: Vec<usize> = assignments
                    .iter()
                    .copied()
                    .filter(|&k| number_of(&lines[k]).is_some())
                    .collect();
                if let Some(&k) = numeric.get(i % numeric.len().max(1)) {
                    let key = lines[k].split(" = ").next().unwrap_or("").to_string();
                    let x = number_of(&lines[k]).unwrap_or(0.0) * f;
                    lines[k] = format!("{key} = {x:e}");
                }
            }
            Edit::Delete(i) if !lines.is_empty() => {
                let k = i % lines.len();
                lines.remove(k);
            }
            Edit::Duplicate(i) if !lines.is_empty() => {
                let k = i % lines.len();
                let l = lines[k].clone();
                lines.insert(k, l);
            }
            Edit::Insert(i, s) => {
                let k = i % (lines.len() + 1);
                lines.insert(k, s.clone());
            }
            _ => {}
        }
    }
    lines.join("\n")
}

proptest! {
    #![proptest_config(config("tests/fuzz-regressions/scenario.txt", 160))]

    #[test]
    fn the_scenario_reader_refuses_with_a_field_or_accepts_what_every_command_can_run(
        edits in proptest::collection::vec(edit(), 1..4)
    ) {
        let text = apply(&edits);
        match Scenario::from_toml(&text) {
            Err(e) => {
                let msg = e.to_string();
                prop_assert!(
                    msg.contains('.') || msg.contains("line") || msg.contains(':'),
                    "a refusal names a field or a line: {msg}"
                );
            }
            Ok(s) => {
                prop_assert!(s.orbit().is_ok(), "the accepted orbit builds");
                let analysed = s.analyze();
                prop_assert!(analysed.is_ok(), "accepted but not analysable: {:?}", analysed.err());
            }
        }
    }
}

fn csv_line() -> impl Strategy<Value = String> {
    prop_oneof![
        (-1e3f64..1e3, -10f64..10.0).prop_map(|(t, v)| format!("{t},{v}")),
        (0u32..100, -10f64..10.0).prop_map(|(t, v)| format!("{t}, {v}")),
        Just("t,value".to_string()),
        Just("# comment".to_string()),
        Just(String::new()),
        Just("nan,1".to_string()),
        Just("1,inf".to_string()),
        Just("1e308,1e308".to_string()),
        Just("1,2,3".to_string()),
        "[ -~\u{1b}]{0,12}",
    ]
}

proptest! {
    #![proptest_config(config("tests/fuzz-regressions/csv.txt", 256))]

    #[test]
    fn the_csv_reader_never_panics_and_accepts_only_valid_signals(
        lines in proptest::collection::vec(csv_line(), 0..30)
    ) {
        let text = lines.join("\n");
        if let Ok(ReferenceInput::Samples { points }) = ReferenceInput::from_csv_text(&text, "fuzz.csv") {
            prop_assert!(!points.is_empty());
            prop_assert!(points.iter().all(|(t, v)| t.is_finite() && v.is_finite()));
            prop_assert!(points.windows(2).all(|w| w[0].0 < w[1].0));
        }
    }
}
