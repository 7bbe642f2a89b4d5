//! The joint despin design (design::system) on the consistent model of the default scenario,
//! against the independent numpy computation of tests/oracles/system_design.py (the model built
//! there from the parameters, the same design rules, numpy eigenvalues, margins on a dense grid).

use design::system::{DespinSpec, REACH_TOL, Requirements, design_despin};
use scenario::{ModelId, Scenario};
use serde_json::Value;

fn oracle() -> Value {
    let text = include_str!("../../../tests/oracles/system_design.json");
    serde_json::from_str(text).expect("oracle JSON")
}

fn design() -> design::system::DespinDesign {
    let plant = Scenario::paper_default()
        .plant(ModelId::Physical)
        .expect("plant");
    design_despin(&plant, &DespinSpec::default(), &Requirements::default()).expect("design")
}

fn f(v: &Value) -> f64 {
    v.as_f64().expect("number")
}

#[test]
fn gains_poles_and_margins_match_the_numpy_oracle() {
    let d = design();
    let o = oracle();
    // Gains: K_θ from the same closed form (rounding only); K_n from two bisections stopped at
    // 1e-9 relative (Rust) and to machine precision (numpy).
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    assert!(rel(d.pitch_gain_v_per_rad, f(&o["pitch_gain_v_per_rad"])) < 1e-10);
    assert!(rel(d.nutation_rad_s, f(&o["nutation_rad_s"])) < 1e-10);
    assert!(rel(d.dande_gain, f(&o["dande_gain"])) < 1e-8);
    // Poles: the controller's and the slow ones to 1e-7 absolute (the eigenvalue sensitivity to
    // the 1e-9 gain difference is ~1e-9; numpy and nalgebra differ by rounding, 1e-15 of 26);
    // the unreachable orbital and axial modes (|Re| ≤ 1e-8) must agree in |Im| to 1e-12.
    let mut want: Vec<(f64, f64)> = o["joint_poles"]
        .as_array()
        .expect("poles")
        .iter()
        .map(|p| (f(&p[0]), f(&p[1])))
        .collect();
    want.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    assert_eq!(d.modes.len(), want.len());
    for (m, w) in d.modes.iter().zip(&want) {
        if w.0.abs() < 1e-8 {
            assert!((m.pole.im - w.1).abs() < 1e-12, "{:?} vs {w:?}", m.pole);
            assert!(m.pole.re.abs() < 1e-8, "{:?}", m.pole);
            assert!(!m.motor_reachable, "{m:?}");
        } else {
            assert!(
                (m.pole.re - w.0).abs() < 1e-7 && (m.pole.im - w.1).abs() < 1e-7,
                "{:?} vs {w:?}",
                m.pole
            );
            assert!(m.motor_reachable && m.reach >= REACH_TOL, "{m:?}");
        }
    }
    // Margins: the oracle interpolates linearly between grid points 0.6 % apart (and 1.5e-5
    // rad/s near nutation), so crossings agree to 1e-4 relative in ω and 0.01 dB / 0.01°.
    for (bp, key) in d.break_points.iter().zip(["actuator", "theta", "r"]) {
        let om = &o["margins"][key];
        for (got, name) in [
            (&bp.margins.gain_margins_db, "gain_margins_db"),
            (&bp.margins.phase_margins_deg, "phase_margins_deg"),
        ] {
            // Crossings where |L| is below -100 dB (the oracle finds one at the DANDE notch of
            // the θ path, GM 229 dB) are not margins anyone reads; the Rust grid is not
            // clustered at zeros and need not find them.
            let want: Vec<&Value> = om[name]
                .as_array()
                .expect("list")
                .iter()
                .filter(|w| name != "gain_margins_db" || f(&w[1]) < 100.0)
                .collect();
            assert_eq!(got.len(), want.len(), "{key} {name}: {got:?}");
            for (g, w) in got.iter().zip(want) {
                assert!(rel(g.w_rad_s, f(&w[0])) < 1e-4, "{key} {name} {g:?} {w:?}");
                assert!(
                    (g.margin - f(&w[1])).abs() < 1e-2,
                    "{key} {name} {g:?} {w:?}"
                );
            }
        }
    }
}

#[test]
fn the_default_design_meets_every_requirement_strictly() {
    let d = design();
    assert!(d.nutation_target_reached);
    for c in &d.checks {
        assert!(c.met, "{c:?}");
        assert!(c.measured != c.limit, "on a boundary: {c:?}");
    }
    // Nutation 2 % time ln 50 / 0.2 = 19.56 s.
    assert!((d.nutation_settling_2pct_s - 50f64.ln() / 0.2).abs() < 1e-6);
    // The modes the motor cannot move are the thrusters' job: the orbital roll-yaw pair at
    // ±i n0 (n0 = 2π/7225.67) and the axial-momentum mode near 0.
    let n0 = 2.0 * std::f64::consts::PI / 7225.67;
    let unreachable: Vec<_> = d.modes.iter().filter(|m| !m.motor_reachable).collect();
    assert_eq!(unreachable.len(), 3, "{unreachable:?}");
    assert!(
        unreachable
            .iter()
            .filter(|m| (m.pole.im.abs() - n0).abs() < 1e-4 * n0) // shifted by gravity gradient: 7e-6 n0
            .count()
            == 2
    );
}

#[test]
fn an_unreachable_nutation_target_is_reported_and_the_best_gain_used() {
    let plant = Scenario::paper_default()
        .plant(ModelId::Physical)
        .expect("plant");
    let spec = DespinSpec {
        nutation_decay_target_per_s: 1.5,
        ..DespinSpec::default()
    };
    let d = design_despin(&plant, &spec, &Requirements::default()).expect("design");
    assert!(!d.nutation_target_reached);
    // The locus's best is about 0.79 1/s (numpy: 0.790 at K_n = 2e5); the search doubles the
    // gain, so it lands within a factor 2 of the best gain.
    assert!(
        d.nutation_decay_per_s < 1.5 && d.nutation_decay_per_s > 0.5,
        "{}",
        d.nutation_decay_per_s
    );
}

#[test]
fn a_bad_spec_names_its_field() {
    let plant = Scenario::paper_default()
        .plant(ModelId::Physical)
        .expect("plant");
    let spec = DespinSpec {
        pitch_crossover_rad_s: 5.0,
        ..DespinSpec::default()
    };
    let e = design_despin(&plant, &spec, &Requirements::default()).expect_err("refused");
    assert!(e.to_string().contains("pitch_crossover_rad_s"), "{e}");
}
