//! Scoring a design: the closed-loop poles split into the **structural** modes no compensator
//! on this channel can move and the **movable** rest, and the three criteria computed on them.
//!
//! # Structural modes
//! The modes no compensator on the loop's channel can move ([`structure`](super::structure):
//! exact, from the plant's sparsity) are the structural limit of the loop: listed in every
//! result, counted in the verdict, and left out of the criteria, which are computed on the
//! closed-loop poles of the reduced loop (the movable modes) — no matching of poles is involved.
//! On the paper's plants they are the integrators the loop cannot see (the yaw angle in every
//! loop, the roll angle in the θ-loop on Eq. 2).
//!
//! # Criteria (what a design maximises)
//! - [`Criterion::NutationDamping`] — the paper's: the smallest damping ratio
//!   `ζ = −Re λ/|λ|` among the movable **fast** poles (`|λ| ≥ SLOW_MODE_RATE`): the nutation
//!   pairs and the compensator's poles (a stable real pole counts `ζ = 1`, an unstable one
//!   `ζ = −1`). The paper read these off its root loci, so a design with a diverging fast real
//!   pole does not satisfy it however damped its nutation; the **slow** modes (orbit-scale, the
//!   integrators), which the paper did not look at, are left out — and reported in every result.
//! - [`Criterion::StableNutationDamping`] — the corrected criterion: the paper's, with every
//!   movable slow mode also required not to diverge: the smallest `ζ` among the fast poles and
//!   the unstable slow ones (a slow mode that is stable or marginal does not count), and the
//!   design margin ([`DESIGN_MARGIN_PER_S`]) kept by every slow pole the loop placed.
//! - [`Criterion::AllModesDamping`] — the smallest `ζ` among **all** movable poles: a stable real
//!   pole counts `ζ = 1` however slow, an unstable one `ζ = −1`, a marginal one
//!   (`|Re λ| ≤ tol`, [`marginal_tol`]) `ζ = 0`. How slow the slowest mode is, is the decay rate's job.
//! - [`Criterion::DecayRate`] — the slowest decay rate `−max Re λ` over all movable poles, 1/s
//!   (negative when a movable pole is unstable).
//!
//! # Search score
//! [`score`] is the criterion, except that for the two damping criteria a design with an
//! unstable pole among the measured ones scores `−1 − σ/(1 + σ)` with `σ = max Re λ` (1/s) of
//! those poles: in `(−2, −1)`, below every design without such a pole, and rising as the pole
//! moves left. A search therefore first stabilises, then damps, instead of stalling on the flat
//! `ζ = −1` of an unstable real pole. The same holds for a measured pole within
//! [`DESIGN_MARGIN_PER_S`] of the axis, so that no optimum sits on the stability boundary.
//! Reported values are always the plain criteria.

use super::structure::ChannelSplit;
use crate::analysis::{ClosedLoop, marginal_tol};
use crate::{Compensator, DesignError, Loop};
use lti::{Complex64, ModeInfo};
use serde::Serialize;

/// Poles slower than this (`|λ|`, 1/s) are the **slow modes**: the orbit-scale motion (orbital
/// rate 8.7e-4 rad/s, the gravity-gradient pitch divergence 4.9e-4 1/s, the motor lag 9.7e-4
/// 1/s) and the integrators, as opposed to the nutation (3.87 rad/s) and the compensator's own
/// poles (0.1–30 1/s). `1e-2` sits a decade above the first and two below the second.
pub const SLOW_MODE_RATE: f64 = 1e-2;

lti::choice! {
    /// What a design search maximises (module docs).
    pub enum Criterion("criterion") {
        /// The paper's: smallest damping ratio of the movable fast modes (nutation, compensator).
        NutationDamping = "nutation_damping",
        /// The paper's, with no movable slow mode diverging.
        StableNutationDamping = "stable_nutation_damping",
        /// Smallest damping ratio over every movable closed-loop mode.
        AllModesDamping = "all_modes_damping",
        /// Slowest decay rate `−max Re λ` over every movable mode, 1/s.
        DecayRate = "decay_rate",
    }
}

lti::choice! {
    /// Where a pole sits relative to the imaginary axis (the marginal band `tol`,
    /// [`marginal_tol`]).
    pub enum Stability("stability") {
        /// `Re λ < −tol`.
        Stable = "stable",
        /// `|Re λ| ≤ tol`.
        Marginal = "marginal",
        /// `Re λ > tol`.
        Unstable = "unstable",
    }
}

impl Stability {
    /// 0 stable, 1 marginal, 2 unstable: larger is worse.
    pub fn severity(self) -> u8 {
        self as u8
    }

    /// The class of one pole, with the marginal band `|Re λ| ≤ tol_per_s` ([`marginal_tol`]).
    pub fn of(pole: Complex64, tol_per_s: f64) -> Self {
        if pole.re > tol_per_s {
            Stability::Unstable
        } else if pole.re.abs() <= tol_per_s {
            Stability::Marginal
        } else {
            Stability::Stable
        }
    }
}

/// One closed-loop mode with its modal data and role.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ModeReport {
    /// Pole, natural frequency, damping ratio, time constant or time to double, period.
    #[serde(flatten)]
    pub info: ModeInfo,
    /// Stable, marginal or unstable.
    pub stability: Stability,
    /// Whether `Im λ ≠ 0`.
    pub oscillatory: bool,
    /// Whether the mode is structural: no compensator on this channel moves it.
    pub structural: bool,
    /// Whether `|λ| < SLOW_MODE_RATE`.
    pub slow: bool,
}

/// The verdict on a closed loop: never `Stable` while a pole is on or right of the axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Verdict {
    /// Every pole has `Re λ < −tol`.
    Stable,
    /// No pole right of the axis, but some on it (integrators, undamped oscillations).
    Marginal {
        /// How many poles are marginal.
        marginal: usize,
        /// How many of them are structural.
        structural: usize,
    },
    /// Some pole has `Re λ > tol`.
    Unstable {
        /// How many poles are unstable.
        unstable: usize,
        /// How many of them are structural.
        structural: usize,
    },
}

impl Verdict {
    /// The verdict of a closed loop with poles `poles` classified with the marginal band
    /// `tol_per_s` ([`marginal_tol`]); `structural(p)` tells whether a pole is structural (no
    /// compensator on the loop's channel moves it).
    pub fn of_poles(
        poles: &[Complex64],
        tol_per_s: f64,
        structural: impl Fn(Complex64) -> bool,
    ) -> Self {
        let class = |p: &Complex64| Stability::of(*p, tol_per_s);
        let count = |st: Stability| poles.iter().filter(|p| class(p) == st).count();
        let structural_count = |st: Stability| {
            poles
                .iter()
                .filter(|p| class(p) == st && structural(**p))
                .count()
        };
        if count(Stability::Unstable) > 0 {
            Verdict::Unstable {
                unstable: count(Stability::Unstable),
                structural: structural_count(Stability::Unstable),
            }
        } else if count(Stability::Marginal) > 0 {
            Verdict::Marginal {
                marginal: count(Stability::Marginal),
                structural: structural_count(Stability::Marginal),
            }
        } else {
            Verdict::Stable
        }
    }

    /// The one-word class: `stable`, `marginal` or `unstable`.
    pub fn stability(&self) -> Stability {
        match self {
            Verdict::Stable => Stability::Stable,
            Verdict::Marginal { .. } => Stability::Marginal,
            Verdict::Unstable { .. } => Stability::Unstable,
        }
    }
}

/// `n pole` or `n poles`.
fn poles_count(n: usize) -> String {
    if n == 1 {
        "1 pole".into()
    } else {
        format!("{n} poles")
    }
}

/// The one wording of a closed-loop verdict, used by every front end (`dualspin design`,
/// `dualspin analyze`, the report): `stable (every pole strictly in the left half-plane)`,
/// `marginal: 2 poles on the imaginary axis (2 structural), none unstable`,
/// `unstable: 1 pole in the right half-plane (0 structural)`.
impl std::fmt::Display for Verdict {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Verdict::Stable => write!(f, "stable (every pole strictly in the left half-plane)"),
            Verdict::Marginal {
                marginal,
                structural,
            } => write!(
                f,
                "marginal: {} on the imaginary axis ({structural} structural), none unstable",
                poles_count(marginal)
            ),
            Verdict::Unstable {
                unstable,
                structural,
            } => write!(
                f,
                "unstable: {} in the right half-plane ({structural} structural)",
                poles_count(unstable)
            ),
        }
    }
}

/// A design evaluated on its loop: every closed-loop mode and every criterion.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignEvaluation {
    /// The compensator, `C(s) = K ∏(s − z)/∏(s − p)`.
    pub compensator: Compensator,
    /// The root-locus parameter `k` of `1 + k C0 G = 0` (crate docs).
    pub root_locus_gain: f64,
    /// Closed-loop poles, `[re, im]`.
    #[serde(serialize_with = "lti::serde_complex::list")]
    pub closed_loop_poles: Vec<Complex64>,
    /// Every closed-loop mode, in the order of `closed_loop_poles`.
    pub modes: Vec<ModeReport>,
    /// Smallest damping ratio of the movable oscillatory modes alone.
    pub oscillatory_damping: Option<f64>,
    /// The paper's criterion ([`Criterion::NutationDamping`]).
    pub nutation_damping: Option<f64>,
    /// The corrected criterion ([`Criterion::StableNutationDamping`]).
    pub stable_nutation_damping: Option<f64>,
    /// Smallest damping ratio over all movable modes.
    pub all_modes_damping: Option<f64>,
    /// Slowest decay rate over all movable modes, 1/s.
    pub decay_rate_per_s: Option<f64>,
    /// Whether every movable mode is strictly stable (the structural ones aside).
    pub movable_modes_stable: bool,
    /// The verdict over **all** poles, structural ones included.
    pub verdict: Verdict,
    /// The analysis' flagged poles with their causes (PBH tests, [`crate::analysis`]).
    pub flagged: Vec<crate::analysis::FlaggedPole>,
}

impl DesignEvaluation {
    /// The value of one criterion (`None` when it has no mode to measure).
    pub fn criterion(&self, c: Criterion) -> Option<f64> {
        match c {
            Criterion::NutationDamping => self.nutation_damping,
            Criterion::StableNutationDamping => self.stable_nutation_damping,
            Criterion::AllModesDamping => self.all_modes_damping,
            Criterion::DecayRate => self.decay_rate_per_s,
        }
    }

    /// The slow modes (`|λ| < SLOW_MODE_RATE`), structural ones included.
    pub fn slow_modes(&self) -> impl Iterator<Item = &ModeReport> {
        self.modes.iter().filter(|m| m.slow)
    }
}

/// The criteria measured on a set of movable poles (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Measures {
    /// Smallest `ζ` of the movable oscillatory poles.
    pub oscillatory: Option<f64>,
    /// [`Criterion::NutationDamping`].
    pub nutation: Option<f64>,
    /// Largest `Re λ` among the poles `nutation` measures, 1/s.
    pub nutation_max_re: Option<f64>,
    /// [`Criterion::StableNutationDamping`].
    pub stable_nutation: Option<f64>,
    /// Largest `Re λ` among the poles `stable_nutation` measures, 1/s.
    pub stable_nutation_max_re: Option<f64>,
    /// [`Criterion::AllModesDamping`].
    pub all_modes: Option<f64>,
    /// [`Criterion::DecayRate`], 1/s.
    pub decay_rate: Option<f64>,
}

fn min_opt(a: Option<f64>, v: f64) -> Option<f64> {
    Some(a.map_or(v, |a| a.min(v)))
}

/// The movable closed-loop poles of a design, with what they are judged against: the open-loop
/// poles and zeros of the same reduced loop (plant and compensator) and the marginal band.
#[derive(Debug, Clone, PartialEq)]
pub struct MovablePoles {
    /// Closed-loop poles of the reduced loop, 1/s.
    pub poles: Vec<Complex64>,
    /// Open-loop poles and zeros of the reduced loop (the reduced plant's channel and the
    /// compensator's), 1/s: where the root-locus branches start and end.
    pub open_loop_roots: Vec<Complex64>,
    /// Marginal band of `poles` ([`marginal_tol`] of the closed-loop matrix), 1/s.
    pub tol_per_s: f64,
}

impl MovablePoles {
    /// Whether the loop **placed** `p`: it lies farther than [`DESIGN_MARGIN_PER_S`] from every
    /// open-loop pole and zero. A pole within the margin of an open-loop pole is one the loop
    /// left where it was (the consistent model's orbital pair ±j n0, reached from δe only
    /// through gravity gradient); one within the margin of an open-loop zero is held there by
    /// it, at the end of its branch (on the consistent model the θ-loop's slow real pole sits on
    /// the plant's zero near the origin, at −1.3e-11 1/s, whatever the gain). Neither is the
    /// design's to put a margin left of the axis, and neither moves when the printed design is
    /// rounded.
    pub fn placed(&self, p: Complex64) -> bool {
        self.open_loop_roots
            .iter()
            .all(|o| (p - o).norm() > DESIGN_MARGIN_PER_S)
    }
}

/// The criteria of a set of movable poles (module docs).
pub fn measures(set: &MovablePoles) -> Measures {
    let tol_per_s = set.tol_per_s;
    let mut m = Measures::default();
    for p in &set.poles {
        let zeta = damping(*p, tol_per_s);
        if p.im != 0.0 {
            m.oscillatory = min_opt(m.oscillatory, zeta);
        }
        let max = |v: Option<f64>| Some(v.map_or(p.re, |v| v.max(p.re)));
        let fast = p.norm() >= SLOW_MODE_RATE;
        if fast {
            m.nutation = min_opt(m.nutation, zeta);
            m.nutation_max_re = max(m.nutation_max_re);
        }
        let unstable = Stability::of(*p, tol_per_s) == Stability::Unstable;
        if fast || unstable {
            m.stable_nutation = min_opt(m.stable_nutation, zeta);
        }
        if fast || unstable || set.placed(*p) {
            m.stable_nutation_max_re = max(m.stable_nutation_max_re);
        }
        m.all_modes = min_opt(m.all_modes, zeta);
        m.decay_rate = min_opt(m.decay_rate, -p.re);
    }
    m
}

/// The stability margin the tuner asks of every pole a criterion measures, 1/s: a measured pole
/// with Re λ > −1e-6 1/s (amplitude e-folding slower than 11.6 days, 139 of the paper's orbits)
/// scores below every design that keeps all measured poles left of it. For
/// [`Criterion::StableNutationDamping`] the margin covers, besides the fast and the unstable
/// poles whose damping it measures, every slow pole the loop **placed**
/// ([`MovablePoles::placed`]): a slow pair the gain drives across the axis (the directional
/// loop's, which crosses at K = 90173.8868 on the consistent model) must end at least the margin
/// left of it, not on the boundary where the printed design is unstable. Slow poles the loop
/// left where they were (moved by less than the margin) are exempt: no compensator on the
/// channel can place them, and the verdict and the printed poles say where they are.
pub const DESIGN_MARGIN_PER_S: f64 = 1e-6;

/// The value a search maximises (module docs, "Search score"); `−∞` when the criterion has no
/// mode to measure.
pub fn score(set: &MovablePoles, criterion: Criterion) -> f64 {
    let m = measures(set);
    // A design must keep every measured pole at least DESIGN_MARGIN_PER_S left of the
    // imaginary axis: one closer (or across) scores below every design that does, so that no
    // optimum sits on the stability boundary (where the printed, rounded design is unstable).
    let penalised = |value: Option<f64>, max_re: Option<f64>| match (value, max_re) {
        (Some(_), Some(s)) if s > -DESIGN_MARGIN_PER_S => {
            let excess = s + DESIGN_MARGIN_PER_S;
            -1.0 - excess / (1.0 + excess)
        }
        (Some(v), _) => v,
        (None, _) => f64::NEG_INFINITY,
    };
    match criterion {
        Criterion::NutationDamping => penalised(m.nutation, m.nutation_max_re),
        Criterion::StableNutationDamping => penalised(m.stable_nutation, m.stable_nutation_max_re),
        Criterion::AllModesDamping => penalised(m.all_modes, m.decay_rate.map(|d| -d)),
        Criterion::DecayRate => m.decay_rate.unwrap_or(f64::NEG_INFINITY),
    }
}

/// `ζ = −Re λ/|λ|`, and 0 for a marginal pole (`|Re λ| ≤ tol_per_s`: it neither decays nor
/// grows, whatever the rounding of its real part).
fn damping(p: Complex64, tol_per_s: f64) -> f64 {
    if p.re.abs() <= tol_per_s {
        0.0
    } else {
        -p.re / p.norm()
    }
}

/// The movable closed-loop poles of `split`'s reduced loop with compensator `c` (eigenvalues
/// of the closed-loop `A`), the open-loop poles and zeros they are judged against, and their marginal
/// band ([`marginal_tol`] of the matrix's rounding floor).
pub fn closed_loop_poles(
    split: &ChannelSplit,
    c: &Compensator,
) -> Result<MovablePoles, DesignError> {
    let cl = split
        .reduced
        .with_compensator(c.clone())
        .closed_loop_for_poles()?;
    let open_loop_roots = split
        .reduced_plant_poles
        .iter()
        .chain(&split.reduced_plant_zeros)
        .chain(c.poles())
        .chain(c.zeros())
        .copied()
        .collect();
    Ok(MovablePoles {
        poles: cl.poles()?,
        open_loop_roots,
        tol_per_s: marginal_tol(cl.pole_noise_floor()),
    })
}

/// Evaluates a design completely: the full closed loop's poles, the verdict and the analysis'
/// flagged poles ([`Loop::closed_loop_analysis`]), and the criteria on the movable poles (the
/// reduced loop of `split`).
pub fn evaluate(
    lp: &Loop,
    c: &Compensator,
    split: &ChannelSplit,
) -> Result<DesignEvaluation, DesignError> {
    let designed = lp.with_compensator(c.clone());
    let closed: ClosedLoop = designed.closed_loop_analysis()?;
    let movable = closed_loop_poles(split, c)?;
    let m = measures(&movable);
    let movable_tol = movable.tol_per_s;
    // The modes are classified with the full closed loop's band (the verdict's), which the
    // reduced loop's is never wider than by more than rounding.
    let tol = closed.marginal_tol_per_s.max(movable_tol);
    let report = |p: Complex64, structural: bool| ModeReport {
        info: ModeInfo::within_band(p, tol),
        stability: Stability::of(p, tol),
        oscillatory: p.im != 0.0,
        structural,
        slow: p.norm() < SLOW_MODE_RATE,
    };
    let mut modes: Vec<ModeReport> = movable
        .poles
        .iter()
        .map(|&p| report(p, false))
        .chain(split.structural.iter().map(|&p| report(p, true)))
        .collect();
    modes.sort_by(|a, b| {
        a.info
            .pole_re
            .total_cmp(&b.info.pole_re)
            .then(a.info.pole_im.total_cmp(&b.info.pole_im))
    });
    let count = |st: Stability| {
        modes
            .iter()
            .filter(|m| m.stability == st && m.structural)
            .count()
    };
    // The verdict is taken from the full closed loop's poles (the analysis), the structural
    // counts from the split; both sets are the same eigenvalues up to rounding.
    let verdict = match Verdict::of_poles(&closed.closed_loop_poles, tol, |_| false) {
        Verdict::Unstable { unstable, .. } => Verdict::Unstable {
            unstable,
            structural: count(Stability::Unstable),
        },
        Verdict::Marginal { marginal, .. } => Verdict::Marginal {
            marginal,
            structural: count(Stability::Marginal),
        },
        Verdict::Stable => Verdict::Stable,
    };
    Ok(DesignEvaluation {
        compensator: c.clone(),
        root_locus_gain: designed.root_locus_gain(),
        movable_modes_stable: movable
            .poles
            .iter()
            .all(|p| Stability::of(*p, tol) == Stability::Stable),
        closed_loop_poles: closed.closed_loop_poles,
        modes,
        oscillatory_damping: m.oscillatory,
        nutation_damping: m.nutation,
        stable_nutation_damping: m.stable_nutation,
        all_modes_damping: m.all_modes,
        decay_rate_per_s: m.decay_rate,
        verdict,
        flagged: closed.flagged,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn verdict_counts_every_pole_and_reads_the_same_everywhere() {
        let z = |re: f64, im: f64| Complex64::new(re, im);
        let stable = [z(-1.0, 2.0), z(-1.0, -2.0), z(-0.5, 0.0)];
        let tol = crate::analysis::MARGINAL_TOL;
        assert_eq!(Verdict::of_poles(&stable, tol, |_| false), Verdict::Stable);
        let marginal = [z(-1.0, 0.0), z(0.0, 0.0), z(0.0, 0.0)];
        let v = Verdict::of_poles(&marginal, tol, |p| p.re == 0.0);
        assert_eq!(
            v,
            Verdict::Marginal {
                marginal: 2,
                structural: 2
            }
        );
        assert_eq!(
            v.to_string(),
            "marginal: 2 poles on the imaginary axis (2 structural), none unstable"
        );
        // One unstable pole outweighs the marginal ones.
        let unstable = [z(0.0, 0.0), z(4.88e-4, 0.0), z(-1.0, 0.0)];
        let v = Verdict::of_poles(&unstable, tol, |_| false);
        assert_eq!(
            v.to_string(),
            "unstable: 1 pole in the right half-plane (0 structural)"
        );
        assert_eq!(v.stability(), Stability::Unstable);
        assert_eq!(
            Verdict::Stable.to_string(),
            "stable (every pole strictly in the left half-plane)"
        );
    }
}
