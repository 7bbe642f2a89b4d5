//! Part 3's orbit check: the re-tuned loops flown in the paper's evaluation orbit (e = 0.2,
//! i = 30°, spin axis parallel to the pole: equatorially referenced stability axes) for ten
//! orbits (quick: one, output every 5 s instead of 2 s), on the consistent linear time-varying
//! model (`sim::closed_loop`) and on the nonlinear model (`sim::nonlinear`: quaternion
//! attitude, rotor rate, full gravity gradient of the Kepler orbit; DOP853 at rtol 1e-12,
//! atol 1e-14), both from the linear closed loop's equilibrium (which balances the roll torque
//! bias), no reference input.
//!
//! The pointing errors are roll (N–S) and pitch (E–W) against the paper's 0.047° budget; yaw is
//! rotation about the boresight and not a pointing error (physics.md §4.11).

use crate::corrected::TunedLoop;
use crate::runs::{record_angles, scenario_orbit};
use crate::{AuditError, AuditOptions};
use model::nonlinear::{EulerSequence, NonlinearModel, ReferenceFrame};
use model::states::{CONSISTENT_STATES, PHI, PSI, THETA};
use model::timevarying::PhysicalTimeVarying;
use rayon::prelude::*;
use scenario::ReferenceInput;
use scenario::Scenario;
use sim::closed_loop::{AttitudeModel, ClosedLoop, InitialState, Integrator, RunConfig, RunInfo};
use sim::metrics::{AngleMetrics, Pointing};
use sim::nonlinear::report::run_nonlinear_report;
use sim::nonlinear::{NonlinearIntegrator, NonlinearRun, NonlinearSetup};

/// The evaluation orbit's eccentricity (the paper's Section 6).
pub const EVALUATION_E: f64 = 0.2;
/// The evaluation orbit's inclination, deg.
pub const EVALUATION_I_DEG: f64 = 30.0;

/// One re-tuned loop flown on both models.
#[derive(Debug, Clone)]
pub struct Flight {
    /// The loop's name.
    pub name: String,
    /// Output times of the linear run, s.
    pub t_s: Vec<f64>,
    /// φ, θ, ψ of the linear time-varying run, deg.
    pub linear_deg: [Vec<f64>; 3],
    /// φ, θ, ψ of the nonlinear run, deg.
    pub nonlinear_deg: [Vec<f64>; 3],
    /// Metrics of the linear run's φ, θ, ψ.
    pub linear: [AngleMetrics; 3],
    /// Metrics of the nonlinear run's φ, θ, ψ.
    pub nonlinear: [AngleMetrics; 3],
    /// Largest nutation angle of the nonlinear run, deg.
    pub nonlinear_nutation_max_deg: f64,
    /// What the linear simulator used.
    pub linear_info: RunInfo,
}

impl Flight {
    /// Whether the nonlinear run stays bounded and keeps roll and pitch within the budget
    /// after the transient.
    pub fn nonlinear_within_budget(&self) -> bool {
        !self.nonlinear.iter().any(|m| m.diverged)
            && Pointing::from_metrics(&self.nonlinear[0], &self.nonlinear[1])
                .within_budget_after_transient
    }
}

/// The flights of the re-tuned loops.
#[derive(Debug, Clone)]
pub struct Flights {
    /// Duration, s.
    pub duration_s: f64,
    /// Output step, s.
    pub dt_s: f64,
    /// One per tuned loop.
    pub flights: Vec<Flight>,
}

/// Flies every tuned loop (in parallel).
pub fn fly_all(
    sc: &Scenario,
    tuned: &[TunedLoop],
    options: &AuditOptions,
) -> Result<Flights, AuditError> {
    let duration_s = if options.quick {
        sc.orbit.period_s
    } else {
        10.0 * sc.orbit.period_s
    };
    let dt_s = if options.quick { 5.0 } else { 2.0 };
    let flights = tuned
        .par_iter()
        .map(|t| fly(sc, t, duration_s, dt_s))
        .collect::<Result<_, _>>()?;
    Ok(Flights {
        duration_s,
        dt_s,
        flights,
    })
}

fn fly(sc: &Scenario, t: &TunedLoop, duration_s: f64, dt_s: f64) -> Result<Flight, AuditError> {
    let name = t.paper.name().to_string();
    let sim_err = |what: &str| AuditError::sim(format!("{name}: {what}"));
    let orbit = scenario_orbit(sc, EVALUATION_E, EVALUATION_I_DEG, "evaluation orbit")?;
    let params = &sc.spacecraft.physical;
    let model = AttitudeModel::Physical(
        PhysicalTimeVarying::new(params, ReferenceFrame::Equatorial)
            .map_err(AuditError::model("consistent time-varying model"))?,
    );
    let comp = t.tuned.evaluation.compensator.clone();
    let cl = ClosedLoop::new(
        &name,
        model,
        t.paper.sensed(),
        comp.clone(),
        t.paper.feedback(),
    )
    .map_err(sim_err("linear closed loop"))?;
    let cfg = RunConfig {
        duration_s,
        dt_s,
        input: ReferenceInput::None,
        integrator: Integrator::Auto,
        initial: InitialState::Equilibrium,
    };
    let rec = record_angles(&cl, &orbit, &cfg).map_err(sim_err("linear run"))?;
    let setup = NonlinearSetup {
        model: NonlinearModel::from_params(params).map_err(AuditError::model("nonlinear model"))?,
        orbit,
        frame: ReferenceFrame::Equatorial,
        sequence: EulerSequence::Euler321,
    };
    let z0 = cl.equilibrium().unwrap_or_default();
    let mut x0 = model::consistent::ConsistentVector::zeros();
    for (k, v) in z0.iter().take(CONSISTENT_STATES).enumerate() {
        x0[k] = *v;
    }
    let xc0 = z0.get(CONSISTENT_STATES..).unwrap_or(&[]);
    let lp = t.paper.with_compensator(comp);
    let run = NonlinearRun {
        duration_s,
        integrator: NonlinearIntegrator::default(),
        output_step_s: dt_s,
    };
    let (nl, traj) = run_nonlinear_report(&setup, Some(&lp), &ReferenceInput::None, &x0, xc0, &run)
        .map_err(sim_err("nonlinear run"))?;
    let nonlinear_deg =
        [PHI, THETA, PSI].map(|i| traj.states.iter().map(|s| s[i].to_degrees()).collect());
    Ok(Flight {
        name,
        t_s: rec.t_s,
        linear_deg: rec.angles_deg,
        nonlinear_deg,
        linear: rec.metrics,
        nonlinear: [nl.angles.phi, nl.angles.theta, nl.angles.psi],
        nonlinear_nutation_max_deg: nl.nutation_angle_max_deg,
        linear_info: rec.info,
    })
}
