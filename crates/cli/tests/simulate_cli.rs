//! `dualspin simulate` and `sweep` on the built binary: bad input is refused with a message
//! naming the argument and exit code 2; good runs produce the documented JSON and CSV.

mod common;
use common::{dualspin, refused};

#[test]
fn bad_arguments_exit_with_code_2_and_name_the_argument() {
    refused(&["simulate", "--loop", "lateral", "--e", "1.0"], "--e");
    refused(&["simulate", "--loop", "lateral", "--e", "1.5"], "--e");
    refused(
        &["simulate", "--loop", "lateral", "--duration", "-5"],
        "--duration",
    );
    refused(
        &["simulate", "--loop", "lateral", "--duration", "0"],
        "--duration",
    );
    refused(
        &["simulate", "--loop", "lateral", "--orbits", "0"],
        "--orbits",
    );
    refused(&["simulate", "--loop", "lateral", "--dt", "-1"], "--dt");
    refused(&["simulate", "--loop", "sideways"], "--loop");
    refused(
        &[
            "simulate",
            "--loop",
            "lateral",
            "--input",
            "/nonexistent/input.csv",
        ],
        "--input",
    );
    refused(
        &["simulate", "--loop", "lateral", "--model", "toy"],
        "--model",
    );
    refused(&["sweep", "--loop", "lateral", "--e", "0:1.2:0.3"], "--e");
    refused(&["sweep", "--loop", "lateral", "--i-deg", "x"], "--i-deg");
}

#[test]
fn json_has_the_documented_keys() {
    let out = dualspin(&[
        "simulate",
        "--loop",
        "directional",
        "--e",
        "0.1",
        "--i-deg",
        "30",
        "--duration",
        "50",
        "--dt",
        "0.05",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    for key in [
        "peak_deg",
        "damping_time_2pct_s",
        "long_period_min_deg",
        "long_period_max_deg",
        "final_deg",
        "max_abs_deg",
    ] {
        assert!(v["metrics"].get(key).is_some(), "metrics.{key} missing");
    }
    assert_eq!(v["diverged"], serde_json::Value::Bool(false));
    assert_eq!(v["samples"], 1001);
    assert_eq!(v["integrator"]["method"], "dop853");
    assert_eq!(v["header"]["angle"], "psi_S");
    assert_eq!(v["header"]["e"], 0.1);
}

#[test]
fn csv_is_streamed_with_a_header_and_one_row_per_sample() {
    let dir = std::env::temp_dir().join(format!("dualspin-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("run.csv");
    let input = dir.join("input.csv");
    std::fs::write(&input, "t,value\n0,0\n1,1\n2,0\n").unwrap();
    let out = dualspin(&[
        "simulate",
        "--loop",
        "longitudinal",
        "--duration",
        "10",
        "--dt",
        "0.1",
        "--input",
        input.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().filter(|l| !l.starts_with('#')).collect();
    assert!(lines[0].starts_with("t_s,p_rad_s,q_rad_s,r_rad_s,phi_deg,theta_deg,psi_deg"));
    assert_eq!(lines.len(), 1 + 101);
    // δe_ref column follows the file's triangle: 0.5 V at t = 0.5 s.
    let cols: Vec<&str> = lines[0].split(',').collect();
    let k = cols.iter().position(|c| *c == "delta_e_ref_v").unwrap();
    let row: Vec<f64> = lines[6].split(',').map(|s| s.parse().unwrap()).collect();
    assert!((row[0] - 0.5).abs() < 1e-12 && (row[k] - 0.5).abs() < 1e-12);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn sweep_writes_one_row_per_case() {
    let out = dualspin(&[
        "sweep",
        "--loop",
        "lateral",
        "--e",
        "0:0.2:0.1",
        "--i-deg",
        "0:30:30",
        "--duration",
        "20",
        "--dt",
        "0.05",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 1 + 6);
    assert!(lines[0].starts_with("e,i_deg,angle,peak_deg"));
    assert!(lines[1].starts_with("0,0,phi_S,"));
    assert!(lines[6].starts_with("0.2,30,phi_S,"));
}
