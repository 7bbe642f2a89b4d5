//! Building the plant models and loops a scenario describes.

use crate::ScenarioError;
use crate::types::{LoopSpec, ModelId, Scenario};
use design::Loop;
use lti::{Complex64, StateSpace};
use model::ConsistentModel;
use model::states::DELTA_E;

impl Scenario {
    /// The plant model `id` as a state space with inputs [δe, δn] and every state as an output:
    /// the paper's Eq. 2 or Eq. 6 (6 states) from the scenario's printed elements, or the
    /// consistent 7-state model in the scenario's circular orbit (n0 = 2π/period).
    pub fn plant(&self, id: ModelId) -> Result<StateSpace, ScenarioError> {
        let elements = &self.spacecraft.paper_elements;
        let built = match id {
            ModelId::PaperEq2 => elements.without_gravity_gradient().state_space(),
            ModelId::PaperEq6 => elements.state_space(),
            ModelId::Physical => {
                ConsistentModel::new(&self.spacecraft.physical).circular_state_space()
            }
            ModelId::Nonlinear => {
                return Err(ScenarioError::InvalidChoice {
                    field: "model".into(),
                    found: id.name().to_string(),
                    valid: format!(
                        "{} (the nonlinear model has no state space; its Jacobian is `physical`)",
                        ModelId::LINEAR.map(ModelId::name).join(", ")
                    ),
                });
            }
        };
        built.map_err(|e| ScenarioError::Model {
            field: "spacecraft".into(),
            reason: e.to_string(),
        })
    }

    /// The loop of a given name (`longitudinal`, `lateral`, `directional`) closed around its
    /// plant, or an error listing the valid names.
    pub fn loop_named(&self, name: &str) -> Result<Loop, ScenarioError> {
        let spec = self
            .loops
            .get(name)
            .ok_or_else(|| ScenarioError::InvalidChoice {
                field: "loop".into(),
                found: name.to_string(),
                valid: crate::Loops::NAMES.join(", "),
            })?;
        self.build_loop(name, spec)
    }

    /// Builds a [`Loop`] from a spec.
    pub fn build_loop(&self, name: &str, spec: &LoopSpec) -> Result<Loop, ScenarioError> {
        let plant = self.plant(spec.model)?;
        Loop::new(
            name,
            spec.model.name(),
            plant,
            spec.sensed,
            spec.compensator.clone(),
            spec.feedback,
        )
        .map_err(|e| ScenarioError::Model {
            field: format!("loops.{name}"),
            reason: e.to_string(),
        })
    }

    /// The closed-loop poles of plant `model` with every loop of the scenario closed on the
    /// single actuator δe at once (each added by [`StateSpace::feedback_channel_tf`] with its
    /// own compensator, sensed state and sign), sorted like [`StateSpace::poles`].
    pub fn shared_actuator_poles(&self, model: ModelId) -> Result<Vec<Complex64>, ScenarioError> {
        let mut sys = self.plant(model)?;
        for (name, spec) in self.loops.iter() {
            let model_error = |reason: String| ScenarioError::Model {
                field: format!("loops.{name}"),
                reason,
            };
            let c = spec
                .compensator
                .tf()
                .map_err(|e| model_error(format!("compensator: {e}")))?;
            sys = sys
                .feedback_channel_tf(&c, DELTA_E, spec.sensed.index(), spec.feedback)
                .map_err(|e| model_error(format!("closing it on {}: {e}", model.name())))?;
        }
        sys.poles().map_err(|e| ScenarioError::Model {
            field: "loops".into(),
            reason: format!("poles of the shared-actuator loop: {e}"),
        })
    }
}
