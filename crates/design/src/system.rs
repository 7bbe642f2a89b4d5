//! The despin-motor controller of the attitude stability system (docs/attitude-system.md §2):
//! pitch pointing and DANDE on the one actuator δe, designed jointly on the consistent model
//! (docs/physics.md §5.2) by sequential loop closure on root loci.
//!
//! # Measurements (docs/attitude-system.md §1)
//! * θ, platform pitch relative to the stability frame, from the platform's Earth sensor;
//! * r, platform yaw rate (body Z), the nutation signal: the DANDE accelerometer's demodulated
//!   output idealised as a rate, as the paper idealises its sensors (docs/physics.md §7.4).
//!
//! # Structure (negative feedback, δe = δe_ref − C_θ(s) θ − C_n(s) r)
//! ```text
//! C_θ(s) = K_θ (s + z)/(s + p),     z = ω_c/√ρ,  p = ω_c √ρ          (lead, ratio ρ = p/z)
//! C_n(s) = K_n s/(s² + 2 ζ_f ω_n s + ω_n²)                          (band-pass at nutation)
//! ```
//! 1. **Pitch loop** on the open plant: |K_θ| puts the gain crossover |C_θ G_θ(jω_c)| = 1 at the
//!    requested ω_c (the lead's phase peak sits there, at √(z p) = ω_c); the sign is the one whose
//!    closed loop has the more negative slowest motor-reachable pole.
//! 2. **DANDE loop** on the plant with the pitch loop closed: ω_n is the nutation frequency of
//!    that plant (its pole of largest |Im λ|); K_n is the smallest gain on the root locus at which
//!    the nutation pair decays at the target rate (bisection on the closed-loop eigenvalues; if the
//!    target is beyond the locus's best, the best gain, reported as out of reach).
//!
//! # What the motor cannot move (docs/physics.md §4.13)
//! The motor torque is internal: δe moves the spin-axis momentum H only through the attitude
//! dependence of gravity gradient. Each closed-loop mode's reach from δe_ref is its normalised
//! PBH value σ (lti::controllability); modes with σ < [`REACH_TOL`] are reported as not
//! motor-reachable (the orbital roll–yaw mode ±i n0: the direction of H; the axial momentum
//! mode ≈ 0) and are the thrusters' job. The requirements apply to the reachable modes.
//!
//! # Margins
//! At three break points, each loop gain in the 1 + L convention (L = −σ C G with σ the feedback
//! factor, [`lti::margins::crossings`]): the actuator δe (both loops broken together), the θ path with the
//! DANDE loop closed, the r path with the pitch loop closed. Grid points within
//! [`CANCEL_EXCLUDE_REL`] of an unreachable undamped mode are dropped: there L has a pole–zero
//! pair 1e-13 or less apart whose spike is arithmetic, not loop gain.

use crate::{Compensator, DesignError, Loop, SensedState};
use lti::margins::crossings::{Margins, frequency_grid, margins};
use lti::{Complex64, FeedbackSign, StateSpace};
use model::states::DELTA_E;
use serde::Serialize;

/// Reach (normalised PBH σ from δe_ref, relative to the largest σ among the closed loop's modes)
/// below which a mode is reported as not motor-reachable. The absolute σ is scaled by
/// ‖[A − λI, B]‖, which the DANDE gain (K_n ≈ 8e4) inflates, so only ratios compare. Measured
/// on the default design: nutation 0.68, DANDE filter 0.11, pitch/rotor 1.0, axial-momentum
/// mode 2.2e−4, orbital roll–yaw mode 2.5e−5; 5e−3 sits a factor 20 from the nearest of each
/// group. (On the open plant the orbital mode's σ is 4.2e−9 against 1.6e−6 for nutation,
/// docs/physics.md §4.13.)
pub const REACH_TOL: f64 = 5e-3;

/// Relative half-width of the frequency band dropped around an unreachable undamped mode when
/// the margins are computed (module docs). 1e−6 of n0 is 9e−10 rad/s, far wider than the
/// cancellation (the pole–zero distance is ≤ 1e−13 rad/s) and far narrower than any crossover.
pub const CANCEL_EXCLUDE_REL: f64 = 1e-6;

/// Real part below which a pole counts as not unstable in the gain search: the unreachable
/// modes sit at |Re λ| ≤ 1e−16 (eigenvalue rounding of an undamped mode of a matrix whose
/// entries span 1e−7..26); 1e−9 1/s (doubling in 22 years) is far above that noise and far
/// below any divergence that matters over the 30-orbit evaluations (6.5e5 s at most... 1.3e6 s
/// for Molniya: growth 0.13 %).
pub const UNREACHABLE_RE_TOL: f64 = 1e-9;

/// What the despin controller is asked to be (the `[system.despin]` scenario section).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DespinSpec {
    /// Pitch-loop gain crossover ω_c, rad/s.
    pub pitch_crossover_rad_s: f64,
    /// Lead ratio ρ = p/z of the pitch compensator (> 1).
    pub pitch_lead_ratio: f64,
    /// Damping ratio ζ_f of the DANDE band-pass filter.
    pub dande_filter_damping: f64,
    /// Decay rate the DANDE gain is chosen for, 1/s.
    pub nutation_decay_target_per_s: f64,
}

impl Default for DespinSpec {
    /// ω_c = 0.3 rad/s (a decade below nutation, 340 times the orbit rate), ρ = 9 (55° of lead),
    /// ζ_f = 0.5, target decay 0.2 1/s (2 % time 19.6 s, 35 % inside the 30 s requirement).
    fn default() -> Self {
        Self {
            pitch_crossover_rad_s: 0.3,
            pitch_lead_ratio: 9.0,
            dande_filter_damping: 0.5,
            nutation_decay_target_per_s: 0.2,
        }
    }
}

impl DespinSpec {
    /// Checks every field, naming the first bad one.
    pub fn validate(&self) -> Result<(), DesignError> {
        let bad = |what: &'static str, expected: &'static str, v: f64| {
            Err(DesignError::InvalidArgument {
                what,
                expected,
                found: v.to_string(),
            })
        };
        if !(self.pitch_crossover_rad_s.is_finite()
            && self.pitch_crossover_rad_s > 1e-4
            && self.pitch_crossover_rad_s < 3.0)
        {
            return bad(
                "pitch_crossover_rad_s",
                "a crossover in (1e-4, 3) rad/s: above the orbit rate, below nutation",
                self.pitch_crossover_rad_s,
            );
        }
        if !(self.pitch_lead_ratio.is_finite()
            && self.pitch_lead_ratio > 1.0
            && self.pitch_lead_ratio <= 100.0)
        {
            return bad(
                "pitch_lead_ratio",
                "a ratio in (1, 100]",
                self.pitch_lead_ratio,
            );
        }
        if !(self.dande_filter_damping.is_finite()
            && self.dande_filter_damping > 0.0
            && self.dande_filter_damping <= 2.0)
        {
            return bad(
                "dande_filter_damping",
                "a damping ratio in (0, 2]",
                self.dande_filter_damping,
            );
        }
        if !(self.nutation_decay_target_per_s.is_finite()
            && self.nutation_decay_target_per_s > 0.0
            && self.nutation_decay_target_per_s <= 2.0)
        {
            return bad(
                "nutation_decay_target_per_s",
                "a decay rate in (0, 2] 1/s",
                self.nutation_decay_target_per_s,
            );
        }
        Ok(())
    }
}

/// The measured requirements (issue #11).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Requirements {
    /// Every motor-reachable mode decays at least this fast, 1/s.
    pub min_reachable_decay_per_s: f64,
    /// Nutation 2 % time at most, s.
    pub nutation_settling_max_s: f64,
    /// Gain margin at every break point at least, dB.
    pub min_gain_margin_db: f64,
    /// Phase margin at every break point at least, degrees.
    pub min_phase_margin_deg: f64,
}

impl Default for Requirements {
    /// 0.01 1/s (e-folding in 100 s, a seventieth of an orbit), 30 s, 6 dB, 30°.
    fn default() -> Self {
        Self {
            min_reachable_decay_per_s: 0.01,
            nutation_settling_max_s: 30.0,
            min_gain_margin_db: 6.0,
            min_phase_margin_deg: 30.0,
        }
    }
}

/// The 2 % time of an envelope decaying at `decay_per_s`: ln 50 / σ, s.
pub fn settling_2pct_s(decay_per_s: f64) -> f64 {
    50f64.ln() / decay_per_s
}

/// One closed-loop mode of the joint design.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SystemMode {
    /// The pole, `[re, im]`.
    #[serde(serialize_with = "lti::serde_complex::one")]
    pub pole: Complex64,
    /// Decay rate −Re λ, 1/s.
    pub decay_per_s: f64,
    /// Normalised PBH σ from δe_ref relative to the largest among the modes.
    pub reach: f64,
    /// Normalised PBH σ from δe_ref (lti::controllability).
    pub pbh_sigma: f64,
    /// Whether the motor reaches it (reach ≥ [`REACH_TOL`]).
    pub motor_reachable: bool,
    /// What it is.
    pub kind: &'static str,
}

/// A break point's margins.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BreakPoint {
    /// Where the loop is broken.
    pub name: &'static str,
    /// Every crossing.
    pub margins: Margins,
    /// The smallest |gain margin|, dB (`None`: no phase crossover).
    pub min_gain_margin_db: Option<f64>,
    /// The smallest phase margin, degrees (`None`: no gain crossover).
    pub min_phase_margin_deg: Option<f64>,
}

/// One requirement, measured.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Check {
    /// The requirement.
    pub requirement: String,
    /// The measured value.
    pub measured: f64,
    /// The limit.
    pub limit: f64,
    /// Whether it is met (strictly: no design on a boundary).
    pub met: bool,
}

/// The joint despin design, with everything measured.
#[derive(Debug, Clone, Serialize)]
pub struct DespinDesign {
    /// What was asked.
    pub spec: DespinSpec,
    /// The requirements.
    pub requirements: Requirements,
    /// The pitch loop on the open plant.
    #[serde(skip)]
    pub pitch: Loop,
    /// The DANDE loop on the plant with the pitch loop closed.
    #[serde(skip)]
    pub dande: Loop,
    /// K_θ, V/rad.
    pub pitch_gain_v_per_rad: f64,
    /// Lead zero z and pole p, rad/s.
    pub pitch_zero_rad_s: f64,
    /// Lead pole, rad/s.
    pub pitch_pole_rad_s: f64,
    /// Nutation frequency ω_n of the plant with the pitch loop closed, rad/s.
    pub nutation_rad_s: f64,
    /// K_n, V/rad (the band-pass numerator gain; |C_n(jω_n)| = K_n/(2 ζ_f ω_n) V per rad/s).
    pub dande_gain: f64,
    /// Whether the nutation target was reached on the locus (false: best gain used).
    pub nutation_target_reached: bool,
    /// Poles with the pitch loop alone closed.
    #[serde(serialize_with = "lti::serde_complex::list")]
    pub pitch_only_poles: Vec<Complex64>,
    /// Every closed-loop mode of the joint design.
    pub modes: Vec<SystemMode>,
    /// Nutation decay rate, 1/s.
    pub nutation_decay_per_s: f64,
    /// Nutation 2 % time, s.
    pub nutation_settling_2pct_s: f64,
    /// Slowest motor-reachable decay rate, 1/s.
    pub slowest_reachable_decay_per_s: f64,
    /// Largest real part of the modes the motor cannot reach, 1/s.
    pub unreachable_max_re_per_s: f64,
    /// Margins at the break points.
    pub break_points: Vec<BreakPoint>,
    /// The requirement checks.
    pub checks: Vec<Check>,
}

impl DespinDesign {
    /// Whether every requirement is met.
    pub fn meets_requirements(&self) -> bool {
        self.checks.iter().all(|c| c.met)
    }

    /// The joint closed loop: inputs [δe_ref, δn], outputs the plant's states, states
    /// [x, x_θ, x_n].
    pub fn closed_loop(&self) -> Result<StateSpace, DesignError> {
        self.dande.closed_loop()
    }
}

fn sorted_poles(ss: &StateSpace) -> Result<Vec<Complex64>, DesignError> {
    let mut p = ss.poles()?;
    lti::poly::roots::sort_roots(&mut p);
    Ok(p)
}

/// PBH σ of each pole of `ss` from its input 0 (absolute, relative to the largest), in the
/// order of [`StateSpace::poles`].
pub(crate) fn reaches(ss: &StateSpace) -> Result<Vec<(Complex64, f64, f64)>, DesignError> {
    let one = ss.subsystem(&[DELTA_E], &(0..ss.n_outputs()).collect::<Vec<_>>())?;
    let modes = one.controllability_modes(lti::PBH_DEFAULT_TOL)?;
    let max = modes
        .iter()
        .map(|m| m.sigma_normalized)
        .fold(f64::MIN_POSITIVE, f64::max);
    Ok(modes
        .into_iter()
        .map(|m| (m.eigenvalue, m.sigma_normalized, m.sigma_normalized / max))
        .collect())
}

/// The slowest decay among reachable modes of `ss` (−∞ if none).
fn slowest_reachable(ss: &StateSpace) -> Result<f64, DesignError> {
    Ok(reaches(ss)?
        .into_iter()
        .filter(|(_, _, s)| *s >= REACH_TOL)
        .map(|(p, _, _)| -p.re)
        .fold(f64::INFINITY, f64::min))
}

/// A closed loop's modes sorted (by Re, then Im) and what the requirements read off them.
pub(crate) struct ModeSummary {
    pub modes: Vec<SystemMode>,
    pub poles: Vec<Complex64>,
    pub nutation_decay_per_s: f64,
    pub slowest_reachable_decay_per_s: f64,
    pub unreachable_max_re_per_s: f64,
    /// |Im λ| of the oscillatory modes the motor cannot reach: the frequencies the margins'
    /// grid leaves out ([`CANCEL_EXCLUDE_REL`]).
    pub excluded: Vec<f64>,
}

impl ModeSummary {
    /// Sorts `modes` and reads the summary (nutation: the pair near `wn`, rad/s).
    pub(crate) fn of(mut modes: Vec<SystemMode>, wn: f64) -> Self {
        modes.sort_by(|a, b| {
            a.pole
                .re
                .total_cmp(&b.pole.re)
                .then(a.pole.im.total_cmp(&b.pole.im))
        });
        let poles: Vec<Complex64> = modes.iter().map(|m| m.pole).collect();
        let reachable = |r: bool| modes.iter().filter(move |m| m.motor_reachable == r);
        Self {
            nutation_decay_per_s: nutation_decay(&poles, wn),
            slowest_reachable_decay_per_s: reachable(true)
                .map(|m| m.decay_per_s)
                .fold(f64::INFINITY, f64::min),
            unreachable_max_re_per_s: reachable(false)
                .map(|m| m.pole.re)
                .fold(f64::NEG_INFINITY, f64::max),
            excluded: reachable(false)
                .filter(|m| m.pole.im.abs() > 0.0)
                .map(|m| m.pole.im.abs())
                .collect(),
            poles,
            modes,
        }
    }
}

/// The nutation decay of a closed loop: the smallest −Re λ among the oscillatory poles with
/// |Im λ| > 0.3 ω_n (the nutation pair and the band-pass filter's pair; at high DANDE gain they
/// split to 0.75 and 1.25 ω_n, so a band around ω_n would lose them; the pitch pairs have
/// |Im λ| ≤ 0.05 rad/s).
pub(crate) fn nutation_decay(poles: &[Complex64], wn: f64) -> f64 {
    poles
        .iter()
        .filter(|p| p.im.abs() > 0.3 * wn)
        .map(|p| -p.re)
        .fold(f64::INFINITY, f64::min)
}

/// Designs the despin controller on `plant` (inputs [δe, δn], outputs the 7 consistent states).
pub fn design_despin(
    plant: &StateSpace,
    spec: &DespinSpec,
    requirements: &Requirements,
) -> Result<DespinDesign, DesignError> {
    spec.validate()?;
    let wc = spec.pitch_crossover_rad_s;
    let rho = spec.pitch_lead_ratio.sqrt();
    let (z, p) = (wc / rho, wc * rho);
    let theta = SensedState::Theta.index();
    // 1. Pitch loop: |K C0 G(jω_c)| = 1, the better sign.
    let g_theta = plant.freq_response(wc)?[(theta, DELTA_E)];
    let c0 = (Complex64::new(z, wc)) / (Complex64::new(p, wc));
    let k_mag = 1.0 / (c0 * g_theta).norm();
    let mut best: Option<(f64, Loop)> = None;
    for sign in [-1.0, 1.0] {
        let comp = Compensator::real(sign * k_mag, &[-z], &[-p])?;
        let lp = Loop::new(
            "pitch",
            "physical",
            plant.clone(),
            SensedState::Theta,
            comp,
            FeedbackSign::Negative,
        )?;
        let slow = slowest_reachable(&lp.closed_loop()?)?;
        if best.as_ref().is_none_or(|(s, _)| slow > *s) {
            best = Some((slow, lp));
        }
    }
    let (_, pitch) = best.expect("two candidates");
    let pitch_cl = pitch.closed_loop()?;
    let pitch_only_poles = sorted_poles(&pitch_cl)?;
    // 2. DANDE loop on the plant with the pitch loop closed.
    let wn = pitch_only_poles
        .iter()
        .map(|p| p.im.abs())
        .fold(0.0, f64::max);
    let zf = spec.dande_filter_damping;
    let filter_poles = {
        let re = -zf * wn;
        let im = wn * (1.0 - zf * zf).max(0.0).sqrt();
        if zf < 1.0 {
            vec![Complex64::new(re, im), Complex64::new(re, -im)]
        } else {
            let d = wn * (zf * zf - 1.0).sqrt();
            vec![Complex64::new(re + d, 0.0), Complex64::new(re - d, 0.0)]
        }
    };
    let dande_with = |gain: f64| -> Result<Loop, DesignError> {
        let comp = Compensator::new(gain, vec![Complex64::new(0.0, 0.0)], filter_poles.clone())?;
        Loop::new(
            "dande",
            "physical + pitch loop",
            pitch_cl.clone(),
            SensedState::R,
            comp,
            FeedbackSign::Negative,
        )
    };
    let decay_at = |gain: f64| -> Result<f64, DesignError> {
        let poles = dande_with(gain)?.closed_loop()?.poles()?;
        let stable_rest = poles
            .iter()
            .filter(|p| p.im.abs() <= 0.3 * wn)
            .all(|p| p.re < UNREACHABLE_RE_TOL);
        let d = nutation_decay(&poles, wn);
        Ok(if stable_rest { d } else { f64::NEG_INFINITY })
    };
    // The sign that damps nutation at a small gain (1 V/rad at the filter's peak).
    let probe = 2.0 * zf * wn;
    let d0 = nutation_decay(&pitch_only_poles, wn);
    let sign = if decay_at(probe)? >= decay_at(-probe)? {
        1.0
    } else {
        -1.0
    };
    let target = spec.nutation_decay_target_per_s;
    let (mut lo, mut hi) = (0.0, probe);
    let mut reached = false;
    let mut best_g = 0.0;
    let mut best_d = d0;
    for _ in 0..40 {
        let d = decay_at(sign * hi)?;
        if d > best_d {
            best_d = d;
            best_g = hi;
        }
        if d >= target {
            reached = true;
            break;
        }
        if d < best_d * 0.5 {
            break; // past the locus's best
        }
        lo = hi;
        hi *= 2.0;
    }
    let gain = if reached {
        for _ in 0..60 {
            if hi - lo <= 1e-9 * hi {
                break;
            }
            let mid = 0.5 * (lo + hi);
            if decay_at(sign * mid)? >= target {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        sign * hi
    } else {
        sign * best_g
    };
    let dande = dande_with(gain)?;
    let joint = dande.closed_loop()?;
    // Modes, reach and classification.
    let n0 = plant_orbit_rate(plant)?;
    let modes: Vec<SystemMode> = reaches(&joint)?
        .into_iter()
        .map(|(pole, pbh_sigma, reach)| {
            let motor_reachable = reach >= REACH_TOL;
            let kind = classify(pole, reach, wn, n0, wc, &filter_poles);
            SystemMode {
                pole,
                decay_per_s: -pole.re,
                reach,
                pbh_sigma,
                motor_reachable,
                kind,
            }
        })
        .collect();
    let ModeSummary {
        modes,
        poles: joint_poles,
        nutation_decay_per_s,
        slowest_reachable_decay_per_s,
        unreachable_max_re_per_s,
        excluded,
    } = ModeSummary::of(modes, wn);
    let break_points = break_points(plant, &pitch, &dande, &joint_poles, &excluded)?;
    let mut checks = vec![
        Check {
            requirement: "slowest motor-reachable decay rate (1/s) >".into(),
            measured: slowest_reachable_decay_per_s,
            limit: requirements.min_reachable_decay_per_s,
            met: slowest_reachable_decay_per_s > requirements.min_reachable_decay_per_s,
        },
        Check {
            requirement: "nutation 2 % time (s) <".into(),
            measured: settling_2pct_s(nutation_decay_per_s),
            limit: requirements.nutation_settling_max_s,
            met: settling_2pct_s(nutation_decay_per_s) < requirements.nutation_settling_max_s,
        },
    ];
    for bp in &break_points {
        let gm = bp.min_gain_margin_db.map_or(f64::INFINITY, f64::abs);
        checks.push(Check {
            requirement: format!("gain margin at {} (dB) >", bp.name),
            measured: gm,
            limit: requirements.min_gain_margin_db,
            met: gm > requirements.min_gain_margin_db,
        });
        let pm = bp.min_phase_margin_deg.unwrap_or(180.0);
        checks.push(Check {
            requirement: format!("phase margin at {} (deg) >", bp.name),
            measured: pm,
            limit: requirements.min_phase_margin_deg,
            met: pm > requirements.min_phase_margin_deg,
        });
    }
    Ok(DespinDesign {
        spec: *spec,
        requirements: *requirements,
        pitch_gain_v_per_rad: pitch.compensator().gain(),
        pitch_zero_rad_s: z,
        pitch_pole_rad_s: p,
        pitch,
        nutation_rad_s: wn,
        dande_gain: gain,
        dande,
        nutation_target_reached: reached,
        pitch_only_poles,
        modes,
        nutation_decay_per_s,
        nutation_settling_2pct_s: settling_2pct_s(nutation_decay_per_s),
        slowest_reachable_decay_per_s,
        unreachable_max_re_per_s,
        break_points,
        checks,
    })
}

/// The orbit rate n0 of the consistent plant: the angle rows' coupling φ̇ = p − n0 ψ.
fn plant_orbit_rate(plant: &StateSpace) -> Result<f64, DesignError> {
    use model::states::{PHI, PSI};
    Ok(-plant.a()[(PHI, PSI)])
}

fn classify(
    pole: Complex64,
    reach: f64,
    wn: f64,
    n0: f64,
    wc: f64,
    filter: &[Complex64],
) -> &'static str {
    if reach < REACH_TOL {
        return classify_mode(pole, reach, wn, n0);
    }
    if pole.im.abs() > 0.3 * wn {
        let nearest_filter = filter
            .iter()
            .map(|f| (f - pole).norm())
            .fold(f64::INFINITY, f64::min);
        return if nearest_filter < 0.5 * (pole.re.abs() + 1e-3).min(wn) {
            "DANDE filter"
        } else {
            "nutation"
        };
    }
    if pole.norm() < 10.0 * wc {
        "pitch / rotor"
    } else {
        "compensator"
    }
}

/// What a closed-loop mode is, for any controller on the consistent plant: the two modes the
/// motor cannot reach by their frequency, the rest by band (the nutation band |Im λ| > 0.3 ω_n,
/// where the nutation pair and any filter or estimator pair at nutation sit; the slow band).
pub(crate) fn classify_mode(pole: Complex64, reach: f64, wn: f64, n0: f64) -> &'static str {
    if reach < REACH_TOL {
        if (pole.im.abs() - n0).abs() < 0.05 * n0 {
            return "orbital roll-yaw (direction of H): thrusters";
        }
        return "axial momentum (spin-axis H): thrusters";
    }
    if pole.im.abs() > 0.3 * wn {
        "nutation band (nutation, filter or estimator)"
    } else {
        "pitch / rotor / controller"
    }
}

fn break_points(
    plant: &StateSpace,
    pitch: &Loop,
    dande: &Loop,
    joint_poles: &[Complex64],
    excluded: &[f64],
) -> Result<Vec<BreakPoint>, DesignError> {
    let theta = SensedState::Theta.index();
    let r = SensedState::R.index();
    let (cp, cn) = (pitch.compensator().clone(), dande.compensator().clone());
    let (sp, sn) = (pitch.feedback().factor(), dande.feedback().factor());
    // DANDE alone on the open plant (for the θ break point).
    let dande_alone = Loop::new(
        "dande alone",
        "physical",
        plant.clone(),
        SensedState::R,
        cn.clone(),
        dande.feedback(),
    )?
    .closed_loop()?;
    let pitch_closed = pitch.closed_loop()?;
    let mut poles: Vec<Complex64> = plant.poles()?;
    poles.extend(cp.poles());
    poles.extend(cn.poles());
    poles.extend(joint_poles);
    let grid = frequency_grid(1e-6, 1e3, 100, &poles, excluded, CANCEL_EXCLUDE_REL);
    let s = |w: f64| Complex64::new(0.0, w);
    let actuator = margins(
        |w| {
            let g = plant.freq_response(w).ok()?;
            Some(-sp * cp.eval(s(w)) * g[(theta, DELTA_E)] - sn * cn.eval(s(w)) * g[(r, DELTA_E)])
        },
        &grid,
    );
    let theta_path = margins(
        |w| {
            let g = dande_alone.freq_response(w).ok()?;
            Some(-sp * cp.eval(s(w)) * g[(theta, DELTA_E)])
        },
        &grid,
    );
    let r_path = margins(
        |w| {
            let g = pitch_closed.freq_response(w).ok()?;
            Some(-sn * cn.eval(s(w)) * g[(r, DELTA_E)])
        },
        &grid,
    );
    Ok([
        ("actuator δe (both loops)", actuator),
        ("θ path (DANDE closed)", theta_path),
        ("r path (pitch closed)", r_path),
    ]
    .into_iter()
    .map(|(name, m)| BreakPoint {
        name,
        min_gain_margin_db: m.min_gain_margin_db(),
        min_phase_margin_deg: m.min_phase_margin_deg(),
        margins: m,
    })
    .collect())
}
