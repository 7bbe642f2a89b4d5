//! Part 4: the attitude stability system (docs/attitude-system.md) as the report shows it,
//! computed here from the scenario: the joint despin design (`design::system::design_despin`
//! on the consistent model), the root loci of its two sequential closures, and its flights on
//! the nonlinear model (`sim::Study::system`, flown by `sim::system`) in the three evaluation
//! orbits × every fault, plus the ANC case.
//!
//! # The loci (the paper's method, done on the consistent model)
//! Both loops are negative feedback, so each design sits at `k = K` on the locus of
//! `1 + k·C0(s)·G(s) = 0` ([`crate::loci`]):
//! * the pitch loop: `G = θ/δe` of the open 7-state plant, `C0 = (s + z)/(s + p)`,
//!   `k = K_θ`;
//! * the DANDE loop: `G = r/δe` of the plant with the pitch loop closed, `C0 = s/(s² + 2ζ_f ω_n s
//!   + ω_n²)`, `k = K_n`.
//!
//! # The flights
//! Every case is the CLI's (`dualspin simulate --system --orbit O --fault F`) over the span
//! [`SystemAudit::span`]: the same `Study::system` build with the span overridden, flown in
//! parallel (rayon). The 30-orbit evaluation of `[system.evaluation] orbits` costs about
//! 2.6e8 RK4 steps for the twelve cases, far beyond a report's time; the report flies
//! [`REPORT_SPAN_S`] of each (quick: [`QUICK_SPAN_S`]) and says so.
//!
//! The saturated-drive case (`motor_saturated`: the drive's clips narrowed to
//! `[system.faults] saturated_limit_v` at the fault time) is flown with its orbit's case
//! without fault (`sim::SystemStudy::run_with_saturated`): when that flight's commands stay
//! inside the narrower clips from the fault time on, the fault changes nothing and its flight
//! is that one, bit for bit, not flown twice (in the three orbits the drive peaks at 22.5 V
//! in the start-up transient, before the fault at 600 s, and stays far inside 10 V after it).
//!
//! The first [`TRANSIENT_SPAN_S`] of each orbit is flown again with output every
//! [`FINE_OUTPUT_S`] for the nutation and voltage figures.
//!
//! # The ANC case
//! DANDE failed at t = 0 with no initial pointing error (so no precession manoeuvre, whose
//! phased pulses would do ANC's work): the thrusters' ANC alone damps the initial nutation
//! (the check of `crates/sim/tests/system_flight.rs`), over [`ANC_SPAN_S`].

use crate::AuditError;
use crate::loci::StudiedLocus;
use design::system::{DespinDesign, design_despin};
use rayon::prelude::*;
use scenario::{Fault, ModelId, OrbitPreset, Scenario};
use sim::system::SystemResult;
use sim::{Span, Study, SystemOverrides};

/// Span of each flight of the full report, s: a whole orbit of the paper's (7225.67 s) and of
/// the e02 orbit (8143 s), so a whole cycle of δn(t) (the E–W disturbance) and of the
/// gravity-gradient roll torque; of Molniya's 43 082 s orbit the first 8200 s from perigee, the
/// passage where its frame rate varies fastest. The flights cost about 0.64 µs per RK4 step
/// (release build): the nine flights that do not diverge are 3.7e6 steps, about 2.4 s of CPU
/// time, against 2.6e8 steps (about 170 s) at 30 orbits.
pub const REPORT_SPAN_S: f64 = 8200.0;

/// Span of each flight of the quick report, s: past the 600 s transient by a third of it.
pub const QUICK_SPAN_S: f64 = 800.0;

/// Span of the ANC case, s: ANC damps 0.01° within the first 100 s (docs/attitude-system.md
/// §3); three times that shows it stays damped.
pub const ANC_SPAN_S: f64 = 300.0;

/// Transient of the ANC case, s (the nutation after it is the ANC residue).
pub const ANC_TRANSIENT_S: f64 = 100.0;

/// Span of the transient flights (fault none, each orbit) drawn sample by sample, s: the
/// nutation's decay from 0.01° (2 % time 37 s on the nonlinear model) and the voltage it takes.
pub const TRANSIENT_SPAN_S: f64 = 120.0;

/// Output step of the transient and ANC flights, s: 16 samples per nutation period (1.62 s),
/// so the drawn δe follows the DANDE command (the evaluation's 10 s output would alias it).
pub const FINE_OUTPUT_S: f64 = 0.1;

/// One flight: the case and its result (samples kept).
#[derive(Debug, Clone)]
pub struct SystemFlight {
    /// The orbit.
    pub orbit: OrbitPreset,
    /// The fault.
    pub fault: Fault,
    /// The result of `sim::system`.
    pub result: SystemResult,
    /// The stationary armature voltage e0 of the vehicle in this orbit, V (the armature voltage
    /// is e0 + δe).
    pub e0_v: f64,
}

/// Part 4's data.
#[derive(Debug, Clone)]
pub struct SystemAudit {
    /// The joint despin design.
    pub design: DespinDesign,
    /// The pitch loop's locus on the open plant, with the design gain K_θ studied.
    pub pitch_locus: StudiedLocus,
    /// The DANDE loop's locus with the pitch loop closed, with the design gain K_n studied.
    pub dande_locus: StudiedLocus,
    /// The span of every evaluation flight.
    pub span: Span,
    /// Every orbit × fault, in the order of [`OrbitPreset::ALL`] then [`Fault::ALL`].
    pub flights: Vec<SystemFlight>,
    /// The first [`TRANSIENT_SPAN_S`] of each orbit with no fault, sampled every
    /// [`FINE_OUTPUT_S`], in the order of [`OrbitPreset::ALL`].
    pub transients: Vec<SystemFlight>,
    /// DANDE failed at t = 0 in the paper's orbit: ANC alone (module docs), sampled every
    /// [`FINE_OUTPUT_S`].
    pub anc: SystemFlight,
    /// The scenario of the ANC case (the fault at 0 s, transient [`ANC_TRANSIENT_S`], no
    /// initial pointing error).
    pub anc_scenario: Scenario,
}

impl SystemAudit {
    /// Designs, computes the loci and flies every case of `sc` (quick: [`QUICK_SPAN_S`]).
    pub fn of(sc: &Scenario, quick: bool) -> Result<Self, AuditError> {
        let plant = sc.plant(ModelId::Physical)?;
        let design = design_despin(&plant, &sc.system.despin, &sc.system.requirements)
            .map_err(AuditError::design("the despin design ([system.despin])"))?;
        let pitch_locus = StudiedLocus::of(&design.pitch, Some(design.pitch_gain_v_per_rad), None)?;
        let dande_locus = StudiedLocus::of(&design.dande, Some(design.dande_gain), None)?;
        let span = if quick {
            Span::Seconds(QUICK_SPAN_S)
        } else {
            Span::Seconds(REPORT_SPAN_S)
        };
        let mut anc_scenario = sc.clone();
        anc_scenario.system.faults.at_s = 0.0;
        anc_scenario.system.evaluation.transient_s = ANC_TRANSIENT_S;
        anc_scenario.system.evaluation.initial_pointing_deg = 0.0;
        anc_scenario.system.evaluation.output_step_s = FINE_OUTPUT_S;
        let mut fine = sc.clone();
        fine.system.evaluation.output_step_s = FINE_OUTPUT_S;
        // Each orbit's flight without fault is flown with its saturated-drive case
        // (`SystemStudy::run_with_saturated`: one flight when the saturated clips never act).
        let mut jobs: Vec<Job> = Vec::new();
        for o in OrbitPreset::ALL {
            for f in Fault::ALL {
                match f {
                    Fault::None => jobs.push(Job::WithSaturated(sc, o, span)),
                    Fault::MotorSaturated => {}
                    f => jobs.push(Job::One(sc, o, f, span)),
                }
            }
        }
        jobs.extend(
            OrbitPreset::ALL
                .iter()
                .map(|o| Job::One(&fine, *o, Fault::None, Span::Seconds(TRANSIENT_SPAN_S))),
        );
        jobs.push(Job::One(
            &anc_scenario,
            OrbitPreset::Paper,
            Fault::DandeFails,
            Span::Seconds(ANC_SPAN_S),
        ));
        let done = jobs
            .par_iter()
            .map(|job| job.fly(&design))
            .collect::<Result<Vec<_>, _>>()?;
        let n_evaluation = OrbitPreset::ALL.len() * Fault::ALL.len();
        let mut all: Vec<SystemFlight> = done.into_iter().flatten().collect();
        let anc = all.pop().expect("the ANC case was pushed last");
        let transients = all.split_off(n_evaluation);
        // The evaluation flights in the order of OrbitPreset::ALL, then Fault::ALL.
        let mut flights = Vec::with_capacity(n_evaluation);
        for o in OrbitPreset::ALL {
            for f in Fault::ALL {
                let k = all
                    .iter()
                    .position(|x| x.orbit == o && x.fault == f)
                    .expect("every orbit × fault is flown");
                flights.push(all.swap_remove(k));
            }
        }
        Ok(Self {
            design,
            pitch_locus,
            dande_locus,
            span,
            flights,
            transients,
            anc,
            anc_scenario,
        })
    }

    /// The flight of `orbit` × `fault`.
    pub fn flight(&self, orbit: OrbitPreset, fault: Fault) -> Option<&SystemFlight> {
        self.flights
            .iter()
            .find(|f| f.orbit == orbit && f.fault == fault)
    }
}

/// The study of one case: `simulate --system --orbit O --fault F` with the span overridden and
/// the design computed once.
pub fn study(
    sc: &Scenario,
    design: &DespinDesign,
    orbit: OrbitPreset,
    fault: Fault,
    span: Span,
) -> Result<sim::SystemStudy, AuditError> {
    Study::system(
        sc,
        &SystemOverrides {
            orbit: Some(orbit),
            fault: Some(fault),
            span: Some(span),
            design: Some(design.clone()),
            ..SystemOverrides::default()
        },
    )
    .map_err(AuditError::sim(format!(
        "the attitude system in the {orbit} orbit, fault {fault}"
    )))
}

/// One parallel job of [`SystemAudit::of`]: a case, or an orbit's case without fault with its
/// saturated-drive case.
enum Job<'a> {
    One(&'a Scenario, OrbitPreset, Fault, Span),
    WithSaturated(&'a Scenario, OrbitPreset, Span),
}

impl Job<'_> {
    fn fly(&self, design: &DespinDesign) -> Result<Vec<SystemFlight>, AuditError> {
        match *self {
            Job::One(sc, orbit, fault, span) => Ok(vec![fly(sc, design, orbit, fault, span)?]),
            Job::WithSaturated(sc, orbit, span) => {
                let none = study(sc, design, orbit, Fault::None, span)?;
                let saturated = study(sc, design, orbit, Fault::MotorSaturated, span)?;
                let e0_v = none.model().nominal_voltage_v();
                let (a, b) = none.run_with_saturated(&saturated);
                Ok([(Fault::None, a), (Fault::MotorSaturated, b)]
                    .into_iter()
                    .map(|(fault, result)| SystemFlight {
                        orbit,
                        fault,
                        result,
                        e0_v,
                    })
                    .collect())
            }
        }
    }
}

fn fly(
    sc: &Scenario,
    design: &DespinDesign,
    orbit: OrbitPreset,
    fault: Fault,
    span: Span,
) -> Result<SystemFlight, AuditError> {
    let study = study(sc, design, orbit, fault, span)?;
    let e0_v = study.model().nominal_voltage_v();
    let result = study.run();
    Ok(SystemFlight {
        orbit,
        fault,
        result,
        e0_v,
    })
}
