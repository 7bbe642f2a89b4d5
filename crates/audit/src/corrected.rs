//! Part 3 of the audit, the corrected design: the scenario's loops rebuilt around the
//! physically consistent 7-state model (textbook gravity gradient, orbit-rate coupling, rotor
//! rate kept as a state) with the paper's compensators and signs, then re-tuned by the
//! automatic tuner (`design::tune`) seeded with the paper's compensator, for the corrected
//! criterion (the smallest damping ratio of the fast modes, with no movable slow mode
//! diverging: [`Criterion::StableNutationDamping`]), and flown in the paper's orbit
//! ([`crate::flights`]).

use crate::flights::{Flights, fly_all};
use crate::{AuditError, AuditOptions};
use design::Loop;
use design::analysis::ClosedLoop;
use design::tune::{Criterion, LoopStructure, TuneOptions, TunedDesign, tune};
use scenario::{ModelId, Scenario};

/// One of the paper's compensators closed around the consistent model.
#[derive(Debug, Clone)]
pub struct ConsistentLoop {
    /// The loop (the consistent model with the paper's compensator and sign).
    pub lp: Loop,
    /// Its closed-loop analysis.
    pub closed: ClosedLoop,
}

/// One loop's tuning.
#[derive(Debug, Clone)]
pub struct TunedLoop {
    /// The loop (the consistent model with the paper's compensator).
    pub paper: Loop,
    /// The tuner's result.
    pub tuned: TunedDesign,
}

/// Part 3: the paper's compensators on the consistent model, re-tuned, and flown.
#[derive(Debug, Clone)]
pub struct CorrectedDesign {
    /// The paper's compensators, unchanged, on the consistent model.
    pub consistent: Vec<ConsistentLoop>,
    /// The re-tuned loops, in the same order.
    pub tuned: Vec<TunedLoop>,
    /// The re-tuned loops in the paper's evaluation orbit.
    pub flights: Flights,
}

impl CorrectedDesign {
    /// Evaluates, tunes and flies the scenario's loops on the consistent model.
    pub fn of(sc: &Scenario, options: &AuditOptions) -> Result<Self, AuditError> {
        let loops = consistent_loops(sc)?;
        let consistent = loops
            .iter()
            .map(|l| {
                let closed = l
                    .closed_loop_analysis()
                    .map_err(AuditError::design(format!(
                        "{} on the consistent model",
                        l.name()
                    )))?;
                Ok(ConsistentLoop {
                    lp: l.clone(),
                    closed,
                })
            })
            .collect::<Result<_, AuditError>>()?;
        let tuned = tune_loops(&loops, options)?;
        let flights = fly_all(sc, &tuned, options)?;
        Ok(Self {
            consistent,
            tuned,
            flights,
        })
    }
}

/// The scenario's loops rebuilt around the consistent model (same sensor, compensator, sign).
pub fn consistent_loops(sc: &Scenario) -> Result<Vec<Loop>, AuditError> {
    let plant = sc.plant(ModelId::Physical)?;
    sc.loops
        .iter()
        .into_iter()
        .map(|(name, spec)| {
            Loop::new(
                name,
                ModelId::Physical.name(),
                plant.clone(),
                spec.sensed,
                spec.compensator.clone(),
                spec.feedback,
            )
            .map_err(AuditError::design(format!(
                "{name} on the consistent model"
            )))
        })
        .collect()
}

/// The search settings: the tuner's defaults, or a quarter of the global points and two local
/// starts for a quick audit (a smoke test of the same code path).
fn tune_options(paper: &Loop, quick: bool) -> TuneOptions {
    let mut o = TuneOptions {
        seeds: vec![paper.compensator().clone()],
        ..TuneOptions::default()
    };
    if quick {
        o.global_points /= 4;
        o.local_starts = 2;
        o.local.max_evals = 400;
        o.local.max_restarts = 1;
    }
    o
}

/// Tunes every loop of `loops` (the consistent-model loops of [`consistent_loops`]).
pub fn tune_loops(loops: &[Loop], options: &AuditOptions) -> Result<Vec<TunedLoop>, AuditError> {
    loops
        .iter()
        .map(|l| {
            let structure = LoopStructure::like(l.compensator());
            let tuned = tune(
                l,
                &structure,
                Criterion::StableNutationDamping,
                &tune_options(l, options.quick),
            )
            .map_err(AuditError::design(format!("tuning the {} loop", l.name())))?;
            Ok(TunedLoop {
                paper: l.clone(),
                tuned,
            })
        })
        .collect()
}
