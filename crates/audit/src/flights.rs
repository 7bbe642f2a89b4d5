//! Part 3's orbit check: the re-tuned loops flown in the paper's evaluation orbit (e = 0.2,
//! i = 30°, spin axis parallel to the pole: equatorially referenced stability axes) for ten
//! orbits (quick: one, output every 5 s instead of 2 s), on the consistent linear time-varying
//! model (`sim::closed_loop`) and on the nonlinear model (`sim::nonlinear`: quaternion
//! attitude, rotor rate, full gravity gradient of the Kepler orbit; DOP853 at rtol 1e-12,
//! atol 1e-14), both from the linear closed loop's equilibrium (which balances the roll torque
//! bias), no reference input.
//!
//! The pointing errors are roll (N–S) and pitch (E–W) against the paper's 0.047° budget; yaw is
//! rotation about the boresight and not a pointing error (docs/physics.md §4.11).

use crate::corrected::TunedLoop;
use crate::{AuditError, AuditOptions};
use model::{ModelId, ReferenceFrame};
use rayon::prelude::*;
use scenario::{InputChoice, InputKind, LoopId, Scenario};
use sim::closed_loop::RunInfo;
use sim::metrics::{AngleMetrics, POINTING_BUDGET_DEG, Pointing};
use sim::trend::BudgetTrend;
use sim::{InitialKind, Overrides, Span, Study};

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
    /// The trends of the nonlinear run's roll (N–S) and pitch (E–W) envelopes after the
    /// transient, against the pointing budget ([`sim::trend`]).
    pub fn trends(&self) -> [BudgetTrend; 2] {
        trends(&self.t_s, &self.nonlinear_deg, &self.nonlinear)
    }

    /// The same trends of the linear time-varying run.
    pub fn linear_trends(&self) -> [BudgetTrend; 2] {
        trends(&self.t_s, &self.linear_deg, &self.linear)
    }

    /// Whether the nonlinear run stays bounded and keeps roll and pitch within the budget
    /// after the transient.
    pub fn nonlinear_within_budget(&self) -> bool {
        !self.nonlinear.iter().any(|m| m.diverged)
            && Pointing::from_metrics(&self.nonlinear[0], &self.nonlinear[1])
                .within_budget_after_transient
    }
}

fn trends(t_s: &[f64], angles_deg: &[Vec<f64>; 3], m: &[AngleMetrics; 3]) -> [BudgetTrend; 2] {
    [0, 1].map(|j| {
        let y = &angles_deg[j];
        let t = &t_s[..y.len().min(t_s.len())];
        BudgetTrend::of(
            t,
            y,
            m[j].transient_end_s.unwrap_or(0.0),
            POINTING_BUDGET_DEG,
        )
    })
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
    let loop_id =
        LoopId::parse(&name).ok_or_else(|| AuditError::MissingLoop { name: name.clone() })?;
    // The nonlinear study runs the same loop on the physical model beside it (its linear twin),
    // both from that twin's closed-loop equilibrium.
    let overrides = Overrides {
        e: Some(EVALUATION_E),
        i_deg: Some(EVALUATION_I_DEG),
        span: Some(Span::Seconds(duration_s)),
        dt_s: Some(dt_s),
        input: Some(InputChoice::Kind(InputKind::None)),
        model: Some(ModelId::Nonlinear),
        frame: Some(ReferenceFrame::Equatorial),
        initial: Some(InitialKind::Equilibrium),
        compensator: Some(t.tuned.evaluation.compensator.clone()),
        ..Overrides::default()
    };
    let recorded = Study::new(sc, loop_id, &overrides)
        .and_then(|study| study.record())
        .map_err(AuditError::sim(format!("{name}: flight")))?;
    let rec = recorded.linear;
    let (nl, nonlinear_deg) = recorded
        .nonlinear
        .expect("a nonlinear study records its nonlinear run");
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
