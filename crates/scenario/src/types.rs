//! The validated scenario types.

use design::{Compensator, SensedState};
use model::paper_form::PaperElements;
use model::params::PhysicalParams;
use lti::FeedbackSign;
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

/// The plant models a loop can be closed around.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ModelId {
    /// The paper's printed Eq. 2 (no gravity gradient), 6 states.
    PaperEq2,
    /// The paper's printed Eq. 6 (with gravity gradient), 6 states.
    PaperEq6,
    /// The physically consistent 7-state model in the scenario's circular orbit.
    Physical,
}

impl ModelId {
    /// Every model, in report order.
    pub const ALL: [ModelId; 3] = [ModelId::PaperEq2, ModelId::PaperEq6, ModelId::Physical];
    /// The names accepted in scenario files and on the command line.
    pub const NAMES: [&'static str; 3] = ["paper_eq2", "paper_eq6", "physical"];

    /// The name used in files and JSON.
    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }

    /// Parses a name; `None` if unknown.
    pub fn parse(s: &str) -> Option<Self> {
        Self::NAMES
            .iter()
            .position(|n| *n == s)
            .map(|i| Self::ALL[i])
    }
}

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
    pub const NAMES: [&'static str; 3] = ["longitudinal", "lateral", "directional"];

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
        self.iter()
            .into_iter()
            .find(|(n, _)| *n == name)
            .map(|(_, l)| l)
    }
}

/// The reference input δe_ref of a simulation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum InputSpec {
    /// No reference input.
    None,
    /// An impulse of the given area, V·s.
    Impulse {
        /// Area, V·s.
        area_v_s: f64,
    },
    /// A step of the given amplitude, V.
    Step {
        /// Amplitude, V.
        amplitude_v: f64,
    },
    /// A doublet: +A on [0, w), −A on [w, 2w).
    Doublet {
        /// Amplitude, V.
        amplitude_v: f64,
        /// Width of each half, s.
        width_s: f64,
    },
}

/// Simulation settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SimulationSpec {
    /// Duration, s (> 0).
    pub duration_s: f64,
    /// Output step, s (> 0).
    pub dt_s: f64,
    /// The reference input.
    pub input: InputSpec,
}
