//! `dualspin analyze` as data: the open-loop modes of every model and the closed-loop analysis
//! of every loop of a scenario (presentation lives in the CLI and the report).

use crate::ScenarioError;
use crate::types::{ModelId, Scenario};
use design::SensedState;
use design::analysis::LoopAnalysis;
use lti::{Complex64, ModeInfo, PBH_DEFAULT_TOL};
use model::states::DELTA_E;
use serde::Serialize;
use std::collections::BTreeMap;

/// One open-loop mode of a model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OpenLoopMode {
    /// Modal data (pole, natural frequency, damping ratio, time constant or doubling time).
    #[serde(flatten)]
    pub info: ModeInfo,
    /// Whether `|λ| <= design::analysis::MARGINAL_TOL` (1e-12 1/s): zero for every practical
    /// purpose (a time scale beyond 30 000 years), whatever the sign of its computed value.
    /// Some are structural zeros; others, like Eq. 6's −3.18e-13, are genuine eigenvalues of the
    /// printed matrices (confirmed in 60-digit arithmetic, tests/oracles/analyze_paper.py).
    pub effectively_zero: bool,
    /// Whether δe reaches the mode (PBH against the δe column of B, [`PBH_DEFAULT_TOL`]).
    pub controllable_from_delta_e: bool,
    /// Normalised PBH singular value of the controllability test (small: nearly uncontrollable).
    pub controllability_sigma: f64,
    /// Whether each loop's sensed state (p, r, θ) shows the mode (PBH, [`PBH_DEFAULT_TOL`]).
    pub observable_from: BTreeMap<&'static str, bool>,
}

/// The open-loop analysis of one model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelAnalysis {
    /// State names with units.
    pub states: Vec<&'static str>,
    /// Eigenvalues of A, `[re, im]`.
    #[serde(serialize_with = "lti::serde_complex::list")]
    pub eigenvalues: Vec<Complex64>,
    /// Per-mode data, in the order of `eigenvalues`.
    pub modes: Vec<OpenLoopMode>,
    /// Dimension of the subspace δe controls (staircase rank).
    pub controllability_rank_delta_e: usize,
}

/// The whole analysis of a scenario.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScenarioAnalysis {
    /// The scenario's name.
    pub scenario: String,
    /// Open-loop analysis of each model, keyed by model name.
    pub models: BTreeMap<&'static str, ModelAnalysis>,
    /// Closed-loop analysis of each loop, keyed by loop name.
    pub loops: BTreeMap<&'static str, LoopAnalysis>,
    /// The audited contradictions of the paper.
    pub findings: Vec<model::Finding>,
}

/// The sensed states of the paper's three loops, for the per-mode observability columns.
const LOOP_SENSORS: [SensedState; 3] = [SensedState::P, SensedState::R, SensedState::Theta];

impl Scenario {
    /// Analyses every model and every loop of the scenario.
    pub fn analyze(&self) -> Result<ScenarioAnalysis, ScenarioError> {
        let model_err = |field: String| {
            move |e: &dyn std::fmt::Display| ScenarioError::Model {
                field: field.clone(),
                reason: e.to_string(),
            }
        };
        let mut models = BTreeMap::new();
        for id in ModelId::LINEAR {
            let err = model_err(format!("models.{}", id.name()));
            models.insert(id.name(), self.model_analysis(id).map_err(|e| err(&e))?);
        }
        let mut loops = BTreeMap::new();
        for (name, spec) in self.loops.iter() {
            let l = self.build_loop(name, spec)?;
            let analysed = l.analyze().map_err(|e| ScenarioError::Model {
                field: format!("loops.{name}"),
                reason: format!(
                    "the loop cannot be analysed on the {} model ({e}); the spacecraft's entries may leave δe unable to reach the sensed state {}: check [spacecraft]",
                    spec.model.name(),
                    spec.sensed.name()
                ),
            })?;
            loops.insert(name, analysed);
        }
        let findings = model::findings().map_err(|e| model_err("findings".into())(&e))?;
        Ok(ScenarioAnalysis {
            scenario: self.name.clone(),
            models,
            loops,
            findings,
        })
    }

    fn model_analysis(&self, id: ModelId) -> Result<ModelAnalysis, Box<dyn std::error::Error>> {
        let plant = self.plant(id)?;
        let eigenvalues = plant.poles()?;
        let by_delta_e = plant.subsystem(&[DELTA_E], &[0])?;
        let reach = by_delta_e.controllability_modes(PBH_DEFAULT_TOL)?;
        let mut seen = Vec::new();
        for s in LOOP_SENSORS {
            let sub = plant.subsystem(&[DELTA_E], &[s.index()])?;
            seen.push((s.name(), sub.observability_modes(PBH_DEFAULT_TOL)?));
        }
        let modes = eigenvalues
            .iter()
            .enumerate()
            .map(|(i, &pole)| OpenLoopMode {
                info: ModeInfo::of(pole),
                effectively_zero: pole.norm() <= design::analysis::MARGINAL_TOL,
                controllable_from_delta_e: !reach[i].deficient,
                controllability_sigma: reach[i].sigma_normalized,
                observable_from: seen.iter().map(|(n, m)| (*n, !m[i].deficient)).collect(),
            })
            .collect();
        let states = if plant.n_states() == model::states::CONSISTENT_STATES {
            model::states::CONSISTENT_STATE_NAMES.to_vec()
        } else {
            model::states::PAPER_STATE_NAMES.to_vec()
        };
        Ok(ModelAnalysis {
            states,
            eigenvalues,
            modes,
            controllability_rank_delta_e: by_delta_e.controllability_rank()?,
        })
    }
}
