//! The best gain of a fixed zero–pole structure, and the paper's zero sweep (Figs 6–10).
//!
//! # Best gain
//! For fixed compensator zeros and poles, [`best_gain`] maximises a [`Criterion`] over the gain
//! `K` of one sign in `[min_abs, max_abs]`:
//! 1. a scan of `points_per_decade` log-spaced gains (evaluated in parallel), then
//! 2. a golden-section search in `log10 |K|` on the bracket of the scan's best point and its two
//!    neighbours, down to `1e-12` decades.
//!
//! When the maximum is a plateau (two neighbouring scan points within [`PLATEAU_TOL`] of it —
//! typically `ζ = 1` once the nutation pair has broken away onto the real axis), the result is
//! the plateau's smallest `|K|`, found by bisection between the first plateau point and its
//! predecessor: for that plateau, the breakaway gain.
//!
//! The criteria are maxima of minima over modes: piecewise smooth, with the optimum often at a
//! kink where two modes' damping ratios cross or two nutation pairs nearly coalesce (Fig. 12), so
//! a derivative-free bracket search is used. The scan is dense enough (default 200 per decade,
//! 1.2 % apart) that the bracket holds a single peak on the paper's loops.
//!
//! The longitudinal sweep keeps the paper's pole at −1 and moves the zero through the paper's
//! candidates (Figs 6–10); each candidate's criterion is also reported at the paper's gain.

use crate::tune::evaluate::{self, Criterion, DesignEvaluation};
use crate::tune::structure;
use crate::{Compensator, DesignError, Loop};
use lti::Complex64;
use rayon::prelude::*;
use serde::Serialize;

/// The gains a [`best_gain`] search covers, in the compensator gain `K` (one sign).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GainRange {
    /// Smallest `|K|`, > 0.
    pub min_abs: f64,
    /// Largest `|K|`.
    pub max_abs: f64,
    /// `+1` or `−1`: the sign of `K`.
    pub sign: f64,
    /// Scan density, points per decade.
    pub points_per_decade: usize,
}

impl GainRange {
    /// `|K|` from 1 to 1e9 (far beyond the paper's 3e4–1.5e6 either side), 200 points per
    /// decade, with the sign of `gain`.
    pub fn around(gain: f64) -> Self {
        Self {
            min_abs: 1.0,
            max_abs: 1e9,
            sign: if gain < 0.0 { -1.0 } else { 1.0 },
            points_per_decade: 200,
        }
    }
}

/// The best gain found and its criterion value.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GainOptimum {
    /// The maximised criterion.
    pub criterion: Criterion,
    /// The best compensator gain `K`.
    pub gain: f64,
    /// The criterion's value there (the search value: see [`evaluate::score`]).
    pub value: f64,
    /// Whether the best gain is at an end of the range (the optimum may lie beyond).
    pub at_range_end: bool,
}

/// Golden-section tolerance in `log10 |K|`, decades: `1e-12` decades is a relative gain change of
/// `2.3e-12`, near the resolution of the closed-loop eigenvalues themselves.
const GOLDEN_TOL_DECADES: f64 = 1e-12;

/// Values within this of the maximum belong to its plateau. Damping ratios of real poles are
/// exactly 1 (`−Re λ/|λ|` of a real `λ`), other values differ by far more than rounding.
pub const PLATEAU_TOL: f64 = 1e-12;

/// The gain of `lp`'s compensator (zeros and poles kept) that maximises `criterion`.
pub fn best_gain(
    lp: &Loop,
    range: &GainRange,
    criterion: Criterion,
) -> Result<GainOptimum, DesignError> {
    if !(range.min_abs.is_finite()
        && range.max_abs.is_finite()
        && 0.0 < range.min_abs
        && range.min_abs < range.max_abs
        && range.points_per_decade >= 1
        && (range.sign == 1.0 || range.sign == -1.0))
    {
        return Err(DesignError::InvalidArgument {
            what: "gain range",
            expected: "0 < min_abs < max_abs, sign ±1, at least 1 point per decade",
            found: format!("{range:?}"),
        });
    }
    let split = structure::split(lp)?;
    let base = lp.compensator().clone();
    let value_at = |t: f64| -> f64 {
        base.with_gain(range.sign * 10f64.powf(t))
            .and_then(|c| evaluate::closed_loop_poles(&split, &c))
            .map_or(f64::NEG_INFINITY, |set| evaluate::score(&set, criterion))
    };
    let (t0, t1) = (range.min_abs.log10(), range.max_abs.log10());
    let n = ((t1 - t0) * range.points_per_decade as f64).ceil() as usize + 1;
    let ts: Vec<f64> = (0..n)
        .map(|i| t0 + (t1 - t0) * i as f64 / (n - 1) as f64)
        .collect();
    let values: Vec<f64> = ts.par_iter().map(|&t| value_at(t)).collect();
    let i = values
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map(|(i, _)| i)
        .expect("the scan has at least two points (n >= 2 since min_abs < max_abs)");
    let vmax = values[i];
    let on_plateau = |v: f64| v >= vmax - PLATEAU_TOL;
    let first = values
        .iter()
        .position(|&v| on_plateau(v))
        .expect("the maximum itself is on its plateau");
    let (t_best, v_best) = if first + 1 < n && on_plateau(values[first + 1]) {
        // A plateau: its left edge by bisection (or the range's start).
        let (mut a, mut b) = (ts[first.saturating_sub(1)], ts[first]);
        let mut vb = values[first];
        if first > 0 {
            while b - a > GOLDEN_TOL_DECADES {
                let m = 0.5 * (a + b);
                let vm = value_at(m);
                if on_plateau(vm) {
                    (b, vb) = (m, vm);
                } else {
                    a = m;
                }
            }
        }
        (b, vb)
    } else {
        golden(
            &value_at,
            ts[i.saturating_sub(1)],
            ts[(i + 1).min(n - 1)],
            (ts[i], vmax),
        )
    };
    Ok(GainOptimum {
        criterion,
        gain: range.sign * 10f64.powf(t_best),
        value: v_best,
        at_range_end: i == 0 || i == n - 1,
    })
}

/// Golden-section maximisation of `f` on `[a, b]`; the best of its result and `known`.
fn golden(f: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64, known: (f64, f64)) -> (f64, f64) {
    let phi = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - phi * (b - a), a + phi * (b - a));
    let (mut fc, mut fd) = (f(c), f(d));
    while b - a > GOLDEN_TOL_DECADES {
        if fc >= fd {
            (b, d, fd) = (d, c, fc);
            c = b - phi * (b - a);
            fc = f(c);
        } else {
            (a, c, fc) = (c, d, fd);
            d = a + phi * (b - a);
            fd = f(d);
        }
    }
    [known, (c, fc), (d, fd)]
        .into_iter()
        .max_by(|x, y| x.1.total_cmp(&y.1))
        .expect("three candidates")
}

/// One candidate of a zero sweep: its best gain and the design there.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepCandidate {
    /// The compensator zero, 1/s.
    pub zero: f64,
    /// The compensator poles, 1/s (the paper keeps −1).
    #[serde(serialize_with = "lti::serde_complex::list")]
    pub poles: Vec<Complex64>,
    /// The best gain and its criterion value.
    pub best: GainOptimum,
    /// The criterion at the loop's own gain (the paper's −29800), for comparison.
    pub value_at_reference_gain: Option<f64>,
    /// The reference gain.
    pub reference_gain: f64,
    /// The design at the best gain: every mode and the verdict.
    pub at_best: DesignEvaluation,
}

/// The zero sweep: for each zero, the compensator `K (s − zero)/∏(s − p)` with `lp`'s poles,
/// its best gain for `criterion` in `range`, and the criterion at `lp`'s own gain.
pub fn zero_sweep(
    lp: &Loop,
    zeros: &[f64],
    range: &GainRange,
    criterion: Criterion,
) -> Result<Vec<SweepCandidate>, DesignError> {
    let split = structure::split(lp)?;
    let reference = lp.compensator().clone();
    zeros
        .iter()
        .map(|&zero| {
            let c = Compensator::new(
                reference.gain(),
                vec![Complex64::new(zero, 0.0)],
                reference.poles().to_vec(),
            )?;
            let at_reference = evaluate::evaluate(lp, &c, &split)?;
            let candidate = lp.with_compensator(c.clone());
            let best = best_gain(&candidate, range, criterion)?;
            let at_best = evaluate::evaluate(lp, &c.with_gain(best.gain)?, &split)?;
            Ok(SweepCandidate {
                zero,
                poles: reference.poles().to_vec(),
                best,
                value_at_reference_gain: at_reference.criterion(criterion),
                reference_gain: reference.gain(),
                at_best,
            })
        })
        .collect()
}
