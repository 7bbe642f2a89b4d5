//! The validated scenario types.

use crate::ReferenceInput;
use design::{Compensator, SensedState};
use lti::FeedbackSign;
use model::paper_form::PaperElements;
use model::params::PhysicalParams;
use serde::Serialize;

/// A validated scenario.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Scenario {
    /// A short name, recorded in every output header.
    pub name: String,
    /// The spacecraft models.
    pub spacecraft: Spacecraft,
    /// The orbit.
    pub orbit: OrbitSpec,
    /// The three feedback loops.
    pub loops: Loops,
    /// Simulation settings.
    pub simulation: SimulationSpec,
    /// The complete attitude stability system (`[system]`).
    pub system: crate::SystemSpec,
    /// Dispersion campaign settings (`[montecarlo]`; absent: none).
    pub montecarlo: crate::montecarlo::MonteCarloSpec,
}

/// The spacecraft, in the two forms the models take.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Spacecraft {
    /// Matrix elements of the paper-fidelity model with gravity gradient (the paper's Eq. 6 and
    /// Eq. 3); the model without gravity gradient (Eq. 2) is the same with A14 = A25 = A35 = 0.
    pub paper_elements: PaperElements,
    /// Physical parameters for the physically consistent model.
    pub physical: PhysicalParams,
}

pub use model::ModelId;

/// Keplerian orbit settings (validated: period > 0, 0 ≤ e < 1, finite angles).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OrbitSpec {
    /// Orbital period, s (the paper: 7225.67 s).
    pub period_s: f64,
    /// Eccentricity, 0 ≤ e < 1.
    pub e: f64,
    /// Inclination, degrees.
    pub i_deg: f64,
    /// Right ascension of the ascending node, degrees.
    pub raan_deg: f64,
    /// Argument of perigee, degrees.
    pub argp_deg: f64,
    /// Mean anomaly at t = 0, degrees (0: the run starts at perigee).
    pub mean_anomaly_deg: f64,
}

/// One feedback loop: `δe = δe_ref ∓ C(s)·y` with `y` the sensed state.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoopSpec {
    /// The plant model the loop is closed around.
    pub model: ModelId,
    /// The sensed state.
    pub sensed: SensedState,
    /// The compensator `C(s) = K ∏(s − z)/∏(s − p)`.
    pub compensator: Compensator,
    /// The feedback sign: negative means `δe = δe_ref − C(s)·y`.
    pub feedback: FeedbackSign,
}

lti::choice! {
    /// The paper's three loops.
    pub enum LoopId("loop") {
        /// θ-feedback (Eq. 5), the longitudinal (pitch) loop.
        Longitudinal = "longitudinal",
        /// p-feedback (Eq. 8), the lateral (roll) loop.
        Lateral = "lateral",
        /// r-feedback (Eq. 9), the directional (yaw) loop.
        Directional = "directional",
    }
}

/// The paper's three loops.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Loops {
    /// θ-feedback (Eq. 5).
    pub longitudinal: LoopSpec,
    /// p-feedback (Eq. 8).
    pub lateral: LoopSpec,
    /// r-feedback (Eq. 9).
    pub directional: LoopSpec,
}

impl Loops {
    /// The loop names, in order.
    pub const NAMES: [&'static str; 3] = LoopId::NAMES;

    /// `(name, loop)` pairs in order.
    pub fn iter(&self) -> [(&'static str, &LoopSpec); 3] {
        [
            ("longitudinal", &self.longitudinal),
            ("lateral", &self.lateral),
            ("directional", &self.directional),
        ]
    }

    /// The loop of a given name.
    pub fn get(&self, name: &str) -> Option<&LoopSpec> {
        LoopId::parse(name).map(|id| self.of(id))
    }

    /// The loop `id`, to change it.
    pub fn of_mut(&mut self, id: LoopId) -> &mut LoopSpec {
        match id {
            LoopId::Longitudinal => &mut self.longitudinal,
            LoopId::Lateral => &mut self.lateral,
            LoopId::Directional => &mut self.directional,
        }
    }

    /// The loop `id`.
    pub fn of(&self, id: LoopId) -> &LoopSpec {
        match id {
            LoopId::Longitudinal => &self.longitudinal,
            LoopId::Lateral => &self.lateral,
            LoopId::Directional => &self.directional,
        }
    }
}

/// Simulation settings.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimulationSpec {
    /// Duration, s (> 0).
    pub duration_s: f64,
    /// Output step, s (> 0).
    pub dt_s: f64,
    /// The reference input (none, impulse, step or doublet in a file).
    pub input: ReferenceInput,
}
