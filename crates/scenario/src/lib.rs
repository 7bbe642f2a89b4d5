//! Typed, validated TOML scenarios, with the paper's Palapa B2R scenario embedded.
//!
//! A scenario names a spacecraft (the paper's printed matrix elements and/or physical
//! parameters), an orbit, the three feedback loops and the simulation settings. Reading is in two
//! steps: the TOML text is parsed into a table, then [`Scenario::from_toml`] reads and validates
//! it section by section ([`reader::Section`]), so a bad file gets an error that names the field
//! (`loops.lateral.poles[1]: expected a finite number, found "abc"`). The embedded default
//! ([`DEFAULT_TOML`], printed by `dualspin scenario show`) is the paper's scenario and doubles as
//! the commented reference of the format.

pub mod analysis;
pub mod edit;
pub mod error;
pub mod input;
pub mod montecarlo;
mod orbit;
mod parse;
mod plants;
pub mod reader;
pub mod system;
pub mod text;
mod types;

pub use error::ScenarioError;
pub use input::{InputChoice, InputKind, ReferenceInput};
pub use montecarlo::{Dispersed, Dispersion, Distribution, MonteCarloSpec};
pub use system::{
    AncSpec, EvaluationSpec, Fault, FaultSpec, OrbitPreset, SensorSpec, SpinAxisSpec, SystemSpec,
};
pub use types::*;

/// The paper's Palapa B2R scenario, as a commented TOML file.
pub const DEFAULT_TOML: &str = include_str!("default.toml");

impl Scenario {
    /// The embedded default scenario.
    pub fn paper_default() -> Self {
        Self::from_toml(DEFAULT_TOML).expect("the embedded default scenario is valid (tested)")
    }

    /// Reads and validates a scenario from TOML text.
    ///
    /// Validation ends with [`Scenario::analyze`] (every model and loop, a few milliseconds):
    /// a file accepted here is one every command can run, and one that a later step would fail
    /// on is refused now, the error naming the loop or model (a matrix entry of 0 that leaves
    /// δe unable to reach a loop's sensed state, say).
    pub fn from_toml(text: &str) -> Result<Self, ScenarioError> {
        let table = reader::parse_table(text)?;
        let scenario = parse::scenario(&reader::Section::root(&table))?;
        scenario.analyze()?;
        Ok(scenario)
    }

    /// Reads and validates a scenario file.
    pub fn from_file(path: &std::path::Path) -> Result<Self, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Io {
            path: path.display().to_string(),
            reason: e.to_string(),
        })?;
        Self::from_toml(&text)
    }
}
