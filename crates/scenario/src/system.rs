//! The `[system]` section: the complete attitude stability system (docs/attitude-system.md):
//! the despin controller's design targets and requirements, the motor's voltage limit, the
//! thrusters, ANC, spin-axis control, sensors, faults and the evaluation settings; and the three
//! evaluation orbits ([`OrbitPreset`]).

use crate::ScenarioError;
use crate::reader::Section;
use design::system::{DespinSpec, Requirements};
use model::nonlinear::Thrusters;
use orbit::{AnomalyAtEpoch, Orbit};
use serde::Serialize;

lti::choice! {
    /// The evaluation orbits of the attitude stability system.
    pub enum OrbitPreset("orbit preset") {
        /// The paper's: period 7225.67 s, e = 0.2, i = 30° (perigee altitude 84 km: inside the
        /// atmosphere, not a physical orbit).
        Paper = "paper",
        /// A physical e = 0.2 orbit: a = 8750 km (perigee altitude 622 km), i = 30°.
        E02 = "e02",
        /// Molniya: e = 0.74, i = 63.4°, period 43 082 s, argument of perigee 270°.
        Molniya = "molniya",
    }
}

impl OrbitPreset {
    /// The inclination, deg (30° for `paper` and `e02`, 63.4° for `molniya`).
    pub fn inclination_deg(self) -> f64 {
        match self {
            OrbitPreset::Paper | OrbitPreset::E02 => 30.0,
            OrbitPreset::Molniya => 63.4,
        }
    }

    /// The orbit (RAAN 0, the run starting at perigee).
    pub fn orbit(self) -> Result<Orbit, ScenarioError> {
        let deg = f64::to_radians;
        let built = match self {
            OrbitPreset::Paper => Orbit::from_period(
                model::paper::ORBIT_PERIOD_S,
                0.2,
                deg(self.inclination_deg()),
                0.0,
                0.0,
                AnomalyAtEpoch::Mean(0.0),
            ),
            OrbitPreset::E02 => Orbit::from_semi_major_axis(
                8750.0,
                0.2,
                deg(self.inclination_deg()),
                0.0,
                0.0,
                AnomalyAtEpoch::Mean(0.0),
            ),
            OrbitPreset::Molniya => Orbit::from_period(
                43_082.0,
                0.74,
                deg(self.inclination_deg()),
                0.0,
                deg(270.0),
                AnomalyAtEpoch::Mean(0.0),
            ),
        };
        built.map_err(|e| ScenarioError::Model {
            field: "orbit".into(),
            reason: e.to_string(),
        })
    }
}

lti::choice! {
    /// A fault injected at `[system.faults] at_s`.
    pub enum Fault("fault") {
        /// No fault.
        None = "none",
        /// DANDE fails (its output goes to zero); ANC takes over nutation; pitch pointing stays.
        DandeFails = "dande_fails",
        /// The motor voltage freezes at its value at the fault time; ANC takes over nutation.
        MotorStuck = "motor_stuck",
        /// The motor drive saturates at `[system.faults] saturated_limit_v` (armature voltage).
        MotorSaturated = "motor_saturated",
    }
}

/// Active nutation control by thrusters (the back-up when DANDE is off).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AncSpec {
    /// Nutation angle above which ANC fires, degrees.
    pub threshold_deg: f64,
}

/// Spin-axis (N–S) control by precession manoeuvres.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SpinAxisSpec {
    /// A manoeuvre starts when the spin axis's N–S (roll) error exceeds this, degrees.
    pub deadband_deg: f64,
    /// It ends when the spin axis's whole error (N–S and the yaw-plane part) is below this,
    /// degrees.
    pub target_deg: f64,
    /// The longest pulse of a manoeuvre, as a fraction of a rotor revolution relative to the
    /// platform (the torque direction smears over the pulse).
    pub max_pulse_fraction_of_spin: f64,
}

/// Sensor errors (default off).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SensorSpec {
    /// Earth-sensor (roll and pitch) white-noise standard deviation per sample, degrees.
    pub earth_noise_deg: f64,
    /// Earth-sensor bias (roll and pitch), degrees.
    pub earth_bias_deg: f64,
    /// Nutation-sensor (body rates) white-noise standard deviation per sample, rad/s.
    pub rate_noise_rad_s: f64,
    /// Nutation-sensor bias, rad/s.
    pub rate_bias_rad_s: f64,
    /// Seed of the noise generator.
    pub seed: u64,
}

/// Fault settings (the fault itself is chosen per run).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FaultSpec {
    /// Time of the fault, s.
    pub at_s: f64,
    /// Armature-voltage limit of the saturated motor, V.
    pub saturated_limit_v: f64,
}

/// How the system is evaluated on the nonlinear model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EvaluationSpec {
    /// Orbits simulated.
    pub orbits: f64,
    /// RK4 step, s (the thruster quantum must be a whole number of steps).
    pub step_s: f64,
    /// The transient excluded from the pointing figures, s.
    pub transient_s: f64,
    /// Initial nutation angle, degrees.
    pub initial_nutation_deg: f64,
    /// Initial roll (N–S) and pitch (E–W) errors, degrees.
    pub initial_pointing_deg: f64,
    /// Spacing of the recorded samples, s.
    pub output_step_s: f64,
}

/// The `[system]` section.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SystemSpec {
    /// The despin controller's design targets.
    pub despin: DespinSpec,
    /// Its requirements.
    pub requirements: Requirements,
    /// Armature-voltage limit |e0 + δe| of the motor drive, V.
    pub motor_voltage_limit_v: f64,
    /// The thrusters.
    pub thrusters: Thrusters,
    /// ANC.
    pub anc: AncSpec,
    /// Spin-axis control.
    pub spin_axis: SpinAxisSpec,
    /// Sensor errors.
    pub sensors: SensorSpec,
    /// Faults.
    pub faults: FaultSpec,
    /// Evaluation.
    pub evaluation: EvaluationSpec,
}

impl Default for SystemSpec {
    /// The values of `default.toml`'s `[system]` section (sources there).
    fn default() -> Self {
        Self {
            despin: DespinSpec::default(),
            requirements: Requirements::default(),
            motor_voltage_limit_v: 28.0,
            thrusters: Thrusters::default(),
            anc: AncSpec {
                threshold_deg: 0.01,
            },
            spin_axis: SpinAxisSpec {
                deadband_deg: 0.02,
                target_deg: 0.005,
                max_pulse_fraction_of_spin: 0.1666667,
            },
            sensors: SensorSpec {
                earth_noise_deg: 0.0,
                earth_bias_deg: 0.0,
                rate_noise_rad_s: 0.0,
                rate_bias_rad_s: 0.0,
                seed: 1,
            },
            faults: FaultSpec {
                at_s: 600.0,
                saturated_limit_v: 10.0,
            },
            evaluation: EvaluationSpec {
                orbits: 30.0,
                step_s: 0.02,
                transient_s: 600.0,
                initial_nutation_deg: 0.01,
                initial_pointing_deg: 0.02,
                output_step_s: 10.0,
            },
        }
    }
}

pub(crate) fn system(s: &Section) -> Result<SystemSpec, ScenarioError> {
    let d = SystemSpec::default();
    let in_range = |sec: &Section, key: &'static str, v: f64, lo: f64, hi: f64, what: &str| {
        sec.check(key, v, v.is_finite() && v > lo && v <= hi, what)
    };
    let despin = match s.opt_section("despin")? {
        Some(x) => {
            let spec = DespinSpec {
                pitch_crossover_rad_s: x
                    .f64_or("pitch_crossover_rad_s", d.despin.pitch_crossover_rad_s)?,
                pitch_lead_ratio: x.f64_or("pitch_lead_ratio", d.despin.pitch_lead_ratio)?,
                dande_filter_damping: x
                    .f64_or("dande_filter_damping", d.despin.dande_filter_damping)?,
                nutation_decay_target_per_s: x.f64_or(
                    "nutation_decay_target_per_s",
                    d.despin.nutation_decay_target_per_s,
                )?,
            };
            spec.validate().map_err(|e| match e {
                design::DesignError::InvalidArgument {
                    what,
                    expected,
                    found,
                } => ScenarioError::OutOfRange {
                    field: x.field(what),
                    expected: expected.into(),
                    found,
                },
                other => ScenarioError::Model {
                    field: x.path().to_string(),
                    reason: other.to_string(),
                },
            })?;
            x.finish()?;
            spec
        }
        None => d.despin,
    };
    let requirements = match s.opt_section("requirements")? {
        Some(x) => {
            let r = Requirements {
                min_reachable_decay_per_s: x.f64_or(
                    "min_reachable_decay_per_s",
                    d.requirements.min_reachable_decay_per_s,
                )?,
                nutation_settling_max_s: x.f64_or(
                    "nutation_settling_max_s",
                    d.requirements.nutation_settling_max_s,
                )?,
                min_gain_margin_db: x
                    .f64_or("min_gain_margin_db", d.requirements.min_gain_margin_db)?,
                min_phase_margin_deg: x
                    .f64_or("min_phase_margin_deg", d.requirements.min_phase_margin_deg)?,
            };
            in_range(
                &x,
                "min_reachable_decay_per_s",
                r.min_reachable_decay_per_s,
                0.0,
                10.0,
                "a decay rate in (0, 10] 1/s",
            )?;
            in_range(
                &x,
                "nutation_settling_max_s",
                r.nutation_settling_max_s,
                0.0,
                1e6,
                "a time in (0, 1e6] s",
            )?;
            in_range(
                &x,
                "min_gain_margin_db",
                r.min_gain_margin_db,
                0.0,
                100.0,
                "a margin in (0, 100] dB",
            )?;
            in_range(
                &x,
                "min_phase_margin_deg",
                r.min_phase_margin_deg,
                0.0,
                90.0,
                "a margin in (0, 90] deg",
            )?;
            x.finish()?;
            r
        }
        None => d.requirements,
    };
    let motor_voltage_limit_v = s.f64_or("motor_voltage_limit_v", d.motor_voltage_limit_v)?;
    in_range(
        s,
        "motor_voltage_limit_v",
        motor_voltage_limit_v,
        0.0,
        1000.0,
        "a voltage limit in (0, 1000] V",
    )?;
    let thrusters = match s.opt_section("thrusters")? {
        Some(x) => {
            let t = &d.thrusters;
            let th = Thrusters {
                thrust_n: x.f64_or("thrust_n", t.thrust_n)?,
                moment_arm_m: x.f64_or("moment_arm_m", t.moment_arm_m)?,
                min_on_time_s: x.f64_or("min_on_time_s", t.min_on_time_s)?,
                quantum_s: x.f64_or("quantum_s", t.quantum_s)?,
                isp_s: x.f64_or("isp_s", t.isp_s)?,
                misalignment_deg: x.f64_or("misalignment_deg", t.misalignment_deg)?,
                impulse_scale: x.f64_or("impulse_scale", t.impulse_scale)?,
            };
            th.validate().map_err(|e| match e {
                model::DualspinError::InvalidParameter { name, reason } => ScenarioError::Model {
                    field: x.field(name),
                    reason,
                },
                other => ScenarioError::Model {
                    field: x.path().to_string(),
                    reason: other.to_string(),
                },
            })?;
            x.finish()?;
            th
        }
        None => d.thrusters,
    };
    let anc = match s.opt_section("anc")? {
        Some(x) => {
            let threshold_deg = x.f64_or("threshold_deg", d.anc.threshold_deg)?;
            in_range(
                &x,
                "threshold_deg",
                threshold_deg,
                0.0,
                10.0,
                "an angle in (0, 10] deg",
            )?;
            x.finish()?;
            AncSpec { threshold_deg }
        }
        None => d.anc,
    };
    let spin_axis = match s.opt_section("spin_axis")? {
        Some(x) => {
            let deadband_deg = x.f64_or("deadband_deg", d.spin_axis.deadband_deg)?;
            in_range(
                &x,
                "deadband_deg",
                deadband_deg,
                0.0,
                10.0,
                "an angle in (0, 10] deg",
            )?;
            let target_deg = x.f64_or("target_deg", d.spin_axis.target_deg)?;
            in_range(
                &x,
                "target_deg",
                target_deg,
                0.0,
                deadband_deg,
                "an angle in (0, deadband_deg]",
            )?;
            let frac = x.f64_or(
                "max_pulse_fraction_of_spin",
                d.spin_axis.max_pulse_fraction_of_spin,
            )?;
            in_range(
                &x,
                "max_pulse_fraction_of_spin",
                frac,
                0.0,
                0.5,
                "a fraction in (0, 0.5]",
            )?;
            x.finish()?;
            SpinAxisSpec {
                deadband_deg,
                target_deg,
                max_pulse_fraction_of_spin: frac,
            }
        }
        None => d.spin_axis,
    };
    let sensors = match s.opt_section("sensors")? {
        Some(x) => {
            let nonneg = |key: &'static str, def: f64, hi: f64| -> Result<f64, ScenarioError> {
                let v = x.f64_or(key, def)?;
                x.check(
                    key,
                    v,
                    v.is_finite() && v.abs() <= hi,
                    "a finite value within the range",
                )
            };
            let earth_noise_deg = nonneg("earth_noise_deg", 0.0, 1.0)?;
            x.check(
                "earth_noise_deg",
                earth_noise_deg,
                earth_noise_deg >= 0.0,
                "a standard deviation >= 0",
            )?;
            let earth_bias_deg = nonneg("earth_bias_deg", 0.0, 1.0)?;
            let rate_noise_rad_s = nonneg("rate_noise_rad_s", 0.0, 0.1)?;
            x.check(
                "rate_noise_rad_s",
                rate_noise_rad_s,
                rate_noise_rad_s >= 0.0,
                "a standard deviation >= 0",
            )?;
            let rate_bias_rad_s = nonneg("rate_bias_rad_s", 0.0, 0.1)?;
            let seed = x.f64_or("seed", 1.0)?;
            x.check(
                "seed",
                seed,
                seed >= 0.0 && seed.fract() == 0.0 && seed < 9.0e15,
                "a whole number >= 0",
            )?;
            x.finish()?;
            SensorSpec {
                earth_noise_deg,
                earth_bias_deg,
                rate_noise_rad_s,
                rate_bias_rad_s,
                seed: seed as u64,
            }
        }
        None => d.sensors,
    };
    let faults = match s.opt_section("faults")? {
        Some(x) => {
            let at_s = x.f64_or("at_s", d.faults.at_s)?;
            x.check(
                "at_s",
                at_s,
                at_s.is_finite() && at_s >= 0.0,
                "a time >= 0 s",
            )?;
            let saturated_limit_v = x.f64_or("saturated_limit_v", d.faults.saturated_limit_v)?;
            in_range(
                &x,
                "saturated_limit_v",
                saturated_limit_v,
                0.0,
                1000.0,
                "a voltage in (0, 1000] V",
            )?;
            x.finish()?;
            FaultSpec {
                at_s,
                saturated_limit_v,
            }
        }
        None => d.faults,
    };
    let evaluation = match s.opt_section("evaluation")? {
        Some(x) => {
            let e = &d.evaluation;
            let ev = EvaluationSpec {
                orbits: x.f64_or("orbits", e.orbits)?,
                step_s: x.f64_or("step_s", e.step_s)?,
                transient_s: x.f64_or("transient_s", e.transient_s)?,
                initial_nutation_deg: x.f64_or("initial_nutation_deg", e.initial_nutation_deg)?,
                initial_pointing_deg: x.f64_or("initial_pointing_deg", e.initial_pointing_deg)?,
                output_step_s: x.f64_or("output_step_s", e.output_step_s)?,
            };
            in_range(
                &x,
                "orbits",
                ev.orbits,
                0.0,
                1000.0,
                "a number of orbits in (0, 1000]",
            )?;
            in_range(
                &x,
                "step_s",
                ev.step_s,
                1e-4,
                0.1,
                "a step in (1e-4, 0.1] s",
            )?;
            x.check(
                "transient_s",
                ev.transient_s,
                ev.transient_s.is_finite() && ev.transient_s >= 0.0,
                "a time >= 0 s",
            )?;
            x.check(
                "initial_nutation_deg",
                ev.initial_nutation_deg,
                ev.initial_nutation_deg.is_finite() && ev.initial_nutation_deg.abs() <= 10.0,
                "an angle within ±10°",
            )?;
            x.check(
                "initial_pointing_deg",
                ev.initial_pointing_deg,
                ev.initial_pointing_deg.is_finite() && ev.initial_pointing_deg.abs() <= 10.0,
                "an angle within ±10°",
            )?;
            in_range(
                &x,
                "output_step_s",
                ev.output_step_s,
                0.0,
                1e5,
                "a step in (0, 1e5] s",
            )?;
            x.finish()?;
            ev
        }
        None => d.evaluation,
    };
    let q = thrusters.quantum_s / evaluation.step_s;
    if (q - q.round()).abs() > 1e-9 * q || q.round() < 1.0 {
        return Err(ScenarioError::OutOfRange {
            field: s.field("thrusters.quantum_s"),
            expected: "a whole number (>= 1) of evaluation.step_s".into(),
            found: format!(
                "{} s with a step of {} s",
                thrusters.quantum_s, evaluation.step_s
            ),
        });
    }
    s.finish()?;
    Ok(SystemSpec {
        despin,
        requirements,
        motor_voltage_limit_v,
        thrusters,
        anc,
        spin_axis,
        sensors,
        faults,
        evaluation,
    })
}
