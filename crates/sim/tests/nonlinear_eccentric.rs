//! A finding of the nonlinear validation: in an eccentric orbit the linear models about the
//! nominal miss a kinematic product that is first order in e.
//!
//! With the θ loop holding the body on the LVLH axes the platform's pitch rate follows the frame,
//! q = ω_y − n0 = −δn = 2e n0 cos M + O(e²), while the roll sits at the offset φ_eq ≈ −6e-5 rad
//! that balances the roll torque bias (zeroth order in e). The exact 3-2-1 kinematics give
//! ψ̇ ≈ r + (n0 + q) φ; the linear models keep ψ̇ = r + n0 φ, dropping q·φ_eq — a forcing of
//! order e at the orbit frequency, which drives the undamped orbital roll–yaw mode (±i n0) at
//! resonance. Over one orbit at e = 0.01 the linear time-varying model's yaw is 4.6× the
//! nonlinear one; adding q·φ to ψ̇ removes 93 % of the gap. A linear model for eccentric orbits
//! should be linearised about the trimmed equilibrium (φ_eq ≠ 0), not the nominal.

use design::{Compensator, Loop, SensedState};
use lti::FeedbackSign;
use model::nonlinear::{EulerSequence, NonlinearModel, StabilityFrame};
use model::{ConsistentModel, dimensional_example};
use nalgebra::SVector;
use orbit::{Orbit, Propagator};
use sim::integrate::{AdaptiveConfig, AdaptiveRk, DOP853, OdeSystem, Output};
use sim::nonlinear::{NonlinearIntegrator, NonlinearRun, NonlinearSetup, simulate_nonlinear};

/// Gain, zero and pole of the paper's θ loop (Eq. 5), negative feedback.
const K: f64 = -29800.0;
const ZERO: f64 = -0.498;
const POLE: f64 = -1.0;

fn doublet(t: f64) -> f64 {
    if t < 1.0 {
        1.0
    } else if t < 2.0 {
        -1.0
    } else {
        0.0
    }
}

/// The consistent model with its orbit-varying coefficients A(w2, ν̇), bias(w2) and the δn input,
/// closed by the θ loop (realisation in `rhs`); optionally with the kinematic product q·φ in ψ̇.
struct TimeVaryingLinear {
    model: ConsistentModel,
    orbit: Propagator,
    bilinear: bool,
}

impl OdeSystem for TimeVaryingLinear {
    fn dim(&self) -> usize {
        8
    }
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        let r = self.orbit.rates_at(t);
        let a = self.model.a(r.w2_rad2_s2, r.nu_dot_rad_s);
        let b = self.model.b();
        let state = SVector::<f64, 7>::from_column_slice(&x[..7]);
        // C(s) = K (s − z)/(s − p) = K + K (p − z)/(s − p): x_c' = p x_c + θ,
        // u_c = K (p − z) x_c + K θ; negative feedback δe = δe_ref − u_c.
        let theta = x[4];
        let uc = K * (POLE - ZERO) * x[7] + K * theta;
        let de = doublet(t) - uc;
        let d = a * state
            + self.model.bias(r.w2_rad2_s2)
            + b.column(0) * de
            + b.column(1) * r.delta_n_rad_s;
        dx[..7].copy_from_slice(d.as_slice());
        dx[7] = POLE * x[7] + theta;
        if self.bilinear {
            dx[5] += x[1] * x[3];
        }
    }
}

fn final_angles_deg(p: &model::PhysicalParams, orbit: Orbit, bilinear: bool) -> (f64, f64) {
    let mut sys = TimeVaryingLinear {
        model: ConsistentModel::new(p),
        orbit: Propagator::new(orbit),
        bilinear,
    };
    let mut x = vec![0.0; 8];
    AdaptiveRk::new(DOP853, 8, AdaptiveConfig::new(1e-12, 1e-16))
        .expect("valid tolerances")
        .integrate(
            &mut sys,
            0.0,
            &mut x,
            orbit.period_s(),
            Output::Ends,
            |_, _| {},
        )
        .expect("integrates");
    (x[3].to_degrees(), x[5].to_degrees())
}

#[test]
fn eccentric_orbit_long_period_yaw_needs_the_q_phi_kinematic_term() {
    let p = dimensional_example().expect("identifies");
    let orbit = Orbit::paper(0.01, 0.0).expect("paper orbit");
    let setup = NonlinearSetup {
        model: NonlinearModel::from_params(&p).expect("k > 0"),
        orbit,
        frame: StabilityFrame::Lvlh,
        sequence: EulerSequence::Euler321,
    };
    let plant = ConsistentModel::new(&p)
        .circular_state_space()
        .expect("finite");
    let lp = Loop::new(
        "longitudinal",
        "consistent",
        plant,
        SensedState::Theta,
        Compensator::real(K, &[ZERO], &[POLE]).expect("valid"),
        FeedbackSign::Negative,
    )
    .expect("valid loop");
    let run = NonlinearRun {
        duration_s: orbit.period_s(),
        // Converged: rtol 1e-12, 1e-13 and 1e-14 give ψ(7220 s) = 3.17039e-5° to 6 digits.
        integrator: NonlinearIntegrator::default(),
        output_step_s: 10.0,
    };
    let nl = simulate_nonlinear(&setup, Some(&lp), doublet, &SVector::zeros(), &run).expect("runs");
    let last = nl.states.last().expect("samples");
    let (phi_nl, psi_nl) = (last[3].to_degrees(), last[5].to_degrees());
    let (phi_lin, psi_lin) = final_angles_deg(&p, orbit, false);
    let (phi_bi, psi_bi) = final_angles_deg(&p, orbit, true);
    // Without the product the linear yaw after one orbit is 4.6× the nonlinear one
    // (1.469e-4° against 3.170e-5°); the product removes 93 % of the gap (4.02e-5°). The rest
    // comes from the smaller products along the trajectory (q² in the roll bias, ψ̇ θ in φ̇, …).
    assert!(
        psi_lin.abs() > 3.0 * psi_nl.abs(),
        "{psi_lin:e} vs {psi_nl:e}"
    );
    assert!(
        (psi_bi - psi_nl).abs() < 0.1 * (psi_lin - psi_nl).abs(),
        "{psi_bi:e} vs {psi_nl:e} (without the product {psi_lin:e})"
    );
    // Roll, dominated by the bias offset, agrees to 3 % either way.
    assert!(
        (phi_bi / phi_nl - 1.0).abs() < 3e-2,
        "{phi_bi:e} vs {phi_nl:e}"
    );
    assert!(
        (phi_lin / phi_nl - 1.0).abs() < 3e-2,
        "{phi_lin:e} vs {phi_nl:e}"
    );
}
