//! Work that user input sizes is bounded before it starts, with the flag named and exit 2:
//! integrator tolerances outside the range where results mean something, Magnus sub-steps, and
//! sweep grids whose product of axes is too large.

use std::process::Command;

fn refused(args: &[&str], flag: &str) {
    let out = Command::new(env!("CARGO_BIN_EXE_dualspin"))
        .args(args)
        .output()
        .expect("the binary runs");
    assert_eq!(out.status.code(), Some(2), "{args:?}");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(flag), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(
        err.len() < 300,
        "the message stays short (no 309-digit numbers): {err}"
    );
}

#[test]
fn unbounded_work_is_refused_before_it_starts() {
    let base = [
        "simulate",
        "--loop",
        "lateral",
        "--e",
        "0.1",
        "--duration",
        "10",
    ];
    let with = |extra: &[&'static str]| {
        let mut v: Vec<&str> = base.to_vec();
        v.extend_from_slice(extra);
        v
    };
    refused(
        &with(&["--integrator", "dop853", "--rtol", "1e308"]),
        "--rtol",
    );
    refused(&with(&["--integrator", "dop853", "--atol", "1"]), "--atol");
    refused(
        &with(&["--integrator", "dop853", "--rtol", "1e-300"]),
        "--rtol",
    );
    refused(
        &with(&["--integrator", "magnus4", "--magnus-step", "1e-300"]),
        "--magnus-step",
    );
    refused(
        &[
            "sweep",
            "--loop",
            "lateral",
            "--e",
            "0:0.99:0.00001",
            "--i-deg",
            "0:180:0.01",
        ],
        "--e × --i-deg",
    );
}

#[test]
fn zoom_windows_f64_cannot_draw_are_refused() {
    let svg = std::env::temp_dir().join(format!("dualspin-zoom-{}.svg", std::process::id()));
    let svg = svg.to_str().unwrap();
    for zoom in [
        "-1e308,1e308,-1,1",
        "1e300,1.0000000000000001e300,-1,1",
        "0,1e-300,-1,1",
        "-1,1,5,5.0000000000001",
    ] {
        refused(
            &["rlocus", "--loop", "lateral", "--svg", svg, "--zoom", zoom],
            "--zoom",
        );
    }
    assert!(!std::path::Path::new(svg).exists(), "nothing written");
}
