//! A feedback loop: plant, sensed state, compensator and feedback sign.
//!
//! ```text
//!   δe_ref ──(+)──▶ [ plant ] ──▶ x ──▶ y = x[sensed]
//!             ▲ σ                          │
//!             └────────── C(s) ◀───────────┘        σ = −1 (negative) or +1 (positive)
//! ```
//! The closed loop `δe = δe_ref + σ·C(s)·y` is built by [`lti::StateSpace::feedback_channel`]; its
//! inputs stay `[δe_ref, δn]`, its outputs the plant's states, its states `[x, x_C]`.

use crate::{Compensator, DesignError, SensedState};
use lti::rlocus::{GainSign, RootLocus, RootLocusOptions};
use lti::{Complex64, FeedbackSign, Polynomial, StateSpace, TransferFunction};
use model::states::DELTA_E;

/// A single-input feedback loop around one plant model.
#[derive(Debug, Clone, PartialEq)]
pub struct Loop {
    name: String,
    model: String,
    plant: StateSpace,
    sensed: SensedState,
    compensator: Compensator,
    feedback: FeedbackSign,
}

impl Loop {
    /// A loop around `plant` (inputs `[δe, δn]`, every state an output), named `name`, whose
    /// plant is the model called `model`.
    pub fn new(
        name: &str,
        model: &str,
        plant: StateSpace,
        sensed: SensedState,
        compensator: Compensator,
        feedback: FeedbackSign,
    ) -> Result<Self, DesignError> {
        if sensed.index() >= plant.n_outputs() {
            return Err(DesignError::SensedStateOutOfRange {
                index: sensed.index(),
                n_states: plant.n_outputs(),
            });
        }
        Ok(Self {
            name: name.to_string(),
            model: model.to_string(),
            plant,
            sensed,
            compensator,
            feedback,
        })
    }

    /// The loop's name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The plant model's name.
    pub fn model(&self) -> &str {
        &self.model
    }
    /// The plant.
    pub fn plant(&self) -> &StateSpace {
        &self.plant
    }
    /// The sensed state.
    pub fn sensed(&self) -> SensedState {
        self.sensed
    }
    /// The compensator.
    pub fn compensator(&self) -> &Compensator {
        &self.compensator
    }
    /// The feedback sign.
    pub fn feedback(&self) -> FeedbackSign {
        self.feedback
    }

    /// The same loop with another compensator.
    pub fn with_compensator(&self, compensator: Compensator) -> Self {
        Self {
            compensator,
            ..self.clone()
        }
    }

    /// The same loop with the other feedback sign.
    pub fn with_flipped_sign(&self) -> Self {
        Self {
            feedback: self.feedback.flipped(),
            ..self.clone()
        }
    }

    /// The open-loop transfer function `G(s) = y(s)/δe(s)` of the plant.
    pub fn plant_tf(&self) -> Result<TransferFunction, DesignError> {
        Ok(self.plant.to_tf(DELTA_E, self.sensed.index())?)
    }

    /// The open loop `N/D = C0(s)·G(s)` of the root locus `1 + k·C0(s)·G(s) = 0`: the
    /// compensator in unit-gain zero–pole form times the plant's `y/δe`, as numerator and
    /// denominator polynomials.
    pub fn root_locus_open_loop(&self) -> Result<(Polynomial, Polynomial), DesignError> {
        let g = self.plant_tf()?;
        let (cn, cd) = self.compensator.unit_polynomials();
        Ok((g.num().mul(&cn), g.den().mul(&cd)))
    }

    /// The root locus `1 + k·C0(s)·G(s) = 0` of this loop over the gains `sign` (the engine's
    /// default resolution, [`RootLocusOptions::default`]). This loop sits at
    /// [`Loop::root_locus_gain`].
    pub fn root_locus(&self, sign: GainSign) -> Result<RootLocus, DesignError> {
        let (n, d) = self.root_locus_open_loop()?;
        let options = RootLocusOptions {
            sign,
            ..RootLocusOptions::default()
        };
        Ok(RootLocus::compute(&n, &d, &options)?)
    }

    /// The root-locus parameter `k` of `1 + k·C0(s)·G(s) = 0` at which this loop sits:
    /// `K` for negative feedback and `−K` for positive feedback (crate docs).
    pub fn root_locus_gain(&self) -> f64 {
        -self.feedback.factor() * self.compensator.gain()
    }

    /// [`Loop::closed_loop`] with the compensator realised as a cascade of first- and
    /// second-order sections ([`Compensator::cascade_state_space`]): the form the closed-loop
    /// poles are computed from (every entry of the size of the poles and zeros, so high-order
    /// compensators keep their accuracy). Its compensator states are not the simulators'.
    pub fn closed_loop_for_poles(&self) -> Result<StateSpace, DesignError> {
        Ok(self.plant.feedback_channel(
            &self.compensator.cascade_state_space()?,
            DELTA_E,
            self.sensed.index(),
            self.feedback,
        )?)
    }

    /// How far `s` is from a root of the characteristic equation `1 + k·C0(s)·G(s) = 0`, as
    /// `|1 + L| / (1 + |L|)` with `L = k·C0(s)·G(s)` evaluated in zero–pole and polynomial form
    /// (a root gives 0 to rounding, a point that is not one about 1); `None` where L is not
    /// finite (at a pole of G or C0).
    pub fn characteristic_residual(&self, s: Complex64) -> Option<f64> {
        let g = self.plant_tf().ok()?.eval(s);
        let l = self.compensator.unit_eval(s) * self.root_locus_gain() * g;
        let r = (1.0 + l).norm() / (1.0 + l.norm());
        r.is_finite().then_some(r)
    }

    /// The closed loop as a state space: inputs `[δe_ref, δn]`, outputs the plant's states,
    /// states `[x, x_C]`.
    pub fn closed_loop(&self) -> Result<StateSpace, DesignError> {
        Ok(self.plant.feedback_channel_tf(
            &self.compensator.tf()?,
            DELTA_E,
            self.sensed.index(),
            self.feedback,
        )?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    #[test]
    fn root_locus_open_loop_is_the_unit_compensator_times_the_plant() {
        // Double integrator y'' = δe, y = x1: G = 1/s². C = 5 (s + 2)/(s + 10), so
        // C0·G = (s + 2) / (s³ + 10 s²) by hand. Tolerance 1e-12: the ss→tf conversion rounds.
        let plant = StateSpace::new(
            DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]),
            DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
            DMatrix::identity(2, 2),
            DMatrix::zeros(2, 1),
        )
        .expect("consistent dimensions");
        let c = Compensator::real(5.0, &[-2.0], &[-10.0]).expect("real zero and pole");
        let lp = Loop::new(
            "test",
            "double integrator",
            plant,
            SensedState::P,
            c,
            FeedbackSign::Negative,
        )
        .expect("state 0 exists");
        let (n, d) = lp.root_locus_open_loop().expect("proper plant");
        let scale = d.coeffs()[d.degree()];
        let close = |got: &[f64], want: &[f64]| {
            got.len() == want.len()
                && got
                    .iter()
                    .zip(want)
                    .all(|(g, w)| (g / scale - w).abs() < 1e-12)
        };
        assert!(close(n.coeffs(), &[2.0, 1.0]), "{:?}", n.coeffs());
        assert!(
            close(d.coeffs(), &[0.0, 0.0, 10.0, 1.0]),
            "{:?}",
            d.coeffs()
        );
    }
}
