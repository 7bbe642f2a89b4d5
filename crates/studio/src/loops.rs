//! The loops the page offers, built once per scenario: the paper's three, the tuned three and
//! the attitude system's despin (DANDE) loop. Each is a `design::Loop` (plant, sensed state,
//! compensator, sign) whose compensator the page drags; what the plant is decides what the
//! drag means:
//!
//! * **paper** (`longitudinal`, `lateral`, `directional`): the scenario's loop on its own model
//!   (Eq. 2 or Eq. 6 as printed), starting at the scenario's design;
//! * **tuned** (`longitudinal_tuned`, …): the same sensed state on the physically consistent
//!   7-state model (`physical`), starting at the compensator the automatic tuner finds there
//!   for the corrected criterion (`audit::corrected::tune_loops`, the report's Part 3, full
//!   search: about 1.6 s for the three at start-up and after a scenario is loaded); dragging
//!   redesigns that loop on the consistent model, and its orbit run and Floquet verdict are on
//!   that model too;
//! * **despin** (`despin`): the DANDE band-pass `K_n s/(s² + 2ζ_f ω_n s + ω_n²)` on the yaw
//!   rate r, closed around the consistent model **with the pitch lead loop held closed at its
//!   design** (`design::system::design_despin`, sequential loop closure): dragging moves the
//!   DANDE filter's zero and poles and gain with the pitch loop fixed; the closed-loop poles are
//!   the joint system's. Its design is the scenario's `[system.despin]` specification, not a
//!   compensator of `[loops]`, so it has no export, orbit run or Floquet verdict here
//!   (`dualspin system` flies it).

use crate::StudioError;
use design::Loop;
use model::ModelId;
use scenario::{LoopId, Scenario};
use serde::Serialize;

/// What kind of loop a choice is (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    /// The scenario's loop as printed.
    Paper,
    /// The scenario's loop on the consistent model, tuned.
    Tuned,
    /// The attitude system's DANDE loop with the pitch loop closed.
    Despin,
}

/// One loop the page offers.
#[derive(Debug, Clone)]
pub struct Choice {
    /// Its name in requests (`lateral`, `lateral_tuned`, `despin`).
    pub name: String,
    /// The scenario loop it stands for (`despin`: none).
    pub scenario_loop: Option<LoopId>,
    /// Its kind.
    pub kind: Kind,
    /// The loop, at its starting design.
    pub lp: Loop,
    /// The model its plant is (and its orbit runs use by default).
    pub model: ModelId,
    /// What dragging its compensator means.
    pub drag: &'static str,
}

/// The loops of one scenario.
#[derive(Debug, Clone)]
pub struct Catalogue {
    /// In the page's order: paper, tuned, despin.
    pub choices: Vec<Choice>,
}

const PAPER_DRAG: &str =
    "the scenario's loop on its printed model: dragging redesigns the paper's compensator";
const TUNED_DRAG: &str = "the same sensed state on the consistent 7-state model, starting at the tuner's design: dragging redesigns it on that model";
const DESPIN_DRAG: &str = "the DANDE band-pass on r around the consistent model with the pitch lead loop held closed: dragging moves the DANDE filter; the poles are the joint system's";

impl Catalogue {
    /// Builds the seven loops of `sc` (module docs).
    pub fn of(sc: &Scenario) -> Result<Self, StudioError> {
        let mut choices = Vec::new();
        for (name, spec) in sc.loops.iter() {
            choices.push(Choice {
                name: name.to_string(),
                scenario_loop: LoopId::parse(name),
                kind: Kind::Paper,
                lp: sc.build_loop(name, spec)?,
                model: spec.model,
                drag: PAPER_DRAG,
            });
        }
        let fail = |what: &str, e: String| StudioError::Loops(format!("{what}: {e}"));
        let consistent = audit::corrected::consistent_loops(sc)
            .map_err(|e| fail("the tuned loops", e.to_string()))?;
        let tuned = audit::corrected::tune_loops(&consistent, &audit::AuditOptions::default())
            .map_err(|e| fail("the tuned loops", e.to_string()))?;
        for t in tuned {
            let name = t.paper.name().to_string();
            let lp = t
                .paper
                .with_design(t.tuned.evaluation.compensator.clone(), t.paper.feedback())
                .map_err(|e| fail(&name, e.to_string()))?;
            choices.push(Choice {
                name: format!("{name}_tuned"),
                scenario_loop: LoopId::parse(&name),
                kind: Kind::Tuned,
                lp,
                model: ModelId::Physical,
                drag: TUNED_DRAG,
            });
        }
        let plant = sc.plant(ModelId::Physical)?;
        let despin =
            design::system::design_despin(&plant, &sc.system.despin, &sc.system.requirements)
                .map_err(|e| fail("the despin loop", e.to_string()))?;
        choices.push(Choice {
            name: "despin".into(),
            scenario_loop: None,
            kind: Kind::Despin,
            lp: despin.dande,
            model: ModelId::Physical,
            drag: DESPIN_DRAG,
        });
        Ok(Self { choices })
    }

    /// The names, in order.
    pub fn names(&self) -> Vec<&str> {
        self.choices.iter().map(|c| c.name.as_str()).collect()
    }

    /// The choice named `name`.
    pub fn get(&self, name: &str) -> Option<&Choice> {
        self.choices.iter().find(|c| c.name == name)
    }
}
