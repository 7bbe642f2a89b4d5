//! The nonlinear closed loop as an ODE system: nonlinear plant, analytic Kepler orbit and a
//! realised compensator feeding δe from the sensed state.
//!
//! State: [q0 q1 q2 q3 ω_x ω_y ω_z Ω | x_C] ([`dualspin::nonlinear::model`] for the first
//! eight). The orbit is propagated analytically (warm-started Kepler solve,
//! [`orbit::Propagator`]); the last orbit sample is cached, so RK4's two mid-step stages and the
//! shared step ends cost one solve each.
//!
//! Sensed values follow the linear models' state ([`dualspin::states`]): p = ω_x, q = ω_y − n0,
//! r = ω_z, and (φ, θ, ψ) the Euler angles of the body relative to the stability frame.

use super::controller::RealisedCompensator;
use crate::integrate::OdeSystem;
use design::SensedState;
use dualspin::nonlinear::model::RATE;
use dualspin::nonlinear::{
    EulerSequence, NONLINEAR_STATES, NonlinearModel, NonlinearState, OrbitSample, StabilityFrame,
};
use orbit::{Orbit, Propagator};

/// What the nonlinear closed loop is made of, apart from the loop.
#[derive(Debug, Clone, PartialEq)]
pub struct NonlinearSetup {
    /// The plant.
    pub model: NonlinearModel,
    /// The orbit (its epoch is t = 0).
    pub orbit: Orbit,
    /// The stability frame the angles are measured from.
    pub frame: StabilityFrame,
    /// The Euler sequence of the angles.
    pub sequence: EulerSequence,
}

/// An orbit evaluator with a one-entry cache.
#[derive(Debug, Clone)]
pub struct OrbitCache {
    propagator: Propagator,
    frame: StabilityFrame,
    t_s: f64,
    sample: OrbitSample,
}

impl OrbitCache {
    /// A cache for `orbit` in `frame`.
    pub fn new(orbit: Orbit, frame: StabilityFrame) -> Self {
        let mut propagator = Propagator::new(orbit);
        let sample = OrbitSample::new(&propagator.state_at(0.0), frame);
        Self {
            propagator,
            frame,
            t_s: 0.0,
            sample,
        }
    }

    /// The sample at `t_s`.
    #[inline]
    pub fn at(&mut self, t_s: f64) -> &OrbitSample {
        if t_s != self.t_s {
            self.sample = OrbitSample::new(&self.propagator.state_at(t_s), self.frame);
            self.t_s = t_s;
        }
        &self.sample
    }
}

/// The sensed value of `which` at plant state `x` (module docs).
#[inline]
pub fn sensed_value(
    which: SensedState,
    model: &NonlinearModel,
    x: &NonlinearState,
    orbit: &OrbitSample,
    seq: EulerSequence,
) -> f64 {
    match which {
        SensedState::P => x[RATE],
        SensedState::Q => x[RATE + 1] - model.params().mean_motion_rad_s(),
        SensedState::R => x[RATE + 2],
        SensedState::Phi => NonlinearModel::euler_angles_rad(x, orbit, seq)[0],
        SensedState::Theta => NonlinearModel::euler_angles_rad(x, orbit, seq)[1],
        SensedState::Psi => NonlinearModel::euler_angles_rad(x, orbit, seq)[2],
    }
}

/// The nonlinear closed loop, generic over the reference input δe_ref(t) (V).
#[derive(Debug, Clone)]
pub struct NonlinearClosedLoop<F> {
    model: NonlinearModel,
    sequence: EulerSequence,
    orbit: OrbitCache,
    controller: Option<RealisedCompensator>,
    reference: F,
}

impl<F: Fn(f64) -> f64> NonlinearClosedLoop<F> {
    /// The closed loop of `setup` with `controller` (`None`: open loop, δe = δe_ref) and
    /// reference `reference`.
    pub fn new(
        setup: &NonlinearSetup,
        controller: Option<RealisedCompensator>,
        reference: F,
    ) -> Self {
        Self {
            model: setup.model.clone(),
            sequence: setup.sequence,
            orbit: OrbitCache::new(setup.orbit, setup.frame),
            controller,
            reference,
        }
    }

    /// Number of compensator states.
    pub fn compensator_order(&self) -> usize {
        self.controller
            .as_ref()
            .map_or(0, RealisedCompensator::order)
    }

    /// δe (V) at time `t_s` and closed-loop state `x`.
    pub fn delta_e_v(&mut self, t_s: f64, x: &[f64]) -> f64 {
        let plant = plant_state(x);
        let orbit = *self.orbit.at(t_s);
        self.delta_e_at(t_s, &plant, &x[NONLINEAR_STATES..], &orbit)
    }

    #[inline]
    fn delta_e_at(&self, t_s: f64, plant: &NonlinearState, xc: &[f64], orbit: &OrbitSample) -> f64 {
        let y = self.sensed(plant, orbit);
        self.delta_e_from(t_s, xc, y)
    }

    /// The sensed value, or 0 in open loop.
    #[inline]
    fn sensed(&self, plant: &NonlinearState, orbit: &OrbitSample) -> f64 {
        self.controller.as_ref().map_or(0.0, |c| {
            sensed_value(c.sensed(), &self.model, plant, orbit, self.sequence)
        })
    }

    #[inline]
    fn delta_e_from(&self, t_s: f64, xc: &[f64], y: f64) -> f64 {
        let r = (self.reference)(t_s);
        self.controller
            .as_ref()
            .map_or(r, |c| r + c.feedback_v(xc, y))
    }
}

/// The first eight entries of a closed-loop state as a plant state.
#[inline]
pub fn plant_state(x: &[f64]) -> NonlinearState {
    let mut p = [0.0; NONLINEAR_STATES];
    p.copy_from_slice(&x[..NONLINEAR_STATES]);
    p
}

impl<F: Fn(f64) -> f64> OdeSystem for NonlinearClosedLoop<F> {
    fn dim(&self) -> usize {
        NONLINEAR_STATES + self.compensator_order()
    }

    #[inline]
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        let plant = plant_state(x);
        let orbit = *self.orbit.at(t);
        let xc = &x[NONLINEAR_STATES..];
        let y = self.sensed(&plant, &orbit);
        let de = self.delta_e_from(t, xc, y);
        let f = self.model.rhs(&plant, &orbit, de);
        dx[..NONLINEAR_STATES].copy_from_slice(&f);
        if let Some(c) = &self.controller {
            c.state_rate(xc, y, &mut dx[NONLINEAR_STATES..]);
        }
    }
}
