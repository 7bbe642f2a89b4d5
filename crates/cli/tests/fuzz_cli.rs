//! Fuzz harness of the command line (proptest, deterministic seed, 48 cases so that it runs in
//! CI in well under a minute): random argument vectors built from the real subcommands and
//! flags with hostile values. Property: the binary ends within 60 s with exit code 0 or 2 and
//! never panics (no "panicked", no backtrace hint). Failing cases are kept under
//! `tests/fuzz-regressions/` and replayed first.

use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence, RngSeed};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("0".to_string()),
        Just("-1".to_string()),
        Just("1e308".to_string()),
        Just("-1e-300".to_string()),
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("0.1".to_string()),
        Just("5".to_string()),
        Just("lateral".to_string()),
        Just("physical".to_string()),
        Just("0:0.1:0.05".to_string()),
        Just("1,2,3,4".to_string()),
        Just("-".to_string()),
        Just("/dev/null".to_string()),
        Just("/nonexistent/x.toml".to_string()),
        Just("\u{1b}[2J".to_string()),
        Just(String::new()),
        "[a-z0-9.,:-]{1,10}",
    ]
}

fn flag() -> impl Strategy<Value = &'static str> {
    prop::sample::select(vec![
        "--loop",
        "--model",
        "--frame",
        "--e",
        "--i-deg",
        "--duration",
        "--dt",
        "--input",
        "--amplitude",
        "--integrator",
        "--rtol",
        "--atol",
        "--initial",
        "--scenario",
        "--json",
        "--gain-sign",
        "--zoom",
        "--criterion",
        "--csv",
        "--svg",
    ])
}

fn command() -> impl Strategy<Value = Vec<&'static str>> {
    prop::sample::select(vec![
        vec!["analyze"],
        vec!["scenario", "check"],
        vec!["scenario", "show"],
        vec!["rlocus", "--loop", "lateral", "--json"],
        vec!["linearize"],
        vec!["design", "--loop", "longitudinal"],
        vec!["simulate", "--loop", "lateral", "--duration", "20"],
        vec!["floquet", "--loop", "lateral", "--e", "0"],
        vec!["claims", "--json"],
    ])
}

fn argv() -> impl Strategy<Value = Vec<String>> {
    (
        command(),
        proptest::collection::vec((flag(), value()), 0..4),
    )
        .prop_map(|(cmd, pairs)| {
            let mut v: Vec<String> = cmd.iter().map(|s| s.to_string()).collect();
            for (f, x) in pairs {
                // Output flags only ever point into a scratch directory.
                let x = if matches!(f, "--csv" | "--svg") {
                    std::env::temp_dir()
                        .join(format!("dualspin-fuzz-{}.out", std::process::id()))
                        .display()
                        .to_string()
                } else {
                    x
                };
                v.push(f.to_string());
                v.push(x);
            }
            v
        })
}

proptest! {
    #![proptest_config(Config {
        cases: 48,
        rng_seed: RngSeed::Fixed(0xc11_f022),
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
            "tests/fuzz-regressions/cli.txt",
        ))),
        ..Config::default()
    })]

    #[test]
    fn the_command_line_ends_with_0_or_2_and_never_panics(args in argv()) {
        let mut child = Command::new(env!("CARGO_BIN_EXE_dualspin"))
            .args(&args)
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("the binary starts");
        // Read standard error beside the wait, so a long message cannot block the child.
        let mut pipe = child.stderr.take().expect("piped");
        let reader = std::thread::spawn(move || {
            let mut err = String::new();
            use std::io::Read;
            let _ = pipe.read_to_string(&mut err);
            err
        });
        let start = Instant::now();
        let status = loop {
            if let Some(s) = child.try_wait().expect("waits") {
                break s;
            }
            if start.elapsed() > Duration::from_secs(60) {
                let _ = child.kill();
                let _ = child.wait();
                prop_assert!(false, "{args:?} ran for more than 60 s");
            }
            std::thread::sleep(Duration::from_millis(10));
        };
        let err = reader.join().expect("the reader ends with the child");
        prop_assert!(!err.contains("panicked") && !err.contains("RUST_BACKTRACE"), "{args:?}: {err}");
        prop_assert!(matches!(status.code(), Some(0 | 2)), "{args:?}: {status:?} {err}");
    }
}
