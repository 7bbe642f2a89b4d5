//! The simulation runs behind the figures: which orbits, how long, and one closed-loop run
//! recorded as roll, pitch and yaw in degrees with their metrics.

use crate::ReportError;
use crate::content::build::ReportOptions;
use crate::figures::Series;
use design::Compensator;
use model::states::{PHI, PSI, THETA};
use model::timevarying::{PaperTimeVarying, PhysicalTimeVarying, ReferenceFrame};
use orbit::{AnomalyAtEpoch, Orbit};
use scenario::ReferenceInput;
use scenario::{LoopSpec, ModelId, Scenario};
use sim::SimError;
use sim::closed_loop::{
    AttitudeModel, ClosedLoop, InitialState, Integrator, RunConfig, RunInfo, simulate,
};
use sim::metrics::{AngleMetrics, AngleTracker, MetricsConfig};

#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct RunSpec {
    pub(super) e: f64,
    pub(super) i_deg: f64,
    pub(super) long: bool,
    pub(super) open_loop: bool,
}

#[derive(Debug, Clone)]
pub(super) struct RunResult {
    pub(super) spec: RunSpec,
    pub(super) t_s: Vec<f64>,
    /// φ, θ, ψ in degrees.
    pub(super) angles_deg: [Vec<f64>; 3],
    pub(super) metrics: [AngleMetrics; 3],
    pub(super) info: RunInfo,
}

impl RunResult {
    pub(super) fn series(&self, angle: usize, name: String) -> Series {
        Series {
            name,
            x: self.t_s.clone(),
            y: self.angles_deg[angle].clone(),
        }
    }

    pub(super) fn value_at(&self, angle: usize, t_s: f64) -> f64 {
        let k = self
            .t_s
            .partition_point(|t| *t < t_s)
            .min(self.t_s.len().saturating_sub(1));
        self.angles_deg[angle].get(k).copied().unwrap_or(f64::NAN)
    }

    /// The long-period range of an angle: the metrics' range after the transient when there is
    /// one, else (no decaying transient, e.g. the open loop) the whole run's range.
    pub(super) fn long_range(&self, angle: usize) -> (f64, f64) {
        let m = &self.metrics[angle];
        if m.transient_end_s.is_some() {
            (m.long_period_min_deg, m.long_period_max_deg)
        } else {
            self.angles_deg[angle]
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                    (a.min(*v), b.max(*v))
                })
        }
    }

    /// Largest |difference| of an angle between two runs on the same grid.
    pub(super) fn max_diff(&self, other: &RunResult, angle: usize) -> f64 {
        self.angles_deg[angle]
            .iter()
            .zip(&other.angles_deg[angle])
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    }
}

pub(super) struct Settings {
    pub(super) short_s: f64,
    pub(super) short_dt_s: f64,
    pub(super) long_s: f64,
    pub(super) long_dt_s: f64,
}

pub(super) fn settings(sc: &Scenario, o: &ReportOptions) -> Settings {
    if o.quick {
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

pub(super) fn run(
    sc: &Scenario,
    name: &str,
    spec: &LoopSpec,
    rs: RunSpec,
    st: &Settings,
) -> Result<RunResult, ReportError> {
    let what = format!("{name} run e = {}, i = {}°", rs.e, rs.i_deg);
    let orbit = scenario_orbit(sc, rs.e, rs.i_deg, what.clone())?;
    let n0 = orbit.mean_motion_rad_s();
    let mu = orbit.mu_km3_s2();
    let elements = sc.spacecraft.paper_elements;
    let model_err = ReportError::model(what.clone());
    let model = match spec.model {
        ModelId::PaperEq2 => AttitudeModel::Paper(
            PaperTimeVarying::new(&elements.without_gravity_gradient(), n0, mu)
                .map_err(model_err)?,
        ),
        ModelId::PaperEq6 => {
            AttitudeModel::Paper(PaperTimeVarying::new(&elements, n0, mu).map_err(model_err)?)
        }
        ModelId::Physical | ModelId::Nonlinear => AttitudeModel::Physical(
            PhysicalTimeVarying::new(&sc.spacecraft.physical, ReferenceFrame::Equatorial)
                .map_err(model_err)?,
        ),
    };
    let compensator = if rs.open_loop {
        Compensator::gain_only(0.0).map_err(ReportError::design("open loop"))?
    } else {
        spec.compensator.clone()
    };
    let sim_err = |source| ReportError::Sim {
        what: what.clone(),
        source,
    };
    let cl =
        ClosedLoop::new(name, model, spec.sensed, compensator, spec.feedback).map_err(sim_err)?;
    let (duration_s, dt_s) = if rs.long {
        (st.long_s, st.long_dt_s)
    } else {
        (st.short_s, st.short_dt_s)
    };
    let cfg = RunConfig {
        duration_s,
        dt_s,
        input: if rs.long {
            ReferenceInput::None
        } else {
            sc.simulation.input.clone()
        },
        integrator: Integrator::Auto,
        initial: InitialState::Zero,
    };
    let rec = record_angles(&cl, &orbit, &cfg).map_err(sim_err)?;
    Ok(RunResult {
        spec: rs,
        t_s: rec.t_s,
        angles_deg: rec.angles_deg,
        metrics: rec.metrics,
        info: rec.info,
    })
}

/// The scenario's orbit (period, node, argument of perigee, anomaly at epoch) with eccentricity
/// `e` and inclination `i_deg`, named `what` in errors.
pub(crate) fn scenario_orbit(
    sc: &Scenario,
    e: f64,
    i_deg: f64,
    what: impl Into<String>,
) -> Result<Orbit, ReportError> {
    let o = &sc.orbit;
    Orbit::from_period(
        o.period_s,
        e,
        i_deg.to_radians(),
        o.raan_deg.to_radians(),
        o.argp_deg.to_radians(),
        AnomalyAtEpoch::Mean(o.mean_anomaly_deg.to_radians()),
    )
    .map_err(|source| ReportError::Orbit {
        what: what.into(),
        source,
    })
}

/// One closed-loop run recorded as roll, pitch and yaw (φ, θ, ψ) in degrees.
pub(crate) struct RecordedAngles {
    /// Output times, s.
    pub t_s: Vec<f64>,
    /// φ, θ, ψ at `t_s`, deg.
    pub angles_deg: [Vec<f64>; 3],
    /// Their metrics over the run's duration ([`MetricsConfig::new`]).
    pub metrics: [AngleMetrics; 3],
    /// What the simulator used.
    pub info: RunInfo,
}

/// Runs `cl` in `orbit` with `cfg` and records φ, θ, ψ in degrees with their metrics.
pub(crate) fn record_angles(
    cl: &ClosedLoop,
    orbit: &Orbit,
    cfg: &RunConfig,
) -> Result<RecordedAngles, SimError> {
    let mc = MetricsConfig::new(cfg.duration_s);
    let mut trackers = [
        AngleTracker::new(mc),
        AngleTracker::new(mc),
        AngleTracker::new(mc),
    ];
    let mut t_s = Vec::new();
    let mut angles_deg: [Vec<f64>; 3] = Default::default();
    let info = simulate(cl, orbit, cfg, |s| {
        t_s.push(s.t_s);
        for (j, idx) in [PHI, THETA, PSI].into_iter().enumerate() {
            let v = s.z[idx].to_degrees();
            angles_deg[j].push(v);
            trackers[j].push(s.t_s, v);
        }
    })?;
    Ok(RecordedAngles {
        t_s,
        angles_deg,
        metrics: trackers.map(|t| t.finish()),
        info,
    })
}

pub(super) fn run_specs() -> Vec<RunSpec> {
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

pub(super) fn find(
    runs: &[RunResult],
    e: f64,
    i_deg: f64,
    long: bool,
    open_loop: bool,
) -> Result<&RunResult, ReportError> {
    runs.iter()
        .find(|r| {
            r.spec
                == RunSpec {
                    e,
                    i_deg,
                    long,
                    open_loop,
                }
        })
        .ok_or_else(|| ReportError::BadFigureData {
            figure: format!("run e = {e}, i = {i_deg}"),
            problem: "missing".into(),
        })
}
