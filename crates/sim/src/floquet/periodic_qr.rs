//! The multipliers of a product of K transition matrices without forming the product:
//! periodic orthogonal iteration (the periodic QR algorithm without shifts) with exact
//! deflation into decoupled clusters, each cluster's eigenvalues from its own scaled product.
//!
//! # Algorithm
//! For the monodromy `M = Φ_K ⋯ Φ_1` and an orthogonal `Q_0`, one **period sweep** is K
//! Householder QR factorisations
//! ```text
//! Φ_k Q_(k−1) = Q_k R_k      (R_k upper triangular with a positive diagonal),  k = 1 … K
//! ⇒  Q_0ᵀ M Q_0 = W R,   W = Q_0ᵀ Q_K (orthogonal),   R = R_K ⋯ R_1 (upper triangular)
//! ```
//! (Bojanczyk, Golub & Van Dooren, "The periodic Schur decomposition. Algorithms and
//! applications", Proc. SPIE 1770, 1992: with `Q_K = Q_0` this is the periodic Schur form; the
//! sweep is their QR step without shift, and Dieci & Van Vleck's discrete QR method for
//! Lyapunov exponents, SIAM J. Numer. Anal. 40, 2002.) Repeating the sweep with `Q_0 ← Q_K` is
//! orthogonal iteration on M: the block of W below the diagonal between two groups of
//! multipliers of moduli |λ_a| < |λ_c| decays like |λ_a/λ_c|^p after p sweeps. R itself is never
//! formed (its entries span e^-186000 … e^8); only `ℓ_j = Σ_k ln r_kk,jj` and the cluster blocks.
//!
//! **Deflation.** After each sweep, index boundaries where every entry of W below-left of the
//! boundary is at most [`DECOUPLED`] split the indices into clusters. Dropping those entries is a
//! relative perturbation of at most [`DECOUPLED`] of the last factor, so the multipliers are
//! exactly those of the block-upper-triangular `W_upper R`: for each cluster c,
//! ```text
//! λ ∈ eig(W_cc · R_K[c,c] ⋯ R_1[c,c])   (diagonal blocks of a block-triangular product)
//! ```
//! and the block product is accumulated with a scale factor per factor (`ln λ = L_c + ln ν`),
//! so it neither overflows nor underflows. A cluster holds the multipliers the iteration
//! cannot separate (complex pairs, equal moduli, Jordan blocks); the sweeps continue until every
//! cluster's spread `max ℓ − min ℓ` is at most [`MAX_SPREAD`] (or [`FloquetOptions::max_periods`]
//! sweeps: [`SimError::FloquetNoConvergence`]).
//!
//! # Accuracy
//! Householder QR is backward stable column by column (Higham, *Accuracy and Stability of
//! Numerical Algorithms*, 2nd ed., Thm 19.4), so each sweep is exact for factors perturbed by
//! O(nε) of their norms; `ln λ_j` is a sum of K logarithms (error O(Kε) absolute, i.e.
//! O(ε/h) in the exponent `ln λ / T`). A factor whose moduli span e^(ρh) loses the smallest
//! one's relative accuracy by up to that factor: the caller keeps ρh ≤ 24 (see
//! [`super::FloquetOptions::stiffness_limit`]). Inside a cluster of spread S the smallest
//! multiplier has relative error up to ~ε e^S, i.e. ε e^S / T in the exponent (e^12 ε / 7225 s
//! = 5e-15 1/s here). Tested against closed forms (constant, triangular, Mathieu) and the scipy
//! oracle in `crates/sim/tests/floquet.rs`.

use super::FloquetOptions;
use super::transition::Transitions;
use crate::SimError;
use lti::Complex64;
use nalgebra::DMatrix;

/// Largest below-boundary entry of W treated as zero: a relative perturbation of one factor
/// of this size, about 500 ε — at the level of the factors' own rounding (each transition
/// matrix is exact to ~1e-15 relative) and above the rounding floor of W = Q_0ᵀ Q_K (≈ n ε).
pub const DECOUPLED: f64 = 1e-13;

/// Largest below-boundary entry of W treated as zero when it couples two modes whose moduli
/// differ by more than e^[`MAX_SPREAD`] per period. Such an entry perturbs the smaller
/// multiplier at first order only through the triangular form's coupling ratios, not through
/// the moduli's ratio (for an upper-triangular `T` the eigenvector entries of mode j are
/// `T_cj/(T_jj − T_cc)` above it and `T_ja/(T_jj − T_aa)` to its right, both bounded when
/// `|T_cc| ≫ |T_jj|`), so dropping it changes ln λ by about its size times the eigenvector
/// condition. Far from normal factors stall at a floor above [`DECOUPLED`]: a re-tuned lateral
/// loop's near-triple real pole (−1.3545, −1.3487, −1.3403 1/s, ln|λ| 61 and 42 apart per
/// period) leaves W's coupling at 1e-10…1e-12 whatever the step, and its exponents, accepted
/// here, equal the circular loop's poles to 1.5e-8 relative (target 1e-6;
/// `crates/sim/tests/floquet.rs`).
pub const DECOUPLED_SEPARATED: f64 = 1e-9;

/// Largest entry of W's last row (left of the diagonal) treated as zero under the determinant
/// rule: the factors' rounding in the unresolved fast direction, amplified by up to
/// e^(h ρ_retained), sets that row's floor (≈ 1e-12 at h ρ_retained ≈ 9); the other
/// multipliers are those of the leading block, which the row perturbs by O(its size) relative
/// (module docs), far below the target.
pub const DECOUPLED_FAST: f64 = 1e-10;

/// Largest spread of ln|λ| inside one cluster before the sweeps stop: the smallest multiplier
/// of the cluster then keeps a relative accuracy of ε e^12 ≈ 4e-11 (module docs).
pub const MAX_SPREAD: f64 = 12.0;

/// The multipliers' logarithms and how they were found.
#[derive(Debug, Clone, PartialEq)]
pub struct LogSpectrum {
    /// ln λ (real part ln|λ|, imaginary part arg λ ∈ (−π, π]), by decreasing ln|λ|.
    pub log_multipliers: Vec<Complex64>,
    /// Period sweeps of orthogonal iteration used.
    pub sweeps: usize,
    /// Sizes of the decoupled clusters, in index order.
    pub clusters: Vec<usize>,
}

/// Householder reflectors of one QR factorisation of an `n × n` matrix, and the sign
/// normalisation `D` (Q = H_0 ⋯ H_(n−2) D).
struct Reflectors {
    n: usize,
    /// Column j: v_j in rows j+1..n (v_jj = 1 implicit).
    v: Vec<f64>,
    tau: Vec<f64>,
    sign: Vec<f64>,
    /// Workspace of [`Self::apply_right`].
    w: Vec<f64>,
}

impl Reflectors {
    fn new(n: usize) -> Self {
        Self {
            n,
            v: vec![0.0; n * n],
            tau: vec![0.0; n],
            sign: vec![1.0; n],
            w: vec![0.0; n],
        }
    }

    /// `m ← m · Q` (column-major `n × n`).
    fn apply_right(&mut self, m: &mut [f64]) {
        let n = self.n;
        let w = &mut self.w;
        for j in 0..n.saturating_sub(1) {
            let tau = self.tau[j];
            if tau == 0.0 {
                continue;
            }
            let v = &self.v[j * n..(j + 1) * n];
            // w = m[:, j..] v  (v_j = 1)
            w.copy_from_slice(&m[j * n..(j + 1) * n]);
            for i in (j + 1)..n {
                let vi = v[i];
                let col = &m[i * n..(i + 1) * n];
                for (wr, c) in w.iter_mut().zip(col) {
                    *wr += c * vi;
                }
            }
            // m[:, j..] -= tau w vᵀ
            for (wr, c) in w.iter().zip(&mut m[j * n..(j + 1) * n]) {
                *c -= tau * wr;
            }
            for i in (j + 1)..n {
                let f = tau * v[i];
                for (wr, c) in w.iter().zip(&mut m[i * n..(i + 1) * n]) {
                    *c -= f * wr;
                }
            }
        }
        for (j, s) in self.sign.iter().enumerate() {
            if *s < 0.0 {
                for c in &mut m[j * n..(j + 1) * n] {
                    *c = -*c;
                }
            }
        }
    }

    /// Factorises `m = Q R` in place: `m` becomes `R` with a positive diagonal (a zero
    /// diagonal entry stays zero), `self` holds Q.
    fn factor(&mut self, m: &mut [f64]) {
        let n = self.n;
        for j in 0..n {
            if j + 1 == n {
                self.tau[j] = 0.0;
            } else {
                let col = &m[j * n..(j + 1) * n];
                let alpha = col[j];
                let tail: f64 = col[j + 1..].iter().map(|x| x * x).sum();
                if tail == 0.0 {
                    self.tau[j] = 0.0;
                } else {
                    let norm = (alpha * alpha + tail).sqrt();
                    let beta = -norm.copysign(alpha);
                    let tau = (beta - alpha) / beta;
                    let scale = 1.0 / (alpha - beta);
                    let v = &mut self.v[j * n..(j + 1) * n];
                    for i in (j + 1)..n {
                        v[i] = m[j * n + i] * scale;
                        m[j * n + i] = 0.0;
                    }
                    m[j * n + j] = beta;
                    self.tau[j] = tau;
                    // Apply H_j = I − τ v vᵀ to columns j+1.. from the left.
                    for c in (j + 1)..n {
                        let colc = &mut m[c * n..(c + 1) * n];
                        let mut s = colc[j];
                        for i in (j + 1)..n {
                            s += v[i] * colc[i];
                        }
                        let f = tau * s;
                        colc[j] -= f;
                        for i in (j + 1)..n {
                            colc[i] -= f * v[i];
                        }
                    }
                }
            }
            // Sign normalisation: row j of R and column j of Q change sign together.
            let s = if m[j * n + j] < 0.0 { -1.0 } else { 1.0 };
            self.sign[j] = s;
            if s < 0.0 {
                for c in j..n {
                    m[c * n + j] = -m[c * n + j];
                }
            }
        }
    }
}

/// The multipliers of the product of `tr`'s factors (module docs).
pub fn log_multipliers(tr: &Transitions, opts: &FloquetOptions) -> Result<LogSpectrum, SimError> {
    iterate(tr, opts, false).map(|r| r.expect("without the determinant rule every result is kept"))
}

/// The multipliers when the factors do not resolve the fastest mode (module docs, "A fast
/// mode by the determinant"): its logarithm is `ln det M` minus the others'. `None` when that
/// mode does not end up alone in the last cluster (the rule does not apply: recompute with
/// factors that resolve it).
pub fn log_multipliers_fast_by_determinant(
    tr: &Transitions,
    opts: &FloquetOptions,
) -> Result<Option<LogSpectrum>, SimError> {
    iterate(tr, opts, true)
}

fn iterate(
    tr: &Transitions,
    opts: &FloquetOptions,
    fast_by_det: bool,
) -> Result<Option<LogSpectrum>, SimError> {
    let n = tr.n;
    let nn = n * n;
    let k_total = tr.intervals;
    // With the determinant rule the last index is the unresolved fast mode: its ℓ comes from
    // ln det M, never from its (rounding-level) diagonal entries.
    let resolved = if fast_by_det && n > 1 { n - 1 } else { n };
    let log_det = tr.log_det_total();
    let mut r_store = vec![0.0; k_total * nn];
    let mut refl = Reflectors::new(n);
    let mut q_start = DMatrix::<f64>::identity(n, n);
    let mut ell = vec![0.0; n];
    for sweep in 1..=opts.max_periods {
        ell.iter_mut().for_each(|l| *l = 0.0);
        for k in 0..k_total {
            let m = &mut r_store[k * nn..(k + 1) * nn];
            let f = tr.factor(k);
            if k == 0 {
                let fm = DMatrix::from_column_slice(n, n, f);
                m.copy_from_slice((fm * &q_start).as_slice());
            } else {
                m.copy_from_slice(f);
                refl.apply_right(m);
            }
            refl.factor(m);
            for (j, l) in ell.iter_mut().enumerate().take(resolved) {
                *l += m[j * n + j].ln();
            }
        }
        if resolved < n {
            ell[n - 1] = log_det - ell[..n - 1].iter().sum::<f64>();
        }
        if ell.iter().any(|l| !l.is_finite()) {
            return Err(SimError::NonFiniteState {
                t_s: tr.step_s * k_total as f64,
            });
        }
        let mut q_end = DMatrix::<f64>::identity(n, n);
        refl.apply_right(q_end.as_mut_slice());
        let w = q_start.transpose() * &q_end;
        let clusters = decoupled_clusters(&w, &ell, resolved);
        let spread = clusters
            .iter()
            .map(|c| {
                let (lo, hi) = c
                    .clone()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), j| {
                        (lo.min(ell[j]), hi.max(ell[j]))
                    });
                hi - lo
            })
            .fold(0.0, f64::max);
        if spread <= MAX_SPREAD {
            if resolved < n && clusters.last().is_none_or(|c| c.len() != 1) {
                return Ok(None);
            }
            let mut logs = Vec::with_capacity(n);
            for c in &clusters {
                if c.start >= resolved {
                    continue;
                }
                if c.len() == 1 {
                    // ln λ = ℓ_j + ln W_jj (W_jj ≈ ±1: a negative real multiplier has arg π).
                    let j = c.start;
                    let lw = Complex64::new(w[(j, j)], 0.0).ln();
                    logs.push(Complex64::new(ell[j] + lw.re, lw.im));
                } else {
                    logs.extend(cluster_log_eigenvalues(&w, &r_store, n, c.clone())?);
                }
            }
            if resolved < n {
                logs.push(fast_log(log_det, &logs));
            }
            logs.sort_by(|a, b| b.re.total_cmp(&a.re).then(b.im.total_cmp(&a.im)));
            return Ok(Some(LogSpectrum {
                log_multipliers: logs,
                sweeps: sweep,
                clusters: clusters.iter().map(|c| c.len()).collect(),
            }));
        }
        if sweep == opts.max_periods {
            return Err(SimError::FloquetNoConvergence {
                stage: "periodic orthogonal iteration",
                iterations: sweep,
                spread,
            });
        }
        q_start = q_end;
    }
    Err(SimError::InvalidArgument {
        what: "max_periods",
        expected: "at least 1",
        found: opts.max_periods.to_string(),
    })
}

/// ln λ of the fast mode from `ln det M = Σ ln λ` and the other multipliers' `others`: a
/// simple real multiplier of a real matrix, so its argument is 0 or π (det M > 0: the sign of
/// the product of the others).
fn fast_log(log_det: f64, others: &[Complex64]) -> Complex64 {
    let re = log_det - others.iter().map(|l| l.re).sum::<f64>();
    let arg: f64 = others.iter().map(|l| l.im).sum();
    let turns = arg / std::f64::consts::TAU;
    let negative = (turns - turns.round()).abs() > 0.25;
    Complex64::new(re, if negative { std::f64::consts::PI } else { 0.0 })
}

/// The finest partition of 0..n into consecutive clusters such that every entry `w[a][c]` below
/// and left of each boundary is at most [`DECOUPLED`], or at most [`DECOUPLED_SEPARATED`] when
/// the two modes it couples are separated by more than [`MAX_SPREAD`] in ln|λ|
/// (`ℓ_c − ℓ_a`); the rows from `resolved` on (the unresolved fast mode of the determinant rule)
/// at most [`DECOUPLED_FAST`].
fn decoupled_clusters(
    w: &DMatrix<f64>,
    ell: &[f64],
    resolved: usize,
) -> Vec<std::ops::Range<usize>> {
    let n = w.nrows();
    let mut out = Vec::new();
    let mut start = 0;
    for b in 1..n {
        // Boundary between b−1 and b: rows b.., columns ..b.
        let coupled = (b..n).any(|a| {
            (0..b).any(|c| {
                let limit = if a >= resolved {
                    DECOUPLED_FAST
                } else if ell[c] - ell[a] > MAX_SPREAD {
                    DECOUPLED_SEPARATED
                } else {
                    DECOUPLED
                };
                w[(a, c)].abs() > limit
            })
        });
        if !coupled {
            out.push(start..b);
            start = b;
        }
    }
    out.push(start..n);
    out
}

/// ln of the eigenvalues of `W_cc · R_K[c,c] ⋯ R_1[c,c]`, the block product scaled by its
/// largest entry after each factor.
fn cluster_log_eigenvalues(
    w: &DMatrix<f64>,
    r_store: &[f64],
    n: usize,
    c: std::ops::Range<usize>,
) -> Result<Vec<Complex64>, SimError> {
    let m = c.len();
    let nn = n * n;
    let mut b = DMatrix::<f64>::identity(m, m);
    let mut blk = DMatrix::<f64>::zeros(m, m);
    let mut log_scale = 0.0;
    for r in r_store.chunks_exact(nn) {
        for jj in 0..m {
            for ii in 0..m {
                blk[(ii, jj)] = r[(c.start + jj) * n + c.start + ii];
            }
        }
        b = &blk * &b;
        let s = b.amax();
        if s > 0.0 && s.is_finite() {
            b /= s;
            log_scale += s.ln();
        }
    }
    let wc = w.view((c.start, c.start), (m, m)).into_owned();
    let mat = wc * b;
    let eig: Vec<Complex64> = if m == 1 {
        vec![Complex64::new(mat[(0, 0)], 0.0)]
    } else {
        let schur = nalgebra::linalg::Schur::try_new(mat, f64::EPSILON, 1000 * m).ok_or(
            SimError::FloquetNoConvergence {
                stage: "real Schur form of a cluster",
                iterations: 1000 * m,
                spread: f64::NAN,
            },
        )?;
        schur.complex_eigenvalues().iter().copied().collect()
    };
    Ok(eig
        .into_iter()
        .map(|nu| {
            let l = nu.ln();
            Complex64::new(l.re + log_scale, l.im)
        })
        .collect())
}
