//! A study: one closed-loop run of a scenario's loop, built and validated in one place.
//!
//! [`Study::new`] takes a validated [`Scenario`], the loop and [`Overrides`] (eccentricity,
//! inclination, duration, output step, input, model, frame, integrator, tolerances, initial
//! state), checks every override once, naming it ([`SimError::InvalidOverride`]'s `field` is
//! the [`Overrides`] field), and builds the orbit, the plant and the closed loop. [`Study::run`]
//! runs it on the model it names:
//! * `paper_eq2`, `paper_eq6`, `physical`: the linear (time-invariant or time-varying) closed
//!   loop, with metrics, optional streaming CSV and progress ([`run_with_metrics`]);
//! * `nonlinear`: the nonlinear platform–rotor closed loop ([`crate::nonlinear::report::run_nonlinear_report`]), side by
//!   side with its linear twin (the same loop on the physical model, same frame and settings).
//!
//! [`Study::run_while`] runs a linear study the same way, handing every output sample to an
//! observer that may cancel it ([`SimError::Cancelled`]): progress and cancellation for a
//! caller that shows a run as it goes (the studio's orbit runs).
//!
//! `dualspin simulate`, `sweep` and the report build their runs here and nowhere else. The
//! complete attitude stability system's flights are built here too: [`Study::system`]
//! ([`system`]: `simulate --system` and the Monte Carlo of the system).
//!
//! Defaults (an override left `None`): e and i from the scenario's orbit; the scenario's
//! duration, step and input; model `paper_eq6` (the paper's simulation model, Eq. 6 with its
//! time-varying terms); frame `equatorial`; integrator `auto`; DOP853 tolerances
//! [`DEFAULT_RTOL`]/[`DEFAULT_ATOL`]; Magnus step [`MAGNUS_STEP_S`]; initial state
//! `equilibrium`.

pub mod system;

use crate::SimError;
use crate::closed_loop::report::{
    RunReport, csv_columns, header, header_lines, run_with_metrics, run_with_metrics_while,
};
use crate::closed_loop::run::{DEFAULT_ATOL, DEFAULT_RTOL, MAGNUS_STEP_S, sample_count};
use crate::closed_loop::{
    AttitudeModel, ClosedLoop, InitialState, Integrator, RunConfig, RunFingerprint, RunInfo,
    fingerprint, simulate_states,
};
use crate::metrics::{AngleMetrics, AngleTracker, MetricsConfig};
use crate::nonlinear::report::{
    NonlinearReport, run_nonlinear_measured, run_nonlinear_report_sensed,
};
use crate::nonlinear::summary::run_nonlinear_summary;
use crate::nonlinear::{
    NonlinearIntegrator, NonlinearRun, NonlinearSample, NonlinearSetup, NonlinearStart,
    NonlinearSummary, NonlinearTrajectory, Sensor,
};
use crate::output::CsvWriter;
use design::{Compensator, Loop};
use model::consistent::ConsistentVector;
use model::nonlinear::{EulerSequence, NonlinearModel};
use model::states::{CONSISTENT_STATES, PHI, PSI, THETA};
use model::timevarying::{PaperTimeVarying, PhysicalTimeVarying};
use model::{ModelId, ReferenceFrame};
use orbit::Orbit;
use scenario::{InputChoice, LoopId, ReferenceInput, Scenario};
use serde::Serialize;
use std::path::Path;

lti::choice! {
    /// Which integrator a study uses (the linear runs: [`Integrator`]; the nonlinear runs:
    /// [`NonlinearIntegrator`]).
    pub enum IntegratorKind("integrator") {
        /// Chosen by the run: exact for time-invariant linear runs, else DOP853.
        Auto = "auto",
        /// Exact zero-/first-order-hold discretisation (time-invariant linear runs).
        Exact = "exact",
        /// Adaptive DOP853 with dense output (`rtol`, `atol`).
        Dop853 = "dop853",
        /// 4th-order Magnus with an exact exponential (linear runs, `magnus_step_s`).
        Magnus4 = "magnus4",
        /// Classical RK4 at the fixed step min(dt, 0.01 s) (nonlinear runs).
        Rk4 = "rk4",
        /// The periodic hold: one-step transitions over the output step tabulated over the
        /// orbit's phase (linear time-varying runs, e ≤ 0.5).
        Periodic = "periodic",
    }
}

lti::choice! {
    /// Where a study starts.
    pub enum InitialKind("initial state") {
        /// The nominal closed loop's equilibrium (balances the physical model's roll bias).
        Equilibrium = "equilibrium",
        /// The nominal, z = 0.
        Zero = "zero",
    }
}

/// The duration of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Span {
    /// Seconds.
    Seconds(f64),
    /// Orbital periods.
    Orbits(f64),
}

/// What a study changes in the scenario (module docs: `None` keeps the default).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Overrides {
    /// Eccentricity, 0 ≤ e < 1.
    pub e: Option<f64>,
    /// Inclination, deg, in [0, 180].
    pub i_deg: Option<f64>,
    /// Duration (field names in errors: `duration_s` or `orbits`).
    pub span: Option<Span>,
    /// Output step, s.
    pub dt_s: Option<f64>,
    /// The reference input's kind or file.
    pub input: Option<InputChoice>,
    /// Input amplitude, V (V·s for an impulse).
    pub amplitude_v: Option<f64>,
    /// Half-width of a doublet, s.
    pub width_s: Option<f64>,
    /// The model.
    pub model: Option<ModelId>,
    /// The reference frame (physical and nonlinear models).
    pub frame: Option<ReferenceFrame>,
    /// The integrator.
    pub integrator: Option<IntegratorKind>,
    /// DOP853 relative tolerance.
    pub rtol: Option<f64>,
    /// DOP853 absolute tolerance.
    pub atol: Option<f64>,
    /// Largest Magnus 4 step, s.
    pub magnus_step_s: Option<f64>,
    /// Largest step of the metrics' grid, s (`None`: resolved to the loop's fastest mode).
    pub metrics_step_s: Option<f64>,
    /// The initial state.
    pub initial: Option<InitialKind>,
    /// The loop's compensator replaced (its sensed state and sign kept); the open loop is
    /// `Compensator::gain_only(0.0)`.
    pub compensator: Option<Compensator>,
    /// The sensor between plant and controller (nonlinear model only; default ideal).
    pub sensor: Option<Sensor>,
    /// Added to the initial state [p q r φ θ ψ δΩ] (rad/s, rad; nonlinear model only).
    pub initial_offset: Option<[f64; CONSISTENT_STATES]>,
}

/// The nonlinear part of a nonlinear study.
#[derive(Debug, Clone)]
struct NonlinearPlan {
    setup: NonlinearSetup,
    design: Loop,
    run: NonlinearRun,
    sensor: Sensor,
    initial_offset: [f64; CONSISTENT_STATES],
}

/// A validated, built run (module docs).
#[derive(Debug, Clone)]
pub struct Study {
    loop_id: LoopId,
    model: ModelId,
    frame: ReferenceFrame,
    e: f64,
    i_deg: f64,
    orbit: Orbit,
    config: RunConfig,
    linear: ClosedLoop,
    nonlinear: Option<NonlinearPlan>,
}

/// What a study produced.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum StudyResult {
    /// A linear run.
    Linear(RunReport),
    /// A nonlinear run and its linear twin on the physical model.
    Nonlinear {
        /// The nonlinear run.
        nonlinear: Box<NonlinearReport>,
        /// The same loop on the linear physical model.
        linear: RunReport,
    },
}

impl StudyResult {
    /// The report of the run on the study's own model: the linear run, or the nonlinear run's
    /// linear twin for a nonlinear study (see [`StudyResult::Nonlinear`] for the nonlinear one).
    pub fn linear(&self) -> &RunReport {
        match self {
            StudyResult::Linear(r) => r,
            StudyResult::Nonlinear { linear, .. } => linear,
        }
    }

    /// Whether the run (either run, for a nonlinear study) diverged.
    pub fn diverged(&self) -> bool {
        match self {
            StudyResult::Linear(r) => r.diverged,
            StudyResult::Nonlinear { nonlinear, linear } => nonlinear.diverged || linear.diverged,
        }
    }
}

fn invalid(field: &'static str, expected: impl Into<String>, found: impl ToString) -> SimError {
    SimError::InvalidOverride {
        field,
        expected: expected.into(),
        found: found.to_string(),
    }
}

/// DOP853 relative tolerances accepted: from 1e-14 (a few ulps of an O(1) state: tighter is
/// rounding noise and an unbounded step count) to 1e-3 (looser turns a stable loop into a
/// "divergence" of integration error; three digits is the least a metric can report).
pub const RTOL_RANGE: (f64, f64) = (1e-14, 1e-3);
/// DOP853 absolute tolerances accepted, rad(/s): from 1e-20 to 1e-8 (the paper reports
/// long-period motions of 1e-8 deg ≈ 2e-10 rad; an absolute error of 1e-8 rad would hide them).
pub const ATOL_RANGE: (f64, f64) = (1e-20, 1e-8);
/// Most Magnus 4 steps a run may take (each a matrix exponential: 1e8 is hours of work).
pub const MAX_MAGNUS_STEPS: f64 = 1e8;

/// A number as a user reads it: plain, or in exponent form when it is very large or small
/// (`1e308`, not 309 digits).
fn show(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-4..1e6).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        v.to_string()
    }
}

fn within(field: &'static str, v: f64, (lo, hi): (f64, f64)) -> Result<f64, SimError> {
    if v.is_finite() && (lo..=hi).contains(&v) {
        Ok(v)
    } else {
        Err(invalid(
            field,
            format!("a value in [{lo:e}, {hi:e}]"),
            show(v),
        ))
    }
}

fn positive(field: &'static str, v: f64) -> Result<f64, SimError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(invalid(field, "a positive finite number", show(v)))
    }
}

impl Study {
    /// Validates `overrides` against `scenario` and builds the run of loop `loop_id`.
    pub fn new(scenario: &Scenario, loop_id: LoopId, o: &Overrides) -> Result<Self, SimError> {
        let e = o.e.unwrap_or(scenario.orbit.e);
        if !(e.is_finite() && (0.0..1.0).contains(&e)) {
            return Err(invalid("e", "an eccentricity 0 <= e < 1", e));
        }
        let i_deg = o.i_deg.unwrap_or(scenario.orbit.i_deg);
        if !(i_deg.is_finite() && (0.0..=180.0).contains(&i_deg)) {
            return Err(invalid("i_deg", "an inclination in [0, 180] deg", i_deg));
        }
        // An orbit the override makes unflyable (perigee below the surface) names the override.
        let orbit = scenario
            .orbit_at(e, i_deg)
            .map_err(|err| match (err, o.e) {
                (
                    scenario::ScenarioError::OutOfRange {
                        expected, found, ..
                    },
                    Some(_),
                ) => invalid("e", expected, found),
                (err, _) => err.into(),
            })?;
        let model = o.model.unwrap_or(ModelId::PaperEq6);
        let frame = o.frame.unwrap_or(ReferenceFrame::Equatorial);
        let mut spec = scenario.loops.of(loop_id).clone();
        if let Some(c) = &o.compensator {
            spec.compensator = c.clone();
        }
        // The linear loop: the model itself, or the nonlinear model's twin on `physical`.
        let elements = scenario.spacecraft.paper_elements;
        let (n0, mu) = (orbit.mean_motion_rad_s(), orbit.mu_km3_s2());
        let plant = match model {
            ModelId::PaperEq2 => AttitudeModel::Paper(PaperTimeVarying::new(
                &elements.without_gravity_gradient(),
                n0,
                mu,
            )?),
            ModelId::PaperEq6 => AttitudeModel::Paper(PaperTimeVarying::new(&elements, n0, mu)?),
            ModelId::Physical | ModelId::Nonlinear => AttitudeModel::Physical(
                PhysicalTimeVarying::new(&scenario.spacecraft.physical, frame)?,
            ),
        };
        let linear = ClosedLoop::new(
            loop_id.name(),
            plant,
            spec.sensed,
            spec.compensator.clone(),
            spec.feedback,
        )?;
        let duration_s = match o.span {
            Some(Span::Seconds(d)) => positive("duration_s", d)?,
            Some(Span::Orbits(n)) => positive("orbits", n)? * orbit.period_s(),
            None => scenario.simulation.duration_s,
        };
        let dt_s = positive("dt_s", o.dt_s.unwrap_or(scenario.simulation.dt_s))?;
        if dt_s > duration_s {
            return Err(invalid(
                "dt_s",
                format!("an output step at most the duration {duration_s} s"),
                dt_s,
            ));
        }
        let input = reference_input(&scenario.simulation.input, o)?;
        let rtol = within("rtol", o.rtol.unwrap_or(DEFAULT_RTOL), RTOL_RANGE)?;
        let atol = within("atol", o.atol.unwrap_or(DEFAULT_ATOL), ATOL_RANGE)?;
        let kind = o.integrator.unwrap_or(IntegratorKind::Auto);
        let integrator = match (kind, model) {
            (IntegratorKind::Auto | IntegratorKind::Rk4, ModelId::Nonlinear) => Integrator::Auto,
            (IntegratorKind::Auto, _) => Integrator::Auto,
            (IntegratorKind::Exact, ModelId::Nonlinear)
            | (IntegratorKind::Magnus4, ModelId::Nonlinear)
            | (IntegratorKind::Periodic, ModelId::Nonlinear) => {
                return Err(invalid(
                    "integrator",
                    "auto, dop853 or rk4 with the nonlinear model",
                    kind,
                ));
            }
            (IntegratorKind::Rk4, _) => {
                return Err(invalid(
                    "integrator",
                    "auto, exact, dop853, magnus4 or periodic with a linear model (rk4 is for the nonlinear model)",
                    kind,
                ));
            }
            (IntegratorKind::Exact, _) => Integrator::Exact,
            (IntegratorKind::Dop853, _) => Integrator::Dop853 { rtol, atol },
            (IntegratorKind::Periodic, _) => Integrator::Periodic,
            (IntegratorKind::Magnus4, _) => {
                let step_s = positive("magnus_step_s", o.magnus_step_s.unwrap_or(MAGNUS_STEP_S))?;
                if duration_s / step_s > MAX_MAGNUS_STEPS {
                    return Err(invalid(
                        "magnus_step_s",
                        format!(
                            "a step of at least {:e} s (at most {MAX_MAGNUS_STEPS:e} steps over {duration_s} s)",
                            duration_s / MAX_MAGNUS_STEPS
                        ),
                        show(step_s),
                    ));
                }
                Integrator::Magnus4 { step_s }
            }
        };
        let initial = match o.initial.unwrap_or(InitialKind::Equilibrium) {
            InitialKind::Equilibrium => InitialState::Equilibrium,
            InitialKind::Zero => InitialState::Zero,
        };
        let metrics_step_s = o
            .metrics_step_s
            .map(|s| positive("metrics_step_s", s))
            .transpose()?;
        let config = RunConfig {
            duration_s,
            dt_s,
            input,
            integrator,
            initial,
            metrics_step_s,
        };
        sample_count(&config)?;
        if model != ModelId::Nonlinear {
            if o.sensor.is_some() {
                return Err(invalid(
                    "sensor",
                    "no sensor model except with the nonlinear model",
                    model,
                ));
            }
            if o.initial_offset.is_some() {
                return Err(invalid(
                    "initial_offset",
                    "no initial offset except with the nonlinear model",
                    model,
                ));
            }
        }
        let sensor = o.sensor.unwrap_or(Sensor::IDEAL);
        for (field, v) in [
            ("sensor.bias", sensor.bias),
            ("sensor.noise_sigma", sensor.noise_sigma),
        ] {
            if !v.is_finite() {
                return Err(invalid(field, "a finite number", v));
            }
        }
        if sensor.noise_sigma < 0.0 {
            return Err(invalid(
                "sensor.noise_sigma",
                "a standard deviation >= 0",
                sensor.noise_sigma,
            ));
        }
        positive("sensor.noise_step_s", sensor.noise_step_s)?;
        let initial_offset = o.initial_offset.unwrap_or([0.0; CONSISTENT_STATES]);
        if let Some(v) = initial_offset.iter().find(|v| !v.is_finite()) {
            return Err(invalid("initial_offset", "finite numbers", v));
        }
        let nonlinear = match model {
            ModelId::Nonlinear => Some(NonlinearPlan {
                setup: NonlinearSetup {
                    model: NonlinearModel::from_params(&scenario.spacecraft.physical)?,
                    orbit,
                    frame,
                    sequence: EulerSequence::Euler321,
                },
                design: scenario.build_loop(loop_id.name(), &spec)?,
                run: NonlinearRun {
                    duration_s,
                    integrator: match kind {
                        IntegratorKind::Rk4 => NonlinearIntegrator::Rk4 {
                            step_s: dt_s.min(0.01),
                        },
                        IntegratorKind::Dop853 => NonlinearIntegrator::Dop853 { rtol, atol },
                        _ => NonlinearIntegrator::default(),
                    },
                    output_step_s: dt_s,
                },
                sensor,
                initial_offset,
            }),
            _ => None,
        };
        Ok(Self {
            loop_id,
            model,
            frame,
            e,
            i_deg,
            orbit,
            config,
            linear,
            nonlinear,
        })
    }

    /// The loop.
    pub fn loop_id(&self) -> LoopId {
        self.loop_id
    }
    /// The model.
    pub fn model(&self) -> ModelId {
        self.model
    }
    /// The reference frame.
    pub fn frame(&self) -> ReferenceFrame {
        self.frame
    }
    /// Eccentricity.
    pub fn e(&self) -> f64 {
        self.e
    }
    /// Inclination as given, deg (the orbit holds radians, whose conversion back would print 30°
    /// as 29.999999999999996).
    pub fn i_deg(&self) -> f64 {
        self.i_deg
    }
    /// The orbit.
    pub fn orbit(&self) -> &Orbit {
        &self.orbit
    }
    /// The linear run's settings (duration, step, input, integrator, initial state).
    pub fn config(&self) -> &RunConfig {
        &self.config
    }
    /// The linear closed loop (for a nonlinear study, its twin on the physical model).
    pub fn closed_loop(&self) -> &ClosedLoop {
        &self.linear
    }
    /// The fingerprint of a linear study's run ([`crate::closed_loop::fingerprint`]): two
    /// studies with equal fingerprints record the same angles, metrics and run info
    /// ([`Study::record`]) bit for bit, so one recording serves both. `None` for a nonlinear
    /// study (its nonlinear run is not fingerprinted) and for a run that is not fingerprinted
    /// (time-invariant, or e > 0.5).
    pub fn linear_fingerprint(&self) -> Result<Option<RunFingerprint>, SimError> {
        if self.nonlinear.is_some() {
            return Ok(None);
        }
        fingerprint(&self.linear, &self.orbit, &self.config)
    }

    /// Output samples the run will emit.
    pub fn samples(&self) -> u64 {
        sample_count(&self.config).expect("validated in Study::new")
    }

    /// The CSV columns of this study's time series.
    pub fn csv_columns(&self) -> Vec<String> {
        match self.nonlinear {
            None => csv_columns(&self.linear),
            Some(_) => NONLINEAR_COLUMNS.iter().map(|c| c.to_string()).collect(),
        }
    }

    /// Header lines for a CSV file of this study.
    pub fn csv_header_lines(&self) -> Vec<String> {
        let mut h = header(&self.linear, &self.orbit, &self.config);
        h.i_deg = self.i_deg;
        match &self.nonlinear {
            None => header_lines(&h, &self.config.integrator),
            Some(plan) => vec![
                "dualspin nonlinear simulation".into(),
                format!(
                    "loop {}, frame {}, e = {}, i = {} deg, input {}",
                    self.loop_id, self.frame, self.e, self.i_deg, h.input
                ),
                format!("integrator {}", plan.run.integrator.describe()),
            ],
        }
    }

    /// Creates the CSV writer of this study's time series at `path` (written to a temporary
    /// file, renamed into place by [`CsvWriter::finish`]).
    pub fn csv_writer(&self, path: &Path) -> Result<CsvWriter, SimError> {
        CsvWriter::create(path, &self.csv_header_lines(), &self.csv_columns())
    }

    /// Runs a linear study as [`Study::run`] does (the same metrics, pointing and report),
    /// handing every output sample to `observe` ([`crate::closed_loop::Sample`]: its index out
    /// of [`Study::samples`], time and closed-loop state), which may stop it: when `observe`
    /// returns `ControlFlow::Break`, the run ends after that sample with
    /// [`SimError::Cancelled`]. This is how a caller shows progress and cancels (the studio's
    /// orbit runs). A nonlinear study is refused (`model`): its integrator is not observable.
    pub fn run_while(
        &self,
        csv: Option<&mut CsvWriter>,
        observe: &mut dyn FnMut(&crate::closed_loop::Sample<'_>) -> std::ops::ControlFlow<()>,
    ) -> Result<StudyResult, SimError> {
        if self.nonlinear.is_some() {
            return Err(invalid(
                "model",
                "a linear model (paper_eq2, paper_eq6, physical) for an observed run",
                self.model,
            ));
        }
        let mut r = run_with_metrics_while(&self.linear, &self.orbit, &self.config, csv, observe)?;
        r.header.i_deg = self.i_deg;
        Ok(StudyResult::Linear(r))
    }

    /// Runs the study, writing every sample to `csv` if given and calling `progress(k)` with
    /// the sample index now and then (linear runs).
    pub fn run(
        &self,
        csv: Option<&mut CsvWriter>,
        progress: &dyn Fn(u64),
    ) -> Result<StudyResult, SimError> {
        let Some(plan) = &self.nonlinear else {
            let mut r = run_with_metrics(&self.linear, &self.orbit, &self.config, csv, progress)?;
            r.header.i_deg = self.i_deg;
            return Ok(StudyResult::Linear(r));
        };
        // The samples stream into the CSV as they are computed: nothing is kept. A write
        // error is kept and returned after the run (the integrator's sink cannot stop it).
        let mut written: Result<(), SimError> = Ok(());
        let mut csv = csv;
        let mut row = [0.0; NONLINEAR_COLUMNS.len()];
        let nl = self.run_nonlinear_streaming(plan, |s| {
            let (Some(w), Ok(())) = (csv.as_deref_mut(), &written) else {
                return;
            };
            row[0] = s.t_s;
            for i in 0..CONSISTENT_STATES {
                row[1 + i] = if (3..6).contains(&i) {
                    s.state[i].to_degrees()
                } else {
                    s.state[i]
                };
            }
            row[8] = s.nutation_rad.to_degrees();
            row[9] = s.delta_e_v;
            written = w.row(&row);
        })?;
        written?;
        let mut linear = run_with_metrics(&self.linear, &self.orbit, &self.config, None, &|_| {})?;
        linear.header.i_deg = self.i_deg;
        Ok(StudyResult::Nonlinear {
            nonlinear: Box::new(nl),
            linear,
        })
    }
}

/// A run's roll, pitch and yaw (φ, θ, ψ) in degrees at the output times, with their metrics:
/// what a figure of the run needs.
#[derive(Debug, Clone)]
pub struct RecordedAngles {
    /// Output times, s.
    pub t_s: Vec<f64>,
    /// φ, θ, ψ at `t_s`, deg.
    pub angles_deg: [Vec<f64>; 3],
    /// Metrics of φ, θ, ψ.
    pub metrics: [AngleMetrics; 3],
    /// The simulator's settings and work.
    pub info: RunInfo,
}

/// A study's runs with their angle series kept ([`Study::record`]).
#[derive(Debug, Clone)]
pub struct Recorded {
    /// The linear run (for a nonlinear study, its twin on the physical model).
    pub linear: RecordedAngles,
    /// For a nonlinear study: its report and φ, θ, ψ (deg) at the same output times.
    pub nonlinear: Option<(NonlinearReport, [Vec<f64>; 3])>,
}

impl Study {
    /// Runs the study keeping every output sample's angles (memory: three f64 per sample and
    /// run, bounded by the sample count [`Study::new`] checked).
    pub fn record(&self) -> Result<Recorded, SimError> {
        let mc = MetricsConfig::new(self.config.duration_s);
        let mut trackers = [
            AngleTracker::new(mc),
            AngleTracker::new(mc),
            AngleTracker::new(mc),
        ];
        let mut t_s = Vec::new();
        let mut angles_deg: [Vec<f64>; 3] = Default::default();
        // The angles only: the samples' δn is not evaluated.
        let info = simulate_states(&self.linear, &self.orbit, &self.config, |s| {
            t_s.push(s.t_s);
            for (j, idx) in [PHI, THETA, PSI].into_iter().enumerate() {
                let v = s.z[idx].to_degrees();
                angles_deg[j].push(v);
                trackers[j].push(s.t_s, v);
            }
        })?;
        let linear = RecordedAngles {
            t_s,
            angles_deg,
            metrics: trackers.map(|t| t.finish()),
            info,
        };
        let nonlinear = match &self.nonlinear {
            None => None,
            Some(plan) => {
                let (nl, traj) = self.run_nonlinear(plan)?;
                let deg = [PHI, THETA, PSI]
                    .map(|i| traj.states.iter().map(|s| s[i].to_degrees()).collect());
                Some((nl, deg))
            }
        };
        Ok(Recorded { linear, nonlinear })
    }

    /// The nonlinear run alone, measured as it streams, nothing kept
    /// ([`crate::nonlinear::summary`]: pointing, nutation damping time, peak voltage,
    /// divergence); `None` for a linear study. No linear twin is run. The sensor and initial
    /// offset of the [`Overrides`] apply here as in [`Study::run`] and [`Study::record`].
    pub fn run_summary(&self) -> Option<Result<NonlinearSummary, SimError>> {
        let plan = self.nonlinear.as_ref()?;
        let (x0, xc0) = self.nonlinear_start();
        Some(run_nonlinear_summary(
            &plan.setup,
            &plan.design,
            &self.config.input,
            &NonlinearStart { x0: &x0, xc0: &xc0 },
            &plan.sensor,
            &plan.run,
        ))
    }

    /// The nonlinear run of `plan` from [`Self::nonlinear_start`], its header inclination the
    /// user's degrees.
    fn run_nonlinear(
        &self,
        plan: &NonlinearPlan,
    ) -> Result<(NonlinearReport, NonlinearTrajectory), SimError> {
        let (x0, xc0) = self.nonlinear_start();
        let (mut nl, traj) = run_nonlinear_report_sensed(
            &plan.setup,
            Some(&plan.design),
            &self.config.input,
            &NonlinearStart { x0: &x0, xc0: &xc0 },
            &plan.sensor,
            &plan.run,
        )?;
        nl.i_deg = self.i_deg;
        Ok((nl, traj))
    }

    /// [`Self::run_nonlinear`] handing each sample to `on_sample` instead of keeping them.
    fn run_nonlinear_streaming(
        &self,
        plan: &NonlinearPlan,
        on_sample: impl FnMut(&NonlinearSample),
    ) -> Result<NonlinearReport, SimError> {
        let (x0, xc0) = self.nonlinear_start();
        let (mut nl, _) = run_nonlinear_measured(
            &plan.setup,
            Some(&plan.design),
            &self.config.input,
            &NonlinearStart { x0: &x0, xc0: &xc0 },
            &plan.sensor,
            &plan.run,
            on_sample,
        )?;
        nl.i_deg = self.i_deg;
        Ok(nl)
    }

    /// The nonlinear run's start: the linear twin's closed-loop equilibrium [x, x_C] (which
    /// balances the roll bias) or zero, as the plant state and the compensator state, with the
    /// initial offset added to the plant state.
    fn nonlinear_start(&self) -> (ConsistentVector, Vec<f64>) {
        let z0 = match self.config.initial {
            InitialState::Zero => Vec::new(),
            _ => self.linear.equilibrium().unwrap_or_default(),
        };
        let mut x0 = ConsistentVector::zeros();
        for (k, v) in z0.iter().take(CONSISTENT_STATES).enumerate() {
            x0[k] = *v;
        }
        if let Some(plan) = &self.nonlinear {
            for (k, d) in plan.initial_offset.iter().enumerate() {
                x0[k] += d;
            }
        }
        (x0, z0.get(CONSISTENT_STATES..).unwrap_or(&[]).to_vec())
    }
}

/// The columns of a nonlinear study's CSV file.
const NONLINEAR_COLUMNS: [&str; 10] = [
    "t_s",
    "p_rad_s",
    "q_rad_s",
    "r_rad_s",
    "phi_deg",
    "theta_deg",
    "psi_deg",
    "delta_omega_rad_s",
    "nutation_deg",
    "delta_e_v",
];

/// The reference input: the scenario's, with the kind or file, amplitude and width overridden.
fn reference_input(scenario: &ReferenceInput, o: &Overrides) -> Result<ReferenceInput, SimError> {
    let (kind, amp, width) = scenario
        .kind_parts()
        .unwrap_or((scenario::InputKind::None, 1.0, 1.0));
    let amp = o.amplitude_v.unwrap_or(amp);
    if !amp.is_finite() {
        return Err(invalid("amplitude_v", "a finite number", amp));
    }
    let width = positive("width_s", o.width_s.unwrap_or(width))?;
    let input = match &o.input {
        None => ReferenceInput::of_kind(kind, amp, width),
        Some(InputChoice::Kind(k)) => ReferenceInput::of_kind(*k, amp, width),
        Some(InputChoice::File(path)) => ReferenceInput::from_csv_file(path).map_err(|e| {
            invalid(
                "input",
                "none, impulse, step, doublet, or a readable `t,value` CSV file",
                format!("{} ({e})", path.display()),
            )
        })?,
    };
    Ok(input)
}
