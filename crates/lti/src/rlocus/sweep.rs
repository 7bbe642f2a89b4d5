//! Adaptive gain selection along one gain sign, with optimal-assignment branch tracking.
//!
//! The locus of `D(s) + sigma t N(s) = 0` (`sigma = +-1`, `t = |K| >= 0`) is marched from the
//! open-loop poles at `t = 0` with a step-size controller on the *relative* gain increment
//! `rho = t_next / t - 1`: a step is accepted when, on every branch,
//! * the point moved by at most `h(s)`: `step_fraction * view_size` within one view size of the
//!   view centre `c`, growing as `|s - c|^2` beyond (capped at half of `|s - c|`), so a branch
//!   running out along its asymptote needs a bounded number of points per decade of `|s|`;
//! * the polyline turns by at most `max_turn` at the previous point `a` (not checked at an
//!   exactly inserted breakaway gain, where the branches have a genuine corner, nor for segments
//!   shorter than [`NOISE_FACTOR`] times their ends' forward-error estimate, whose direction is
//!   rounding noise, e.g. among the computed copies of a multiple pole).
//!
//! A step that is too long is retried with `rho` scaled by `0.7 / usage` (within `[1/8, 2]`),
//! `usage` being the largest ratio of step to bound; a turn that is too sharp at `a` means the
//! step *into* `a` was too long, so `a` is discarded and re-approached with a shorter step.
//! Accepted steps rescale `rho` the same way, so few steps are rejected. Feature gains
//! (breakaway points, axis crossings) are stepped onto exactly. New roots come from Aberth
//! sweeps warm-started at the secant prediction `S_a + (S_a - S_prev) dt_b / dt_a`, and are
//! assigned to branches by the Hungarian algorithm on distances to that prediction.
//! The march stops, after the largest feature gain, when `m` branches sit (one each) within
//! `zero_fraction * min(view_size, distance to the nearest other pole or zero)` of the `m`
//! zeros and the other `n - m` are farther than `far_factor * view_size` from the centroid with
//! an angle within `asymptote_tol` of an asymptote. A biproper loop is marched in two segments
//! around its escape gain (see [`march`]).

use super::assign::assign;
use super::polish::{modulus, polish, uncertainty};
use crate::{LtiError, Polynomial};
use num_complex::Complex64;

/// Largest accepted relative gain increment per step (`t` grows at most tenfold per step).
const RHO_MAX: f64 = 9.0;
/// Smallest relative increment: below it the gain cannot be resolved in f64 any more, so the
/// step is accepted as is (a "forced" step) to guarantee termination.
const RHO_MIN: f64 = 1e-12;
/// The step controller aims at this fraction of the allowed step length / turn, leaving a margin
/// for the growth of the next step so that few steps are rejected.
const TARGET_USAGE: f64 = 0.7;
/// Largest step beyond the view, relative to the distance from the view centre.
const FAR_REL_STEP: f64 = 0.5;
/// Safety net on the marching loop: trial steps (accepted, rejected or backed up) per allowed
/// point.
const ATTEMPTS_PER_POINT: usize = 50;
/// A segment must be this many times longer than its end points' forward-error estimates for
/// its direction to count in the turn test (its direction is then known to ~0.6 degrees).
const NOISE_FACTOR: f64 = 100.0;
/// Segments shorter than this fraction of the view are treated as stationary for the turn test:
/// their direction is rounding noise.
pub(super) const STATIONARY_FRACTION: f64 = 1e-10;

/// What the march needs to know; all lengths absolute (rad/s).
pub(super) struct Params<'a> {
    pub num: &'a Polynomial,
    pub den: &'a Polynomial,
    pub sigma: f64,
    pub poles: &'a [Complex64],
    pub zeros: &'a [Complex64],
    pub view_centre: Complex64,
    pub view_size: f64,
    pub step_fraction: f64,
    pub max_turn_rad: f64,
    pub zero_fraction: f64,
    pub centroid: Option<f64>,
    pub asymptote_angles_rad: Vec<f64>,
    pub asymptote_tol_rad: f64,
    pub far_factor: f64,
    /// Feature gains `|K|` of this sign, with whether each is a corner (breakaway).
    pub exact: Vec<(f64, bool)>,
    pub max_points: usize,
}

/// The sampled half-locus: `roots[k][i]` is branch `i` at gain `sigma * ts[k]`.
pub(super) struct Sweep {
    pub ts: Vec<f64>,
    pub roots: Vec<Vec<Complex64>>,
    pub complete: bool,
    /// `Some(k)`: one branch passes through infinity between samples `k - 1` and `k` (a
    /// biproper loop at `t* = |lead(D)/lead(N)|`, where `D + K N` loses a degree).
    pub jump: Option<usize>,
    /// Where each branch ends (at the last sample).
    pub ends: Vec<End>,
}

/// One march, possibly in two segments around the escape gain of a biproper loop: the first
/// stops once the escaping branch is `far_factor` view sizes out, the second restarts at the
/// mirrored gain `2 t* - t_end` (where that root is about as far out on the other side, since
/// it grows like `1/(t - t*)`) with the roots computed cold and assigned to the branches.
pub(super) fn march(p: &Params) -> Result<Sweep, LtiError> {
    let mut sweep = march_segments(p)?;
    let last = sweep.roots.last().expect("a sweep has samples");
    sweep.ends = classify(p, &zero_tolerances(p), last);
    Ok(sweep)
}

fn march_segments(p: &Params) -> Result<Sweep, LtiError> {
    let n = p.poles.len();
    if n == 0 {
        return Ok(Sweep {
            ts: vec![0.0],
            roots: vec![Vec::new()],
            complete: true,
            jump: None,
            ends: Vec::new(),
        });
    }
    let escape = (p.num.degree() == p.den.degree())
        .then(|| -p.den.leading_coefficient() / p.num.leading_coefficient())
        .filter(|k| k * p.sigma > 0.0)
        .map(f64::abs);
    let first = segment(p, 0.0, p.poles.to_vec(), escape)?;
    let Some(t_star) = escape else {
        return Ok(first);
    };
    if !first.complete {
        return Ok(first);
    }
    let (mut ts, mut roots) = (first.ts, first.roots);
    let t_end = *ts.last().expect("a segment has samples");
    let last = roots.last().expect("a segment has samples").clone();
    let t_restart = 2.0 * t_star - t_end;
    let new = Polynomial::new(combine(p.den, p.num, p.sigma * t_restart)).roots()?;
    // Predict the escaping branch (the one farthest out) on the other side of the view.
    let c = p.view_centre;
    let far_branch = (0..n)
        .max_by(|&i, &j| (last[i] - c).norm().total_cmp(&(last[j] - c).norm()))
        .expect("n > 0");
    let mut pred = last.clone();
    pred[far_branch] = c - (last[far_branch] - c);
    let perm = assign(&pred, &new);
    let start: Vec<Complex64> = perm.iter().map(|&j| new[j]).collect();
    let second = segment(p, t_restart, start, None)?;
    let jump = Some(ts.len());
    ts.extend(second.ts);
    roots.extend(second.roots);
    Ok(Sweep {
        ts,
        roots,
        complete: second.complete,
        jump,
        ends: Vec::new(),
    })
}

/// Marches from `(t0, r0)`; with `limit = Some(t*)` it stays below `t*` and ends once a branch
/// is `far_factor` view sizes out, otherwise it ends with the zeros/asymptotes test.
fn segment(p: &Params, t0: f64, r0: Vec<Complex64>, limit: Option<f64>) -> Result<Sweep, LtiError> {
    let uncertainties =
        |c: &[f64], r: &[Complex64]| -> Vec<f64> { r.iter().map(|z| uncertainty(c, *z)).collect() };
    let mut uncs = vec![uncertainties(&combine(p.den, p.num, p.sigma * t0), &r0)];
    let mut ts = vec![t0];
    let mut roots = vec![r0];
    let zero_tols = zero_tolerances(p);
    let upper = limit.unwrap_or(f64::INFINITY);
    let mut exact: Vec<(f64, bool)> = p
        .exact
        .iter()
        .copied()
        .filter(|e| e.0 > t0 && e.0 < upper)
        .collect();
    exact.sort_by(|a, b| a.0.total_cmp(&b.0));
    let t_last_feature = exact.last().map_or(0.0, |e| e.0);
    let mut t_first = first_gain(p);
    // After a jump through infinity the branch there moves like 1/(t - t*): start with an
    // increment well below the distance to t*.
    let mut rho: f64 = if t0 > 0.0 {
        (0.1 * (t0 - limit.unwrap_or(0.0)).abs() / t0).clamp(RHO_MIN, 1.0)
    } else {
        1.0
    };
    let mut corners = vec![false];
    let mut complete = false;
    let mut attempts = 0usize;
    while ts.len() < p.max_points && attempts < ATTEMPTS_PER_POINT * p.max_points {
        attempts += 1;
        let k = ts.len() - 1;
        let t_a = ts[k];
        let corner_at_a = corners[k];
        let mut t_b = if t_a == 0.0 {
            t_first
        } else {
            t_a * (1.0 + rho)
        };
        if let Some(l) = limit {
            // Never beyond half-way to the escape gain.
            t_b = t_b.min(t_a + 0.5 * (l - t_a));
        }
        let next_exact = exact.iter().find(|e| e.0 > t_a * (1.0 + RHO_MIN));
        let mut hit = None;
        if let Some(&(e, corner)) = next_exact
            && e <= t_b
        {
            t_b = e;
            hit = Some(corner);
        }
        if !t_b.is_finite() {
            break;
        }
        let s_a = &roots[k];
        let pred: Vec<Complex64> = if k >= 1 && t_a > 0.0 && !corner_at_a {
            let s_p = &roots[k - 1];
            let f = (t_b - t_a) / (t_a - ts[k - 1]);
            s_a.iter().zip(s_p).map(|(a, b)| a + (a - b) * f).collect()
        } else {
            s_a.clone()
        };
        let c_b = combine(p.den, p.num, p.sigma * t_b);
        let new = solve(p, &c_b, t_b, &pred)?;
        let perm = assign(&pred, &new);
        let s_b: Vec<Complex64> = perm.iter().map(|&j| new[j]).collect();
        let relative = if t_a == 0.0 { 1.0 } else { t_b / t_a - 1.0 };
        let u_b = uncertainties(&c_b, &s_b);
        let prev = (k >= 1 && !corner_at_a).then(|| (&roots[k - 1][..], &uncs[k - 1][..]));
        let (length_usage, turn_usage) = step_usage(p, (s_a, &uncs[k]), (&s_b, &u_b), prev);
        let usage = length_usage.max(turn_usage);
        // Step lengths and turns grow about linearly with the gain increment, so the next
        // increment is scaled by TARGET_USAGE / usage (within [1/8, 2] per step).
        let scale = (TARGET_USAGE / usage.max(1e-300)).clamp(0.125, 2.0);
        if length_usage > 1.0 && relative > RHO_MIN {
            if t_a == 0.0 {
                t_first *= scale;
            } else {
                rho = relative * scale;
            }
            continue;
        }
        if turn_usage > 1.0 {
            // The turn at `a` is too sharp: the step into `a` was too long (shortening only the
            // step out of `a` cannot fix it). Back up to the previous sample and retry with a
            // shorter step, unless that step is already at the gain-resolution floor.
            let t_p = ts[k - 1];
            let rel_prev = if t_p == 0.0 { 1.0 } else { t_a / t_p - 1.0 };
            if rel_prev > RHO_MIN {
                let shrink = (TARGET_USAGE / turn_usage).clamp(0.125, 0.5);
                ts.pop();
                roots.pop();
                uncs.pop();
                corners.pop();
                if t_p == 0.0 {
                    t_first = t_a * shrink;
                } else {
                    rho = rel_prev * shrink;
                }
                continue;
            }
        }
        if t_a > 0.0 && hit.is_none() {
            rho = (relative * scale).clamp(RHO_MIN, RHO_MAX);
        } else if t_a == 0.0 {
            // Continue from the accepted first step with the increment it suggests.
            rho = scale.clamp(RHO_MIN, RHO_MAX);
        }
        ts.push(t_b);
        roots.push(s_b);
        uncs.push(u_b);
        corners.push(hit == Some(true));
        let s_new = roots.last().expect("just pushed");
        let done = if limit.is_some() {
            let far = p.far_factor * p.view_size;
            s_new.iter().any(|s| (s - p.view_centre).norm() >= far)
        } else {
            finished(p, &zero_tols, s_new)
        };
        if t_b >= t_last_feature && done {
            complete = true;
            break;
        }
    }
    Ok(Sweep {
        ts,
        roots,
        complete,
        jump: None,
        ends: Vec::new(),
    })
}

/// Roots of `c = D + sigma t N` ([`combine`]), warm-started at `guess`, cold on failure.
fn solve(p: &Params, c: &[f64], t: f64, guess: &[Complex64]) -> Result<Vec<Complex64>, LtiError> {
    let mut z = guess.to_vec();
    if c.len() == z.len() + 1 && polish(c, &mut z) {
        return Ok(z);
    }
    let r = Polynomial::new(c.to_vec()).roots()?;
    if r.len() != guess.len() {
        return Err(LtiError::InvalidArgument {
            what: "gain",
            expected: "a gain at which D + K N keeps the degree of D",
            found: format!("{}", p.sigma * t),
        });
    }
    Ok(r)
}

/// Ascending coefficients of `den + k num`.
pub(super) fn combine(den: &Polynomial, num: &Polynomial, k: f64) -> Vec<f64> {
    let n = den.coeffs().len().max(num.coeffs().len());
    let mut c: Vec<f64> = (0..n).map(|i| den.coeff(i) + k * num.coeff(i)).collect();
    while c.last() == Some(&0.0) {
        c.pop();
    }
    c
}

/// Step bound at `s`: `step_fraction * view_size` within one view size of the view centre;
/// beyond, it grows with the square of the distance `r` (the turn test alone shapes a branch
/// out there, where it runs towards its asymptote), capped at `FAR_REL_STEP * r`.
fn bound(p: &Params, s: Complex64) -> f64 {
    let r = modulus(s - p.view_centre) / p.view_size;
    let h = p.step_fraction * p.view_size * r.max(1.0).powi(2);
    h.min((FAR_REL_STEP * r * p.view_size).max(p.step_fraction * p.view_size))
}

/// The largest `step / bound` (for the step `a -> b`) and the largest `turn / max_turn` (at
/// `a`, between `prev -> a` and `a -> b`) over the branches; each must be `<= 1`. Each argument
/// is a sample's roots with their forward-error estimates. A segment whose length is below
/// [`NOISE_FACTOR`] times its ends' uncertainty (or below [`STATIONARY_FRACTION`] of the view)
/// has no meaningful direction and is left out of the turn test.
fn step_usage(
    p: &Params,
    a: (&[Complex64], &[f64]),
    b: (&[Complex64], &[f64]),
    prev: Option<(&[Complex64], &[f64])>,
) -> (f64, f64) {
    let tiny = STATIONARY_FRACTION * p.view_size;
    let (mut length, mut turn): (f64, f64) = (0.0, 0.0);
    for i in 0..a.0.len() {
        let d = b.0[i] - a.0[i];
        let d_len = modulus(d);
        length = length.max(d_len / bound(p, a.0[i]).min(bound(p, b.0[i])));
        if let Some(prev) = prev {
            let d0 = a.0[i] - prev.0[i];
            let meaningful =
                |len: f64, u1: f64, u2: f64| len > tiny && len > NOISE_FACTOR * u1.max(u2);
            if meaningful(modulus(d0), prev.1[i], a.1[i]) && meaningful(d_len, a.1[i], b.1[i]) {
                turn = turn.max((d / d0).arg().abs() / p.max_turn_rad);
            }
        }
    }
    (length, turn)
}

/// Gain of the first trial step: `|D/N|` at one view size from the view centre, times 1e-6.
/// Only a starting guess: too large a step is halved until accepted, too small a step grows
/// geometrically.
fn first_gain(p: &Params) -> f64 {
    let s = p.view_centre + Complex64::new(p.view_size, p.view_size);
    let k = (p.den.eval_complex(s) / p.num.eval_complex(s)).norm() * 1e-6;
    if k.is_finite() && k > 0.0 { k } else { 1e-6 }
}

pub(super) fn zero_tolerances(p: &Params) -> Vec<f64> {
    p.zeros
        .iter()
        .enumerate()
        .map(|(j, z)| {
            let nearest = p
                .poles
                .iter()
                .chain(
                    p.zeros
                        .iter()
                        .enumerate()
                        .filter(|(i, _)| *i != j)
                        .map(|(_, w)| w),
                )
                .map(|w| (w - z).norm())
                .filter(|d| *d > 0.0)
                .fold(p.view_size, f64::min);
            p.zero_fraction * nearest
        })
        .collect()
}

/// Where each branch has got to at the end of a march.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum End {
    /// Within tolerance of the zero with this index (each zero claimed once).
    Zero(usize),
    /// Far out within tolerance of the asymptote with this index in `asymptote_angles_rad`.
    Asymptote(usize),
    /// Neither (an incomplete march, or the escaping branch before a jump).
    Open,
}

/// Classifies every branch of the sample `s` (greedy unique matching of branches to zeros, by
/// distance, within their tolerances; the rest against the asymptotes).
pub(super) fn classify(p: &Params, zero_tols: &[f64], s: &[Complex64]) -> Vec<End> {
    let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
    for (i, si) in s.iter().enumerate() {
        for (j, z) in p.zeros.iter().enumerate() {
            let d = modulus(si - z);
            if d <= zero_tols[j] {
                pairs.push((d, i, j));
            }
        }
    }
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut ends = vec![End::Open; s.len()];
    let mut zero_used = vec![false; p.zeros.len()];
    for (_, i, j) in pairs {
        if ends[i] == End::Open && !zero_used[j] {
            ends[i] = End::Zero(j);
            zero_used[j] = true;
        }
    }
    if let Some(c) = p.centroid {
        let far = p.far_factor * p.view_size;
        for (si, end) in s.iter().zip(ends.iter_mut()) {
            if *end != End::Open {
                continue;
            }
            let v = si - Complex64::new(c, 0.0);
            if modulus(v) < far {
                continue;
            }
            if let Some(idx) = p.asymptote_angles_rad.iter().position(|phi| {
                (v / Complex64::from_polar(1.0, *phi)).arg().abs() <= p.asymptote_tol_rad
            }) {
                *end = End::Asymptote(idx);
            }
        }
    }
    ends
}

/// Every branch at a zero or on an asymptote.
fn finished(p: &Params, zero_tols: &[f64], s: &[Complex64]) -> bool {
    classify(p, zero_tols, s).iter().all(|e| *e != End::Open)
}
