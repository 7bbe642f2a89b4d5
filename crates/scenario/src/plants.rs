//! Building the plant models and loops a scenario describes.

use crate::ScenarioError;
use crate::types::{LoopSpec, ModelId, Scenario};
use design::Loop;
use dualspin::ConsistentModel;
use lti::StateSpace;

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
}
