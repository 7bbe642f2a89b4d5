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
//! Initial nutation ν: the roll rate p₀ = tan(ν)·h/J_x with h = I_S(Ω_R0 + n0) + I_Y·n0 the spin
//! axis momentum, so the transverse momentum J_x p₀ makes the angle ν (the product of inertia
//! I_YZ's share of the transverse momentum, 3 % for Palapa B2R, neglected).

use crate::MonteCarloError;
use crate::sample::{deviations, noise_key};
use design::Compensator;
use model::params::PhysicalParams;
use model::states::CONSISTENT_STATES;
use scenario::{Dispersed, LoopId, ModelId, Scenario};
use serde::Serialize;
use sim::nonlinear::Sensor;
use sim::{Overrides, Span, Study};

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

/// What defines a campaign (every field is in the result files' fingerprint).
#[derive(Debug, Clone, PartialEq, Serialize)]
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
}

/// The metrics of one case (NaN where not measured: rejected cases, failed runs, or a nutation
/// that did not decay to 1/e within the run).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CaseMetrics {
    /// Largest |φ| after φ's transient (N–S pointing), deg.
    pub ns_deg: f64,
    /// Largest |θ| after θ's transient (E–W pointing), deg.
    pub ew_deg: f64,
    /// Both within the 0.047° budget after the transients.
    pub within_budget: bool,
    /// 1/e decay time of the nutation from its peak, s.
    pub nutation_damping_time_s: f64,
    /// Largest nutation angle, deg.
    pub nutation_angle_max_deg: f64,
    /// Largest |δe|, V.
    pub peak_voltage_v: f64,
    /// Thruster impulse spent, N s (0: the nonlinear model has no thrusters yet).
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
    compensator: Compensator,
    nominal_e: f64,
    nominal_i_deg: f64,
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
        let compensator = match spec.design {
            DesignChoice::Paper => scenario.loops.of(spec.loop_id).compensator.clone(),
            DesignChoice::Tuned => tuned(scenario, spec.loop_id)?,
        };
        let nominal_e = spec.e.unwrap_or(scenario.orbit.e);
        let nominal_i_deg = spec.i_deg.unwrap_or(scenario.orbit.i_deg);
        let campaign = Self {
            spec,
            scenario: scenario.clone(),
            compensator,
            nominal_e,
            nominal_i_deg,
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

    /// The spec.
    pub fn spec(&self) -> &CampaignSpec {
        &self.spec
    }

    /// The scenario.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The compensator flown.
    pub fn compensator(&self) -> &Compensator {
        &self.compensator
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
            compensator: Some(self.compensator.clone()),
            sensor: Some(sensor),
            initial_offset: Some(initial_offset),
            ..Overrides::default()
        }
    }

    /// Case k: drawn, checked, and run unless rejected (module docs).
    pub fn case(&self, k: u64) -> CaseRecord {
        let mc = &self.scenario.montecarlo;
        let seed = self.spec.seed;
        let mut values = *self.scenario.spacecraft.physical.values();
        let mut orbit = self.scenario.orbit;
        orbit.e = self.nominal_e;
        orbit.i_deg = self.nominal_i_deg;
        let mut sensor = Sensor {
            bias: 0.0,
            noise_sigma: mc.sensor_noise_sigma,
            noise_step_s: mc.sensor_noise_step_s,
            noise_key: noise_key(seed, k),
        };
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
            };
            *target += delta;
            used.push(*target);
        }
        let record = |status, reason: String, metrics| CaseRecord {
            k,
            status,
            reason,
            values: used.clone(),
            metrics,
        };
        let reject = |reason: String| record(Status::Rejected, reason, CaseMetrics::NONE);
        if let Some(reason) = unphysical(&values, &orbit, &sensor, nutation_deg) {
            return reject(reason);
        }
        let mut scenario = self.scenario.clone();
        scenario.orbit.mean_anomaly_deg = orbit.mean_anomaly_deg;
        scenario.spacecraft.physical = match PhysicalParams::new(values) {
            Ok(p) => p,
            Err(e) => return reject(format!("physical parameters: {e}")),
        };
        // The perigee first, by its own count (the scenario's orbit check refuses it too).
        let n = std::f64::consts::TAU / scenario.orbit.period_s;
        let perigee_km = (orbit::EARTH_MU_KM3_S2 / (n * n)).cbrt() * (1.0 - orbit.e);
        if (0.0..1.0).contains(&orbit.e) && perigee_km <= orbit::EARTH_EQUATORIAL_RADIUS_KM {
            return reject(format!(
                "perigee below the surface: radius {perigee_km:.1} km under {} km",
                orbit::EARTH_EQUATORIAL_RADIUS_KM
            ));
        }
        if let Err(e) = scenario.orbit_at(orbit.e, orbit.i_deg) {
            return reject(format!("orbit: {e}"));
        }
        let h = values.is_rotor_kgm2
            * (values.rotor_rate_rel_platform_rad_s + values.mean_motion_rad_s)
            + values.iy_platform_kgm2 * values.mean_motion_rad_s;
        let mut offset = [0.0; CONSISTENT_STATES];
        offset[model::states::P] = nutation_deg.to_radians().tan() * h / values.jx_kgm2;
        offset[model::states::PHI] = attitude_deg[0].to_radians();
        offset[model::states::THETA] = attitude_deg[1].to_radians();
        offset[model::states::PSI] = attitude_deg[2].to_radians();
        let study = match Study::new(
            &scenario,
            self.spec.loop_id,
            &self.overrides(orbit.e, orbit.i_deg, sensor, offset),
        ) {
            Ok(s) => s,
            Err(e) => {
                return record(
                    Status::Failed,
                    format!("building the run: {e}"),
                    CaseMetrics {
                        diverged: true,
                        ..CaseMetrics::NONE
                    },
                );
            }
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
            Err(e) => record(
                Status::Failed,
                e.to_string(),
                CaseMetrics {
                    diverged: true,
                    ..CaseMetrics::NONE
                },
            ),
        }
    }
}

/// The first physical check a drawn case fails (module docs of [`crate::sample`]), or `None`.
fn unphysical(
    v: &model::params::ParamValues,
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
