//! Closed-loop runs against closed forms and against each other.

mod common;
use common::paper_loop;

use model::timevarying::{PaperTimeVarying, PhysicalTimeVarying, ReferenceFrame};
use orbit::Orbit;
use scenario::ReferenceInput;
use scenario::Scenario;
use sim::closed_loop::{AttitudeModel, ClosedLoop, InitialState, Integrator, RunConfig, simulate};

fn physical_loop(name: &str, frame: ReferenceFrame) -> ClosedLoop {
    let s = Scenario::paper_default();
    let spec = s.loops.get(name).expect("paper loop");
    let m = PhysicalTimeVarying::new(&s.spacecraft.physical, frame).expect("valid");
    ClosedLoop::new(
        name,
        AttitudeModel::Physical(m),
        spec.sensed,
        spec.compensator.clone(),
        spec.feedback,
    )
    .expect("closes")
}

fn run(cl: &ClosedLoop, orbit: &Orbit, cfg: &RunConfig) -> (Vec<f64>, Vec<Vec<f64>>) {
    let mut t = Vec::new();
    let mut z = Vec::new();
    let info = simulate(cl, orbit, cfg, |s| {
        t.push(s.t_s);
        z.push(s.z.to_vec());
    })
    .expect("runs");
    assert!(info.failure.is_none(), "{:?}", info.failure);
    assert_eq!(info.samples, t.len() as u64);
    (t, z)
}

fn doublet(duration_s: f64, dt_s: f64, integrator: Integrator) -> RunConfig {
    RunConfig {
        duration_s,
        dt_s,
        input: ReferenceInput::Doublet {
            amplitude_v: 1.0,
            width_s: 1.0,
        },
        integrator,
        initial: InitialState::Equilibrium,
        metrics_step_s: None,
    }
}

/// Largest difference relative to the largest |value| of the reference.
fn max_rel_diff(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    a.iter()
        .flatten()
        .zip(b.iter().flatten())
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

#[test]
fn exact_and_adaptive_agree_on_a_time_invariant_run() {
    let orbit = Orbit::paper(0.0, 0.0).unwrap();
    let cl = paper_loop("lateral", &orbit);
    let (_, exact) = run(&cl, &orbit, &doublet(60.0, 0.01, Integrator::Exact));
    let tight = Integrator::Dop853 {
        rtol: 1e-12,
        atol: 1e-18,
    };
    let (_, adaptive) = run(&cl, &orbit, &doublet(60.0, 0.01, tight));
    // DOP853 at rtol 1e-12 over 60 s of a loop with a −25.9 s⁻¹ pole: global error ~1e-11 of
    // the largest state; the exact recurrence has only rounding.
    let d = max_rel_diff(&adaptive, &exact);
    assert!(d < 1e-9, "exact vs DOP853: {d:e}");
    // Magnus 4 is exact for constant coefficients (one exponential per step); what is left is
    // the rounding of ~100 Padé-13 exponentials of ‖A h‖ ≈ 6: 1e-10.
    let (_, magnus) = run(
        &cl,
        &orbit,
        &doublet(60.0, 0.5, Integrator::Magnus4 { step_s: 0.25 }),
    );
    let (_, exact_half) = run(&cl, &orbit, &doublet(60.0, 0.5, Integrator::Exact));
    let d = max_rel_diff(&magnus, &exact_half);
    assert!(d < 1e-10, "exact vs Magnus 4: {d:e}");
}

#[test]
fn time_varying_path_at_zero_eccentricity_equals_the_time_invariant_run() {
    // The physical model in the equatorial frame: at e = 0, i = 0 its coefficients are
    // constant, so the time-varying machinery (Kepler solve, varying entries, bias) must
    // reproduce the exact discretisation.
    let orbit = Orbit::paper(0.0, 0.0).unwrap();
    let cl = physical_loop("directional", ReferenceFrame::Equatorial);
    let cfg = |i| doublet(200.0, 1.0, i);
    let (_, exact) = run(&cl, &orbit, &cfg(Integrator::Exact));
    let (_, magnus) = run(&cl, &orbit, &cfg(Integrator::Magnus4 { step_s: 1.0 }));
    let d = max_rel_diff(&magnus, &exact);
    // Rounding of 200 exponentials and of the bias by two routes: 1e-10.
    assert!(d < 1e-10, "Magnus vs exact: {d:e}");
    // The paper model is LVLH: inclination has no effect, so the i = 30° run through the
    // time-varying path equals the equatorial exact run.
    let inclined = Orbit::paper(0.0, 30f64.to_radians()).unwrap();
    let cl = paper_loop("longitudinal", &inclined);
    let tight = Integrator::Dop853 {
        rtol: 1e-12,
        atol: 1e-18,
    };
    let (_, tv) = run(&cl, &inclined, &doublet(100.0, 0.05, tight));
    let (_, ti) = run(&cl, &orbit, &doublet(100.0, 0.05, Integrator::Exact));
    let d = max_rel_diff(&tv, &ti);
    assert!(d < 1e-9, "inclined TV vs exact: {d:e}");
}

/// Turning points of `y` (parabola-refined), as (t, y).
fn turning_points(t: &[f64], y: &[f64]) -> Vec<(f64, f64)> {
    let dt = t[1] - t[0];
    (1..y.len() - 1)
        .filter(|&k| (y[k] - y[k - 1]) * (y[k + 1] - y[k]) < 0.0)
        .map(|k| {
            let (a, b, c) = (y[k - 1], y[k], y[k + 1]);
            let d = 0.5 * (a - c) / (a - 2.0 * b + c);
            (t[k] + d * dt, b - 0.25 * (a - c) * d)
        })
        .collect()
}

#[test]
fn simulated_decay_rate_is_the_dominant_closed_loop_pole() {
    let orbit = Orbit::paper(0.0, 0.0).unwrap();
    let cl = paper_loop("lateral", &orbit);
    // The dominant oscillatory pole of the lateral loop: −0.2618 ± 3.2513j (docs/physics.md §4.10).
    let poles = cl.nominal().poles().unwrap();
    let dominant = poles
        .iter()
        .filter(|p| p.im > 1.0)
        .max_by(|a, b| a.re.total_cmp(&b.re))
        .copied()
        .unwrap();
    assert!((dominant.re + 0.2618).abs() < 1e-3, "{dominant}");
    let (t, z) = run(&cl, &orbit, &doublet(40.0, 0.01, Integrator::Exact));
    let phi: Vec<f64> = z.iter().map(|z| z[model::states::PHI]).collect();
    // After 6 s the −2.24 and −25.8 s⁻¹ modes are below e^-13 of their start; the slow modes
    // (|λ| < 3e-3 s⁻¹) are a locally linear drift, removed by the neighbour midpoint.
    let pts: Vec<(f64, f64)> = turning_points(&t, &phi)
        .into_iter()
        .filter(|p| p.0 > 6.0 && p.0 < 35.0)
        .collect();
    let env: Vec<(f64, f64)> = (1..pts.len() - 1)
        .map(|j| {
            let mid = 0.5 * (pts[j - 1].1 + pts[j + 1].1);
            (pts[j].0, (pts[j].1 - mid).abs().ln())
        })
        .collect();
    let n = env.len() as f64;
    let (mt, my) = env
        .iter()
        .fold((0.0, 0.0), |(a, b), (t, y)| (a + t / n, b + y / n));
    let slope = env.iter().map(|(t, y)| (t - mt) * (y - my)).sum::<f64>()
        / env.iter().map(|(t, _)| (t - mt).powi(2)).sum::<f64>();
    // Least squares over ~16 turning points of a sampled (dt = 0.01 s) signal: 0.5 %.
    assert!(
        (slope - dominant.re).abs() < 5e-3 * dominant.re.abs(),
        "decay rate {slope} vs pole {}",
        dominant.re
    );
}

#[test]
fn delta_n_has_zero_mean_over_an_orbit() {
    use model::timevarying::{TimeVaryingModel, Variation};
    let orbit = Orbit::paper(0.2, 30f64.to_radians()).unwrap();
    let n0 = orbit.mean_motion_rad_s();
    let s = Scenario::paper_default();
    let paper = PaperTimeVarying::new(&s.spacecraft.paper_elements, n0, orbit.mu_km3_s2()).unwrap();
    let phys =
        PhysicalTimeVarying::new(&s.spacecraft.physical, ReferenceFrame::Equatorial).unwrap();
    let models: [&dyn TimeVaryingModel; 2] = [&paper, &phys];
    for m in models {
        // Trapezoid rule over one period of a smooth periodic function: spectrally accurate.
        let steps = 20_000;
        let h = orbit.period_s() / steps as f64;
        let mut v = Variation::default();
        let (mut sum, mut peak) = (0.0, 0.0f64);
        for k in 0..steps {
            m.eval(&orbit.rates_at(k as f64 * h), &mut v);
            sum += v.delta_n_rad_s;
            peak = peak.max(v.delta_n_rad_s.abs());
        }
        let mean = sum / steps as f64;
        // |δn| reaches 0.53 n0 at e = 0.2; its mean is zero to rounding.
        assert!(peak > 0.4 * n0, "{}", m.model_id());
        assert!(
            mean.abs() < 1e-12 * n0,
            "{}: mean δn {mean:e}",
            m.model_id()
        );
    }
}

#[test]
fn paper_model_ignores_inclination_exactly() {
    use model::timevarying::{TimeVaryingModel, Variation};
    let s = Scenario::paper_default();
    let flat = Orbit::paper(0.2, 0.0).unwrap();
    let tilted = Orbit::paper(0.2, 30f64.to_radians()).unwrap();
    let m = PaperTimeVarying::new(
        &s.spacecraft.paper_elements,
        flat.mean_motion_rad_s(),
        flat.mu_km3_s2(),
    )
    .unwrap();
    let (mut a, mut b, mut c) = (
        Variation::default(),
        Variation::default(),
        Variation::default(),
    );
    for k in 0..200 {
        let t = k as f64 * 37.3;
        m.eval(&flat.rates_at(t), &mut a);
        m.eval(&tilted.rates_at(t), &mut b);
        assert_eq!(a, b, "Kepler radius does not depend on i");
        // The literal R = |(R_XI, R_YI, R_ZI)|: the same to rounding (1e-12 of the entries).
        let st = tilted.state_at(t);
        m.eval_from_position(&st.position_eci_km, &st.velocity_eci_km_s, &mut c);
        for (x, y) in a.delta_a[..5].iter().zip(&c.delta_a[..5]) {
            assert!((x - y).abs() <= 1e-12 * 1e-6_f64.max(x.abs()), "{x} vs {y}");
        }
    }
}

#[test]
fn bad_run_settings_are_refused() {
    let orbit = Orbit::paper(0.0, 0.0).unwrap();
    let cl = paper_loop("lateral", &orbit);
    for (d, dt) in [
        (0.0, 0.01),
        (-5.0, 0.01),
        (10.0, 0.0),
        (10.0, 20.0),
        (f64::NAN, 1.0),
    ] {
        let cfg = doublet(d, dt, Integrator::Auto);
        assert!(simulate(&cl, &orbit, &cfg, |_| {}).is_err(), "{d} {dt}");
    }
    let ecc = Orbit::paper(0.1, 0.0).unwrap();
    let cfg = doublet(10.0, 0.1, Integrator::Exact);
    assert!(
        simulate(&cl, &ecc, &cfg, |_| {}).is_err(),
        "exact needs time invariance"
    );
}

#[test]
fn off_grid_breakpoints_are_split_exactly() {
    // Doublet halves of 0.015 s on a 0.01 s grid: the exact path splits the steps containing
    // 0.015 s and 0.03 s; DOP853 restarts there. Both are exact to their tolerances.
    let orbit = Orbit::paper(0.0, 0.0).unwrap();
    let cl = paper_loop("directional", &orbit);
    let cfg = |integrator| RunConfig {
        duration_s: 20.0,
        dt_s: 0.01,
        input: ReferenceInput::Doublet {
            amplitude_v: 2.0,
            width_s: 0.015,
        },
        integrator,
        initial: InitialState::Zero,
        metrics_step_s: None,
    };
    let (_, exact) = run(&cl, &orbit, &cfg(Integrator::Exact));
    let tight = Integrator::Dop853 {
        rtol: 1e-12,
        atol: 1e-20,
    };
    let (_, adaptive) = run(&cl, &orbit, &cfg(tight));
    let d = max_rel_diff(&adaptive, &exact);
    // DOP853 at rtol 1e-12 over 20 s: 1e-9 of the largest state.
    assert!(d < 1e-9, "split steps: {d:e}");
}

#[test]
fn lvlh_physical_model_ignores_inclination() {
    // With the orbit-referenced frame the consistent model sees only w2, ν̇, δn: no i.
    let flat = Orbit::paper(0.1, 0.0).unwrap();
    let tilted = Orbit::paper(0.1, 30f64.to_radians()).unwrap();
    let cl = physical_loop("longitudinal", ReferenceFrame::Lvlh);
    let (_, a) = run(&cl, &flat, &doublet(200.0, 0.5, Integrator::Auto));
    let (_, b) = run(&cl, &tilted, &doublet(200.0, 0.5, Integrator::Auto));
    assert_eq!(a, b, "identical coefficients give identical runs");
    // The equatorial frame does see it (the tilt β(t) of the nadir).
    let cl = physical_loop("longitudinal", ReferenceFrame::Equatorial);
    let (_, c) = run(&cl, &flat, &doublet(200.0, 0.5, Integrator::Auto));
    let (_, d) = run(&cl, &tilted, &doublet(200.0, 0.5, Integrator::Auto));
    assert!(
        max_rel_diff(&d, &c) > 1e-6,
        "inclination acts in the equatorial frame"
    );
}

#[test]
fn the_metrics_grid_is_resolved_to_the_fastest_mode_unless_set() {
    // The lateral loop's fastest closed-loop pole is the compensator's −25.76 1/s: 0.3 rad of it
    // is 0.0116 s, so a 1 s output step takes ⌈1 · 25.76 / 0.3⌉ = 86 metric samples per step.
    // `metrics_step_s` replaces that resolution (the output grid itself at ≥ dt).
    use sim::closed_loop::report::metric_substeps;
    let orbit = Orbit::paper(0.2, 30f64.to_radians()).unwrap();
    let cl = paper_loop("lateral", &orbit);
    let with = |metrics_step_s| RunConfig {
        metrics_step_s,
        ..doublet(3000.0, 1.0, Integrator::Auto)
    };
    let omega = cl
        .nominal()
        .poles()
        .unwrap()
        .iter()
        .fold(0.0f64, |a, p| a.max(p.norm()));
    assert_eq!(
        metric_substeps(&cl, &with(None)),
        (omega / 0.3).ceil() as u64
    );
    assert_eq!(metric_substeps(&cl, &with(None)), 86);
    assert_eq!(metric_substeps(&cl, &with(Some(1.0))), 1);
    assert_eq!(metric_substeps(&cl, &with(Some(5.0))), 1);
    assert_eq!(metric_substeps(&cl, &with(Some(0.25))), 4);
    assert_eq!(metric_substeps(&cl, &with(Some(0.3))), 4);
}

#[test]
fn simulate_states_emits_the_same_samples_without_the_drift_rate() {
    let orbit = Orbit::paper(0.2, 30f64.to_radians()).unwrap();
    let cl = paper_loop("lateral", &orbit);
    let cfg = doublet(200.0, 0.5, Integrator::Auto);
    let collect = |states: bool| {
        let mut rows: Vec<(u64, Vec<u64>, u64, f64)> = Vec::new();
        let mut sink = |s: &sim::closed_loop::Sample<'_>| {
            rows.push((
                s.t_s.to_bits(),
                s.z.iter().map(|v| v.to_bits()).collect(),
                s.delta_e_ref_v.to_bits(),
                s.delta_n_rad_s,
            ))
        };
        let info = if states {
            sim::closed_loop::simulate_states(&cl, &orbit, &cfg, &mut sink)
        } else {
            simulate(&cl, &orbit, &cfg, &mut sink)
        }
        .unwrap();
        (rows, info)
    };
    let (full, info_full) = collect(false);
    let (states, info_states) = collect(true);
    assert_eq!(info_full, info_states);
    assert_eq!(full.len(), states.len());
    for (a, b) in full.iter().zip(&states) {
        assert_eq!((&a.0, &a.1, &a.2), (&b.0, &b.1, &b.2));
        assert!(a.3.is_finite() && b.3.is_nan());
    }
}
