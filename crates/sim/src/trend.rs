//! The trend of an angle's envelope, against a budget: whether the angle grows steadily over a
//! run and, if it does, when it would leave the budget.
//!
//! # Method
//! The samples from `t_start_s` on are cut into [`WINDOWS`] windows of equal duration; each
//! window's envelope point is its largest `|y|` at the time it occurs. A least-squares line
//! `|y| ≈ a + b·t` through these points ([`fit_line`]) gives the growth rate `b` (deg/s) and
//! the coefficient of determination `R²`. The envelope **grows steadily** when
//! * `b > 0`,
//! * the line rises by at least [`MIN_RISE_REL`] of its mean over the fitted span (a drift,
//!   not rounding), and
//! * `R² ≥` [`MIN_R2`] (the envelope follows the line; a beat or one late swing does not).
//!
//! A growing envelope inside the budget is extrapolated along the line to the time it reaches
//! the budget, `t = (budget − a)/b`. The extrapolation is linear: a slow divergence (an
//! exponential) reaches the budget sooner, so the time is an upper bound when the envelope
//! accelerates.

use serde::Serialize;

/// Windows of the envelope (enough points for a fit, each long enough to hold several
/// long-period swings of a ten-orbit run).
pub const WINDOWS: usize = 10;
/// Smallest rise of the fitted line over its span, relative to its mean, that counts as growth.
pub const MIN_RISE_REL: f64 = 0.10;
/// Smallest coefficient of determination of a steady trend.
pub const MIN_R2: f64 = 0.8;

/// A least-squares straight line `y ≈ intercept + slope·x`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LineFit {
    /// Slope, unit of y per unit of x.
    pub slope: f64,
    /// Value at `x = 0`.
    pub intercept: f64,
    /// Coefficient of determination (1 when every point is on the line; 1 for constant y).
    pub r2: f64,
}

/// The least-squares line through `(x, y)`; `None` with fewer than two distinct abscissae or a
/// non-finite value.
pub fn fit_line(x: &[f64], y: &[f64]) -> Option<LineFit> {
    let n = x.len().min(y.len());
    if n < 2 || x.iter().chain(y).take(2 * n).any(|v| !v.is_finite()) {
        return None;
    }
    let nf = n as f64;
    let mx = x[..n].iter().sum::<f64>() / nf;
    let my = y[..n].iter().sum::<f64>() / nf;
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for (xi, yi) in x[..n].iter().zip(&y[..n]) {
        let (dx, dy) = (xi - mx, yi - my);
        sxx += dx * dx;
        sxy += dx * dy;
        syy += dy * dy;
    }
    if sxx <= 0.0 {
        return None;
    }
    let slope = sxy / sxx;
    let residual = syy - slope * sxy;
    let r2 = if syy > 0.0 {
        (1.0 - residual / syy).clamp(0.0, 1.0)
    } else {
        1.0
    };
    Some(LineFit {
        slope,
        intercept: my - slope * mx,
        r2,
    })
}

/// The envelope points of `y` over `t` from `t_start_s` on: for each of `windows` windows of
/// equal duration, the time and value of the largest `|y|` (empty windows are skipped).
pub fn envelope(t_s: &[f64], y: &[f64], t_start_s: f64, windows: usize) -> Vec<(f64, f64)> {
    let n = t_s.len().min(y.len());
    let Some(&t_end) = t_s[..n].last() else {
        return Vec::new();
    };
    if windows == 0 || t_end <= t_start_s {
        return Vec::new();
    }
    let width = (t_end - t_start_s) / windows as f64;
    let mut best: Vec<Option<(f64, f64)>> = vec![None; windows];
    for (t, v) in t_s[..n].iter().zip(&y[..n]) {
        if *t < t_start_s || !v.is_finite() {
            continue;
        }
        let k = (((t - t_start_s) / width) as usize).min(windows - 1);
        if best[k].is_none_or(|(_, b)| v.abs() > b) {
            best[k] = Some((*t, v.abs()));
        }
    }
    best.into_iter().flatten().collect()
}

/// An angle's envelope trend against a budget.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct BudgetTrend {
    /// The fitted growth rate of the envelope, deg/s (`None`: too few points to fit).
    pub slope_deg_per_s: Option<f64>,
    /// The fit's coefficient of determination.
    pub r2: Option<f64>,
    /// Whether the envelope grows steadily (module docs).
    pub growing: bool,
    /// The fitted envelope at the end of the run, deg.
    pub end_envelope_deg: Option<f64>,
    /// Whether the largest `|y|` from `t_start_s` on is within the budget.
    pub within_budget: bool,
    /// For a growing envelope within the budget: when the line reaches the budget, s from the
    /// start of the run (at or after the end of the run).
    pub leaves_budget_at_s: Option<f64>,
}

impl BudgetTrend {
    /// The trend of `y` (deg) over `t_s` from `t_start_s` on (the end of the transient),
    /// against `budget_deg`.
    pub fn of(t_s: &[f64], y_deg: &[f64], t_start_s: f64, budget_deg: f64) -> Self {
        let env = envelope(t_s, y_deg, t_start_s, WINDOWS);
        let max_after = env.iter().map(|p| p.1).fold(0.0, f64::max);
        let within_budget = max_after <= budget_deg;
        let (x, y): (Vec<f64>, Vec<f64>) = env.iter().copied().unzip();
        let Some(fit) = (env.len() >= 3).then(|| fit_line(&x, &y)).flatten() else {
            return Self {
                within_budget,
                ..Self::default()
            };
        };
        let (x0, x1) = (x[0], x[x.len() - 1]);
        let line = |t: f64| fit.intercept + fit.slope * t;
        let mean = 0.5 * (line(x0) + line(x1));
        let rise = line(x1) - line(x0);
        let growing =
            fit.slope > 0.0 && mean > 0.0 && rise >= MIN_RISE_REL * mean && fit.r2 >= MIN_R2;
        let t_end = t_s.last().copied().unwrap_or(x1);
        let leaves_budget_at_s = (growing && within_budget)
            .then(|| ((budget_deg - fit.intercept) / fit.slope).max(t_end));
        Self {
            slope_deg_per_s: Some(fit.slope),
            r2: Some(fit.r2),
            growing,
            end_envelope_deg: Some(line(t_end)),
            within_budget,
            leaves_budget_at_s,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_line_through_exact_points_is_exact() {
        let x = [0.0, 1.0, 2.0, 3.0];
        let y = x.map(|v| 2.0 - 0.5 * v);
        let f = fit_line(&x, &y).unwrap();
        assert!((f.slope + 0.5).abs() < 1e-15 && (f.intercept - 2.0).abs() < 1e-15);
        assert!((f.r2 - 1.0).abs() < 1e-15);
        // Closed form for y = [0, 1, 0, 1] on x = 0..3: slope 0.2, intercept 0.2, R² = 0.2.
        let f = fit_line(&x, &[0.0, 1.0, 0.0, 1.0]).unwrap();
        assert!((f.slope - 0.2).abs() < 1e-15 && (f.intercept - 0.2).abs() < 1e-15);
        assert!((f.r2 - 0.2).abs() < 1e-14, "{}", f.r2);
        assert!(fit_line(&[1.0, 1.0], &[0.0, 1.0]).is_none());
    }

    /// `(a + b t)·cos(2π t / P)` sampled at P/100: every peak is a sample, so the envelope
    /// points lie on `a + b t` and the fit returns `b` and the budget crossing
    /// `(budget − a)/b` to rounding.
    #[test]
    fn a_growing_oscillation_is_extrapolated_to_the_budget() {
        let (a, b, period) = (0.01, 5e-8, 600.0);
        let t: Vec<f64> = (0..=72_000).map(|k| k as f64 * period / 100.0).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|t| (a + b * t) * (std::f64::consts::TAU * t / period).cos())
            .collect();
        let budget = 0.047;
        let tr = BudgetTrend::of(&t, &y, 1000.0, budget);
        let slope = tr.slope_deg_per_s.unwrap();
        assert!((slope / b - 1.0).abs() < 1e-9, "{slope}");
        assert!(tr.growing && tr.within_budget);
        let cross = tr.leaves_budget_at_s.unwrap();
        assert!((cross / ((budget - a) / b) - 1.0).abs() < 1e-6, "{cross}");
        // Past the budget: no extrapolation, the budget is already left.
        let over = BudgetTrend::of(&t, &y, 1000.0, 0.03);
        assert!(!over.within_budget && over.leaves_budget_at_s.is_none());
    }

    #[test]
    fn a_steady_or_decaying_oscillation_is_not_growing() {
        let t: Vec<f64> = (0..=20_000).map(|k| k as f64).collect();
        let steady: Vec<f64> = t.iter().map(|t| 0.02 * (t / 50.0).sin()).collect();
        let tr = BudgetTrend::of(&t, &steady, 0.0, 0.047);
        assert!(!tr.growing && tr.within_budget && tr.leaves_budget_at_s.is_none());
        let decaying: Vec<f64> = t
            .iter()
            .map(|t| 0.02 * (-t / 5000.0).exp() * (t / 50.0).sin())
            .collect();
        let tr = BudgetTrend::of(&t, &decaying, 0.0, 0.047);
        assert!(!tr.growing && tr.slope_deg_per_s.unwrap() < 0.0);
    }
}
