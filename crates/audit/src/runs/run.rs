//! One run of the simulations: its settings and its result.

use super::RecordedAngles;
use super::Settings;
use crate::AuditError;
use design::Compensator;
use scenario::{InputChoice, InputKind, LoopId, LoopSpec, Scenario};
use sim::{InitialKind, Overrides, Span, Study};

/// Which run: orbit, short (scenario's input) or long (drift only), closed or open loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSpec {
    /// Eccentricity.
    pub e: f64,
    /// Inclination, deg.
    pub i_deg: f64,
    /// The long, drift-only run.
    pub long: bool,
    /// The open loop (C = 0).
    pub open_loop: bool,
}

/// One run's recorded angles and metrics.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// Which run.
    pub spec: RunSpec,
    /// φ, θ, ψ (deg) with their metrics and the simulator's settings.
    pub recorded: RecordedAngles,
}

impl RunResult {
    /// The angle `angle` (deg) at the first output time not before `t_s` (the last one when
    /// the run is shorter; NaN for an empty run).
    pub fn value_at(&self, angle: usize, t_s: f64) -> f64 {
        let t = &self.recorded.t_s;
        let k = t
            .partition_point(|x| *x < t_s)
            .min(t.len().saturating_sub(1));
        self.recorded.angles_deg[angle]
            .get(k)
            .copied()
            .unwrap_or(f64::NAN)
    }

    /// The long-period range of an angle: the metrics' range after the transient when there is
    /// one, else (no decaying transient, e.g. the open loop) the whole run's range.
    pub fn long_range(&self, angle: usize) -> (f64, f64) {
        let m = &self.recorded.metrics[angle];
        if m.transient_end_s.is_some() {
            (m.long_period_min_deg, m.long_period_max_deg)
        } else {
            self.recorded.angles_deg[angle]
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                    (a.min(*v), b.max(*v))
                })
        }
    }

    /// Largest |difference| of an angle between two runs on the same grid.
    pub fn max_diff(&self, other: &RunResult, angle: usize) -> f64 {
        self.recorded.angles_deg[angle]
            .iter()
            .zip(&other.recorded.angles_deg[angle])
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    }

    /// The last output time, s (0 for an empty run).
    pub fn end_s(&self) -> f64 {
        self.recorded.t_s.last().copied().unwrap_or(0.0)
    }
}

/// One run of the loop `name` (`spec`) with the settings `st`.
pub fn run(
    sc: &Scenario,
    name: &str,
    spec: &LoopSpec,
    rs: RunSpec,
    st: &Settings,
) -> Result<RunResult, AuditError> {
    let study = study(sc, name, spec, rs, st)?;
    record(name, &study, rs)
}

/// What a run is called in an error.
fn what(name: &str, rs: RunSpec) -> String {
    format!("{name} run e = {}, i = {}°", rs.e, rs.i_deg)
}

/// Runs `study`, the run `rs` of the loop `name` ([`study`]).
pub fn record(name: &str, study: &Study, rs: RunSpec) -> Result<RunResult, AuditError> {
    let recorded = study
        .record()
        .map_err(AuditError::sim(what(name, rs)))?
        .linear;
    Ok(RunResult { spec: rs, recorded })
}

/// The study of the run `rs` of the loop `name` (`spec`) with the settings `st`, not yet run.
pub fn study(
    sc: &Scenario,
    name: &str,
    spec: &LoopSpec,
    rs: RunSpec,
    st: &Settings,
) -> Result<Study, AuditError> {
    let loop_id = LoopId::parse(name).ok_or_else(|| AuditError::MissingLoop {
        name: name.to_string(),
    })?;
    let (duration_s, dt_s) = if rs.long {
        (st.long_s, st.long_dt_s)
    } else {
        (st.short_s, st.short_dt_s)
    };
    let overrides = Overrides {
        e: Some(rs.e),
        i_deg: Some(rs.i_deg),
        span: Some(Span::Seconds(duration_s)),
        dt_s: Some(dt_s),
        // The long runs are driven by the orbit alone; the short ones by the scenario's input.
        input: rs.long.then_some(InputChoice::Kind(InputKind::None)),
        model: Some(spec.model),
        initial: Some(InitialKind::Zero),
        compensator: if rs.open_loop {
            Some(Compensator::gain_only(0.0).map_err(AuditError::design("open loop"))?)
        } else {
            None
        },
        ..Overrides::default()
    };
    Study::new(sc, loop_id, &overrides).map_err(AuditError::sim(what(name, rs)))
}

/// Every run of one loop, in a fixed order (module docs of [`super`]).
pub fn run_specs() -> Vec<RunSpec> {
    let mut v = Vec::new();
    for long in [false, true] {
        for e in [0.0, 0.1, 0.2] {
            v.push(RunSpec {
                e,
                i_deg: 30.0,
                long,
                open_loop: false,
            });
        }
        v.push(RunSpec {
            e: 0.2,
            i_deg: 0.0,
            long,
            open_loop: false,
        });
        if !long {
            v.push(RunSpec {
                e: 0.2,
                i_deg: 15.0,
                long,
                open_loop: false,
            });
        }
    }
    v.push(RunSpec {
        e: 0.2,
        i_deg: 30.0,
        long: true,
        open_loop: true,
    });
    v
}
