//! A box-bounded Nelder–Mead simplex search (maximisation) and Halton start points: the local
//! and global halves of the tuner's search.
//!
//! # Nelder–Mead
//! The standard coefficients (Nelder & Mead 1965; Lagarias et al. 1998): reflection 1,
//! expansion 2, contraction ½, shrink ½. The box is enforced by projecting every trial point
//! onto it (clamping each coordinate), which keeps the simplex feasible without a penalty.
//! The initial simplex steps `step_fraction` of the box width along each axis (inward from a
//! face). The search stops when the simplex's value spread is at most `f_tol` and its largest
//! coordinate spread at most `x_tol` (both absolute, in the search coordinates), or after
//! `max_evals` evaluations. The criteria are non-smooth (a minimum over modes), where a simplex
//! can stall on a ridge: [`maximise`] therefore restarts from the best vertex with a fresh
//! simplex until a restart no longer improves the value (at most `max_restarts` times).
//!
//! # Halton points
//! The first `n` points of the Halton sequence in bases 2, 3, 5, 7, … (skipping the origin),
//! mapped into the box: a deterministic low-discrepancy cover of the search box.

/// Settings of one local search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalOptions {
    /// Initial simplex edge as a fraction of each box width.
    pub step_fraction: f64,
    /// Stop when the vertices' values differ by at most this.
    pub f_tol: f64,
    /// ... and their coordinates by at most this.
    pub x_tol: f64,
    /// Evaluation budget of one simplex run.
    pub max_evals: usize,
    /// Restarts from the best vertex while they improve.
    pub max_restarts: usize,
}

/// A local maximum found by [`maximise`].
#[derive(Debug, Clone, PartialEq)]
pub struct LocalResult {
    /// The best point.
    pub x: Vec<f64>,
    /// Its value.
    pub value: f64,
    /// Objective evaluations used.
    pub evaluations: usize,
}

/// Projects `x` onto the box `[lo, hi]`.
fn clamp(x: &mut [f64], lo: &[f64], hi: &[f64]) {
    for ((v, l), h) in x.iter_mut().zip(lo).zip(hi) {
        *v = v.clamp(*l, *h);
    }
}

/// Maximises `f` over the box from `x0` (module docs). A non-finite value counts as `−∞`.
pub fn maximise(
    f: &dyn Fn(&[f64]) -> f64,
    x0: &[f64],
    lo: &[f64],
    hi: &[f64],
    o: &LocalOptions,
) -> LocalResult {
    let eval = |x: &[f64]| {
        let v = f(x);
        if v.is_nan() { f64::NEG_INFINITY } else { v }
    };
    let mut best = x0.to_vec();
    clamp(&mut best, lo, hi);
    let mut best_value = eval(&best);
    let mut evaluations = 1;
    for _ in 0..=o.max_restarts {
        let (x, v, n) = simplex_run(&eval, &best, best_value, lo, hi, o);
        evaluations += n;
        let improved = v > best_value;
        if v >= best_value {
            best = x;
            best_value = v;
        }
        if !improved {
            break;
        }
    }
    LocalResult {
        x: best,
        value: best_value,
        evaluations,
    }
}

/// One Nelder–Mead run from `x0` (value `v0`); returns the best vertex, its value and the
/// evaluations used.
fn simplex_run(
    f: &dyn Fn(&[f64]) -> f64,
    x0: &[f64],
    v0: f64,
    lo: &[f64],
    hi: &[f64],
    o: &LocalOptions,
) -> (Vec<f64>, f64, usize) {
    let n = x0.len();
    let evals = std::cell::Cell::new(0usize);
    let call = |x: &[f64]| {
        evals.set(evals.get() + 1);
        f(x)
    };
    let mut simplex: Vec<(Vec<f64>, f64)> = vec![(x0.to_vec(), v0)];
    for i in 0..n {
        let mut x = x0.to_vec();
        let step = o.step_fraction * (hi[i] - lo[i]);
        // Step inward: away from the nearer face, so the vertex differs from x0 after clamping.
        x[i] += if x0[i] + step <= hi[i] { step } else { -step };
        clamp(&mut x, lo, hi);
        let v = call(&x);
        simplex.push((x, v));
    }
    let point = |base: &[f64], dir: &[f64], t: f64| -> Vec<f64> {
        let mut x: Vec<f64> = base.iter().zip(dir).map(|(b, d)| b + t * (d - b)).collect();
        clamp(&mut x, lo, hi);
        x
    };
    while evals.get() < o.max_evals {
        // Best first (largest value).
        simplex.sort_by(|a, b| b.1.total_cmp(&a.1));
        let f_spread = simplex[0].1 - simplex[n].1;
        let x_spread = (0..n)
            .map(|i| {
                let (mn, mx) = simplex
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |a, v| {
                        (a.0.min(v.0[i]), a.1.max(v.0[i]))
                    });
                mx - mn
            })
            .fold(0.0, f64::max);
        if f_spread.is_finite() && f_spread <= o.f_tol && x_spread <= o.x_tol {
            break;
        }
        if x_spread <= o.x_tol * 1e-3 {
            // Collapsed onto a point (e.g. all vertices −∞ on a flat region): nothing to gain.
            break;
        }
        let centroid: Vec<f64> = (0..n)
            .map(|i| simplex[..n].iter().map(|v| v.0[i]).sum::<f64>() / n as f64)
            .collect();
        let worst = simplex[n].clone();
        // Reflection through the centroid: x_r = c + (c − x_w), i.e. t = −1 from c towards x_w.
        let xr = point(&centroid, &worst.0, -1.0);
        let vr = call(&xr);
        if vr > simplex[0].1 {
            let xe = point(&centroid, &worst.0, -2.0);
            let ve = call(&xe);
            simplex[n] = if ve > vr { (xe, ve) } else { (xr, vr) };
            continue;
        }
        if vr > simplex[n - 1].1 {
            simplex[n] = (xr, vr);
            continue;
        }
        // Contraction: outside if the reflection beat the worst, inside otherwise.
        let (xc, vc) = if vr > worst.1 {
            let xc = point(&centroid, &worst.0, -0.5);
            let vc = call(&xc);
            (xc, vc)
        } else {
            let xc = point(&centroid, &worst.0, 0.5);
            let vc = call(&xc);
            (xc, vc)
        };
        if vc > worst.1.max(vr) {
            simplex[n] = (xc, vc);
            continue;
        }
        // Shrink towards the best vertex.
        let best = simplex[0].0.clone();
        for v in simplex.iter_mut().skip(1) {
            let x = point(&best, &v.0, 0.5);
            let fx = call(&x);
            *v = (x, fx);
        }
    }
    simplex.sort_by(|a, b| b.1.total_cmp(&a.1));
    let (x, v) = simplex.swap_remove(0);
    (x, v, evals.get())
}

/// The first primes, the Halton bases of up to 16 dimensions.
const PRIMES: [u64; 16] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53];

/// The most dimensions [`halton_box`] covers.
pub const MAX_DIMENSIONS: usize = PRIMES.len();

/// The radical inverse of `i` in base `b`: the Halton coordinate.
fn radical_inverse(mut i: u64, b: u64) -> f64 {
    let (mut inv, mut f) = (0.0, 1.0 / b as f64);
    while i > 0 {
        inv += f * (i % b) as f64;
        i /= b;
        f /= b as f64;
    }
    inv
}

/// `n` Halton points (indices 1..=n) in the box `[lo, hi]` (at most [`MAX_DIMENSIONS`] axes).
pub fn halton_box(n: usize, lo: &[f64], hi: &[f64]) -> Vec<Vec<f64>> {
    (1..=n as u64)
        .map(|i| {
            lo.iter()
                .zip(hi)
                .zip(PRIMES)
                .map(|((l, h), b)| l + (h - l) * radical_inverse(i, b))
                .collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn options() -> LocalOptions {
        LocalOptions {
            step_fraction: 0.1,
            f_tol: 1e-14,
            x_tol: 1e-9,
            max_evals: 5000,
            max_restarts: 5,
        }
    }

    #[test]
    fn finds_the_rosenbrock_optimum() {
        // −Rosenbrock: maximum 0 at (1, 1) (closed form).
        let f = |x: &[f64]| -(100.0 * (x[1] - x[0] * x[0]).powi(2) + (1.0 - x[0]).powi(2));
        let r = maximise(&f, &[-1.2, 1.0], &[-5.0, -5.0], &[5.0, 5.0], &options());
        assert!(
            (r.x[0] - 1.0).abs() < 1e-5 && (r.x[1] - 1.0).abs() < 1e-5,
            "{r:?}"
        );
    }

    #[test]
    fn respects_the_box_and_finds_a_corner_optimum() {
        // max of x + 2y on [0,1]×[0,1] is at the corner (1, 1).
        let f = |x: &[f64]| x[0] + 2.0 * x[1];
        let r = maximise(&f, &[0.2, 0.3], &[0.0, 0.0], &[1.0, 1.0], &options());
        assert!(r.x.iter().all(|v| (0.0..=1.0).contains(v)));
        assert!((r.value - 3.0).abs() < 1e-8, "{r:?}");
    }

    #[test]
    fn non_smooth_max_min_is_found() {
        // max over x of min(x, 2 − 3x) is at x = 0.5 with value 0.5 (the kink, closed form).
        let f = |x: &[f64]| x[0].min(2.0 - 3.0 * x[0]);
        let r = maximise(&f, &[0.0], &[-2.0], &[2.0], &options());
        assert!(
            (r.x[0] - 0.5).abs() < 1e-7 && (r.value - 0.5).abs() < 1e-7,
            "{r:?}"
        );
    }

    #[test]
    fn halton_points_match_the_sequence() {
        // Base 2: 1/2, 1/4, 3/4; base 3: 1/3, 2/3, 1/9 (definition).
        let p = halton_box(3, &[0.0, 0.0], &[1.0, 1.0]);
        let want = [[0.5, 1.0 / 3.0], [0.25, 2.0 / 3.0], [0.75, 1.0 / 9.0]];
        for (got, w) in p.iter().zip(want) {
            assert!((got[0] - w[0]).abs() < 1e-15 && (got[1] - w[1]).abs() < 1e-15);
        }
    }
}
