//! Closed-loop analysis of a [`Loop`]: poles, modal data and a stability verdict that names
//! every unstable or marginal pole with its time to double or its cause.
//!
//! # Classification (stated tolerances)
//! A closed-loop pole λ is, with `tol = max(MARGINAL_TOL, n²·ε·‖Â‖_F)` ([`marginal_tol`]),
//! - **unstable** when `Re λ > tol`: reported with its time to double `ln 2 / Re λ`;
//! - **marginal** when `|Re λ| <= tol`: a pole at the origin or on the jω axis;
//! - **stable** otherwise.
//!
//! `MARGINAL_TOL = 1e-12` 1/s: the acceptance bound for poles at the origin (issue 2), and far
//! below the slowest genuine instability of the paper's loops (+9.7e-7 1/s, a doubling time of
//! 8.3 days). `n²·ε·‖Â‖_F` is the rounding floor of the eigenvalues of the closed-loop matrix
//! the poles come from ([`lti::StateSpace::pole_noise_floor`]: the backward error of the QR
//! algorithm on its balanced part): a real part inside it is rounding noise, and a pole there
//! is marginal, never "unstable, doubling every 6.9 million days". The tolerance used is kept
//! with every result ([`ClosedLoop::marginal_tol_per_s`]).
//!
//! The **cause** of a marginal or unstable pole is found by PBH tests of the closed loop
//! against the loop's own input δe_ref and output y (the sensed state): a mode the reference
//! cannot reach or the sensor cannot see is one the loop cannot move — for example the yaw
//! integrator ψ̇ = r in the θ-loop.

use crate::{DesignError, Loop};
use lti::{Cancellation, Complex64, FeedbackSign, MINREAL_DEFAULT_TOL, ModeInfo, PBH_DEFAULT_TOL};
use model::states::DELTA_E;
use serde::Serialize;

/// Poles with `|Re λ|` at most this (1/s) are marginal, whatever the matrix (module docs).
pub const MARGINAL_TOL: f64 = 1e-12;

/// The marginal band of poles whose rounding floor is `noise_floor_per_s`
/// ([`lti::StateSpace::pole_noise_floor`]): `max(MARGINAL_TOL, noise_floor_per_s)`, 1/s.
pub fn marginal_tol(noise_floor_per_s: f64) -> f64 {
    MARGINAL_TOL.max(noise_floor_per_s)
}

/// Largest characteristic residual `|1 + L|/(1 + |L|)` of a closed-loop pole taken as verified
/// ([`Loop::characteristic_residual`]): the eigenvalues of a well-scaled closed loop give
/// 1e-12 and better here; a pole off by 1e-6 relative to its branch's sensitivity is noise.
pub const POLE_RESIDUAL_TOL: f64 = 1e-6;

/// Why a closed-loop pole is not stable.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum PoleIssue {
    /// `Re λ > 0`: grows, doubling every `time_to_double_s`.
    Unstable {
        /// `ln 2 / Re λ`, s.
        time_to_double_s: f64,
    },
    /// `|Re λ| <= tol` ([`marginal_tol`]): neither grows nor decays.
    Marginal,
}

/// A closed-loop pole that is unstable or marginal, with what the loop can do about it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlaggedPole {
    /// The pole, `[re, im]`.
    #[serde(serialize_with = "lti::serde_complex::one")]
    pub pole: Complex64,
    /// Unstable or marginal.
    pub issue: PoleIssue,
    /// Whether δe_ref can excite the mode (PBH, [`PBH_DEFAULT_TOL`]).
    pub reachable_from_input: bool,
    /// Whether the sensed state shows the mode (PBH, [`PBH_DEFAULT_TOL`]).
    pub visible_to_sensor: bool,
    /// How strongly δe_ref reaches the mode: the relative PBH measure σ_min/σ_max of
    /// [A − λI, B] (0: not at all; the yes/no above is this against [`PBH_DEFAULT_TOL`]).
    pub reach_pbh: f64,
    /// How strongly the sensed state shows the mode: σ_min/σ_max of [A − λI; C].
    pub visibility_pbh: f64,
    /// A sentence naming the cause.
    pub cause: String,
}

/// The closed loop at one feedback sign.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClosedLoop {
    /// The feedback sign.
    pub feedback: FeedbackSign,
    /// Closed-loop poles, `[re, im]`.
    #[serde(serialize_with = "lti::serde_complex::list")]
    pub closed_loop_poles: Vec<Complex64>,
    /// Modal data of each pole.
    pub modes: Vec<ModeInfo>,
    /// Whether every pole is strictly stable.
    pub stable: bool,
    /// The marginal band `|Re λ| ≤ tol` these poles were classified with, 1/s
    /// ([`marginal_tol`] of the closed-loop matrix's rounding floor).
    pub marginal_tol_per_s: f64,
    /// Every unstable or marginal pole.
    pub flagged: Vec<FlaggedPole>,
    /// The smallest damping ratio among the oscillatory poles (the nutation modes).
    pub min_oscillatory_damping: Option<f64>,
    /// Poles the loop reaches and sees that are not roots of `1 + k·C0·G = 0` to
    /// [`POLE_RESIDUAL_TOL`] ([`Loop::characteristic_residual`]): printed with a warning, never
    /// as fact. Empty for every design of the paper and the tuner.
    #[serde(serialize_with = "lti::serde_complex::list")]
    pub unverified_poles: Vec<Complex64>,
}

impl ClosedLoop {
    /// The verdict over every pole, in the one wording of [`crate::tune::Verdict`]'s `Display`;
    /// a flagged pole is structural when the loop's reference cannot reach it and its sensor
    /// cannot see it (the integrators the loop leaves alone, as the tuner's channel split
    /// counts them).
    pub fn verdict(&self) -> crate::tune::Verdict {
        crate::tune::Verdict::of_poles(&self.closed_loop_poles, self.marginal_tol_per_s, |p| {
            self.flagged
                .iter()
                .any(|f| f.pole == p && !f.reachable_from_input && !f.visible_to_sensor)
        })
    }
}

/// Everything `dualspin analyze` reports about a loop.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoopAnalysis {
    /// The plant model's name.
    pub model: String,
    /// The sensed state.
    pub sensed: crate::SensedState,
    /// The compensator.
    pub compensator: crate::Compensator,
    /// The root-locus parameter `k` of `1 + k C0 G = 0` at this design.
    pub root_locus_gain: f64,
    /// Poles of the plant (eigenvalues of A).
    #[serde(serialize_with = "lti::serde_complex::list")]
    pub plant_poles: Vec<Complex64>,
    /// Transmission zeros of the plant channel `y/δe`.
    #[serde(serialize_with = "lti::serde_complex::list")]
    pub plant_zeros: Vec<Complex64>,
    /// Near pole–zero cancellations of `y/δe` (`|p − z| <= MINREAL_DEFAULT_TOL·max(1, |p|)`).
    pub near_cancellations: Vec<Cancellation>,
    /// The closed loop with the loop's sign (its `feedback` field is the loop's sign).
    #[serde(flatten)]
    pub closed: ClosedLoop,
    /// The closed loop with the other sign, to show what it does.
    pub other_sign: ClosedLoop,
    /// The sign under which the nutation modes are damped (the larger smallest oscillatory
    /// damping ratio of the two signs); the paper's printed signs are inconsistent, so this is
    /// what fixes each loop's sign (issue 2, item 4).
    pub nutation_damping_sign: FeedbackSign,
}

impl Loop {
    /// Analyses the loop with its sign and with the other sign.
    pub fn analyze(&self) -> Result<LoopAnalysis, DesignError> {
        let channel = self
            .plant()
            .subsystem(&[DELTA_E], &[self.sensed().index()])?;
        let (_, cancellations) = self.plant_tf()?.minreal(MINREAL_DEFAULT_TOL)?;
        let closed = self.closed_loop_analysis()?;
        let other = self.with_flipped_sign().closed_loop_analysis()?;
        Ok(LoopAnalysis {
            model: self.model().to_string(),
            sensed: self.sensed(),
            compensator: self.compensator().clone(),
            root_locus_gain: self.root_locus_gain(),
            plant_poles: self.plant().poles()?,
            plant_zeros: channel.zeros()?,
            near_cancellations: cancellations,
            nutation_damping_sign: nutation_damping_sign(&closed, &other),
            closed,
            other_sign: other,
        })
    }

    /// Poles, modal data and flagged poles of the closed loop.
    pub fn closed_loop_analysis(&self) -> Result<ClosedLoop, DesignError> {
        let cl = self.closed_loop_for_poles()?;
        let poles = cl.poles()?;
        let tol = marginal_tol(cl.pole_noise_floor());
        let seen = cl.subsystem(&[DELTA_E], &[self.sensed().index()])?;
        let reach = seen.controllability_modes(PBH_DEFAULT_TOL)?;
        let see = seen.observability_modes(PBH_DEFAULT_TOL)?;
        let mut flagged = Vec::new();
        for (i, &pole) in poles.iter().enumerate() {
            let issue = if pole.re > tol {
                PoleIssue::Unstable {
                    time_to_double_s: std::f64::consts::LN_2 / pole.re,
                }
            } else if pole.re.abs() <= tol {
                PoleIssue::Marginal
            } else {
                continue;
            };
            let reachable = !reach[i].deficient;
            let visible = !see[i].deficient;
            flagged.push(FlaggedPole {
                pole,
                issue,
                reachable_from_input: reachable,
                visible_to_sensor: visible,
                reach_pbh: reach[i].sigma_normalized,
                visibility_pbh: see[i].sigma_normalized,
                cause: cause(issue, pole, tol, reachable, visible, self.sensed().name()),
            });
        }
        // Every pole the loop reaches and sees must be a root of 1 + k C0 G = 0 (the others are
        // cancelled in G, where the residual means nothing).
        let unverified_poles: Vec<Complex64> = poles
            .iter()
            .enumerate()
            .filter(|(i, _)| !reach[*i].deficient && !see[*i].deficient)
            .filter(|(_, p)| {
                self.characteristic_residual(**p)
                    .is_none_or(|r| r > POLE_RESIDUAL_TOL)
            })
            .map(|(_, p)| *p)
            .collect();
        let modes: Vec<ModeInfo> = poles
            .iter()
            .map(|&p| ModeInfo::within_band(p, tol))
            .collect();
        let min_oscillatory_damping = modes
            .iter()
            .filter(|m| m.pole_im.abs() > 0.0)
            .filter_map(|m| m.zeta)
            .reduce(f64::min);
        Ok(ClosedLoop {
            feedback: self.feedback(),
            stable: flagged.is_empty(),
            marginal_tol_per_s: tol,
            closed_loop_poles: poles,
            modes,
            flagged,
            min_oscillatory_damping,
            unverified_poles,
        })
    }
}

/// The sign whose closed loop has the larger smallest oscillatory damping ratio.
fn nutation_damping_sign(a: &ClosedLoop, b: &ClosedLoop) -> FeedbackSign {
    let worst = |c: &ClosedLoop| c.min_oscillatory_damping.unwrap_or(f64::NEG_INFINITY);
    if worst(a) >= worst(b) {
        a.feedback
    } else {
        b.feedback
    }
}

fn cause(
    issue: PoleIssue,
    pole: Complex64,
    tol: f64,
    reachable: bool,
    visible: bool,
    sensed: &str,
) -> String {
    let what = match issue {
        PoleIssue::Unstable { time_to_double_s } => {
            format!("unstable, doubling every {}", human_time(time_to_double_s))
        }
        PoleIssue::Marginal if pole.norm() <= tol => "an integrator (pole at the origin)".into(),
        PoleIssue::Marginal if pole.im == 0.0 => format!(
            "a real pole at {:.4e} 1/s, on the axis to within the rounding floor ±{tol:.1e} 1/s of this closed loop",
            pole.re
        ),
        PoleIssue::Marginal if pole.re != 0.0 => format!(
            "undamped oscillation at {:.4e} rad/s (Re λ = {:.3e} 1/s, within the rounding floor ±{tol:.1e} 1/s of this closed loop)",
            pole.im.abs(),
            pole.re
        ),
        PoleIssue::Marginal => format!("undamped oscillation at {:.4e} rad/s", pole.im.abs()),
    };
    let why = match (reachable, visible) {
        (true, true) => {
            "the loop sees and drives it but does not move it into the left half-plane".to_string()
        }
        (true, false) => format!("the loop cannot see it: it does not show in {sensed}"),
        (false, true) => "the loop cannot drive it: δe does not reach it".to_string(),
        (false, false) => format!("the loop can neither see it in {sensed} nor drive it with δe"),
    };
    format!("{what}; {why}")
}

/// Seconds in the most readable unit.
fn human_time(t_s: f64) -> String {
    match t_s {
        t if t < 120.0 => format!("{t:.1} s"),
        t if t < 7200.0 => format!("{:.1} min", t / 60.0),
        t if t < 172_800.0 => format!("{:.1} h", t / 3600.0),
        t => format!("{:.1} days", t / 86_400.0),
    }
}
