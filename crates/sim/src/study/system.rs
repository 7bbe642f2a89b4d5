//! A study of the complete attitude stability system: one flight of the despin controller,
//! thrusters, ANC and spin-axis control on the nonlinear model, built and validated here
//! ([`Study::system`]) and flown by [`crate::system`] (docs/attitude-system.md §4).
//!
//! [`Study::system`] takes a validated [`Scenario`] and [`SystemOverrides`], checks every
//! override once, naming it ([`SimError::InvalidOverride`]'s `field` is the
//! [`SystemOverrides`] field), and builds the orbit, the vehicle in it, the despin controller's
//! realisation and the start. [`SystemStudy::run`] flies it keeping a sample every
//! `[system.evaluation] output_step_s`; [`SystemStudy::run_summary`] flies it keeping nothing
//! (the figures are measured as it streams: what a Monte Carlo case needs).
//!
//! Defaults (an override left `None`): orbit preset `paper`, fault `none`, duration
//! `[system.evaluation] orbits` orbital periods; the preset's e, i and mean anomaly at epoch;
//! the despin design `design::system::design_despin` of the scenario's physical model with its
//! `[system.despin]` targets; no initial offset.
//!
//! The orbit of a study is the preset's with e, i and the mean anomaly at epoch replaced when
//! they are overridden; its period (hence its size) is the preset's. The vehicle is the
//! scenario's physical parameters in a circular orbit of that period
//! (`PhysicalParams::with_orbit_period_s`); the start is the one of [`crate::system`] (roll and
//! pitch `initial_pointing_deg`, nutation `initial_nutation_deg`) plus the initial offset,
//! added to the linear state [p q r φ θ ψ δΩ] before it is mapped to the nonlinear state.

use crate::SimError;
use crate::nonlinear::controller::RealisedCompensator;
use crate::study::Span;
use crate::system::{MAX_STEPS, SystemCase, SystemResult, fly};
use design::system::{DespinDesign, design_despin};
use model::nonlinear::NonlinearModel;
use model::params::PhysicalParams;
use model::states::CONSISTENT_STATES;
use orbit::{AnomalyAtEpoch, Orbit};
use scenario::{Fault, ModelId, OrbitPreset, Scenario, SystemSpec};

use super::Study;

/// What a system study changes (module docs: `None` keeps the default).
#[derive(Debug, Clone, Default)]
pub struct SystemOverrides {
    /// The evaluation orbit.
    pub orbit: Option<OrbitPreset>,
    /// The fault injected at `[system.faults] at_s`.
    pub fault: Option<Fault>,
    /// Duration (field names in errors: `duration_s` or `orbits`).
    pub span: Option<Span>,
    /// Eccentricity of the orbit, 0 ≤ e < 1 (perigee above the surface).
    pub e: Option<f64>,
    /// Inclination, deg, in [0, 180].
    pub i_deg: Option<f64>,
    /// Mean anomaly at epoch t = 0, deg (finite).
    pub mean_anomaly_deg: Option<f64>,
    /// The despin controller flown (a Monte Carlo flies the nominal vehicle's design on every
    /// dispersed vehicle).
    pub design: Option<DespinDesign>,
    /// Added to the start's linear state [p q r φ θ ψ δΩ] (rad/s, rad).
    pub initial_offset: Option<[f64; CONSISTENT_STATES]>,
}

/// A validated, built flight of the attitude stability system (module docs).
#[derive(Debug, Clone)]
pub struct SystemStudy {
    pub(crate) spec: SystemSpec,
    pub(crate) case: SystemCase,
    pub(crate) orbit: Orbit,
    pub(crate) params: PhysicalParams,
    pub(crate) model: NonlinearModel,
    pub(crate) design: DespinDesign,
    pub(crate) pitch: RealisedCompensator,
    pub(crate) dande: RealisedCompensator,
    pub(crate) duration_s: f64,
    pub(crate) n_steps: u64,
    pub(crate) initial_offset: [f64; CONSISTENT_STATES],
}

fn invalid(field: &'static str, expected: impl Into<String>, found: impl ToString) -> SimError {
    SimError::InvalidOverride {
        field,
        expected: expected.into(),
        found: found.to_string(),
    }
}

impl Study {
    /// Validates `o` against `scenario` and builds the flight of the attitude stability system
    /// (module docs).
    pub fn system(scenario: &Scenario, o: &SystemOverrides) -> Result<SystemStudy, SimError> {
        let spec = scenario.system;
        let preset = o.orbit.unwrap_or(OrbitPreset::Paper);
        let fault = o.fault.unwrap_or(Fault::None);
        let base = preset.orbit()?;
        let orbit = if o.e.is_none() && o.i_deg.is_none() && o.mean_anomaly_deg.is_none() {
            base
        } else {
            let e = o.e.unwrap_or(base.eccentricity());
            if !(e.is_finite() && (0.0..1.0).contains(&e)) {
                return Err(invalid("e", "an eccentricity 0 <= e < 1", e));
            }
            let i_rad = match o.i_deg {
                Some(i) if !(i.is_finite() && (0.0..=180.0).contains(&i)) => {
                    return Err(invalid("i_deg", "an inclination in [0, 180] deg", i));
                }
                Some(i) => i.to_radians(),
                None => base.inclination_rad(),
            };
            let m0 = match o.mean_anomaly_deg {
                Some(m) if !m.is_finite() => {
                    return Err(invalid("mean_anomaly_deg", "a finite angle in deg", m));
                }
                Some(m) => m.to_radians(),
                None => base.mean_anomaly_at_epoch_rad(),
            };
            let orbit = Orbit::from_period(
                base.period_s(),
                e,
                i_rad,
                base.raan_rad(),
                base.argp_rad(),
                AnomalyAtEpoch::Mean(m0),
            )?;
            if orbit.perigee_altitude_km() <= 0.0 {
                return Err(invalid(
                    "e",
                    format!(
                        "an eccentricity whose perigee is above the surface (below {:.6} for \
                         the {preset} orbit's size)",
                        1.0 - orbit::EARTH_EQUATORIAL_RADIUS_KM / orbit.semi_major_axis_km()
                    ),
                    e,
                ));
            }
            orbit
        };
        let period_s = orbit.period_s();
        let duration_s = match o.span {
            Some(Span::Seconds(d)) if !(d.is_finite() && d > 0.0) => {
                return Err(invalid("duration_s", "a finite duration > 0 s", d));
            }
            Some(Span::Orbits(n)) if !(n.is_finite() && n > 0.0) => {
                return Err(invalid("orbits", "a finite number of orbits > 0", n));
            }
            Some(Span::Seconds(d)) => d,
            Some(Span::Orbits(n)) => n * period_s,
            None => spec.evaluation.orbits * period_s,
        };
        let h = spec.evaluation.step_s;
        let n_steps = (duration_s / h).round();
        if n_steps > MAX_STEPS {
            return Err(invalid(
                "duration_s",
                format!("at most {MAX_STEPS:e} steps of [system.evaluation] step_s"),
                format!("{duration_s} s at {h} s"),
            ));
        }
        let params = scenario.spacecraft.physical.with_orbit_period_s(period_s)?;
        let model = NonlinearModel::from_params(&params)?;
        let design = match &o.design {
            Some(d) => d.clone(),
            None => {
                let plant = scenario.plant(ModelId::Physical)?;
                design_despin(&plant, &spec.despin, &spec.requirements)?
            }
        };
        let pitch = RealisedCompensator::new(&design.pitch)?;
        let dande = RealisedCompensator::new(&design.dande)?;
        if pitch.order() != 1 || dande.order() != 2 {
            return Err(SimError::Dimension {
                what: "despin compensator orders (pitch, DANDE)",
                expected: 3,
                found: pitch.order() + dande.order(),
            });
        }
        let initial_offset = o.initial_offset.unwrap_or([0.0; CONSISTENT_STATES]);
        if let Some(v) = initial_offset.iter().find(|v| !v.is_finite()) {
            return Err(invalid("initial_offset", "finite numbers", v));
        }
        Ok(SystemStudy {
            spec,
            case: SystemCase {
                orbit: preset,
                fault,
                duration_s: o.span.map(|_| duration_s),
            },
            orbit,
            params,
            model,
            design,
            pitch,
            dande,
            duration_s,
            n_steps: n_steps as u64,
            initial_offset,
        })
    }
}

impl SystemStudy {
    /// The case (orbit preset, fault, duration as overridden).
    pub fn case(&self) -> &SystemCase {
        &self.case
    }
    /// The orbit flown.
    pub fn orbit(&self) -> &Orbit {
        &self.orbit
    }
    /// The despin controller flown.
    pub fn design(&self) -> &DespinDesign {
        &self.design
    }
    /// The vehicle flown: the scenario's in a circular orbit of the flight's period (its
    /// stationary armature voltage e0 is `nominal_voltage_v()`).
    pub fn model(&self) -> &NonlinearModel {
        &self.model
    }
    /// The `[system]` settings in force.
    pub fn spec(&self) -> &SystemSpec {
        &self.spec
    }
    /// Simulated time, s.
    pub fn duration_s(&self) -> f64 {
        self.duration_s
    }

    /// Flies the study, keeping a sample every `[system.evaluation] output_step_s`.
    pub fn run(&self) -> SystemResult {
        fly(self, true)
    }

    /// Flies the study keeping no sample (`samples` empty): the figures only.
    pub fn run_summary(&self) -> SystemResult {
        fly(self, false)
    }

    /// Flies this study and `saturated` ([`SystemStudy::run`] of each), sharing one flight when
    /// that is provably the same computation: when this study has no fault, `saturated` is the
    /// same study (every field equal) with the fault `motor_saturated`, and this flight's drive
    /// commands from the fault time on stay strictly inside the saturated drive's clips
    /// ([`crate::system::CommandRange::within_saturated`]; or the flight ended before the fault
    /// time), the
    /// fault's only act — narrowing those clips — returns every command unchanged, so the
    /// saturated flight is this one bit for bit and is not flown again (its result is this
    /// one's with its own case). Otherwise both are flown. Returns (this flight, `saturated`'s).
    pub fn run_with_saturated(&self, saturated: &SystemStudy) -> (SystemResult, SystemResult) {
        let none = self.run();
        let pair = self.case.fault == Fault::None
            && saturated.case.fault == Fault::MotorSaturated
            && SystemCase {
                fault: Fault::MotorSaturated,
                ..self.case
            } == saturated.case
            && self.spec == saturated.spec
            && self.orbit == saturated.orbit
            && self.params == saturated.params
            && self.model == saturated.model
            && self.pitch == saturated.pitch
            && self.dande == saturated.dande
            && self.duration_s == saturated.duration_s
            && self.n_steps == saturated.n_steps
            && self.initial_offset == saturated.initial_offset;
        let limit_v = self
            .spec
            .faults
            .saturated_limit_v
            .min(self.spec.motor_voltage_limit_v);
        let e0_v = self.model.nominal_voltage_v();
        let unclipped = !none.diverged
            && none
                .commands_after_fault_time
                .is_none_or(|c| c.within_saturated(limit_v, e0_v));
        if pair && unclipped {
            let shared = SystemResult {
                case: saturated.case,
                ..none.clone()
            };
            (none, shared)
        } else {
            (none, saturated.run())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn field(o: SystemOverrides) -> &'static str {
        match Study::system(&Scenario::paper_default(), &o) {
            Err(SimError::InvalidOverride { field, .. }) => field,
            other => panic!("expected an invalid override, got {other:?}"),
        }
    }

    #[test]
    fn bad_overrides_are_named() {
        let o = SystemOverrides::default;
        assert_eq!(
            field(SystemOverrides {
                e: Some(1.0),
                ..o()
            }),
            "e"
        );
        // The paper orbit's a = 8078 km: e = 0.3 puts the perigee at 5655 km, under the surface.
        assert_eq!(
            field(SystemOverrides {
                e: Some(0.3),
                ..o()
            }),
            "e"
        );
        assert_eq!(
            field(SystemOverrides {
                i_deg: Some(181.0),
                ..o()
            }),
            "i_deg"
        );
        assert_eq!(
            field(SystemOverrides {
                mean_anomaly_deg: Some(f64::NAN),
                ..o()
            }),
            "mean_anomaly_deg"
        );
        assert_eq!(
            field(SystemOverrides {
                span: Some(Span::Orbits(-1.0)),
                ..o()
            }),
            "orbits"
        );
        assert_eq!(
            field(SystemOverrides {
                span: Some(Span::Seconds(1e12)),
                ..o()
            }),
            "duration_s"
        );
        let mut offset = [0.0; CONSISTENT_STATES];
        offset[3] = f64::INFINITY;
        assert_eq!(
            field(SystemOverrides {
                initial_offset: Some(offset),
                ..o()
            }),
            "initial_offset"
        );
    }

    #[test]
    fn the_summary_flight_is_the_recorded_one_without_its_samples() {
        let study = Study::system(
            &Scenario::paper_default(),
            &SystemOverrides {
                span: Some(Span::Seconds(200.0)),
                ..SystemOverrides::default()
            },
        )
        .expect("valid");
        let (full, summary) = (study.run(), study.run_summary());
        assert!(!full.samples.is_empty() && summary.samples.is_empty());
        assert_eq!(
            SystemResult {
                samples: Vec::new(),
                ..full
            },
            summary
        );
        // 200 s at 0.02 s.
        assert_eq!(summary.steps, 10_000);
    }

    #[test]
    fn an_offset_and_an_orbit_override_reach_the_flight() {
        let sc = Scenario::paper_default();
        let fly = |o: SystemOverrides| {
            Study::system(
                &sc,
                &SystemOverrides {
                    span: Some(Span::Seconds(100.0)),
                    ..o
                },
            )
            .expect("valid")
            .run_summary()
        };
        let nominal = fly(SystemOverrides::default());
        // An extra 0.01° of initial nutation as p0 = ν |H| / J_x (the start's own rule).
        let p = &sc.spacecraft.physical;
        let h = p.jy_total_kgm2() * p.mean_motion_rad_s() + p.rotor_momentum_rel_nms();
        let mut offset = [0.0; CONSISTENT_STATES];
        offset[model::states::P] = 0.01f64.to_radians() * h / p.jx_kgm2();
        let nutated = fly(SystemOverrides {
            initial_offset: Some(offset),
            ..SystemOverrides::default()
        });
        // 0.01° + 0.01° of nutation at the start, to the state mapping's rounding and the
        // I_YZ coupling's share (1e-3 relative).
        let ratio = nutated.nutation.initial_deg / nominal.nutation.initial_deg;
        assert!((ratio - 2.0).abs() < 2e-3, "{ratio}");
        let e01 = fly(SystemOverrides {
            e: Some(0.1),
            ..SystemOverrides::default()
        });
        assert_eq!(e01.period_s, nominal.period_s);
        assert!(e01.perigee_altitude_km > nominal.perigee_altitude_km + 500.0);
    }
}
