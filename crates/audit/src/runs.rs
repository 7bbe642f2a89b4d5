//! The orbit simulations of Section 6 and the Appendix with the closed-loop simulator
//! (`sim::closed_loop`): which runs, and their recorded angles and metrics.
//!
//! # Runs (per loop, on the loop's own paper-fidelity model in LVLH axes)
//! * **short** (500 s; quick: 100 s; output every 0.05 s) with the scenario's reference input on
//!   δe_ref: eccentricity e ∈ {0, 0.1, 0.2} at i = 30° and inclination i ∈ {0°, 15°, 30°} at
//!   e = 0.2;
//! * **long** (10 orbits; quick: 1 orbit; output every 2 s, quick 5 s) with no reference input,
//!   so only the orbital drift δn(t) and the time-varying gravity gradient drive the attitude:
//!   e ∈ {0, 0.1, 0.2} at i = 30° and i ∈ {0°, 30°} at e = 0.2, plus the open loop (C = 0) at
//!   e = 0.2, i = 30° for the open-loop amplitudes the paper compares with.
//!
//! The integrator is the simulator's automatic choice
//! ([`Integrator::Auto`](sim::closed_loop::Integrator::Auto)): exact discretisation when the
//! coefficients are constant (e = 0), an adaptive integrator otherwise; each run keeps its
//! [`RunInfo`](sim::closed_loop::RunInfo). Runs are independent and run in parallel (rayon).
//!
//! Angles are φ, θ, ψ in degrees (`deg = rad · 180/π`), indexed 0, 1, 2.
//!
//! # Runs that are the same computation
//! A run whose fingerprint ([`sim::Study::linear_fingerprint`]: the settings, the initial state
//! and the compiled right-hand side, bit for bit) equals an earlier run's is not integrated
//! again: it takes that run's samples, metrics and run info, which its own integration would
//! reproduce bit for bit. In the full set these are each loop's runs at e = 0.2 and i = 0°
//! (short and long) and 15° (short), the same as at i = 30°: inclination does not enter the
//! paper-fidelity models in LVLH axes, so their tables of the time-varying coefficients are
//! equal bit for bit (the claims' "no inclination effect" is this equality). That is 9 of the
//! 24 time-varying runs, about 30 % of their work. (The lateral and directional open loops are
//! the same Eq. 6 plant with C = 0, but one entry of their A_cl0 is +0 in one and −0 in the
//! other, so they are not taken as one run.)

mod run;

pub use run::{RunResult, RunSpec, record, run, run_specs, study};
pub use sim::study::RecordedAngles;

use crate::{AuditError, AuditOptions};
use rayon::prelude::*;
use scenario::Scenario;
use sim::Study;
use sim::closed_loop::RunFingerprint;

/// A loop of the simulations and the attitude angle its claims measure (0 φ, 1 θ, 2 ψ).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SimulatedLoop {
    /// The scenario's loop name.
    pub name: &'static str,
    /// The angle it controls: θ for longitudinal, φ for lateral, ψ for directional.
    pub angle: usize,
}

/// The three loops, in the paper's order.
pub const SIMULATED_LOOPS: [SimulatedLoop; 3] = [
    SimulatedLoop {
        name: "longitudinal",
        angle: 1,
    },
    SimulatedLoop {
        name: "lateral",
        angle: 0,
    },
    SimulatedLoop {
        name: "directional",
        angle: 2,
    },
];

/// Durations and output steps of the runs (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Short runs, s.
    pub short_s: f64,
    /// Their output step, s.
    pub short_dt_s: f64,
    /// Long runs, s.
    pub long_s: f64,
    /// Their output step, s.
    pub long_dt_s: f64,
}

impl Settings {
    /// The full runs, or the quick ones (module docs).
    pub fn new(sc: &Scenario, options: &AuditOptions) -> Self {
        if options.quick {
            Settings {
                short_s: 100.0,
                short_dt_s: 0.05,
                long_s: sc.orbit.period_s,
                long_dt_s: 5.0,
            }
        } else {
            Settings {
                short_s: 500.0,
                short_dt_s: 0.05,
                long_s: 10.0 * sc.orbit.period_s,
                long_dt_s: 2.0,
            }
        }
    }
}

/// The runs of one loop.
#[derive(Debug, Clone)]
pub struct LoopRuns {
    /// The loop and its angle.
    pub lp: SimulatedLoop,
    /// Its runs, in [`run_specs`] order.
    pub runs: Vec<RunResult>,
}

impl LoopRuns {
    /// The run with these settings.
    pub fn find(
        &self,
        e: f64,
        i_deg: f64,
        long: bool,
        open_loop: bool,
    ) -> Result<&RunResult, AuditError> {
        let spec = RunSpec {
            e,
            i_deg,
            long,
            open_loop,
        };
        self.runs
            .iter()
            .find(|r| r.spec == spec)
            .ok_or_else(|| AuditError::MissingRun {
                loop_name: self.lp.name.into(),
                e,
                i_deg,
                long,
                open_loop,
            })
    }

    /// The largest difference of the loop's angle between i = 30° and i = 0° at e = 0.2, deg:
    /// (short runs, long runs).
    pub fn inclination_effect_deg(&self) -> Result<(f64, f64), AuditError> {
        let a = self.lp.angle;
        let short = self
            .find(0.2, 30.0, false, false)?
            .max_diff(self.find(0.2, 0.0, false, false)?, a);
        let long = self
            .find(0.2, 30.0, true, false)?
            .max_diff(self.find(0.2, 0.0, true, false)?, a);
        Ok((short, long))
    }
}

/// Every simulation run of the three loops.
#[derive(Debug, Clone)]
pub struct SimulationRuns {
    /// Durations and steps.
    pub settings: Settings,
    /// The runs of each loop of [`SIMULATED_LOOPS`], in that order.
    pub loops: Vec<LoopRuns>,
}

impl SimulationRuns {
    /// Runs everything (in parallel), each distinct computation once (module docs).
    pub fn of(sc: &Scenario, options: &AuditOptions) -> Result<Self, AuditError> {
        let st = Settings::new(sc, options);
        let specs = run_specs();
        let jobs: Vec<(usize, RunSpec)> = (0..SIMULATED_LOOPS.len())
            .flat_map(|l| specs.iter().map(move |s| (l, *s)))
            .collect();
        let studies: Vec<Result<Study, AuditError>> = jobs
            .par_iter()
            .map(|(l, rs)| {
                let name = SIMULATED_LOOPS[*l].name;
                let spec = sc
                    .loops
                    .get(name)
                    .ok_or_else(|| AuditError::MissingLoop { name: name.into() })?;
                study(sc, name, spec, *rs, &st)
            })
            .collect();
        // A study whose fingerprint cannot be formed is simply run (its run reports the error).
        let prints: Vec<Option<RunFingerprint>> = studies
            .par_iter()
            .map(|s| {
                s.as_ref()
                    .ok()
                    .and_then(|s| s.linear_fingerprint().ok().flatten())
            })
            .collect();
        // Each job's source: the first job with its fingerprint (itself if none before).
        let source: Vec<usize> = (0..jobs.len())
            .map(|j| {
                prints[j]
                    .as_ref()
                    .and_then(|p| (0..j).find(|&i| prints[i].as_ref() == Some(p)))
                    .unwrap_or(j)
            })
            .collect();
        drop(prints);
        let recorded: Vec<Option<Result<RunResult, AuditError>>> = (0..jobs.len())
            .into_par_iter()
            .map(|j| match (&studies[j], source[j] == j) {
                (Ok(s), true) => {
                    let (l, rs) = jobs[j];
                    Some(record(SIMULATED_LOOPS[l].name, s, rs))
                }
                _ => None,
            })
            .collect();
        let mut loops: Vec<LoopRuns> = SIMULATED_LOOPS
            .iter()
            .map(|lp| LoopRuns {
                lp: *lp,
                runs: Vec::new(),
            })
            .collect();
        // In job order: the first error is the one a run-by-run loop would meet. A shared run's
        // source comes before it, so it is in `results` (or its error was returned).
        let mut results: Vec<RunResult> = Vec::with_capacity(jobs.len());
        for (j, ((study, rec), &(_, rs))) in
            studies.into_iter().zip(recorded).zip(&jobs).enumerate()
        {
            study?;
            let r = match rec {
                Some(r) => r?,
                None => RunResult {
                    spec: rs,
                    recorded: results[source[j]].recorded.clone(),
                },
            };
            results.push(r);
        }
        for (r, &(l, _)) in results.into_iter().zip(&jobs) {
            loops[l].runs.push(r);
        }
        Ok(Self {
            settings: st,
            loops,
        })
    }

    /// The runs of the loop `name`.
    pub fn of_loop(&self, name: &str) -> Result<&LoopRuns, AuditError> {
        self.loops
            .iter()
            .find(|l| l.lp.name == name)
            .ok_or_else(|| AuditError::MissingLoop { name: name.into() })
    }
}
