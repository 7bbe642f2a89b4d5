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
use dualspin::states::DELTA_E;
use lti::{FeedbackSign, StateSpace, TransferFunction};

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

    /// The root-locus parameter `k` of `1 + k·C0(s)·G(s) = 0` at which this loop sits:
    /// `K` for negative feedback and `−K` for positive feedback (crate docs).
    pub fn root_locus_gain(&self) -> f64 {
        -self.feedback.factor() * self.compensator.gain()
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
