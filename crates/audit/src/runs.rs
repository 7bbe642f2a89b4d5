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
//! Angles are φ, θ, ψ in degrees (`deg = rad · 180/π`), indexed 0, 1, 2.

mod run;

pub use run::{RunResult, RunSpec, run, run_specs};
pub use sim::study::RecordedAngles;

use crate::{AuditError, AuditOptions};
use rayon::prelude::*;
use scenario::Scenario;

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
    /// Runs everything (in parallel).
    pub fn of(sc: &Scenario, options: &AuditOptions) -> Result<Self, AuditError> {
        let st = Settings::new(sc, options);
        let specs = run_specs();
        let jobs: Vec<(usize, RunSpec)> = (0..SIMULATED_LOOPS.len())
            .flat_map(|l| specs.iter().map(move |s| (l, *s)))
            .collect();
        let results: Vec<Result<(usize, RunResult), AuditError>> = jobs
            .par_iter()
            .map(|(l, rs)| {
                let name = SIMULATED_LOOPS[*l].name;
                let spec = sc
                    .loops
                    .get(name)
                    .ok_or_else(|| AuditError::MissingLoop { name: name.into() })?;
                run(sc, name, spec, *rs, &st).map(|r| (*l, r))
            })
            .collect();
        let mut loops: Vec<LoopRuns> = SIMULATED_LOOPS
            .iter()
            .map(|lp| LoopRuns {
                lp: *lp,
                runs: Vec::new(),
            })
            .collect();
        for r in results {
            let (l, r) = r?;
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
