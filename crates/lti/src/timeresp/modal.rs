//! The exact-hold recurrence in a real block-diagonal (modal) basis.
//!
//! With a diagonalisable state matrix, `A = T Λ_R T⁻¹` where `Λ_R` is real block-diagonal: a
//! 1×1 block `λ` per real eigenvalue (column of `T`: its eigenvector `v`) and a 2×2 block
//! `[[σ, ω], [−ω, σ]]` per complex pair `σ ± iω` (columns `Re v`, `Im v` of the eigenvector of
//! `σ + iω`: `A (vr + i vi) = (σ + iω)(vr + i vi)` gives `A [vr vi] = [vr vi] [[σ, ω], [−ω, σ]]`).
//! Then `Φ = e^{Ah} = T e^{Λ_R h} T⁻¹` and in the coordinates `w = T⁻¹ x` the recurrence of
//! [`super::Discretized`] decouples:
//!
//! ```text
//! w_{k+1} = Φ_m w_k + Γ0_m u_k + Γ1_m (u_{k+1} − u_k),
//! Φ_m = T⁻¹ Φ T (block-diagonal),  Γ0_m = T⁻¹ Γ0,  Γ1_m = T⁻¹ Γ1,   x_k = T w_k,
//! ```
//!
//! so a step costs at most 4 multiply–adds per pair and 1 per real mode instead of `n²`, and
//! only the outputs asked for need the `T` rows.
//!
//! `Φ_m` is the exact exponential of each block of `Λ_R` (`e^{λh}`; the 2×2 exponential), so
//! the decay and rotation per step carry no rounding of the basis: over 7.2 million steps an
//! error δ in a block's entries grows to ~7e6 δ, and keeping instead the diagonal blocks of
//! the similarity `T⁻¹ Φ T` (dropping its off-block rounding, 9e-13 on the lateral loop) was
//! measured 2.6e-8 from the dense run over 600 s. `T⁻¹ Φ T` must equal `Φ_m` to
//! [`RESIDUAL_PER_CONDITION`] `κ ε` of its largest entry, with the condition number
//! `κ(T) = ‖T‖₁ ‖T⁻¹‖₁`.
//!
//! **Nearly defective pairs.** Two close real eigenvalues (a double integrator split by
//! rounding: the paper's lateral loop has 0 and −1.2e-13) have nearly parallel eigenvectors, so
//! `κ(T)` is huge (7.8e7 there). Such a pair gets one 2×2 block spanned by an orthonormal
//! basis of its invariant plane instead (inverse subspace iteration shifted to the pair's
//! mean: four solves, each shrinking the other eigenvalues' components by the ratio of the
//! distances, at most [`CLUSTER_ISOLATION`]); `Φ_m` is then a general 2×2 block. The two
//! closest isolated lone real eigenvalues are grouped so while `κ(T)` is too large, at most
//! [`MAX_CLUSTERS`] times.
//!
//! **When it is refused** ([`ModalHold::new`] returns `None`, the caller keeps the dense form):
//! a matrix whose defective part needs a block larger than 2×2 (a triple real eigenvalue, a
//! repeated complex pair) has no well-conditioned basis of 1×1 and 2×2 blocks: `κ(T)` grows
//! without bound as the eigenvectors become parallel. The rounding of one change of basis is
//! about `κ(T) ε` relative to the largest state; [`MAX_CONDITION`] = 1e6 keeps it at ≈ 2e-10,
//! under the 1e-9 agreement the exact runs are tested to (python-control's `forced_response`,
//! `crates/sim/tests/closed_loop_oracle.rs`). The paper's lateral loop, with its near-double
//! zero grouped, has κ₁ = 6.7e5 (as separate eigenvectors 7.8e7); its modal run agrees with
//! the dense one to the figure measured in `crates/sim/tests/closed_loop_modal.rs`.
//!
//! Eigenvectors: inverse iteration on `A − μ I` with `μ` displaced from the eigenvalue by
//! 1e-10 of `max(|λ|, ‖A‖₁)` (four solves in complex arithmetic), columns normalised to unit
//! length (near-optimal for `κ`, van der Sluis 1969).

use super::Discretized;
use crate::{Complex64, LtiError};
use nalgebra::{DMatrix, Matrix2};

/// Largest condition number `κ₁(T)` of the eigenbasis accepted (module docs).
pub const MAX_CONDITION: f64 = 1e6;

/// Solves of the inverse (subspace) iteration: each shrinks the other eigenvalues'
/// components by |λ − μ|/|λ_other − μ|, 1e-4 for the paper lateral loop's closest pair
/// (0.0012 apart, μ displaced by 1e-7), so four reach rounding.
const INVERSE_ITERATIONS: usize = 4;

/// A pair of real eigenvalues is grouped only if its spread is at most this fraction of its
/// distance to the rest of the spectrum (see `merge_closest`).
pub const CLUSTER_ISOLATION: f64 = 1e-3;

/// Most pairs of close real eigenvalues grouped into one 2×2 block (module docs).
pub const MAX_CLUSTERS: usize = 2;

/// `T⁻¹ Φ T` must equal the block-diagonal `Φ_m` to this many times `κ₁(T) ε` (relative to its
/// largest entry): the rounding of the two products is about `κ ε`; an eigenbasis that is not
/// one (a wrong eigenvector, an unconverged plane) leaves an O(1) residual.
pub const RESIDUAL_PER_CONDITION: f64 = 100.0;

/// One diagonal block of the modal form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ModalBlock {
    /// A real mode: `w_j ← a w_j`.
    Real {
        /// Its coordinate index `j`.
        index: usize,
        /// `Φ_m[j, j]`.
        a: f64,
    },
    /// A complex pair: `(w_j, w_{j+1}) ← [[a11, a12], [a21, a22]] (w_j, w_{j+1})`.
    Pair {
        /// The first of its two coordinate indices.
        index: usize,
        /// `Φ_m` restricted to the block, row-major.
        a: [f64; 4],
    },
}

/// The exact-hold recurrence of a [`Discretized`] system in its real modal basis (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct ModalHold {
    t: DMatrix<f64>,
    t_inv: DMatrix<f64>,
    blocks: Vec<ModalBlock>,
    gamma0: DMatrix<f64>,
    gamma1: DMatrix<f64>,
    condition: f64,
    residual: f64,
}

/// An eigenvector of `a` for `lam` by inverse iteration (module docs), unit length; `None` if
/// the shifted matrix is singular to working precision.
pub(crate) fn eigenvector(a: &DMatrix<f64>, lam: Complex64, scale: f64) -> Option<Vec<Complex64>> {
    let n = a.nrows();
    let shift = lam + Complex64::new(1e-10 * scale.max(lam.norm()), 0.0);
    let m = DMatrix::from_fn(n, n, |i, j| {
        let d = if i == j {
            shift
        } else {
            Complex64::new(0.0, 0.0)
        };
        Complex64::new(a[(i, j)], 0.0) - d
    });
    let lu = m.lu();
    let mut v = nalgebra::DVector::from_element(n, Complex64::new(1.0, 0.0));
    for _ in 0..INVERSE_ITERATIONS {
        v = lu.solve(&v)?;
        let norm = v.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
        if !(norm.is_finite() && norm > 0.0) {
            return None;
        }
        v /= Complex64::new(norm, 0.0);
    }
    // The phase that makes Re v ⟂ Im v (vᵀv real: vᵀv = |vr|² − |vi|² + 2i vr·vi), the best
    // conditioned real pair spanning the same plane.
    let vtv: Complex64 = v.iter().map(|z| z * z).sum();
    if vtv.norm() > 0.0 {
        v *= Complex64::from_polar(1.0, -0.5 * vtv.arg());
    }
    Some(v.iter().copied().collect())
}

fn norm1(m: &DMatrix<f64>) -> f64 {
    m.column_iter()
        .map(|c| c.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// A diagonal block of `Λ_R` (the continuous-time modal matrix).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Cont {
    Real(f64),
    Two(Matrix2<f64>),
}

/// Each block's first column in `T` and its block of `Λ_R`.
type Layout = Vec<(usize, Cont)>;

/// A group of eigenvalues that gets one diagonal block.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Group {
    Real(f64),
    Pair(Complex64),
    /// Two close real eigenvalues (a nearly defective pair): their invariant plane.
    Cluster(f64, f64),
}

/// An orthonormal basis of the invariant plane of the real eigenvalues `l1`, `l2` of `a`, by
/// inverse subspace iteration shifted to their mean (module docs).
fn cluster_plane(a: &DMatrix<f64>, l1: f64, l2: f64, scale: f64) -> Option<[Vec<f64>; 2]> {
    let n = a.nrows();
    let mid = 0.5 * (l1 + l2);
    let shift = mid + 1e-10 * scale.max(mid.abs());
    let m = DMatrix::from_fn(n, n, |i, j| a[(i, j)] - if i == j { shift } else { 0.0 });
    let lu = m.lu();
    // Start: (1, …, 1) and an alternating, slowly varying column (independent of the first).
    let mut x = DMatrix::from_fn(n, 2, |i, j| {
        if j == 1 && i % 2 == 1 {
            -1.0 + 0.1 * i as f64
        } else {
            1.0
        }
    });
    for _ in 0..INVERSE_ITERATIONS {
        x = lu.solve(&x)?;
        // Gram–Schmidt, twice for the second column.
        let c0 = x.column(0).normalize();
        let mut c1 = x.column(1).into_owned();
        for _ in 0..2 {
            c1 -= &c0 * c0.dot(&c1);
        }
        let norm = c1.norm();
        if !(norm.is_finite() && norm > 0.0 && c0.iter().all(|v| v.is_finite())) {
            return None;
        }
        x.set_column(0, &c0);
        x.set_column(1, &(c1 / norm));
    }
    Some([
        x.column(0).iter().copied().collect(),
        x.column(1).iter().copied().collect(),
    ])
}

/// The basis `T` of `groups` (columns in group order) and each group's first column and
/// width, or `None` if an eigenvector or plane cannot be computed.
fn basis(a: &DMatrix<f64>, groups: &[Group], scale: f64) -> Option<(DMatrix<f64>, Layout)> {
    let n = a.nrows();
    let mut t = DMatrix::<f64>::zeros(n, n);
    let mut kinds = Vec::with_capacity(groups.len());
    let mut col = 0;
    for g in groups {
        match *g {
            Group::Real(l) => {
                let v = eigenvector(a, Complex64::new(l, 0.0), scale)?;
                let norm = v.iter().map(|z| z.re * z.re).sum::<f64>().sqrt();
                if norm.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) || col >= n {
                    return None;
                }
                for (i, z) in v.iter().enumerate() {
                    t[(i, col)] = z.re / norm;
                }
                kinds.push((col, Cont::Real(l)));
                col += 1;
            }
            Group::Pair(l) => {
                let v = eigenvector(a, l, scale)?;
                let (nr, ni) = v
                    .iter()
                    .fold((0.0, 0.0), |(r, i), z| (r + z.re * z.re, i + z.im * z.im));
                let (nr, ni) = (nr.sqrt(), ni.sqrt());
                if !(nr > 0.0 && ni > 0.0) || col + 1 >= n {
                    return None;
                }
                // Scaling Re v and Im v apart keeps A [vr vi] = [vr vi] B with B a scaled
                // rotation block (similar, not equal, to [[σ, ω], [−ω, σ]]): still 2×2.
                for (i, z) in v.iter().enumerate() {
                    t[(i, col)] = z.re / nr;
                    t[(i, col + 1)] = z.im / ni;
                }
                // A T = T D⁻¹ M D with D = diag(1/nr, 1/ni), M = [[σ, ω], [−ω, σ]].
                let (sg, om) = (l.re, l.im);
                kinds.push((
                    col,
                    Cont::Two(Matrix2::new(sg, om * nr / ni, -om * ni / nr, sg)),
                ));
                col += 2;
            }
            Group::Cluster(l1, l2) => {
                let [c0, c1] = cluster_plane(a, l1, l2, scale)?;
                if col + 1 >= n {
                    return None;
                }
                let q = DMatrix::from_fn(n, 2, |i, j| if j == 0 { c0[i] } else { c1[i] });
                // The plane is invariant (A Q = Q B) and Q orthonormal: B = Qᵀ A Q.
                let b = q.transpose() * a * &q;
                for i in 0..n {
                    t[(i, col)] = c0[i];
                    t[(i, col + 1)] = c1[i];
                }
                kinds.push((
                    col,
                    Cont::Two(Matrix2::new(b[(0, 0)], b[(0, 1)], b[(1, 0)], b[(1, 1)])),
                ));
                col += 2;
            }
        }
    }
    (col == n).then_some((t, kinds))
}

/// Merges the two closest lone real eigenvalues of `groups` (of the spectrum `eig`) into a
/// [`Group::Cluster`], if they are isolated: their distance at most [`CLUSTER_ISOLATION`] of
/// the distance from their mean to every other eigenvalue, so that each step of the inverse
/// subspace iteration gains at least three digits. `false` if no pair qualifies.
fn merge_closest(groups: &mut Vec<Group>, eig: &[Complex64]) -> bool {
    let reals: Vec<(usize, f64)> = groups
        .iter()
        .enumerate()
        .filter_map(|(i, g)| match g {
            Group::Real(l) => Some((i, *l)),
            _ => None,
        })
        .collect();
    let mut best: Option<(usize, usize, f64)> = None;
    for (x, &(i, li)) in reals.iter().enumerate() {
        for &(j, lj) in &reals[x + 1..] {
            let d = (li - lj).abs();
            let mid = Complex64::new(0.5 * (li + lj), 0.0);
            let others = eig
                .iter()
                .filter(|l| **l != Complex64::new(li, 0.0) && **l != Complex64::new(lj, 0.0))
                .map(|l| (l - mid).norm())
                .fold(f64::INFINITY, f64::min);
            if d <= CLUSTER_ISOLATION * others && best.is_none_or(|(_, _, bd)| d < bd) {
                best = Some((i, j, d));
            }
        }
    }
    let Some((i, j, _)) = best else {
        return false;
    };
    let (Group::Real(li), Group::Real(lj)) = (groups[i], groups[j]) else {
        unreachable!("both are lone real eigenvalues")
    };
    groups[i] = Group::Cluster(li, lj);
    groups.remove(j);
    true
}

impl ModalHold {
    /// The modal form of `d` (module docs), or `None` when `A` has no well-conditioned real
    /// block-diagonal basis with blocks of at most 2×2 (`κ₁(T)` above [`MAX_CONDITION`] after
    /// grouping up to [`MAX_CLUSTERS`] pairs of close real eigenvalues, or a residual above
    /// [`RESIDUAL_PER_CONDITION`] `κ ε`): the caller then keeps the dense recurrence.
    pub fn new(d: &Discretized) -> Result<Option<Self>, LtiError> {
        let a = d.a();
        let n = a.nrows();
        let eig = crate::linalg::eigenvalues(a)?;
        let scale = norm1(a);
        let mut groups: Vec<Group> = eig
            .iter()
            .filter(|l| l.im >= 0.0)
            .map(|l| {
                if l.im == 0.0 {
                    Group::Real(l.re)
                } else {
                    Group::Pair(*l)
                }
            })
            .collect();
        let mut merges = 0;
        let (t, t_inv, kinds, condition) = loop {
            let found = basis(a, &groups, scale).and_then(|(t, kinds)| {
                let t_inv = t.clone().try_inverse()?;
                let condition = norm1(&t) * norm1(&t_inv);
                Some((t, t_inv, kinds, condition))
            });
            match found {
                Some(f) if f.3.is_finite() && f.3 <= MAX_CONDITION => break f,
                _ if merges < MAX_CLUSTERS && merge_closest(&mut groups, &eig) => merges += 1,
                _ => return Ok(None),
            }
        };
        // Φ_m from the blocks of Λ_R (exact exponentials of 1×1 and 2×2 blocks, so that the
        // recurrence's decay and rotation per step do not carry the basis's rounding), then
        // checked against the similarity of the dense Φ.
        let h = d.step_s();
        let mut phi_m = DMatrix::zeros(n, n);
        let mut blocks = Vec::with_capacity(kinds.len());
        for &(j, c) in &kinds {
            match c {
                Cont::Real(l) => {
                    let a = (l * h).exp();
                    phi_m[(j, j)] = a;
                    blocks.push(ModalBlock::Real { index: j, a });
                }
                Cont::Two(b) => {
                    let e = (b * h).exp();
                    phi_m.view_mut((j, j), (2, 2)).copy_from(&e);
                    blocks.push(ModalBlock::Pair {
                        index: j,
                        a: [e[(0, 0)], e[(0, 1)], e[(1, 0)], e[(1, 1)]],
                    });
                }
            }
        }
        let similar = &t_inv * d.phi() * &t;
        let biggest = phi_m.amax();
        let residual = if biggest > 0.0 {
            (&similar - &phi_m).amax() / biggest
        } else {
            0.0
        };
        let allowed = RESIDUAL_PER_CONDITION * condition * f64::EPSILON;
        if residual.is_nan() || residual > allowed {
            return Ok(None);
        }
        Ok(Some(Self {
            gamma0: &t_inv * d.gamma0(),
            gamma1: &t_inv * d.gamma1(),
            t,
            t_inv,
            blocks,
            condition,
            residual,
        }))
    }

    /// How fast the modal recurrence drifts from the dense one: both run `steps` steps twice,
    /// homogeneous from the state `T·(1, …, 1)` (every mode excited) and forced by a held unit
    /// input on every input channel from zero, and the largest difference relative to the
    /// largest state is divided by `steps`. The drift of a run of `N` steps is about `N` times
    /// this (the rounding of a block's decay and rotation accumulates linearly), which is how
    /// a caller decides whether the modal path may run it.
    pub fn drift_per_step(&self, d: &Discretized, steps: usize) -> f64 {
        let n = self.t.nrows();
        let m = self.gamma0.ncols();
        let ones_u = nalgebra::DVector::from_element(m, 1.0);
        let mut worst = 0.0f64;
        for forced in [false, true] {
            let (mut w, gw, gz) = if forced {
                (
                    nalgebra::DVector::zeros(n),
                    &self.gamma0 * &ones_u,
                    d.gamma0() * &ones_u,
                )
            } else {
                (
                    nalgebra::DVector::from_element(n, 1.0),
                    nalgebra::DVector::zeros(n),
                    nalgebra::DVector::zeros(n),
                )
            };
            let mut z = &self.t * &w;
            let mut next_w = w.clone();
            let (mut diff, mut scale) = (0.0f64, 0.0f64);
            for _ in 0..steps {
                z = d.phi() * &z + &gz;
                for b in &self.blocks {
                    match *b {
                        ModalBlock::Real { index: j, a } => next_w[j] = a * w[j] + gw[j],
                        ModalBlock::Pair { index: j, a } => {
                            next_w[j] = a[0] * w[j] + a[1] * w[j + 1] + gw[j];
                            next_w[j + 1] = a[2] * w[j] + a[3] * w[j + 1] + gw[j + 1];
                        }
                    }
                }
                std::mem::swap(&mut w, &mut next_w);
                let zm = &self.t * &w;
                diff = diff.max((&zm - &z).amax());
                scale = scale.max(z.amax());
            }
            if scale > 0.0 && steps > 0 {
                worst = worst.max(diff / scale / steps as f64);
            }
        }
        worst
    }

    /// The eigenbasis `T` (`x = T w`).
    pub fn t(&self) -> &DMatrix<f64> {
        &self.t
    }
    /// `T⁻¹` (`w = T⁻¹ x`).
    pub fn t_inv(&self) -> &DMatrix<f64> {
        &self.t_inv
    }
    /// The diagonal blocks of `Φ_m`, in coordinate order.
    pub fn blocks(&self) -> &[ModalBlock] {
        &self.blocks
    }
    /// `Γ0_m = T⁻¹ Γ0`.
    pub fn gamma0(&self) -> &DMatrix<f64> {
        &self.gamma0
    }
    /// `Γ1_m = T⁻¹ Γ1`.
    pub fn gamma1(&self) -> &DMatrix<f64> {
        &self.gamma1
    }
    /// `κ₁(T) = ‖T‖₁ ‖T⁻¹‖₁`.
    pub fn condition(&self) -> f64 {
        self.condition
    }
    /// `max |T⁻¹ Φ T − Φ_m| / max |Φ_m|`: how far the dense `Φ` seen in the basis is from the
    /// block-diagonal `Φ_m` (rounding of the two products, and the eigenbasis's error).
    pub fn residual(&self) -> f64 {
        self.residual
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::StateSpace;

    fn hold(a: DMatrix<f64>, h: f64) -> Discretized {
        let n = a.nrows();
        let sys = StateSpace::new(
            a,
            DMatrix::from_element(n, 1, 1.0),
            DMatrix::zeros(1, n),
            DMatrix::zeros(1, 1),
        )
        .expect("valid");
        Discretized::new(&sys, h).expect("finite")
    }

    #[test]
    fn modal_recurrence_equals_the_dense_one() {
        // A damped oscillator (−0.3 ± 2i), a real pole −1.5 and an integrator (0): two real
        // modes and one pair.
        let a = DMatrix::from_row_slice(
            4,
            4,
            &[
                -0.3, 2.0, 0.0, 0.0, //
                -2.0, -0.3, 0.5, 0.0, //
                0.0, 0.0, -1.5, 0.0, //
                1.0, 0.0, 0.0, 0.0,
            ],
        );
        let d = hold(a, 0.05);
        let m = ModalHold::new(&d)
            .expect("eigenvalues")
            .expect("diagonalisable");
        assert_eq!(m.blocks().len(), 3);
        // T Φ_m T⁻¹ reproduces Φ: the dropped off-block part is rounding.
        let phi_m = block_matrix(&m, 4);
        let back = m.t() * phi_m * m.t_inv();
        // κ ε bound of the module docs, with κ of this basis (printed by the assert).
        let tol = 10.0 * m.condition() * f64::EPSILON;
        assert!((back - d.phi()).amax() <= tol, "κ = {}", m.condition());
        assert!((m.t() * m.gamma0() - d.gamma0()).amax() <= tol);
    }

    /// The block-diagonal transition matrix Φ_m of `m`'s blocks, `n × n`.
    fn block_matrix(m: &ModalHold, n: usize) -> DMatrix<f64> {
        let mut phi_m = DMatrix::zeros(n, n);
        for b in m.blocks() {
            match *b {
                ModalBlock::Real { index, a } => phi_m[(index, index)] = a,
                ModalBlock::Pair { index: j, a } => {
                    phi_m[(j, j)] = a[0];
                    phi_m[(j, j + 1)] = a[1];
                    phi_m[(j + 1, j)] = a[2];
                    phi_m[(j + 1, j + 1)] = a[3];
                }
            }
        }
        phi_m
    }

    #[test]
    fn a_nearly_defective_pair_gets_one_block() {
        // A Jordan block perturbed by 1e-9 beside a damped mode: eigenvectors 1e-9 apart in
        // angle (κ ≈ 1e9 as eigenvectors), so the pair shares one 2×2 block.
        let a = DMatrix::from_row_slice(
            3,
            3,
            &[-1.0, 1.0, 0.3, 0.0, -1.0 - 1e-9, 0.0, 0.0, 0.0, -4.0],
        );
        let d = hold(a, 0.01);
        let m = ModalHold::new(&d)
            .expect("eigenvalues")
            .expect("one cluster");
        assert_eq!(m.blocks().len(), 2);
        assert!(m.condition() <= MAX_CONDITION);
        let phi_m = block_matrix(&m, 3);
        let back = m.t() * phi_m * m.t_inv();
        assert!((back - d.phi()).amax() <= 10.0 * m.condition() * f64::EPSILON);
    }

    #[test]
    fn a_defective_triple_is_refused() {
        // A 3×3 Jordan block (triple eigenvalue −0.5, one eigenvector): no basis of 1×1 and
        // 2×2 blocks.
        let a = DMatrix::from_row_slice(3, 3, &[-0.5, 1.0, 0.0, 0.0, -0.5, 1.0, 0.0, 0.0, -0.5]);
        assert!(
            ModalHold::new(&hold(a, 0.01))
                .expect("eigenvalues")
                .is_none()
        );
    }
}
