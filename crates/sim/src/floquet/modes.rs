//! Exponents paired with the circular-orbit poles they continue, and the verdict.
//!
//! # Pairing
//! μ is defined modulo `i ω_T`, ω_T = 2π/T. Each multiplier is matched to one pole p of the
//! circular loop (greedily, closest pair first) by the distance
//! `|Re μ − Re p| + |Im μ − Im p| mod ω_T` (the imaginary difference wrapped to (−ω_T/2, ω_T/2]),
//! and its exponent is put on the branch `Im μ = (arg λ + 2π m)/T` nearest Im p. At e = 0 the
//! multipliers are `e^(pT)`, so this returns the poles themselves (to rounding).
//!
//! # Verdict ([`Stability`])
//! Each exponent is judged against its own **marginal band** `b` (1/s): `Re μ > b` is unstable
//! (doubling time ln 2 / Re μ), `|Re μ| ≤ b` marginal (the loops' integrators, the orbital
//! roll–yaw mode), else stable; the analysis' verdict is the worst of its modes'. The band is
//! the accuracy floor of that exponent:
//! ```text
//! b = max(MARGINAL_TOL, ε^(1/m) / T),   m = #{ j : |ln λ_j − ln λ_i| ≤ COINCIDENT_LOG }
//! ```
//! `MARGINAL_TOL = 1e-10` 1/s is the floor of a simple multiplier (module docs of [`super`]).
//! But m coincident multipliers forming a Jordan block are sensitive like ε^(1/m) (a
//! perturbation ε of M splits them by ε^(1/m) of their modulus), so their exponents are only
//! good to ~ε^(1/m)/T: 2.1e-12 1/s for m = 2 (below the floor), 8.4e-10 for m = 3, 1.7e-8 for
//! m = 4 at T = 7225.67 s. The physical model's integrator and orbital roll–yaw mode (0, ±i n0:
//! all three multipliers 1 at e = 0, since n0 T = 2π) form such a cluster, and at e = 0.2 it
//! yields exponents like +1.06e-10 1/s that are rounding, not divergence. Multipliers count as
//! coincident within `COINCIDENT_LOG = ε^(1/4)` (1.2e-4) in ln λ (the imaginary part wrapped
//! modulo 2π): the widest spread of a defective cluster of up to four, and far below the
//! separation of any two distinct modes of the loops (the closest, a complex pair's conjugates
//! at Im μ T ≥ 0.05). The slowest genuine divergence of the paper's loops (+9.7e-7 1/s) is 1e3
//! times above the widest band a three-fold cluster gets.

use super::Spectrum;
use crate::SimError;
use lti::Complex64;
use serde::Serialize;

/// |Re μ| at most this (1/s) is marginal for a simple multiplier (module docs).
pub const MARGINAL_TOL: f64 = 1e-10;

/// Multipliers closer than this in ln λ are coincident (module docs): ε^(1/4).
pub const COINCIDENT_LOG: f64 = 1.220_703_125e-4;

/// Stable, marginal or unstable: the one verdict type ([`design::tune::evaluate::Stability`]),
/// here classified at each mode's marginal band.
pub use design::tune::evaluate::Stability;

/// The verdict of an exponent's real part within the marginal band `band_per_s`.
pub fn verdict_of(re_exponent: f64, band_per_s: f64) -> Stability {
    if re_exponent > band_per_s {
        Stability::Unstable
    } else if re_exponent >= -band_per_s {
        Stability::Marginal
    } else {
        Stability::Stable
    }
}

/// The marginal band of each of `log_multipliers` over the period `period_s` (module docs).
pub fn marginal_bands(log_multipliers: &[Complex64], period_s: f64) -> Vec<f64> {
    let tau = std::f64::consts::TAU;
    log_multipliers
        .iter()
        .map(|li| {
            let m = log_multipliers
                .iter()
                .filter(|lj| {
                    let d = *lj - li;
                    Complex64::new(d.re, wrap(d.im, tau)).norm() <= COINCIDENT_LOG
                })
                .count();
            MARGINAL_TOL.max(f64::EPSILON.powf(1.0 / m as f64) / period_s)
        })
        .collect()
}

/// One Floquet multiplier, its exponent and the circular-orbit pole it continues.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FloquetMode {
    /// λ, `[re, im]` (0 below e^-745).
    #[serde(serialize_with = "lti::serde_complex::one")]
    pub multiplier: Complex64,
    /// ln|λ| (exact where λ underflows).
    pub ln_abs_multiplier: f64,
    /// μ = ln(λ)/T on the branch nearest the circular pole, 1/s, `[re, im]`.
    #[serde(serialize_with = "lti::serde_complex::one")]
    pub exponent: Complex64,
    /// The pole of the circular-orbit loop this mode continues, `[re, im]`.
    #[serde(serialize_with = "lti::serde_complex::one")]
    pub circular_pole: Complex64,
    /// The marginal band of this exponent, 1/s (module docs).
    pub marginal_band_per_s: f64,
    /// The verdict of this exponent within its band.
    pub stability: Stability,
    /// ln 2 / Re μ when unstable, s.
    pub doubling_time_s: Option<f64>,
}

/// The Floquet analysis of one system: every mode and the verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FloquetAnalysis {
    /// The period T, s.
    pub period_s: f64,
    /// Intervals of the factored monodromy.
    pub intervals: usize,
    /// Interval length, s.
    pub step_s: f64,
    /// Orthogonal-iteration sweeps used.
    pub sweeps: usize,
    /// Whether the fastest mode's multiplier came from `ln det M` (see [`super`], step 3).
    pub fast_by_determinant: bool,
    /// The modes, by increasing Re μ then Im μ (the pole order of `lti`).
    pub modes: Vec<FloquetMode>,
    /// The verdict: the worst of the modes'.
    pub stability: Stability,
    /// The largest Re μ, 1/s.
    pub max_real_exponent: f64,
    /// The widest marginal band among the modes, 1/s.
    pub max_marginal_band_per_s: f64,
}

/// `x` wrapped to (−w/2, w/2].
fn wrap(x: f64, w: f64) -> f64 {
    x - w * (x / w).round()
}

impl FloquetAnalysis {
    /// Pairs `sp`'s multipliers with `circular` poles (module docs); the counts must agree.
    pub fn pair(sp: &Spectrum, circular: &[Complex64]) -> Result<Self, SimError> {
        let n = sp.log_multipliers.len();
        if circular.len() != n {
            return Err(SimError::Dimension {
                what: "circular-orbit poles",
                expected: n,
                found: circular.len(),
            });
        }
        let t = sp.period_s;
        let w = std::f64::consts::TAU / t;
        let principal: Vec<Complex64> = sp.log_multipliers.iter().map(|l| l / t).collect();
        let bands = marginal_bands(&sp.log_multipliers, t);
        let mut pairs: Vec<(f64, usize, usize)> = Vec::with_capacity(n * n);
        for (i, mu) in principal.iter().enumerate() {
            for (j, p) in circular.iter().enumerate() {
                let d = (mu.re - p.re).abs() + wrap(mu.im - p.im, w).abs();
                pairs.push((d, i, j));
            }
        }
        pairs.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
        let mut pole_of = vec![usize::MAX; n];
        let mut taken = vec![false; n];
        for (_, i, j) in pairs {
            if pole_of[i] == usize::MAX && !taken[j] {
                pole_of[i] = j;
                taken[j] = true;
            }
        }
        let mut modes: Vec<FloquetMode> = sp
            .log_multipliers
            .iter()
            .zip(&principal)
            .zip(&pole_of)
            .zip(&bands)
            .map(|(((l, mu), &j), &band)| {
                let p = circular[j];
                let im = mu.im + w * ((p.im - mu.im) / w).round();
                let exponent = Complex64::new(mu.re, im);
                let stability = verdict_of(mu.re, band);
                FloquetMode {
                    multiplier: l.exp(),
                    ln_abs_multiplier: l.re,
                    exponent,
                    circular_pole: p,
                    marginal_band_per_s: band,
                    stability,
                    doubling_time_s: (stability == Stability::Unstable)
                        .then(|| std::f64::consts::LN_2 / mu.re),
                }
            })
            .collect();
        modes.sort_by(|a, b| {
            a.exponent
                .re
                .total_cmp(&b.exponent.re)
                .then(a.exponent.im.total_cmp(&b.exponent.im))
        });
        let max_real_exponent = modes
            .iter()
            .map(|m| m.exponent.re)
            .fold(f64::NEG_INFINITY, f64::max);
        let stability = modes
            .iter()
            .map(|m| m.stability)
            .max_by_key(|s| s.severity())
            .unwrap_or(Stability::Stable);
        let max_marginal_band_per_s = bands.iter().copied().fold(MARGINAL_TOL, f64::max);
        Ok(Self {
            period_s: t,
            intervals: sp.intervals,
            step_s: sp.step_s,
            sweeps: sp.sweeps,
            fast_by_determinant: sp.fast_by_determinant,
            stability,
            max_real_exponent,
            max_marginal_band_per_s,
            modes,
        })
    }

    /// The unstable modes, fastest first.
    pub fn unstable(&self) -> impl Iterator<Item = &FloquetMode> {
        self.modes
            .iter()
            .rev()
            .filter(|m| m.stability == Stability::Unstable)
    }
}
