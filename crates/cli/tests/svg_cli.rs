//! `simulate --svg` and `sweep --svg`: the figures are written atomically and show what the run
//! and the sweep computed.

mod common;
use common::{dualspin, json, refused};

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("dualspin-svg-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

#[test]
fn simulate_svg_draws_the_angles_and_a_log_axis_when_the_run_diverges() {
    let calm = tmp("calm.svg");
    let o = dualspin(&[
        "simulate",
        "--loop",
        "lateral",
        "--duration",
        "200",
        "--svg",
        calm.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = std::fs::read_to_string(&calm).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("angle (deg)") && svg.contains("θ (pitch)"));
    // The paper's r-loop diverges (+4.88e-4 1/s) over ten orbits: `simulate --json` says so,
    // and the figure is drawn in log10 |angle|.
    let v = json(&[
        "simulate",
        "--loop",
        "directional",
        "--orbits",
        "10",
        "--json",
    ]);
    assert_eq!(v["diverged"], true);
    let div = tmp("div.svg");
    let o = dualspin(&[
        "simulate",
        "--loop",
        "directional",
        "--orbits",
        "10",
        "--svg",
        div.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    assert!(
        std::fs::read_to_string(&div)
            .unwrap()
            .contains("log10 |angle / deg|")
    );
}

#[test]
fn sweep_svg_maps_each_case_as_simulate_judges_it() {
    let path = tmp("map.svg");
    let o = dualspin(&[
        "sweep",
        "--loop",
        "longitudinal",
        "--e",
        "0:0.2:0.1",
        "--i-deg",
        "0",
        "--duration",
        "300",
        "--svg",
        path.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut within = 0;
    for e in ["0", "0.1", "0.2"] {
        let v = json(&[
            "simulate",
            "--loop",
            "longitudinal",
            "--e",
            e,
            "--i-deg",
            "0",
            "--duration",
            "300",
            "--json",
        ]);
        if v["pointing"]["within_budget_after_transient"] == true {
            within += 1;
        }
    }
    let svg = std::fs::read_to_string(&path).unwrap();
    // One filled cell per case in its category's colour, plus one legend swatch per category.
    assert_eq!(svg.matches("#009E73").count(), within + 1, "{svg}");
    assert_eq!(svg.matches("#D55E00").count(), 3 - within + 1);
}

#[test]
fn an_svg_onto_the_scenario_is_refused() {
    let sc = tmp("s.toml");
    std::fs::write(&sc, scenario::DEFAULT_TOML).unwrap();
    let p = sc.to_str().unwrap();
    refused(
        &["simulate", "--loop", "lateral", "--scenario", p, "--svg", p],
        "--svg",
    );
    refused(
        &["sweep", "--loop", "lateral", "--scenario", p, "--svg", p],
        "--svg",
    );
    assert_eq!(
        std::fs::read_to_string(&sc).unwrap(),
        scenario::DEFAULT_TOML
    );
}
