//! Classical stability margins of a single loop transfer function given as a function `L(jω)`
//! on a caller's grid (the attitude system's break points of a state-space loop, where no
//! polynomial form is at hand; [`super::LoopGain`] is the polynomial loop's) (negative-feedback
//! convention: the closed loop is stable when `1 + L` has no zeros in the right half plane).
//!
//! - **Gain margin** at each phase crossover ω_pc (where `L(jω)` crosses the negative real axis,
//!   `Im L = 0`, `Re L < 0`): `GM = −20 log10 |L(jω_pc)|` dB. A positive value is how much the
//!   gain may grow, a negative one how much it may shrink (a conditionally stable loop), before
//!   the Nyquist curve passes through −1.
//! - **Phase margin** at each gain crossover ω_gc (`|L(jω_gc)| = 1`): the angle between
//!   `L(jω_gc)` and −1, `PM = 180° − |arg L(jω_gc)|` (arg in (−180°, 180°]), always ≥ 0; it is
//!   a distance, the closed-loop stability itself is the eigenvalues' business.
//!
//! Crossings are bracketed on a frequency grid ([`frequency_grid`]: logarithmic, plus points
//! clustered around every lightly damped pole, where `L` turns by 180° within a band of width
//! ~|Re λ|) and refined by bisection to a relative frequency width of
//! [`BISECTION_REL_TOL`]. A crossing narrower than the grid's spacing can be missed; the grid
//! around each given pole resolves bands down to 1e-3 of that pole's |Re λ|.

use crate::Complex64;
use serde::Serialize;

/// Bisection stops when the bracket is narrower than this fraction of its frequency: 1e-12
/// leaves three decades above f64's 2.2e-16 so the sign tests on `Im L` and `|L| − 1` still
/// mean something, and places the crossing far more finely than any margin needs.
pub const BISECTION_REL_TOL: f64 = 1e-12;

/// One crossing and its margin.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Crossing {
    /// The crossover frequency, rad/s.
    pub w_rad_s: f64,
    /// The margin there: dB for a gain margin, degrees for a phase margin.
    pub margin: f64,
}

/// Every gain and phase crossover of a loop on a grid, with the smallest margins.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Margins {
    /// Gain margins (dB) at the phase crossovers, by increasing frequency.
    pub gain_margins_db: Vec<Crossing>,
    /// Phase margins (degrees) at the gain crossovers, by increasing frequency.
    pub phase_margins_deg: Vec<Crossing>,
}

impl Margins {
    /// The gain margin of smallest magnitude, dB (`None`: no phase crossover, infinite).
    pub fn min_gain_margin_db(&self) -> Option<f64> {
        self.gain_margins_db
            .iter()
            .map(|c| c.margin)
            .min_by(|a, b| a.abs().total_cmp(&b.abs()))
    }
    /// The smallest phase margin, degrees (`None`: no gain crossover).
    pub fn min_phase_margin_deg(&self) -> Option<f64> {
        self.phase_margins_deg
            .iter()
            .map(|c| c.margin)
            .min_by(|a, b| a.total_cmp(b))
    }
}

/// A frequency grid from `lo_rad_s` to `hi_rad_s` with `per_decade` logarithmic points, plus
/// for every pole λ with |Im λ| in range the points |Im λ| ± d·max(|Re λ|, 1e-12·|λ|) for
/// d in {1e-3, 3e-3, 1e-2, …, 1e3} (the band where a lightly damped resonance turns the phase).
/// Points within `exclude_rel` of an entry of `exclude_rad_s` (relative) are dropped: used for
/// near pole–zero cancellations whose spike is not part of the loop. Sorted, deduplicated.
pub fn frequency_grid(
    lo_rad_s: f64,
    hi_rad_s: f64,
    per_decade: usize,
    poles: &[Complex64],
    exclude_rad_s: &[f64],
    exclude_rel: f64,
) -> Vec<f64> {
    let (l0, l1) = (lo_rad_s.log10(), hi_rad_s.log10());
    let n = ((l1 - l0) * per_decade as f64).ceil().max(1.0) as usize;
    let mut w: Vec<f64> = (0..=n)
        .map(|k| 10f64.powf(l0 + (l1 - l0) * k as f64 / n as f64))
        .collect();
    let steps = [
        1e-3, 3e-3, 1e-2, 3e-2, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0, 300.0, 1e3,
    ];
    for p in poles {
        let wi = p.im.abs();
        if wi <= lo_rad_s || wi >= hi_rad_s {
            continue;
        }
        let width = p.re.abs().max(1e-12 * p.norm());
        w.push(wi);
        for d in steps {
            for s in [-1.0, 1.0] {
                let x = wi + s * d * width;
                if x > lo_rad_s && x < hi_rad_s {
                    w.push(x);
                }
            }
        }
    }
    w.retain(|x| {
        exclude_rad_s
            .iter()
            .all(|e| (x - e).abs() > exclude_rel * e.abs())
    });
    w.sort_by(f64::total_cmp);
    w.dedup_by(|a, b| (*a - *b).abs() <= 1e-15 * b.abs());
    w
}

/// The margins of `l` (L(jω) as a function of ω) on `grid` (ascending). Points where `l`
/// returns `None` (a pole on the axis) break the brackets around them.
pub fn margins<F: Fn(f64) -> Option<Complex64>>(l: F, grid: &[f64]) -> Margins {
    let vals: Vec<Option<Complex64>> = grid.iter().map(|&w| l(w)).collect();
    let mut gms = Vec::new();
    let mut pms = Vec::new();
    for k in 0..grid.len().saturating_sub(1) {
        let (Some(a), Some(b)) = (vals[k], vals[k + 1]) else {
            continue;
        };
        // Phase crossover: Im L changes sign where Re L < 0.
        if a.im.signum() != b.im.signum() && (a.re < 0.0 || b.re < 0.0) {
            let f = |w: f64| l(w).map(|v| v.im);
            if let Some((w, v)) = bisect(&f, grid[k], grid[k + 1], a.im)
                .and_then(|w| l(w).filter(|v| v.re < 0.0).map(|v| (w, v)))
            {
                gms.push(Crossing {
                    w_rad_s: w,
                    margin: -20.0 * v.norm().log10(),
                });
            }
        }
        // Gain crossover: |L| − 1 changes sign.
        let (ma, mb) = (a.norm() - 1.0, b.norm() - 1.0);
        if ma.signum() != mb.signum() {
            let f = |w: f64| l(w).map(|v| v.norm() - 1.0);
            if let Some((w, v)) =
                bisect(&f, grid[k], grid[k + 1], ma).and_then(|w| l(w).map(|v| (w, v)))
            {
                pms.push(Crossing {
                    w_rad_s: w,
                    margin: 180.0 - v.arg().to_degrees().abs(),
                });
            }
        }
    }
    Margins {
        gain_margins_db: gms,
        phase_margins_deg: pms,
    }
}

/// Bisection of a sign change of `f` on [lo, hi], `f(lo)` = `flo`.
fn bisect<F: Fn(f64) -> Option<f64>>(f: &F, mut lo: f64, mut hi: f64, mut flo: f64) -> Option<f64> {
    for _ in 0..200 {
        if hi - lo <= BISECTION_REL_TOL * hi {
            break;
        }
        let mid = 0.5 * (lo + hi);
        let fm = f(mid)?;
        if fm.signum() == flo.signum() {
            lo = mid;
            flo = fm;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// L(s) = K / (s (s + 1)^2): phase −180° at ω = 1, |L(j1)| = K/2, so GM = 20 log10(2/K)
    /// (closed form); the gain crossover solves ω (1 + ω²) = K.
    #[test]
    fn third_order_type_one_loop_matches_the_closed_forms() {
        let k = 0.5;
        let l = |w: f64| {
            let s = Complex64::new(0.0, w);
            Some(k / (s * (s + 1.0) * (s + 1.0)))
        };
        let grid = frequency_grid(1e-3, 1e3, 50, &[], &[], 0.0);
        let m = margins(l, &grid);
        assert_eq!(m.gain_margins_db.len(), 1);
        let gm = m.gain_margins_db[0];
        assert!((gm.w_rad_s - 1.0).abs() < 1e-9);
        assert!((gm.margin - 20.0 * (2.0 / k).log10()).abs() < 1e-9);
        // ω³ + ω − 0.5 = 0 → ω = 0.4238537990...; PM = 180 − 90 − 2 atan ω.
        let wgc = 0.423_853_799_069_911_3;
        let pm = m.phase_margins_deg[0];
        assert!((pm.w_rad_s - wgc).abs() < 1e-9, "{}", pm.w_rad_s);
        assert!((pm.margin - (90.0 - 2.0 * wgc.atan().to_degrees())).abs() < 1e-7);
    }

    /// A lightly damped resonance (ζ = 1e-6), L = 0.1 ω0² / (s² + 2ζω0 s + ω0²): |L| = 1 where
    /// |ω0² − ω²| = 0.1 ω0² (to O(ζ²)), on either side of the peak. The phase turns from 0 to
    /// −180° inside the 1e-6-wide band at ω0 but reaches −180° only as ω → ∞: no phase crossover.
    #[test]
    fn a_sharp_resonance_has_its_two_gain_crossovers() {
        let (w0, zeta) = (3.87, 1e-6);
        let pole = Complex64::new(-zeta * w0, w0);
        let l = move |w: f64| {
            let s = Complex64::new(0.0, w);
            Some(0.1 * w0 * w0 / (s * s + 2.0 * zeta * w0 * s + w0 * w0))
        };
        let grid = frequency_grid(1e-2, 1e2, 20, &[pole], &[], 0.0);
        let m = margins(l, &grid);
        // |L| = 1 where |ω0² − ω²| ≈ 0.1 ω0²: ω ≈ ω0 √(1 ± 0.1).
        let ws: Vec<f64> = m.phase_margins_deg.iter().map(|c| c.w_rad_s).collect();
        assert_eq!(ws.len(), 2, "{ws:?}");
        assert!((ws[0] - w0 * 0.9f64.sqrt()).abs() < 1e-5);
        assert!((ws[1] - w0 * 1.1f64.sqrt()).abs() < 1e-5);
        assert!(m.gain_margins_db.is_empty(), "{:?}", m.gain_margins_db);
        // With a lag 1/(s + 0.01) the phase at ω0 is −90° − atan(ω0/0.01) = −179.85°; the
        // resonance adds the missing 0.15° within ~ζω0 above ω0: found only thanks to the cluster.
        let lag = move |w: f64| {
            let s = Complex64::new(0.0, w);
            l(w).map(|v| v / (s + 0.01))
        };
        let m = margins(lag, &grid);
        assert_eq!(m.gain_margins_db.len(), 1, "{:?}", m.gain_margins_db);
        let gm = m.gain_margins_db[0];
        assert!(
            gm.w_rad_s > w0 && gm.w_rad_s < w0 * (1.0 + 1e-3),
            "{}",
            gm.w_rad_s
        );
    }
}
