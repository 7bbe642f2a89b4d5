//! The automatic tuner: given a loop structure (how many real zeros and poles, the gain sign,
//! bounds), the compensator that maximises a [`Criterion`] over the closed-loop modes.
//!
//! # Search space
//! A design is `C(s) = K ∏(s − z_i)/∏(s − p_j)` with real zeros and poles in the open left
//! half-plane (a right-half-plane compensator zero would add a non-minimum-phase zero, a
//! right-half-plane pole an unstable compensator). It is searched in the coordinates
//! `x = [log10 |K|, log10(−z_1), …, log10(−p_1), …]`, in which the box bounds are a box and the
//! decades the paper's numbers span (`|K|` from 3e4 to 1.5e6, roots from 0.4 to 26 1/s) are
//! equally resolved. The sign of `K` is fixed per search ([`GainSign`]; `Both` runs both).
//!
//! # Search (documented global-then-local)
//! 1. **Global**: `global_points` Halton points of the box (deterministic, low discrepancy),
//!    plus the seeds (e.g. the paper's design) projected into the box, all evaluated in
//!    parallel (rayon).
//! 2. **Local**: Nelder–Mead with restarts ([`nelder_mead`]) from the best `local_starts`
//!    mutually distinct points (at least 5 % of the box apart in some coordinate) and from every
//!    seed, in parallel; the best result wins.
//!
//! **Ties.** A damping criterion is often flat — `ζ = 1` once every measured pole is real — and a
//! simplex on a plateau stops anywhere on it (on the consistent model's lateral loop, at
//! `|K| = 2e8`). The damping searches therefore maximise the score minus
//! [`GAIN_TIE_BREAK_PER_DECADE`]` · log10 |K|`: at most 1e-8 over the whole box, far below any
//! difference in a damping ratio that matters, and enough to slide along a plateau to its
//! smallest gain. Reported values are the plain criteria. The decay-rate search has no tie-break
//! (its values, down to 1e-7 1/s, are not dimensionless).
//!
//! A seed's local search only ever improves on the seed, so the tuner always matches or beats a
//! seeded design on the criterion it maximises.
//!
//! # Honesty
//! The criteria are computed on the movable modes; the structural modes (integrators no
//! compensator on this channel can move, [`evaluate`]) are reported in every result, and the
//! verdict covers every pole: [`Verdict::Stable`] only when every closed-loop pole, structural
//! or not, has `Re λ < −MARGINAL_TOL`.

pub mod evaluate;
pub mod nelder_mead;
pub mod structure;

pub use evaluate::{Criterion, DesignEvaluation, ModeReport, Stability, Verdict};

use crate::{Compensator, DesignError, Loop};
use lti::Complex64;
pub use lti::rlocus::GainSign;
use nelder_mead::{LocalOptions, halton_box, maximise};
use rayon::prelude::*;
use serde::Serialize;

/// Damping-criterion search scores lose this much per decade of `|K|` (module docs).
pub const GAIN_TIE_BREAK_PER_DECADE: f64 = 1e-9;

/// The structure of the compensator to tune and the box it lives in.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LoopStructure {
    /// Number of real zeros.
    pub zeros: usize,
    /// Number of real poles (at least `zeros`: the compensator must be proper).
    pub poles: usize,
    /// The sign of `K`.
    pub gain_sign: GainSign,
    /// Bounds `[min, max]` on `|K|`, `0 < min < max`.
    pub gain_abs: [f64; 2],
    /// Bounds `[most negative, least negative]` on every zero, both `< 0`.
    pub zero_range: [f64; 2],
    /// Bounds `[most negative, least negative]` on every pole, both `< 0`.
    pub pole_range: [f64; 2],
}

/// Default bounds on `|K|`: from far below to far above the paper's gains (3e4–1.5e6).
pub const DEFAULT_GAIN_ABS: [f64; 2] = [1.0, 1e9];
/// Default bounds on zeros and poles, 1/s: from the slow-mode scale (1e-3) to well beyond the
/// paper's fastest compensator pole (−25.9), 100 1/s.
pub const DEFAULT_ROOT_RANGE: [f64; 2] = [-100.0, -1e-3];

impl LoopStructure {
    /// The structure of a compensator with real zeros and poles, with the default bounds and the
    /// sign of its gain.
    pub fn like(c: &Compensator) -> Self {
        Self {
            zeros: c.zeros().len(),
            poles: c.poles().len(),
            gain_sign: if c.gain() < 0.0 {
                GainSign::Negative
            } else {
                GainSign::Positive
            },
            gain_abs: DEFAULT_GAIN_ABS,
            zero_range: DEFAULT_ROOT_RANGE,
            pole_range: DEFAULT_ROOT_RANGE,
        }
    }

    fn validate(&self) -> Result<(), DesignError> {
        let bad = |what: &'static str, expected: &'static str, found: String| {
            Err(DesignError::InvalidArgument {
                what,
                expected,
                found,
            })
        };
        if self.zeros > self.poles {
            return Err(DesignError::ImproperCompensator {
                zeros: self.zeros,
                poles: self.poles,
            });
        }
        if self.dims() > nelder_mead::MAX_DIMENSIONS {
            return bad(
                "structure",
                "at most 15 zeros and poles in all",
                format!("{} zeros, {} poles", self.zeros, self.poles),
            );
        }
        let [g0, g1] = self.gain_abs;
        if !(g0.is_finite() && g1.is_finite() && 0.0 < g0 && g0 < g1) {
            return bad("gain_abs", "0 < min < max, finite", format!("{g0}, {g1}"));
        }
        for (what, [a, b]) in [
            ("zero_range", self.zero_range),
            ("pole_range", self.pole_range),
        ] {
            if !(a.is_finite() && b.is_finite() && a < b && b < 0.0) {
                return bad(
                    what,
                    "most negative < least negative < 0",
                    format!("{a}, {b}"),
                );
            }
        }
        Ok(())
    }

    fn dims(&self) -> usize {
        1 + self.zeros + self.poles
    }

    /// Box bounds of the search coordinates (module docs).
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        let mut lo = vec![self.gain_abs[0].log10()];
        let mut hi = vec![self.gain_abs[1].log10()];
        for (count, [a, b]) in [(self.zeros, self.zero_range), (self.poles, self.pole_range)] {
            for _ in 0..count {
                lo.push((-b).log10());
                hi.push((-a).log10());
            }
        }
        (lo, hi)
    }

    /// The compensator at search coordinates `x` with gain sign `sign` (±1).
    fn compensator(&self, x: &[f64], sign: f64) -> Result<Compensator, DesignError> {
        let root = |v: f64| -(10f64.powf(v));
        let zeros: Vec<f64> = x[1..1 + self.zeros].iter().map(|&v| root(v)).collect();
        let poles: Vec<f64> = x[1 + self.zeros..].iter().map(|&v| root(v)).collect();
        Compensator::real(sign * 10f64.powf(x[0]), &zeros, &poles)
    }

    /// Search coordinates of a compensator of this structure, `None` if it does not fit (other
    /// counts, complex roots, right-half-plane roots, zero gain).
    fn coordinates(&self, c: &Compensator) -> Option<(Vec<f64>, f64)> {
        if c.zeros().len() != self.zeros || c.poles().len() != self.poles || c.gain() == 0.0 {
            return None;
        }
        let mut x = vec![c.gain().abs().log10()];
        for r in c.zeros().iter().chain(c.poles()) {
            if r.im != 0.0 || r.re >= 0.0 {
                return None;
            }
            x.push((-r.re).log10());
        }
        Some((x, c.gain().signum()))
    }

    fn signs(&self) -> Vec<f64> {
        match self.gain_sign {
            GainSign::Positive => vec![1.0],
            GainSign::Negative => vec![-1.0],
            GainSign::Both => vec![-1.0, 1.0],
        }
    }
}

/// Settings of the search (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct TuneOptions {
    /// Halton points of the global phase (per gain sign).
    pub global_points: usize,
    /// Local searches from the best distinct global points (per gain sign).
    pub local_starts: usize,
    /// Designs to start local searches from (ignored when they do not fit the structure).
    pub seeds: Vec<Compensator>,
    /// The local searches' settings.
    pub local: LocalOptions,
}

impl Default for TuneOptions {
    fn default() -> Self {
        Self {
            // 256 points: 4 per axis-decade pair in the 4-dimensional lateral box; measured
            // enough for the paper's loops (the results do not change with 1024).
            global_points: 256,
            local_starts: 6,
            seeds: Vec::new(),
            local: LocalOptions {
                step_fraction: 0.05,
                // The criteria are damping ratios (order 0.01–1) and decay rates (1e-4–1 1/s):
                // 1e-10 is far below any difference that matters, and x_tol = 1e-9 decades is a
                // relative change of 2.3e-9 in a gain or root.
                f_tol: 1e-10,
                x_tol: 1e-9,
                max_evals: 4000,
                max_restarts: 8,
            },
        }
    }
}

/// The tuner's result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TunedDesign {
    /// The maximised criterion.
    pub criterion: Criterion,
    /// The structure and box searched.
    pub structure: LoopStructure,
    /// The criterion's value at the tuned design (`None` when it has no mode to measure).
    pub value: Option<f64>,
    /// The tuned design, every closed-loop mode and the verdict.
    pub evaluation: DesignEvaluation,
    /// The structural modes left out of the criterion: no compensator on this channel moves
    /// them, `[re, im]`.
    #[serde(serialize_with = "lti::serde_complex::list")]
    pub structural_modes: Vec<Complex64>,
    /// Which parameters ended on a bound of the box (`gain`, `zero 1`, `pole 2`, …): the
    /// optimum may lie beyond it.
    pub at_bounds: Vec<String>,
    /// Objective evaluations used.
    pub evaluations: usize,
    /// How many seeds fitted the structure and were searched from.
    pub seeds_used: usize,
}

/// Tunes the compensator of `lp` for `criterion` (module docs). The loop's feedback sign is kept.
pub fn tune(
    lp: &Loop,
    structure: &LoopStructure,
    criterion: Criterion,
    options: &TuneOptions,
) -> Result<TunedDesign, DesignError> {
    structure.validate()?;
    let split = self::structure::split(lp)?;
    let tie_break = match criterion {
        Criterion::DecayRate => 0.0,
        _ => GAIN_TIE_BREAK_PER_DECADE,
    };
    let (lo, hi) = structure.bounds();
    let mut best: Option<(Vec<f64>, f64, f64)> = None;
    let mut evaluations = 0;
    let mut seeds_used = 0;
    for sign in structure.signs() {
        let objective = |x: &[f64]| -> f64 {
            structure
                .compensator(x, sign)
                .and_then(|c| evaluate::closed_loop_poles(&split, &c))
                .map_or(f64::NEG_INFINITY, |set| {
                    evaluate::score(&set, criterion) - tie_break * x[0]
                })
        };
        let seeds: Vec<Vec<f64>> = options
            .seeds
            .iter()
            .filter_map(|c| structure.coordinates(c))
            .filter(|(_, s)| *s == sign)
            .map(|(mut x, _)| {
                for ((v, l), h) in x.iter_mut().zip(&lo).zip(&hi) {
                    *v = v.clamp(*l, *h);
                }
                x
            })
            .collect();
        let n_seeds = seeds.len();
        seeds_used += n_seeds;
        let mut scored: Vec<(Vec<f64>, f64)> = halton_box(options.global_points, &lo, &hi)
            .into_par_iter()
            .map(|x| {
                let v = objective(&x);
                (x, v)
            })
            .collect();
        evaluations += scored.len();
        scored.sort_by(|a, b| b.1.total_cmp(&a.1));
        let mut starts: Vec<Vec<f64>> = seeds;
        for (x, _) in &scored {
            if starts.len() >= options.local_starts + n_seeds {
                break;
            }
            let distinct = starts.iter().all(|s| {
                s.iter()
                    .zip(x)
                    .zip(lo.iter().zip(&hi))
                    .any(|((a, b), (l, h))| (a - b).abs() > 0.05 * (h - l))
            });
            if distinct {
                starts.push(x.clone());
            }
        }
        let results: Vec<_> = starts
            .par_iter()
            .map(|x0| maximise(&objective, x0, &lo, &hi, &options.local))
            .collect();
        for r in results {
            evaluations += r.evaluations;
            if best.as_ref().is_none_or(|b| r.value > b.1) {
                best = Some((r.x, r.value, sign));
            }
        }
    }
    let (x, _, sign) = best.ok_or(DesignError::InvalidArgument {
        what: "tune options",
        expected: "at least one global point, local start or seed",
        found: "none".into(),
    })?;
    let c = structure.compensator(&x, sign)?;
    let evaluation = evaluate::evaluate(lp, &c, &split)?;
    let names: Vec<String> = std::iter::once("gain".to_string())
        .chain((1..=structure.zeros).map(|i| format!("zero {i}")))
        .chain((1..=structure.poles).map(|i| format!("pole {i}")))
        .collect();
    // A coordinate within 1e-6 decades (2.3e-6 relative) of a face is on it.
    let at_bounds = names
        .into_iter()
        .zip(x.iter().zip(lo.iter().zip(&hi)))
        .filter(|(_, (v, (l, h)))| (*v - *l).abs() < 1e-6 || (*h - *v).abs() < 1e-6)
        .map(|(n, _)| n)
        .collect();
    Ok(TunedDesign {
        criterion,
        structure: *structure,
        value: evaluation.criterion(criterion),
        evaluation,
        structural_modes: split.structural,
        at_bounds,
        evaluations,
        seeds_used,
    })
}
