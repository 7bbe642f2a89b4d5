//! Order of convergence of the fixed-step engine for each tableau: the slope of log(error)
//! against log(h) must be the classical order within ±0.3 (a fit over a factor-4 range of h,
//! chosen so errors stay well above rounding and in the asymptotic regime).

use sim::integrate::{DOP853, DP54, FixedRk, OdeSystem, RK4, Tableau};

/// y' = λ y with λ = −1 + 2i as a real 2-vector: a non-trivial eigenvalue so the error
/// constant of every order is nonzero.
struct Linear;
impl OdeSystem for Linear {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = -x[0] - 2.0 * x[1];
        dx[1] = 2.0 * x[0] - x[1];
    }
}

/// Harmonic oscillator x'' = −ω² x, ω = 1.3, with a forcing cos(t) that makes it
/// time-dependent: x = A cos ωt + B sin ωt + cos t/(ω² − 1).
struct Oscillator;
const W: f64 = 1.3;
impl OdeSystem for Oscillator {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = -W * W * x[0] + t.cos();
    }
}

fn oscillator_exact(t: f64) -> [f64; 2] {
    // x(0) = 1, v(0) = 0: B = 0, A = 1 − 1/(ω² − 1).
    let p = 1.0 / (W * W - 1.0);
    let a = 1.0 - p;
    [
        a * (W * t).cos() + p * t.cos(),
        -a * W * (W * t).sin() - p * t.sin(),
    ]
}

fn linear_exact(t: f64) -> [f64; 2] {
    let e = (-t).exp();
    [e * (2.0 * t).cos(), e * (2.0 * t).sin()]
}

fn slope<S: OdeSystem>(
    tab: Tableau,
    sys: &mut S,
    t_end: f64,
    steps: &[u64],
    exact: fn(f64) -> [f64; 2],
) -> f64 {
    let pts: Vec<(f64, f64)> = steps
        .iter()
        .map(|&n| {
            let mut x = [1.0, 0.0];
            let h = t_end / n as f64;
            FixedRk::new(tab, 2)
                .integrate(sys, 0.0, &mut x, h, n, |_, _| {})
                .unwrap();
            let e = exact(t_end);
            let err = ((x[0] - e[0]).powi(2) + (x[1] - e[1]).powi(2)).sqrt();
            (h.ln(), err.ln())
        })
        .collect();
    // Least-squares slope.
    let m = pts.len() as f64;
    let (sx, sy) = pts.iter().fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
    let (mx, my) = (sx / m, sy / m);
    let num: f64 = pts.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    let den: f64 = pts.iter().map(|(x, _)| (x - mx).powi(2)).sum();
    num / den
}

#[test]
fn orders_on_linear_decay() {
    // Step counts: errors from ~1e-5 down to ~1e-11 for RK4, ~1e-13 at most for DOP853.
    for (tab, steps, order) in [
        (RK4, [20u64, 40, 80], 4.0),
        (DP54, [10, 20, 40], 5.0),
        (DOP853, [4, 6, 8], 8.0),
    ] {
        let p = slope(tab, &mut Linear, 2.0, &steps, linear_exact);
        assert!((p - order).abs() < 0.3, "{}: slope {p}", tab.name);
    }
}

#[test]
fn orders_on_forced_oscillator() {
    for (tab, steps, order) in [
        (RK4, [40u64, 80, 160], 4.0),
        (DP54, [20, 40, 80], 5.0),
        (DOP853, [8, 12, 16], 8.0),
    ] {
        let p = slope(tab, &mut Oscillator, 10.0, &steps, oscillator_exact);
        assert!((p - order).abs() < 0.3, "{}: slope {p}", tab.name);
    }
}
