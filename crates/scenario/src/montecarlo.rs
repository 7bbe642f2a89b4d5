//! The `[montecarlo]` section: which parameters a dispersion campaign draws, and from what.
//!
//! Each dispersed parameter is a key of `[montecarlo.dispersions]` naming a [`Dispersed`]
//! parameter, its value an inline table giving a [`Distribution`] of the *deviation* δ from the
//! nominal value (the scenario's own value; 0 for the sensor and initial-state parameters), in
//! the unit the key names:
//! ```toml
//! [montecarlo.dispersions]
//! jx_kgm2 = { distribution = "normal", sigma = 5.0 }              # δ ~ N(0, 5²) kg m²
//! rotor_rate_rel_platform_rad_s = { distribution = "uniform", lo = -0.05, hi = 0.05 }
//! e = { distribution = "truncated_normal", mean = 0.01, sigma = 0.01, lo = 0.0, hi = 0.05 }
//! ```
//! A case's value of parameter P is `nominal(P) + δ_P`. The distributions:
//! * `normal`: δ ~ N(mean, sigma²), `mean` default 0, sigma > 0;
//! * `uniform`: δ ~ U[lo, hi), lo < hi;
//! * `truncated_normal`: N(mean, sigma²) restricted to [lo, hi] (drawn by rejection), lo < hi,
//!   and the interval must hold at least [`MIN_TRUNCATED_MASS`] of the normal's probability.
//!
//! The loop campaigns and the attitude-system campaigns (`montecarlo run --system`) read the
//! same section; the thruster parameters exist only in the system (a loop campaign refuses
//! them), the sensor parameters only in the loops (the system's sensors are `[system.sensors]`,
//! its noise drawn per case from (seed, k)).
//!
//! Sampling, the physical checks of a drawn case and the runs live in the `montecarlo` crate;
//! this module only reads and validates the section. Adding a dispersed parameter is one line
//! at the end of [`Dispersed`] (the end: a parameter's random stream is keyed by its index,
//! so earlier parameters keep their draws), plus the line of the `montecarlo` crate's
//! `Campaign::draw` that the compiler asks for.

use crate::ScenarioError;
use crate::reader::Section;
use serde::Serialize;

lti::choice! {
    /// A parameter a campaign can disperse (the key in `[montecarlo.dispersions]`; module docs).
    pub enum Dispersed("dispersed parameter") {
        /// Roll-axis total inertia J_x, kg m².
        JxKgm2 = "jx_kgm2",
        /// Yaw-axis total inertia J_z, kg m².
        JzKgm2 = "jz_kgm2",
        /// Platform spin-axis inertia I_Y, kg m².
        IyPlatformKgm2 = "iy_platform_kgm2",
        /// Rotor spin inertia I_S, kg m².
        IsRotorKgm2 = "is_rotor_kgm2",
        /// Platform product of inertia I_YZ, kg m².
        IyzPlatformKgm2 = "iyz_platform_kgm2",
        /// Rotor rate relative to the platform Ω_R0, rad/s.
        RotorRateRelPlatformRadS = "rotor_rate_rel_platform_rad_s",
        /// Despin-motor gain b = N/R_dc, N m/V.
        MotorGainNmPerV = "motor_gain_nm_per_v",
        /// Despin-motor damping k, N m s/rad.
        MotorDampingNmsPerRad = "motor_damping_nms_per_rad",
        /// Constant bias of the sensed state fed to the controller, in the sensed state's SI
        /// unit (rad/s for p, q, r; rad for φ, θ, ψ). Nominal 0.
        SensorBias = "sensor_bias",
        /// Standard deviation of the sensor's noise, in the sensed state's SI unit. Nominal
        /// `[montecarlo] sensor_noise_sigma` (default 0: no noise); a negative draw is rejected.
        SensorNoiseSigma = "sensor_noise_sigma",
        /// Initial nutation angle, deg: the roll rate p₀ = tan(ν)·h/J_x at t = 0. Nominal 0.
        InitialNutationDeg = "initial_nutation_deg",
        /// Initial roll φ₀, deg, added to the start. Nominal 0.
        InitialRollDeg = "initial_roll_deg",
        /// Initial pitch θ₀, deg, added to the start. Nominal 0.
        InitialPitchDeg = "initial_pitch_deg",
        /// Initial yaw ψ₀, deg, added to the start. Nominal 0.
        InitialYawDeg = "initial_yaw_deg",
        /// Orbit eccentricity (nominal: the run's e).
        E = "e",
        /// Orbit inclination, deg (nominal: the run's i).
        IDeg = "i_deg",
        /// Mean anomaly at epoch t = 0, deg (nominal: `[orbit] mean_anomaly_deg`; for the
        /// attitude system, the orbit preset's, 0).
        MeanAnomalyDeg = "mean_anomaly_deg",
        /// Thrust misalignment δ of the rotor's thrusters towards the tangential direction, deg
        /// (nominal: `[system.thrusters] misalignment_deg`): the transverse torque is scaled by
        /// cos δ and the rotor gets the axial torque F l sin δ (`model::nonlinear::thrusters`).
        /// Attitude-system campaigns only; a case beyond ±10° is rejected.
        ThrusterMisalignmentDeg = "thruster_misalignment_deg",
        /// Relative impulse error ε of the thrusters: the thrust delivered is F (1 + ε)
        /// (nominal: `[system.thrusters] impulse_scale` − 1). Attitude-system campaigns only; a
        /// case with 1 + ε outside (0, 2] is rejected.
        ThrusterImpulseError = "thruster_impulse_error",
    }
}

/// The least probability a truncated normal's interval may hold: rejection sampling then needs
/// on average at most 1000 normal draws per sample (and fails to find one in
/// `montecarlo`'s 10⁵ attempts with probability e^-100).
pub const MIN_TRUNCATED_MASS: f64 = 1e-3;

/// The distribution of a parameter's deviation from its nominal value (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "distribution")]
pub enum Distribution {
    /// N(mean, sigma²).
    Normal {
        /// Mean of the deviation.
        mean: f64,
        /// Standard deviation, > 0.
        sigma: f64,
    },
    /// U[lo, hi).
    Uniform {
        /// Lower bound.
        lo: f64,
        /// Upper bound, > lo.
        hi: f64,
    },
    /// N(mean, sigma²) restricted to [lo, hi].
    TruncatedNormal {
        /// Mean of the untruncated normal.
        mean: f64,
        /// Standard deviation of the untruncated normal, > 0.
        sigma: f64,
        /// Lower bound.
        lo: f64,
        /// Upper bound, > lo.
        hi: f64,
    },
}

lti::choice! {
    /// The names of the distributions (the `distribution` key).
    pub enum DistributionKind("distribution") {
        /// [`Distribution::Normal`].
        Normal = "normal",
        /// [`Distribution::Uniform`].
        Uniform = "uniform",
        /// [`Distribution::TruncatedNormal`].
        TruncatedNormal = "truncated_normal",
    }
}

/// One dispersed parameter.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Dispersion {
    /// The parameter.
    pub parameter: Dispersed,
    /// Its deviation's distribution.
    pub distribution: Distribution,
}

/// The validated `[montecarlo]` section (absent: no dispersion, seed 0).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MonteCarloSpec {
    /// Default seed of a campaign (`--seed` overrides it).
    pub seed: u64,
    /// Nominal standard deviation of the sensor noise, in the sensed state's SI unit (0: off).
    pub sensor_noise_sigma: f64,
    /// Spacing of the sensor-noise samples, s: the noise is white samples at this spacing,
    /// linearly interpolated (a band-limited noise the adaptive integrator can follow).
    pub sensor_noise_step_s: f64,
    /// The dispersions, in the order of [`Dispersed::ALL`] (one per parameter at most).
    pub dispersions: Vec<Dispersion>,
}

/// Default noise-sample spacing: 0.1 s, ten samples per second, well above the nutation
/// frequency (ω ≈ h/√(J_x J_z) ≈ 3.9 rad/s, 0.6 Hz, for Palapa B2R) so the noise reaches the
/// loop's bandwidth.
pub const DEFAULT_SENSOR_NOISE_STEP_S: f64 = 0.1;

impl Default for MonteCarloSpec {
    /// No dispersion, seed 0, no sensor noise (an absent section).
    fn default() -> Self {
        Self {
            seed: 0,
            sensor_noise_sigma: 0.0,
            sensor_noise_step_s: DEFAULT_SENSOR_NOISE_STEP_S,
            dispersions: Vec::new(),
        }
    }
}

impl MonteCarloSpec {
    /// The distribution of `p`, if it is dispersed.
    pub fn of(&self, p: Dispersed) -> Option<Distribution> {
        self.dispersions
            .iter()
            .find(|d| d.parameter == p)
            .map(|d| d.distribution)
    }
}

/// Φ(x), the standard normal distribution function, from erfc (Abramowitz and Stegun 7.1.26,
/// absolute error below 1.5e-7: enough to check an interval's mass against
/// [`MIN_TRUNCATED_MASS`]).
fn normal_cdf(x: f64) -> f64 {
    let z = x.abs() / std::f64::consts::SQRT_2;
    let t = 1.0 / (1.0 + 0.3275911 * z);
    let poly = t
        * (0.254829592
            + t * (-0.284496736 + t * (1.421413741 + t * (-1.453152027 + t * 1.061405429))));
    let erfc = poly * (-z * z).exp();
    if x >= 0.0 {
        1.0 - 0.5 * erfc
    } else {
        0.5 * erfc
    }
}

pub(crate) fn montecarlo(s: &Section) -> Result<MonteCarloSpec, ScenarioError> {
    let seed = s.f64_or("seed", 0.0)?;
    s.check(
        "seed",
        seed,
        seed >= 0.0 && seed.fract() == 0.0 && seed <= 2f64.powi(53),
        "an integer seed in [0, 2^53]",
    )?;
    let sensor_noise_sigma = s.f64_or("sensor_noise_sigma", 0.0)?;
    s.check(
        "sensor_noise_sigma",
        sensor_noise_sigma,
        sensor_noise_sigma >= 0.0,
        "a standard deviation >= 0",
    )?;
    let step = s.f64_or("sensor_noise_step_s", DEFAULT_SENSOR_NOISE_STEP_S)?;
    s.check(
        "sensor_noise_step_s",
        step,
        step >= 1e-3,
        "a noise-sample spacing >= 0.001 s",
    )?;
    let mut dispersions = Vec::new();
    if let Some(d) = s.opt_section("dispersions")? {
        for p in Dispersed::ALL {
            if let Some(t) = d.opt_section(p.name())? {
                dispersions.push(Dispersion {
                    parameter: p,
                    distribution: distribution(&t)?,
                });
            }
        }
        d.finish()?;
    }
    s.finish()?;
    Ok(MonteCarloSpec {
        seed: seed as u64,
        sensor_noise_sigma,
        sensor_noise_step_s: step,
        dispersions,
    })
}

fn distribution(t: &Section) -> Result<Distribution, ScenarioError> {
    let kind = t
        .opt_choice(
            "distribution",
            &DistributionKind::NAMES,
            DistributionKind::parse,
        )?
        .ok_or_else(|| ScenarioError::Missing {
            field: t.field("distribution"),
            expected: "one of normal, uniform, truncated_normal",
        })?;
    let sigma = |t: &Section| -> Result<f64, ScenarioError> {
        let v = t.f64("sigma")?;
        t.check("sigma", v, v > 0.0, "a standard deviation > 0")
    };
    let bounds = |t: &Section| -> Result<(f64, f64), ScenarioError> {
        let lo = t.f64("lo")?;
        let hi = t.f64("hi")?;
        t.check("hi", hi, hi > lo, &format!("an upper bound > lo = {lo}"))?;
        Ok((lo, hi))
    };
    let d = match kind {
        DistributionKind::Normal => Distribution::Normal {
            mean: t.f64_or("mean", 0.0)?,
            sigma: sigma(t)?,
        },
        DistributionKind::Uniform => {
            let (lo, hi) = bounds(t)?;
            Distribution::Uniform { lo, hi }
        }
        DistributionKind::TruncatedNormal => {
            let mean = t.f64_or("mean", 0.0)?;
            let sigma = sigma(t)?;
            let (lo, hi) = bounds(t)?;
            let mass = normal_cdf((hi - mean) / sigma) - normal_cdf((lo - mean) / sigma);
            if mass < MIN_TRUNCATED_MASS {
                return Err(ScenarioError::OutOfRange {
                    field: t.path().to_string(),
                    expected: format!(
                        "an interval [lo, hi] holding at least {MIN_TRUNCATED_MASS} of N(mean, sigma²) \
                         (move it towards the mean or widen it)"
                    ),
                    found: format!("[{lo}, {hi}] holding {mass:.2e}"),
                });
            }
            Distribution::TruncatedNormal {
                mean,
                sigma,
                lo,
                hi,
            }
        }
    };
    t.finish()?;
    Ok(d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Scenario;

    fn with(section: &str) -> Result<Scenario, ScenarioError> {
        Scenario::from_toml(&format!("{}\n{section}", crate::DEFAULT_TOML))
    }

    #[test]
    fn normal_cdf_matches_known_values() {
        // Φ(0) = 0.5, Φ(1.96) = 0.9750021, Φ(-3) = 0.0013499 (tables).
        assert!((normal_cdf(0.0) - 0.5).abs() < 1e-7);
        assert!((normal_cdf(1.96) - 0.9750021).abs() < 2e-7);
        assert!((normal_cdf(-3.0) - 0.0013499).abs() < 2e-7);
    }

    #[test]
    fn a_section_reads_into_typed_dispersions() {
        let s = with(
            "[montecarlo]\nseed = 7\n[montecarlo.dispersions]\n\
             e = { distribution = \"uniform\", lo = 0.0, hi = 0.1 }\n\
             jx_kgm2 = { distribution = \"normal\", sigma = 5 }\n",
        )
        .expect("valid");
        let mc = s.montecarlo;
        assert_eq!(mc.seed, 7);
        // In the order of Dispersed::ALL, whatever the file's order.
        assert_eq!(mc.dispersions[0].parameter, Dispersed::JxKgm2);
        assert_eq!(
            mc.of(Dispersed::E),
            Some(Distribution::Uniform { lo: 0.0, hi: 0.1 })
        );
        assert_eq!(
            mc.of(Dispersed::JxKgm2),
            Some(Distribution::Normal {
                mean: 0.0,
                sigma: 5.0
            })
        );
    }

    #[test]
    fn the_commented_example_of_default_toml_is_valid() {
        let example: String = crate::DEFAULT_TOML
            .lines()
            .skip_while(|l| !l.starts_with("# [montecarlo]"))
            .map(|l| format!("{}\n", l.trim_start_matches("# ")))
            .collect();
        assert!(example.contains("[montecarlo.dispersions]"));
        let mc = with(&example).expect("the example parses").montecarlo;
        assert_eq!(mc.seed, 7);
        assert_eq!(mc.dispersions.len(), 4);
    }

    #[test]
    fn bad_dispersions_name_the_field() {
        let cases = [
            (
                "jx_kgm2 = { distribution = \"normal\", sigma = -1 }",
                "montecarlo.dispersions.jx_kgm2.sigma",
            ),
            (
                "jx_kgm2 = { distribution = \"gauss\", sigma = 1 }",
                "montecarlo.dispersions.jx_kgm2.distribution",
            ),
            (
                "e = { distribution = \"uniform\", lo = 0.1, hi = 0.0 }",
                "montecarlo.dispersions.e.hi",
            ),
            (
                "e = { distribution = \"truncated_normal\", sigma = 0.01, lo = 0.5, hi = 0.6 }",
                "montecarlo.dispersions.e",
            ),
            (
                "jx = { distribution = \"normal\", sigma = 1 }",
                "montecarlo.dispersions.jx",
            ),
            (
                "e = { distribution = \"normal\", sigma = 1, lo = 0 }",
                "montecarlo.dispersions.e.lo",
            ),
        ];
        for (line, field) in cases {
            let err = with(&format!("[montecarlo.dispersions]\n{line}\n")).unwrap_err();
            let msg = err.to_string();
            assert!(msg.starts_with(&format!("{field}:")), "{line}: {msg}");
        }
    }
}
