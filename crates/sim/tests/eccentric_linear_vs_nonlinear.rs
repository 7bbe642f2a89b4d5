//! The physically consistent linear time-varying model against the nonlinear model in eccentric
//! orbits (issue 4 item 2, issue 5 item 3).
//!
//! Setup: the paper's longitudinal (θ) loop and 1 V doublet, from the circular closed-loop
//! equilibrium (the roll offset φ_eq ≈ −6e-5 rad that balances the roll torque bias), 3-2-1
//! angles, LVLH frame (i = 0) and equatorial frame (i = 30°). The linear runs are the simulator's
//! ([`sim::closed_loop::simulate`], DOP853) on [`PhysicalTimeVarying`] linearised about the
//! frame-following reference ([`Linearisation::FrameFollowing`], the default) and, for the
//! record, about the circular nominal ([`Linearisation::CircularNominal`], the model before the
//! correction); the nonlinear run is [`simulate_nonlinear_from`] with the same loop (DOP853 at
//! rtol 1e-12).
//!
//! Measure: the long-period roll and yaw, φ − φ_eq and ψ sampled every 10 s (the nutation is
//! ~1e-9 rad here, far below them): the largest |linear − nonlinear| over the run relative to the
//! nonlinear model's largest excursion, and the final values. Measured (frame-following, relative
//! gap of (φ, ψ)):
//! ```text
//! LVLH e 0.01, 1 orbit   9.3e-5, 2.8e-4   (circular nominal: 0.065, 0.15; final ψ 3.64× too big)
//! LVLH e 0.01, 10 orbits 9.3e-5, 2.8e-4   (0.83, 1.54)
//! LVLH e 0.2, 1 orbit    2.7e-4, 1.2e-4   (3.2, 2.0)
//! LVLH e 0.2, 10 orbits  1.8e-5, 1.3e-5   (2.6, 2.8)
//! equatorial i 30°, e 0.01 / 0.2, 1 and 10 orbits: ≤ 2.9e-4   (0.12 … 5.3)
//! ```
//! The remaining gap is not eccentricity's: in absolute terms it is (2.1e-9, 3.5e-9) rad in a
//! circular orbit, (2.1e-9, 3.4e-9) at e = 0.01 and (2.6e-9, 1.9e-9) at e = 0.2 after one orbit,
//! and it does not grow over ten orbits (the circular-nominal model's gap: 1.4e-6 / 1.9e-6 rad at
//! e = 0.01 and 3.0e-5 / 3.2e-5 rad at e = 0.2). It is the circular model's own second-order
//! error, O(φ_eq²) ≈ 3.6e-9 rad: the linear equilibrium the runs start from differs from the
//! nonlinear one at that order, so the nonlinear run carries an undamped orbital roll–yaw
//! oscillation of that size (it is independent of the doublet's amplitude and of starting on the
//! frame-following reference, both checked). Including φ_eq in the reference would remove it.
//!
//! Scope: the frame-following reference assumes the θ loop holds the pitch. With the pitch free
//! (open loop, or the paper's p loop alone) the platform keeps roughly its inertial pitch rate,
//! θ follows ∫δn (max 0.031 rad at e = 0.01, 0.75 rad at e = 0.2 over one orbit, measured on the
//! nonlinear model), and neither linearisation about θ = 0 holds: open loop at e = 0.01 the
//! relative (φ, ψ) gap is (0.32, 0.46) frame-following against (0.32, 0.21) circular nominal
//! (0.005 in a circular orbit). Such runs would need a reference with θ_ref(t), which depends on
//! the loop and is not a function of the orbit rates the time-varying models see. (The r loop
//! alone diverges in pitch even in a circular orbit.)

use model::PhysicalParams;
use model::nonlinear::{EulerSequence, NonlinearModel, ReferenceFrame};
use model::timevarying::{Linearisation, PhysicalTimeVarying};
use nalgebra::SVector;
use orbit::Orbit;
use scenario::ReferenceInput;
use scenario::Scenario;
use sim::closed_loop::{AttitudeModel, ClosedLoop, InitialState, Integrator, RunConfig, simulate};
use sim::nonlinear::{NonlinearIntegrator, NonlinearRun, NonlinearSetup, simulate_nonlinear_from};

/// Output step, s: 720 samples per orbit resolve the orbital-period motion.
const DT_S: f64 = 10.0;

/// Sampled (φ, ψ), rad.
type Angles = Vec<[f64; 2]>;

fn input() -> ReferenceInput {
    ReferenceInput::Doublet {
        amplitude_v: 1.0,
        width_s: 1.0,
    }
}

fn params() -> PhysicalParams {
    Scenario::paper_default().spacecraft.physical
}

fn closed_loop(p: &PhysicalParams, frame: ReferenceFrame, lin: Linearisation) -> ClosedLoop {
    let sc = Scenario::paper_default();
    let spec = sc.loops.get("longitudinal").expect("paper loop");
    let tv = PhysicalTimeVarying::with_linearisation(p, frame, lin).expect("n0 > 0");
    ClosedLoop::new(
        "longitudinal",
        AttitudeModel::Physical(tv),
        spec.sensed,
        spec.compensator.clone(),
        spec.feedback,
    )
    .expect("closes")
}

fn linear_run(cl: &ClosedLoop, orbit: &Orbit, duration_s: f64) -> Angles {
    let cfg = RunConfig {
        duration_s,
        dt_s: DT_S,
        input: input(),
        // rtol 1e-12 (the nonlinear run's): the integration error is ~1e-10 of the excursions,
        // far below the model differences measured here.
        integrator: Integrator::Dop853 {
            rtol: 1e-12,
            atol: 1e-16,
        },
        initial: InitialState::Equilibrium,
        metrics_step_s: None,
    };
    let mut out = Vec::new();
    let info = simulate(cl, orbit, &cfg, |s| out.push([s.z[3], s.z[5]])).expect("runs");
    assert!(info.failure.is_none(), "{:?}", info.failure);
    out
}

struct Runs {
    nonlinear: Angles,
    reference: Angles,
    nominal: Angles,
    phi_eq: f64,
}

fn runs(e: f64, incl_deg: f64, frame: ReferenceFrame, orbits: f64) -> Runs {
    let p = params();
    let orbit = Orbit::paper(e, incl_deg.to_radians()).expect("paper orbit");
    let duration_s = orbits * orbit.period_s();
    let cl = closed_loop(&p, frame, Linearisation::FrameFollowing);
    let reference = linear_run(&cl, &orbit, duration_s);
    let nominal = linear_run(
        &closed_loop(&p, frame, Linearisation::CircularNominal),
        &orbit,
        duration_s,
    );
    // Both linearisations share the circular nominal, hence the initial equilibrium.
    let z0 = cl.equilibrium().expect("regular closed loop");
    let setup = NonlinearSetup {
        model: NonlinearModel::from_params(&p).expect("k > 0"),
        orbit,
        frame: match frame {
            ReferenceFrame::Lvlh => ReferenceFrame::Lvlh,
            ReferenceFrame::Equatorial => ReferenceFrame::Equatorial,
        },
        sequence: EulerSequence::Euler321,
    };
    let lp = Scenario::paper_default()
        .loop_named("longitudinal")
        .expect("paper loop");
    let x0 = SVector::<f64, 7>::from_column_slice(&z0[..7]);
    let run = NonlinearRun {
        duration_s,
        integrator: NonlinearIntegrator::default(),
        output_step_s: DT_S,
    };
    let inp = input();
    let nl = simulate_nonlinear_from(
        &setup,
        Some(&lp),
        move |t| inp.value_at(t),
        &x0,
        &z0[7..],
        &run,
    )
    .expect("runs");
    Runs {
        nonlinear: nl.states.iter().map(|s| [s[3], s[5]]).collect(),
        reference,
        nominal,
        phi_eq: z0[3],
    }
}

/// Largest |linear − nonlinear| of (φ, ψ) over the run, rad.
fn abs_gap(r: &Runs, linear: &Angles) -> [f64; 2] {
    let mut diff = [0.0f64; 2];
    for (a, b) in r.nonlinear.iter().zip(linear) {
        for k in 0..2 {
            diff[k] = diff[k].max((a[k] - b[k]).abs());
        }
    }
    diff
}

/// Largest |linear − nonlinear| of (φ, ψ) over the run, relative to the nonlinear model's
/// largest |φ − φ_eq| and |ψ|.
fn gap(r: &Runs, linear: &Angles) -> [f64; 2] {
    assert_eq!(r.nonlinear.len(), linear.len(), "same sample grid");
    let mut diff = [0.0f64; 2];
    let mut scale = [0.0f64; 2];
    for (a, b) in r.nonlinear.iter().zip(linear) {
        let dev = [a[0] - r.phi_eq, a[1]];
        for k in 0..2 {
            diff[k] = diff[k].max((a[k] - b[k]).abs());
            scale[k] = scale[k].max(dev[k].abs());
        }
    }
    [diff[0] / scale[0], diff[1] / scale[1]]
}

/// Runs a case, prints the numbers, and checks the frame-following model's gap against `tol`
/// (both angles). Returns (frame-following gap, circular-nominal gap, final ψ of nonlinear,
/// frame-following, circular-nominal).
fn check(e: f64, incl_deg: f64, frame: ReferenceFrame, orbits: f64, tol: f64) -> [f64; 7] {
    let r = runs(e, incl_deg, frame, orbits);
    let (g_ref, g_nom) = (gap(&r, &r.reference), gap(&r, &r.nominal));
    let last = |v: &Angles| v.last().expect("samples")[1];
    let finals = [last(&r.nonlinear), last(&r.reference), last(&r.nominal)];
    eprintln!(
        "{frame:?} e {e} i {incl_deg} {orbits} orbits: gap (phi, psi) frame-following \
         {:.2e}, {:.2e}, circular nominal {:.2e}, {:.2e}; final psi nonlinear {:.4e}, \
         frame-following {:.4e}, circular nominal {:.4e} rad",
        g_ref[0], g_ref[1], g_nom[0], g_nom[1], finals[0], finals[1], finals[2]
    );
    assert!(g_ref[0] < tol && g_ref[1] < tol, "{g_ref:?}");
    [
        g_ref[0], g_ref[1], g_nom[0], g_nom[1], finals[0], finals[1], finals[2],
    ]
}

// Tolerance: 1e-3 of the excursion, 3× the largest gap measured (module docs), well below the
// circular-nominal model's 6e-2 … 3.

#[test]
fn lvlh_e001_one_orbit() {
    let g = check(0.01, 0.0, ReferenceFrame::Lvlh, 1.0, 1e-3);
    // Before the correction the yaw after one orbit was 3.6× the nonlinear one (the CLI's
    // `simulate --model nonlinear` gap); now the final yaw agrees to 1e-4 of itself.
    assert!(g[6] / g[4] > 3.0, "{g:?}");
    assert!((g[5] / g[4] - 1.0).abs() < 1e-3, "{g:?}");
    // And the circular-nominal gap is > 100× the frame-following one.
    assert!(g[3] > 100.0 * g[1], "{g:?}");
}

#[test]
fn remaining_gap_is_the_circular_orbits_own() {
    // Absolute gap of the frame-following model at e = 0.2 against the same measure in a
    // circular orbit (where both linearisations coincide): within 2× (measured 0.55 – 1.2×),
    // while the circular-nominal model's is > 1000× (measured 9000×).
    let circ = runs(0.0, 0.0, ReferenceFrame::Lvlh, 1.0);
    let ecc = runs(0.2, 0.0, ReferenceFrame::Lvlh, 1.0);
    let floor = abs_gap(&circ, &circ.reference);
    let (g_ref, g_nom) = (abs_gap(&ecc, &ecc.reference), abs_gap(&ecc, &ecc.nominal));
    eprintln!("absolute gap (phi, psi): circular {floor:?}, e 0.2 {g_ref:?}, nominal {g_nom:?}");
    for k in 0..2 {
        assert!(g_ref[k] < 2.0 * floor[k], "{k}: {g_ref:?} vs {floor:?}");
        assert!(g_nom[k] > 1e3 * floor[k], "{k}: {g_nom:?} vs {floor:?}");
    }
}

#[test]
fn lvlh_e001_ten_orbits() {
    check(0.01, 0.0, ReferenceFrame::Lvlh, 10.0, 1e-3);
}

#[test]
fn lvlh_e02_one_and_ten_orbits() {
    let g = check(0.2, 0.0, ReferenceFrame::Lvlh, 1.0, 1e-3);
    assert!(g[2] > 1.0 && g[3] > 1.0, "{g:?}");
    check(0.2, 0.0, ReferenceFrame::Lvlh, 10.0, 1e-3);
}

#[test]
fn equatorial_e001_and_e02() {
    for e in [0.01, 0.2] {
        for orbits in [1.0, 10.0] {
            check(e, 30.0, ReferenceFrame::Equatorial, orbits, 1e-3);
        }
    }
}
