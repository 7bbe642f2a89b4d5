//! The modal block path of time-invariant runs against the dense per-sample path it replaces
//! (`closed_loop::modal` against `closed_loop::exact` with `AngleTracker::push`), on the
//! paper's loops, the physical model (bias state), a sampled input (first-order hold), steps
//! split at off-grid breakpoints and a loop whose state matrix is defective.

mod common;
use common::paper_loop;

use model::states::{PHI, PSI, THETA};
use model::timevarying::{PhysicalTimeVarying, ReferenceFrame};
use orbit::Orbit;
use scenario::{ReferenceInput, Scenario};
use sim::closed_loop::modal::{Basis, run_exact_blocks};
use sim::closed_loop::report::run_exact_with_metrics;
use sim::closed_loop::{
    AttitudeModel, ClosedLoop, InitialState, Integrator, RunConfig, Sample, simulate,
};
use sim::metrics::{AngleMetrics, AngleTracker, MetricsConfig};

fn physical_loop(name: &str) -> ClosedLoop {
    let s = Scenario::paper_default();
    let spec = s.loops.get(name).expect("paper loop");
    let m = PhysicalTimeVarying::new(&s.spacecraft.physical, ReferenceFrame::Lvlh).expect("valid");
    ClosedLoop::new(
        name,
        AttitudeModel::Physical(m),
        spec.sensed,
        spec.compensator.clone(),
        spec.feedback,
    )
    .expect("closes")
}

fn config(duration_s: f64, dt_s: f64, input: ReferenceInput, initial: InitialState) -> RunConfig {
    RunConfig {
        duration_s,
        dt_s,
        input,
        integrator: Integrator::Exact,
        initial,
        metrics_step_s: None,
    }
}

fn doublet(width_s: f64) -> ReferenceInput {
    ReferenceInput::Doublet {
        amplitude_v: 1.0,
        width_s,
    }
}

/// Every state of the dense per-sample path, and the metrics its samples give
/// (`AngleTracker::push`, one sample at a time: the path before the modal one).
fn dense_reference(
    cl: &ClosedLoop,
    orbit: &Orbit,
    cfg: &RunConfig,
) -> (Vec<Vec<f64>>, [AngleMetrics; 3]) {
    let mc = MetricsConfig::new(cfg.duration_s);
    let mut tr = [
        AngleTracker::new(mc),
        AngleTracker::new(mc),
        AngleTracker::new(mc),
    ];
    let mut z = Vec::new();
    simulate(cl, orbit, cfg, |s: &Sample<'_>| {
        z.push(s.z.to_vec());
        for (t, i) in tr.iter_mut().zip([PHI, THETA, PSI]) {
            t.push(s.t_s, s.z[i].to_degrees());
        }
    })
    .expect("runs");
    (z, tr.map(|t| t.finish()))
}

/// Every state row of the block path.
fn block_states(cl: &ClosedLoop, cfg: &RunConfig, modal: bool) -> (Vec<Vec<f64>>, Basis) {
    let n = cl.n_states();
    let n_samples = (cfg.duration_s / cfg.dt_s + 1e-9).floor() as u64 + 1;
    let z0 = match cfg.initial {
        InitialState::Equilibrium => cl.equilibrium().expect("regular"),
        _ => vec![0.0; n],
    };
    let rows: Vec<(usize, f64)> = (0..n).map(|i| (i, 1.0)).collect();
    let mut z = Vec::new();
    let (_, basis) = run_exact_blocks(
        cl,
        &z0,
        cfg.dt_s,
        n_samples,
        &cfg.input,
        &rows,
        modal,
        |b| {
            for i in 0..b.len {
                z.push(b.rows.iter().map(|r| r[i]).collect());
            }
        },
    )
    .expect("runs");
    (z, basis)
}

fn max_rel_diff(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    a.iter()
        .flatten()
        .zip(b.iter().flatten())
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

/// `a` and `b` agree to `tol` relative to `scale` (both `None` also agrees).
fn close(what: &str, a: Option<f64>, b: Option<f64>, scale: f64, tol: f64) {
    match (a, b) {
        (None, None) => {}
        (Some(x), Some(y)) => assert!(
            (x - y).abs() <= tol * scale.max(y.abs()),
            "{what}: {x:e} vs {y:e}"
        ),
        _ => panic!("{what}: {a:?} vs {b:?}"),
    }
}

fn metrics_agree(m: &AngleMetrics, r: &AngleMetrics, s: f64, what: &str) {
    // The tolerance of the exact runs' oracle test (python-control, 1e-9 of the largest
    // value, here the largest of the three angles `s`): the two paths differ by rounding
    // amplified by κ(T) ≤ 1e6 (≈ 2e-10).
    let tol = 1e-9;
    close(
        &format!("{what} peak"),
        Some(m.peak_deg),
        Some(r.peak_deg),
        s,
        tol,
    );
    close(
        &format!("{what} max"),
        Some(m.max_abs_deg),
        Some(r.max_abs_deg),
        s,
        tol,
    );
    close(
        &format!("{what} final"),
        Some(m.final_deg),
        Some(r.final_deg),
        s,
        tol,
    );
    close(
        &format!("{what} long-period min"),
        Some(m.long_period_min_deg),
        Some(r.long_period_min_deg),
        s,
        tol,
    );
    close(
        &format!("{what} long-period max"),
        Some(m.long_period_max_deg),
        Some(r.long_period_max_deg),
        s,
        tol,
    );
    // Times: to one sample (a turning point can move by rounding of a flat extremum).
    assert!(
        (m.peak_time_s - r.peak_time_s).abs() <= 0.011,
        "{what} peak time"
    );
    close(
        &format!("{what} damping 2 %"),
        m.damping_time_2pct_s,
        r.damping_time_2pct_s,
        1.0,
        1e-6,
    );
    assert_eq!(m.diverged, r.diverged, "{what} divergence");
}

fn check(cl: &ClosedLoop, orbit: &Orbit, cfg: &RunConfig) -> Basis {
    let (z_ref, m_ref) = dense_reference(cl, orbit, cfg);
    let (z_modal, basis) = block_states(cl, cfg, true);
    // States: the oracle test's 1e-9 of the largest state (module docs of lti's modal form:
    // the change of basis adds ≈ κ ε ≤ 2e-11).
    let d = max_rel_diff(&z_modal, &z_ref);
    assert!(d <= 1e-9, "{}: modal vs dense states {d:e}", cl.name());
    let (z_dense, dense) = block_states(cl, cfg, false);
    assert_eq!(dense, Basis::Dense);
    // The settled part by powers of Φ (closed_loop::powers docs): both paths accumulate
    // rounding of order N n ε over N steps of an n-state loop.
    let d = max_rel_diff(&z_dense, &z_ref);
    let bound = z_ref.len() as f64 * z_ref[0].len() as f64 * f64::EPSILON;
    eprintln!(
        "{}: dense blocks vs per-sample {d:e} (bound {bound:e})",
        cl.name()
    );
    assert!(
        d <= bound,
        "{}: dense blocks vs per-sample states {d:e} > {bound:e}",
        cl.name()
    );
    for modal in [true, false] {
        let (r, _) = run_exact_with_metrics(cl, orbit, cfg, None, &|_| {}, modal).expect("runs");
        let got = [&r.angles.phi, &r.angles.theta, &r.angles.psi];
        let s = m_ref.iter().fold(0.0f64, |a, m| a.max(m.max_abs_deg));
        for (j, name) in ["phi", "theta", "psi"].iter().enumerate() {
            let basis = if modal { "modal" } else { "dense" };
            metrics_agree(
                got[j],
                &m_ref[j],
                s,
                &format!("{} {name} ({basis})", cl.name()),
            );
        }
    }
    basis
}

#[test]
fn modal_path_matches_the_dense_path_on_the_paper_loops() {
    let orbit = Orbit::paper(0.0, 0.0).expect("valid");
    let cfg = config(600.0, 0.01, doublet(1.0), InitialState::Zero);
    let lateral = check(&paper_loop("lateral", &orbit), &orbit, &cfg);
    assert_eq!(
        lateral,
        Basis::Modal,
        "the lateral loop has a well-conditioned eigenbasis"
    );
    check(&paper_loop("directional", &orbit), &orbit, &cfg);
    // Off-grid doublet halves (split steps) on the lateral loop.
    let split = config(60.0, 0.01, doublet(0.015), InitialState::Zero);
    check(&paper_loop("lateral", &orbit), &orbit, &split);
}

#[test]
fn nearly_defective_and_defective_loops() {
    let orbit = Orbit::paper(0.0, 0.0).expect("valid");
    let cfg = config(600.0, 0.01, doublet(1.0), InitialState::Zero);
    // The longitudinal loop of Eq. 6 has the nearly double eigenvalue 0 of the undamped
    // roll–yaw integrators: one 2×2 block spans their plane.
    let basis = check(&paper_loop("longitudinal", &orbit), &orbit, &cfg);
    assert_eq!(basis, Basis::Modal);
    // A compensator with a triple pole at −1 and a tiny gain (1e-9 of the paper's): its
    // companion realisation is a 3×3 Jordan block, barely perturbed by the loop. No basis of
    // 1×1 and 2×2 blocks: the dense recurrence, with the same results.
    let s = Scenario::paper_default();
    let spec = s.loops.get("lateral").expect("paper loop");
    let m = model::timevarying::PaperTimeVarying::new(
        &s.spacecraft.paper_elements,
        orbit.mean_motion_rad_s(),
        orbit.mu_km3_s2(),
    )
    .expect("valid");
    let cl = ClosedLoop::new(
        "lateral",
        AttitudeModel::Paper(m),
        spec.sensed,
        design::Compensator::real(1.5e-3, &[-4.1], &[-1.0, -1.0, -1.0]).expect("valid"),
        spec.feedback,
    )
    .expect("closes");
    assert_eq!(check(&cl, &orbit, &cfg), Basis::Dense);
}

#[test]
fn modal_path_matches_with_a_bias_state_and_a_sampled_input() {
    // The physical model's roll bias (an augmented constant state) from its equilibrium, and
    // a piecewise-linear input (first-order hold).
    let orbit = Orbit::paper(0.0, 0.0).expect("valid");
    let input = ReferenceInput::Samples {
        points: vec![(0.0, 0.0), (0.5, 1.0), (1.5, -1.0), (2.0, 0.0)],
    };
    for name in ["lateral", "longitudinal", "directional"] {
        let cfg = config(300.0, 0.01, input.clone(), InitialState::Equilibrium);
        // The bias state keeps the dense recurrence (closed_loop::modal docs).
        assert_eq!(check(&physical_loop(name), &orbit, &cfg), Basis::Dense);
    }
    // The sampled input (first-order hold) on the paper's lateral loop, in the modal basis.
    let cfg = config(300.0, 0.01, input, InitialState::Zero);
    assert_eq!(
        check(&paper_loop("lateral", &orbit), &orbit, &cfg),
        Basis::Modal
    );
}

#[test]
fn the_dense_block_path_stops_where_the_per_sample_path_does() {
    // The paper's r-loop keeps the unstable real pole +4.8828e-4 1/s (docs/physics.md §5.6):
    // its doublet response overflows f64 after ~1.5e6 s (tests/non_finite.rs). The chunked
    // settled part (closed_loop::powers) must end at the same first non-finite sample as
    // the per-sample recurrence, having emitted the samples before it.
    let orbit = Orbit::paper(0.0, 0.0).expect("valid");
    let cl = paper_loop("directional", &orbit);
    let (dt_s, n_samples) = (100.0, 25_000u64);
    let z0 = vec![0.0; cl.n_states()];
    let input = doublet(100.0);
    let reference =
        sim::closed_loop::exact::run_exact(&cl, &z0, dt_s, n_samples, &input, |_, _, _, _| {
            std::ops::ControlFlow::Continue(())
        })
        .expect("runs");
    let stop = reference.non_finite_at_s.expect("overflows within the run");
    let mut emitted = 0u64;
    let (stats, basis) = run_exact_blocks(
        &cl,
        &z0,
        dt_s,
        n_samples,
        &input,
        &[(PHI, 1.0), (THETA, 1.0), (PSI, 1.0)],
        false,
        |b| {
            assert_eq!(b.k0, emitted, "consecutive blocks");
            assert!(
                b.rows
                    .iter()
                    .all(|r| r[..b.len].iter().all(|v| v.is_finite()))
            );
            emitted += b.len as u64;
        },
    )
    .expect("runs");
    assert_eq!(basis, Basis::Dense);
    assert_eq!(stats.non_finite_at_s, Some(stop));
    assert_eq!(
        emitted as f64 * dt_s,
        stop,
        "every sample before the first non-finite one"
    );
}
