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
use model::nonlinear::attitude::{AngleReader, inertial_from_body};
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
    SensedReader::new(which, model, seq).read(x, body_from_inertial, orbit)
}

/// How [`sensed_value`] reads one sensed state, decided once (which state entry and offset, or
/// which DCM entries and function), so that a loop reading it at every right-hand side does not
/// redo the choice.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SensedReader {
    /// x\[index\] − offset (p, q − n0, r).
    Rate {
        /// The plant-state index.
        index: usize,
        /// Subtracted, rad/s.
        offset: f64,
    },
    /// An Euler angle of C_BS = C_BI C_IS.
    Angle(AngleReader),
}

impl SensedReader {
    /// The reader of `which` for `model` and angles in `seq`.
    pub fn new(which: SensedState, model: &NonlinearModel, seq: EulerSequence) -> Self {
        let rate = |index, offset| SensedReader::Rate { index, offset };
        match which {
            SensedState::P => rate(RATE, 0.0),
            SensedState::Q => rate(RATE + 1, model.params().mean_motion_rad_s()),
            SensedState::R => rate(RATE + 2, 0.0),
            SensedState::Phi => SensedReader::Angle(seq.angle_reader(0)),
            SensedState::Theta => SensedReader::Angle(seq.angle_reader(1)),
            SensedState::Psi => SensedReader::Angle(seq.angle_reader(2)),
        }
    }

    /// The sensed value at plant state `x` with attitude C_BI = `body_from_inertial`.
    #[inline]
    pub fn read(
        &self,
        x: &NonlinearState,
        body_from_inertial: &Matrix3<f64>,
        orbit: &OrbitSample,
    ) -> f64 {
        match self {
            // x − 0 is x: p and r read exactly their state.
            SensedReader::Rate { index, offset } => x[*index] - offset,
            SensedReader::Angle(a) => a.from_product(body_from_inertial, &orbit.eci_from_stability),
        }
    }
}

/// The nonlinear closed loop, generic over the reference input δe_ref(t) (V).
#[derive(Debug, Clone)]
pub struct NonlinearClosedLoop<F> {
    model: NonlinearModel,
    orbit: OrbitCache,
    /// The compensator and how its sensed state is read.
    controller: Option<(RealisedCompensator, SensedReader)>,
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
        let controller = controller.map(|c| {
            let reader = SensedReader::new(c.sensed(), &setup.model, setup.sequence);
            (c, reader)
        });
        Self {
            model: setup.model.clone(),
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
        self.controller.as_ref().map_or(0, |(c, _)| c.order())
    }

    /// δe (V) at time `t_s` and closed-loop state `x`.
    pub fn delta_e_v(&mut self, t_s: f64, x: &[f64]) -> f64 {
        let plant = plant_state(x);
        let orbit = *self.orbit.at(t_s);
        let c_bi = body_from_inertial(&plant);
        let y = sensed(&self.controller, &self.sensor, t_s, &plant, &c_bi, &orbit);
        delta_e_from(
            &self.controller,
            &self.reference,
            t_s,
            &x[NONLINEAR_STATES..],
            y,
        )
    }
}

/// The sensed value as the sensor reads it at `t_s`, or 0 in open loop.
#[inline(always)]
fn sensed(
    controller: &Option<(RealisedCompensator, SensedReader)>,
    sensor: &Sensor,
    t_s: f64,
    plant: &NonlinearState,
    c_bi: &Matrix3<f64>,
    orbit: &OrbitSample,
) -> f64 {
    controller.as_ref().map_or(0.0, |(_, reader)| {
        sensor.reading(t_s, reader.read(plant, c_bi, orbit))
    })
}

/// δe = δe_ref + σ u_C (or δe_ref in open loop), V.
#[inline(always)]
fn delta_e_from<F: Fn(f64) -> f64>(
    controller: &Option<(RealisedCompensator, SensedReader)>,
    reference: &F,
    t_s: f64,
    xc: &[f64],
    y: f64,
) -> f64 {
    let r = reference(t_s);
    controller
        .as_ref()
        .map_or(r, |(c, _)| r + c.feedback_v(xc, y))
}

/// C_BI = R(q)ᵀ of the plant state's quaternion.
#[inline(always)]
fn body_from_inertial(x: &NonlinearState) -> Matrix3<f64> {
    inertial_from_body(&[x[QUAT], x[QUAT + 1], x[QUAT + 2], x[QUAT + 3]]).transpose()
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
        // Disjoint borrows of the fields: the orbit sample is read in place, not copied, and
        // the plant state by reference.
        let Self {
            model,
            orbit,
            controller,
            sensor,
            reference,
        } = self;
        let (plant, xc) = x.split_at(NONLINEAR_STATES);
        let plant: &NonlinearState = plant.try_into().expect("the state holds the plant");
        let orbit = orbit.at(t);
        let c_bi = body_from_inertial(plant);
        let y = sensed(controller, sensor, t, plant, &c_bi, orbit);
        let de = delta_e_from(controller, reference, t, xc, y);
        let (dplant, dxc) = dx.split_at_mut(NONLINEAR_STATES);
        dplant.copy_from_slice(&model.rhs_with_attitude(plant, &c_bi, orbit, de));
        if let Some((c, _)) = controller {
            c.state_rate(xc, y, dxc);
        }
    }
}
