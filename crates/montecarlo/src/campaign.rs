//! A campaign: the nominal run, its dispersions, and case k built and run from (seed, k).
//!
//! Each case is a nonlinear closed-loop [`Study`] (model `nonlinear`, the scenario's frame
//! default `equatorial`, DOP853 at its default tolerances) of the chosen loop with the paper's
//! compensator or the tuned one (`audit::corrected`: the scenario's compensator re-tuned on the
//! consistent model for the corrected criterion, computed once per campaign, deterministic),
//! over `orbits` orbital periods at output step `dt_s`, started from the nominal closed loop's
//! equilibrium plus the drawn initial state, under the scenario's reference input. Its
//! parameters are the nominal ones plus the deviations drawn for case k ([`crate::sample`]);
//! a case failing a physical check is [`Status::Rejected`] and not run. A run that stops on a
//! non-finite state or an exhausted step budget is [`Status::Failed`] and counts as diverged.
//!
//! Nominal values: the scenario's physical parameters, the run's e and i (`--e`/`--i-deg`, else
//! the scenario's orbit), the scenario's mean anomaly at epoch, the `[montecarlo]` sensor noise
//! (default 0) and zero sensor bias and initial offsets.
//!
//! # The attitude system
//! With [`CampaignSpec::system`] set, each case is instead a flight of the complete attitude
//! stability system ([`sim::Study::system`]: despin controller, thrusters, ANC, spin-axis
//! control; RK4 at `[system.evaluation] step_s`) in the chosen orbit preset with the chosen
//! fault, over `orbits` of the preset's periods (longer than `[system.evaluation]
//! transient_s`: the pointing is measured after it), no sample kept. The despin controller is
//! designed once, on the nominal vehicle (`design::system::design_despin`), and flown on every
//! dispersed one. Nominal values there: the preset's e, i (or `--e`/`--i-deg`) and mean anomaly
//! (0), the `[system.thrusters]` misalignment and impulse error (`impulse_scale − 1`), the
//! `[system.evaluation]` start; the sensor errors are `[system.sensors]`' with the noise seed
//! drawn from (seed, k) ([`crate::sample::noise_key`]). Its metrics: N–S and E–W pointing after
//! the transient, the nutation damping time (the last time in the transient at which the
//! nutation angle exceeds 1/e of its initial value), the largest nutation angle and |δe|, and the
//! thruster impulse (the only campaigns whose impulse is not 0). `loop_id`, `design` and `dt_s`
//! are not used (the flight's step is the system's).
//!
//! A dispersion that does not exist in what is flown is refused when the campaign is built,
//! naming the field: the thruster parameters in a loop campaign, the loop sensor's bias and
//! noise (and a non-zero `[montecarlo] sensor_noise_sigma`) in a system campaign.
//!
//! Initial nutation ν: the roll rate p₀ = tan(ν)·h/J_x with h = I_S(Ω_R0 + n0) + I_Y·n0 the spin
//! axis momentum, so the transverse momentum J_x p₀ makes the angle ν (the product of inertia
//! I_YZ's share of the transverse momentum, 3 % for Palapa B2R, neglected).

use crate::MonteCarloError;
use crate::sample::{deviations, noise_key};
use design::Compensator;
use design::system::DespinDesign;
use model::nonlinear::Thrusters;
use model::params::{ParamValues, PhysicalParams};
use model::states::CONSISTENT_STATES;
use scenario::{Dispersed, Fault, LoopId, ModelId, OrbitPreset, OrbitSpec, Scenario};
use serde::{Deserialize, Serialize};
use sim::nonlinear::Sensor;
use sim::{Overrides, Span, Study, SystemOverrides};

lti::choice! {
    /// Which compensator the campaign flies.
    pub enum DesignChoice("design") {
        /// The scenario's compensator (the paper's design).
        Paper = "paper",
        /// The scenario's compensator re-tuned on the consistent model (`audit::corrected`).
        Tuned = "tuned",
    }
}

lti::choice! {
    /// What became of a case.
    pub enum Status("status") {
        /// Run to the end (it may still have diverged by the metrics' rules).
        Ok = "ok",
        /// Not physical: not run (the reason says which check failed).
        Rejected = "rejected",
        /// The run stopped early (non-finite state, step budget): counted as diverged.
        Failed = "failed",
    }
}

/// Most cases in one campaign: 10⁶ (a million one-orbit cases is about a core-day; larger
/// campaigns are several campaigns with different seeds).
pub const MAX_CASES: u64 = 1_000_000;
/// Most orbits per case: 100 (a case is then about ten core-seconds).
pub const MAX_ORBITS: f64 = 100.0;
/// Default output step of a case, s: 0.1 s, sixteen samples per nutation period (1.6 s), enough
/// for the peak-refined metrics; the integrator's own steps are unaffected.
pub const DEFAULT_DT_S: f64 = 0.1;

/// The attitude system's orbit and fault, for a campaign that flies it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct SystemTarget {
    /// The orbit preset.
    pub orbit: OrbitPreset,
    /// The fault, at `[system.faults] at_s`.
    pub fault: Fault,
}

/// What defines a campaign (every field is in the result files' fingerprint).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CampaignSpec {
    /// The loop flown.
    pub loop_id: LoopId,
    /// The paper's or the tuned compensator.
    pub design: DesignChoice,
    /// The seed.
    pub seed: u64,
    /// Number of cases, k = 0..cases.
    pub cases: u64,
    /// Orbital periods per case.
    pub orbits: f64,
    /// Output step, s.
    pub dt_s: f64,
    /// Nominal eccentricity (`None`: the scenario's).
    pub e: Option<f64>,
    /// Nominal inclination, deg (`None`: the scenario's).
    pub i_deg: Option<f64>,
    /// Fly the complete attitude system instead of one loop (module docs); absent from the
    /// fingerprint when `None`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub system: Option<SystemTarget>,
}

/// The metrics of one case (NaN where not measured: rejected cases, failed runs, or a nutation
/// that did not decay to 1/e within the run).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CaseMetrics {
    /// Largest |φ| after φ's transient (N–S pointing), deg (the system: after
    /// `[system.evaluation] transient_s`).
    pub ns_deg: f64,
    /// Largest |θ| after θ's transient (E–W pointing), deg.
    pub ew_deg: f64,
    /// Both within the 0.047° budget after the transients.
    pub within_budget: bool,
    /// Nutation damping time, s: for a loop the 1/e decay time of p's envelope from its peak;
    /// for the attitude system the last time in the transient at which the nutation angle
    /// exceeds 1/e of its initial value (module docs).
    pub nutation_damping_time_s: f64,
    /// Largest nutation angle, deg.
    pub nutation_angle_max_deg: f64,
    /// Largest |δe|, V.
    pub peak_voltage_v: f64,
    /// Thruster impulse spent, N s (0 for a loop: only the attitude system has thrusters).
    pub thruster_impulse_n_s: f64,
    /// Diverged (by the metrics' rules, or a failed run).
    pub diverged: bool,
}

impl CaseMetrics {
    const NONE: CaseMetrics = CaseMetrics {
        ns_deg: f64::NAN,
        ew_deg: f64::NAN,
        within_budget: false,
        nutation_damping_time_s: f64::NAN,
        nutation_angle_max_deg: f64::NAN,
        peak_voltage_v: f64::NAN,
        thruster_impulse_n_s: f64::NAN,
        diverged: false,
    };
}

/// One case: its number, what became of it, the parameter values it used (one per dispersion,
/// in the spec's order) and its metrics.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CaseRecord {
    /// The case number k.
    pub k: u64,
    /// What became of it.
    pub status: Status,
    /// Why it was rejected or failed (empty otherwise).
    pub reason: String,
    /// The value of each dispersed parameter (nominal + deviation), in the spec's order.
    pub values: Vec<f64>,
    /// Its metrics.
    pub metrics: CaseMetrics,
}

/// A validated campaign, ready to run any case.
#[derive(Debug, Clone)]
pub struct Campaign {
    spec: CampaignSpec,
    scenario: Scenario,
    /// The loop's compensator (a loop campaign).
    compensator: Option<Compensator>,
    /// The despin design flown, for a system campaign.
    despin: Option<DespinDesign>,
    nominal_e: f64,
    nominal_i_deg: f64,
    nominal_mean_anomaly_deg: f64,
    /// The nominal orbit's period, s (the perigee check).
    nominal_period_s: f64,
}

/// Case k's vehicle, orbit, sensor, thrusters and start as drawn (nominal + deviations),
/// before the physical checks ([`Campaign::draw`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Draw {
    /// The physical parameters' values.
    pub values: ParamValues,
    /// The orbit (e, i, mean anomaly at epoch are the drawn ones; for a system campaign the
    /// period is the preset's).
    pub orbit: OrbitSpec,
    /// The loop's sensor (loop campaigns).
    pub sensor: Sensor,
    /// The thrusters (system campaigns; the scenario's `[system.thrusters]` otherwise).
    pub thrusters: Thrusters,
    /// Initial nutation angle, deg (added to the start).
    pub nutation_deg: f64,
    /// Initial roll, pitch, yaw, deg (added to the start).
    pub attitude_deg: [f64; 3],
    /// The value of each dispersed parameter, in the spec's order.
    pub used: Vec<f64>,
}

fn invalid(
    field: &'static str,
    expected: impl Into<String>,
    found: impl ToString,
) -> MonteCarloError {
    MonteCarloError::Invalid {
        field,
        expected: expected.into(),
        found: found.to_string(),
    }
}

impl Campaign {
    /// Validates `spec` against `scenario` (the fields named as the command-line flags:
    /// `--cases`, `--orbits`, `--dt`, `--e`, `--i-deg`), builds the nominal study once, and for
    /// [`DesignChoice::Tuned`] runs the tuner.
    pub fn new(scenario: &Scenario, spec: CampaignSpec) -> Result<Self, MonteCarloError> {
        if !(1..=MAX_CASES).contains(&spec.cases) {
            return Err(invalid(
                "--cases",
                format!("a number of cases in [1, {MAX_CASES}] (split larger campaigns by seed)"),
                spec.cases,
            ));
        }
        if !(spec.orbits.is_finite() && spec.orbits > 0.0 && spec.orbits <= MAX_ORBITS) {
            return Err(invalid(
                "--orbits",
                format!("a number of orbits in (0, {MAX_ORBITS}]"),
                spec.orbits,
            ));
        }
        applicable(scenario, spec.system.is_some())?;
        if let Some(target) = spec.system {
            return Self::new_system(scenario, spec, target);
        }
        let compensator = match spec.design {
            DesignChoice::Paper => scenario.loops.of(spec.loop_id).compensator.clone(),
            DesignChoice::Tuned => tuned(scenario, spec.loop_id)?,
        };
        let nominal_e = spec.e.unwrap_or(scenario.orbit.e);
        let nominal_i_deg = spec.i_deg.unwrap_or(scenario.orbit.i_deg);
        let campaign = Self {
            spec,
            scenario: scenario.clone(),
            compensator: Some(compensator),
            despin: None,
            nominal_e,
            nominal_i_deg,
            nominal_mean_anomaly_deg: scenario.orbit.mean_anomaly_deg,
            nominal_period_s: scenario.orbit.period_s,
        };
        // The nominal case must build: this checks e, i, the step and the loop once, named.
        Study::new(
            scenario,
            campaign.spec.loop_id,
            &campaign.overrides(
                nominal_e,
                nominal_i_deg,
                Sensor::IDEAL,
                [0.0; CONSISTENT_STATES],
            ),
        )
        .map_err(|e| match e {
            sim::SimError::InvalidOverride {
                field: "dt_s",
                expected,
                found,
            } => invalid("--dt", expected, found),
            sim::SimError::InvalidOverride {
                field: "e",
                expected,
                found,
            } => invalid("--e", expected, found),
            sim::SimError::InvalidOverride {
                field: "i_deg",
                expected,
                found,
            } => invalid("--i-deg", expected, found),
            other => other.into(),
        })?;
        Ok(campaign)
    }

    /// A campaign of the attitude system (module docs): the nominal flight built once (which
    /// checks e, i and the span, named as the flags), its despin design kept.
    fn new_system(
        scenario: &Scenario,
        spec: CampaignSpec,
        target: SystemTarget,
    ) -> Result<Self, MonteCarloError> {
        let base = target.orbit.orbit()?;
        let nominal = Study::system(
            scenario,
            &SystemOverrides {
                orbit: Some(target.orbit),
                fault: Some(target.fault),
                span: Some(Span::Orbits(spec.orbits)),
                e: spec.e,
                i_deg: spec.i_deg,
                ..SystemOverrides::default()
            },
        )
        .map_err(|e| match e {
            sim::SimError::InvalidOverride {
                field,
                expected,
                found,
            } => invalid(
                match field {
                    "e" => "--e",
                    "i_deg" => "--i-deg",
                    _ => "--orbits",
                },
                expected,
                found,
            ),
            other => other.into(),
        })?;
        let transient_s = scenario.system.evaluation.transient_s;
        if nominal.duration_s() <= transient_s {
            return Err(invalid(
                "--orbits",
                format!(
                    "a span longer than [system.evaluation] transient_s = {transient_s} s (the \
                     pointing is measured after it; one {} orbit is {} s)",
                    target.orbit,
                    base.period_s()
                ),
                format!("{} orbits = {} s", spec.orbits, nominal.duration_s()),
            ));
        }
        Ok(Self {
            nominal_e: spec.e.unwrap_or(base.eccentricity()),
            nominal_i_deg: spec.i_deg.unwrap_or(target.orbit.inclination_deg()),
            nominal_mean_anomaly_deg: base.mean_anomaly_at_epoch_rad().to_degrees(),
            nominal_period_s: base.period_s(),
            despin: Some(nominal.design().clone()),
            compensator: None,
            scenario: scenario.clone(),
            spec,
        })
    }

    /// The spec.
    pub fn spec(&self) -> &CampaignSpec {
        &self.spec
    }

    /// The scenario.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The compensator flown (a loop campaign).
    pub fn compensator(&self) -> Option<&Compensator> {
        self.compensator.as_ref()
    }

    /// The despin design flown (a system campaign).
    pub fn despin(&self) -> Option<&DespinDesign> {
        self.despin.as_ref()
    }

    /// What the controller flown is, for the fingerprint: the loop's compensator, or the despin
    /// design's gains, zero, pole and nutation frequency.
    pub fn controller(&self) -> String {
        match &self.despin {
            None => format!("{:?}", self.compensator.as_ref().expect("a loop campaign")),
            Some(d) => format!(
                "despin K_theta {:e} z {:e} p {:e} K_n {:e} w_n {:e} zeta_f {:e}",
                d.pitch_gain_v_per_rad,
                d.pitch_zero_rad_s,
                d.pitch_pole_rad_s,
                d.dande_gain,
                d.nutation_rad_s,
                d.spec.dande_filter_damping
            ),
        }
    }

    /// The dispersed parameters, in the order of the cases' values.
    pub fn parameters(&self) -> Vec<Dispersed> {
        self.scenario
            .montecarlo
            .dispersions
            .iter()
            .map(|d| d.parameter)
            .collect()
    }

    fn overrides(
        &self,
        e: f64,
        i_deg: f64,
        sensor: Sensor,
        initial_offset: [f64; CONSISTENT_STATES],
    ) -> Overrides {
        Overrides {
            e: Some(e),
            i_deg: Some(i_deg),
            span: Some(Span::Orbits(self.spec.orbits)),
            dt_s: Some(self.spec.dt_s),
            model: Some(ModelId::Nonlinear),
            compensator: self.compensator.clone(),
            sensor: Some(sensor),
            initial_offset: Some(initial_offset),
            ..Overrides::default()
        }
    }

    /// Case k's parameters as drawn from (seed, k) (module docs), before any check.
    pub fn draw(&self, k: u64) -> Draw {
        let mc = &self.scenario.montecarlo;
        let seed = self.spec.seed;
        let mut values = *self.scenario.spacecraft.physical.values();
        let mut orbit = self.scenario.orbit;
        orbit.e = self.nominal_e;
        orbit.i_deg = self.nominal_i_deg;
        orbit.mean_anomaly_deg = self.nominal_mean_anomaly_deg;
        orbit.period_s = self.nominal_period_s;
        let mut sensor = Sensor {
            bias: 0.0,
            noise_sigma: mc.sensor_noise_sigma,
            noise_step_s: mc.sensor_noise_step_s,
            noise_key: noise_key(seed, k),
        };
        let mut thrusters = self.scenario.system.thrusters;
        let mut impulse_error = thrusters.impulse_scale - 1.0;
        let (mut nutation_deg, mut attitude_deg) = (0.0, [0.0; 3]);
        let devs = deviations(mc, seed, k);
        let mut used = Vec::with_capacity(devs.len());
        for (d, delta) in mc.dispersions.iter().zip(&devs) {
            // One line per dispersed parameter: where its deviation goes.
            let target: &mut f64 = match d.parameter {
                Dispersed::JxKgm2 => &mut values.jx_kgm2,
                Dispersed::JzKgm2 => &mut values.jz_kgm2,
                Dispersed::IyPlatformKgm2 => &mut values.iy_platform_kgm2,
                Dispersed::IsRotorKgm2 => &mut values.is_rotor_kgm2,
                Dispersed::IyzPlatformKgm2 => &mut values.iyz_platform_kgm2,
                Dispersed::RotorRateRelPlatformRadS => &mut values.rotor_rate_rel_platform_rad_s,
                Dispersed::MotorGainNmPerV => &mut values.motor_gain_nm_per_v,
                Dispersed::MotorDampingNmsPerRad => &mut values.motor_damping_nms_per_rad,
                Dispersed::SensorBias => &mut sensor.bias,
                Dispersed::SensorNoiseSigma => &mut sensor.noise_sigma,
                Dispersed::InitialNutationDeg => &mut nutation_deg,
                Dispersed::InitialRollDeg => &mut attitude_deg[0],
                Dispersed::InitialPitchDeg => &mut attitude_deg[1],
                Dispersed::InitialYawDeg => &mut attitude_deg[2],
                Dispersed::E => &mut orbit.e,
                Dispersed::IDeg => &mut orbit.i_deg,
                Dispersed::MeanAnomalyDeg => &mut orbit.mean_anomaly_deg,
                Dispersed::ThrusterMisalignmentDeg => &mut thrusters.misalignment_deg,
                Dispersed::ThrusterImpulseError => &mut impulse_error,
            };
            *target += delta;
            used.push(*target);
        }
        thrusters.impulse_scale = 1.0 + impulse_error;
        Draw {
            values,
            orbit,
            sensor,
            thrusters,
            nutation_deg,
            attitude_deg,
            used,
        }
    }

    /// Case k: drawn, checked, and run unless rejected (module docs).
    pub fn case(&self, k: u64) -> CaseRecord {
        let draw = self.draw(k);
        let record = |status, reason: String, metrics| CaseRecord {
            k,
            status,
            reason,
            values: draw.used.clone(),
            metrics,
        };
        let reject = |reason: String| record(Status::Rejected, reason, CaseMetrics::NONE);
        let failed = |reason: String| {
            record(
                Status::Failed,
                reason,
                CaseMetrics {
                    diverged: true,
                    ..CaseMetrics::NONE
                },
            )
        };
        let (values, orbit) = (&draw.values, &draw.orbit);
        if let Some(reason) = unphysical(values, orbit, &draw.sensor, draw.nutation_deg) {
            return reject(reason);
        }
        if self.despin.is_some()
            && let Err(e) = draw.thrusters.validate()
        {
            return reject(format!("thrusters: {e}"));
        }
        let mut scenario = self.scenario.clone();
        scenario.orbit.mean_anomaly_deg = orbit.mean_anomaly_deg;
        scenario.spacecraft.physical = match PhysicalParams::new(*values) {
            Ok(p) => p,
            Err(e) => return reject(format!("physical parameters: {e}")),
        };
        // The perigee first, by its own count (the scenario's orbit check refuses it too).
        let n = std::f64::consts::TAU / orbit.period_s;
        let perigee_km = (orbit::EARTH_MU_KM3_S2 / (n * n)).cbrt() * (1.0 - orbit.e);
        if perigee_km <= orbit::EARTH_EQUATORIAL_RADIUS_KM {
            return reject(format!(
                "perigee below the surface: radius {perigee_km:.1} km under {} km",
                orbit::EARTH_EQUATORIAL_RADIUS_KM
            ));
        }
        let h = values.is_rotor_kgm2
            * (values.rotor_rate_rel_platform_rad_s + values.mean_motion_rad_s)
            + values.iy_platform_kgm2 * values.mean_motion_rad_s;
        let mut offset = [0.0; CONSISTENT_STATES];
        offset[model::states::P] = draw.nutation_deg.to_radians().tan() * h / values.jx_kgm2;
        offset[model::states::PHI] = draw.attitude_deg[0].to_radians();
        offset[model::states::THETA] = draw.attitude_deg[1].to_radians();
        offset[model::states::PSI] = draw.attitude_deg[2].to_radians();
        if let (Some(design), Some(target)) = (&self.despin, self.spec.system) {
            scenario.system.thrusters = draw.thrusters;
            scenario.system.sensors.seed = noise_key(self.spec.seed, k).word(0);
            let study = match Study::system(
                &scenario,
                &SystemOverrides {
                    orbit: Some(target.orbit),
                    fault: Some(target.fault),
                    span: Some(Span::Orbits(self.spec.orbits)),
                    e: Some(orbit.e),
                    i_deg: Some(orbit.i_deg),
                    mean_anomaly_deg: Some(orbit.mean_anomaly_deg),
                    design: Some(design.clone()),
                    initial_offset: Some(offset),
                },
            ) {
                Ok(s) => s,
                Err(e) => return failed(format!("building the flight: {e}")),
            };
            let r = study.run_summary();
            return record(
                Status::Ok,
                String::new(),
                CaseMetrics {
                    ns_deg: r.pointing.ns_after_transient_max_abs_deg,
                    ew_deg: r.pointing.ew_after_transient_max_abs_deg,
                    within_budget: r.pointing.within_budget_after_transient && !r.diverged,
                    nutation_damping_time_s: r.nutation.damping_time_1e_s.unwrap_or(f64::NAN),
                    nutation_angle_max_deg: r.nutation.max_deg,
                    peak_voltage_v: r.max_abs_delta_e_v,
                    thruster_impulse_n_s: r.thrusters.impulse_n_s,
                    diverged: r.diverged,
                },
            );
        }
        if let Err(e) = scenario.orbit_at(orbit.e, orbit.i_deg) {
            return reject(format!("orbit: {e}"));
        }
        let study = match Study::new(
            &scenario,
            self.spec.loop_id,
            &self.overrides(orbit.e, orbit.i_deg, draw.sensor, offset),
        ) {
            Ok(s) => s,
            Err(e) => return failed(format!("building the run: {e}")),
        };
        match study.run_summary().expect("a nonlinear study") {
            Ok(s) => record(
                Status::Ok,
                String::new(),
                CaseMetrics {
                    ns_deg: s.pointing.ns_after_transient_max_abs_deg,
                    ew_deg: s.pointing.ew_after_transient_max_abs_deg,
                    within_budget: s.pointing.within_budget_after_transient && !s.diverged,
                    nutation_damping_time_s: s.nutation_damping_time_s.unwrap_or(f64::NAN),
                    nutation_angle_max_deg: s.nutation_angle_max_deg,
                    peak_voltage_v: s.peak_voltage_v,
                    thruster_impulse_n_s: 0.0,
                    diverged: s.diverged,
                },
            ),
            Err(e) => failed(e.to_string()),
        }
    }
}

/// Refuses a dispersion that does not exist in what the campaign flies (module docs).
fn applicable(scenario: &Scenario, system: bool) -> Result<(), MonteCarloError> {
    let mc = &scenario.montecarlo;
    for d in &mc.dispersions {
        let field = format!("montecarlo.dispersions.{}", d.parameter);
        match d.parameter {
            Dispersed::ThrusterMisalignmentDeg | Dispersed::ThrusterImpulseError if !system => {
                return Err(MonteCarloError::Dispersion {
                    field,
                    expected: "no thruster dispersion in a loop campaign (the loops have no \
                               thrusters): fly the attitude system (--system) or remove it"
                        .into(),
                });
            }
            Dispersed::SensorBias | Dispersed::SensorNoiseSigma if system => {
                return Err(MonteCarloError::Dispersion {
                    field,
                    expected: "no loop-sensor dispersion in a system campaign (the system's \
                               sensors are [system.sensors]): remove it or run a loop campaign"
                        .into(),
                });
            }
            _ => {}
        }
    }
    if system && mc.sensor_noise_sigma != 0.0 {
        return Err(MonteCarloError::Dispersion {
            field: "montecarlo.sensor_noise_sigma".into(),
            expected: format!(
                "0 in a system campaign (found {}; the system's sensor noise is \
                 [system.sensors] earth_noise_deg and rate_noise_rad_s)",
                mc.sensor_noise_sigma
            ),
        });
    }
    Ok(())
}

/// The first physical check a drawn case fails (module docs of [`crate::sample`]), or `None`.
fn unphysical(
    v: &ParamValues,
    orbit: &scenario::OrbitSpec,
    sensor: &Sensor,
    nutation_deg: f64,
) -> Option<String> {
    for (name, x) in [
        ("jx_kgm2", v.jx_kgm2),
        ("jz_kgm2", v.jz_kgm2),
        ("iy_platform_kgm2", v.iy_platform_kgm2),
        ("is_rotor_kgm2", v.is_rotor_kgm2),
        ("motor_gain_nm_per_v", v.motor_gain_nm_per_v),
        ("motor_damping_nms_per_rad", v.motor_damping_nms_per_rad),
    ] {
        if x.is_nan() || x <= 0.0 {
            return Some(format!("non-positive value: {name} = {x}"));
        }
    }
    // Principal moments: J_x and the eigenvalues of [[J_y, I_YZ], [I_YZ, J_z]].
    let jy = v.iy_platform_kgm2 + v.is_rotor_kgm2;
    let (mid, half) = (
        0.5 * (jy + v.jz_kgm2),
        (0.25 * (jy - v.jz_kgm2).powi(2) + v.iyz_platform_kgm2.powi(2)).sqrt(),
    );
    let moments = [v.jx_kgm2, mid - half, mid + half];
    if moments[1] <= 0.0 {
        return Some(format!(
            "inertia not positive definite: principal moment {:.6} kg m² (|I_YZ| too large)",
            moments[1]
        ));
    }
    for i in 0..3 {
        let others = moments[(i + 1) % 3] + moments[(i + 2) % 3];
        if moments[i] > others {
            return Some(format!(
                "inertia triangle inequality: principal moment {:.6} > {:.6} kg m², the sum of the other two",
                moments[i], others
            ));
        }
    }
    if !(0.0..1.0).contains(&orbit.e) {
        return Some(format!("eccentricity: e = {} outside [0, 1)", orbit.e));
    }
    if !(0.0..=180.0).contains(&orbit.i_deg) {
        return Some(format!(
            "inclination: i = {} deg outside [0, 180]",
            orbit.i_deg
        ));
    }
    if sensor.noise_sigma.is_nan() || sensor.noise_sigma < 0.0 {
        return Some(format!(
            "sensor noise: sigma = {} is negative",
            sensor.noise_sigma
        ));
    }
    if nutation_deg.is_nan() || nutation_deg.abs() >= 90.0 {
        return Some(format!(
            "initial nutation: {nutation_deg} deg is not below 90 deg"
        ));
    }
    None
}

/// The scenario's compensator of `loop_id` re-tuned on the consistent model, as the report's
/// Part 3 tunes it (`audit::corrected::tune_loops`, full search).
fn tuned(scenario: &Scenario, loop_id: LoopId) -> Result<Compensator, MonteCarloError> {
    let fail = |reason: String| MonteCarloError::Tuning {
        loop_name: loop_id.name().to_string(),
        reason,
    };
    let loops = audit::corrected::consistent_loops(scenario).map_err(|e| fail(e.to_string()))?;
    let lp = loops
        .into_iter()
        .find(|l| l.name() == loop_id.name())
        .ok_or_else(|| fail("no such loop in the scenario".into()))?;
    let t = audit::corrected::tune_loops(&[lp], &audit::AuditOptions::default())
        .map_err(|e| fail(e.to_string()))?;
    Ok(t[0].tuned.evaluation.compensator.clone())
}
