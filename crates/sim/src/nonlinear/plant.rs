//! The nonlinear closed loop as an ODE system: nonlinear plant, analytic Kepler orbit and a
//! realised compensator feeding δe from the sensed state.
//!
//! State: [q0 q1 q2 q3 ω_x ω_y ω_z Ω | x_C] ([`model::nonlinear::model`] for the first
//! eight). The orbit comes from exact Kepler nodes interpolated to the stage times
//! ([`super::orbit_table`]).
//!
//! Sensed values follow the linear models' state ([`model::states`]): p = ω_x, q = ω_y − n0,
//! r = ω_z, and (φ, θ, ψ) the Euler angles of the body relative to the stability frame.

use super::controller::RealisedCompensator;
use super::sensor::Sensor;
use crate::integrate::OdeSystem;
use design::SensedState;
use model::nonlinear::attitude::inertial_from_body;
use model::nonlinear::model::{QUAT, RATE};
use model::nonlinear::{
    EulerSequence, NONLINEAR_STATES, NonlinearModel, NonlinearState, OrbitSample, ReferenceFrame,
};
use nalgebra::Matrix3;
use orbit::Orbit;

pub use super::orbit_table::OrbitCache;

/// What the nonlinear closed loop is made of, apart from the loop.
#[derive(Debug, Clone, PartialEq)]
pub struct NonlinearSetup {
    /// The plant.
    pub model: NonlinearModel,
    /// The orbit (its epoch is t = 0).
    pub orbit: Orbit,
    /// The stability frame the angles are measured from.
    pub frame: ReferenceFrame,
    /// The Euler sequence of the angles.
    pub sequence: EulerSequence,
}

/// The sensed value of `which` at plant state `x` with attitude C_BI = `body_from_inertial`
/// (module docs).
#[inline]
pub fn sensed_value(
    which: SensedState,
    model: &NonlinearModel,
    x: &NonlinearState,
    body_from_inertial: &Matrix3<f64>,
    orbit: &OrbitSample,
    seq: EulerSequence,
) -> f64 {
    let angle =
        |index| seq.angle_from_product(body_from_inertial, &orbit.eci_from_stability, index);
    match which {
        SensedState::P => x[RATE],
        SensedState::Q => x[RATE + 1] - model.params().mean_motion_rad_s(),
        SensedState::R => x[RATE + 2],
        SensedState::Phi => angle(0),
        SensedState::Theta => angle(1),
        SensedState::Psi => angle(2),
    }
}

/// The nonlinear closed loop, generic over the reference input δe_ref(t) (V).
#[derive(Debug, Clone)]
pub struct NonlinearClosedLoop<F> {
    model: NonlinearModel,
    sequence: EulerSequence,
    orbit: OrbitCache,
    controller: Option<RealisedCompensator>,
    sensor: Sensor,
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
            sensor: Sensor::IDEAL,
            reference,
        }
    }

    /// The same loop with the controller reading the sensed state through `sensor`
    /// ([`super::sensor`]; the default is [`Sensor::IDEAL`]).
    pub fn with_sensor(mut self, sensor: Sensor) -> Self {
        self.sensor = sensor;
        self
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
        let c_bi = inertial_from_body(&quaternion(plant)).transpose();
        let y = self.sensed(t_s, plant, &c_bi, orbit);
        self.delta_e_from(t_s, xc, y)
    }

    /// The sensed value as the sensor reads it at `t_s`, or 0 in open loop.
    #[inline]
    fn sensed(
        &self,
        t_s: f64,
        plant: &NonlinearState,
        c_bi: &Matrix3<f64>,
        orbit: &OrbitSample,
    ) -> f64 {
        self.controller.as_ref().map_or(0.0, |c| {
            let y = sensed_value(c.sensed(), &self.model, plant, c_bi, orbit, self.sequence);
            self.sensor.reading(t_s, y)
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

#[inline]
fn quaternion(x: &NonlinearState) -> [f64; 4] {
    [x[QUAT], x[QUAT + 1], x[QUAT + 2], x[QUAT + 3]]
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
        let c_bi = inertial_from_body(&quaternion(&plant)).transpose();
        let y = self.sensed(t, &plant, &c_bi, &orbit);
        let de = self.delta_e_from(t, xc, y);
        let f = self.model.rhs_with_attitude(&plant, &c_bi, &orbit, de);
        dx[..NONLINEAR_STATES].copy_from_slice(&f);
        if let Some(c) = &self.controller {
            c.state_rate(xc, y, &mut dx[NONLINEAR_STATES..]);
        }
    }
}
