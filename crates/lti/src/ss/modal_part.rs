//! The part of a state-space system on a chosen set of its modes (modal truncation).
//!
//! With the real modal basis A = T Λ_R T⁻¹ (columns of T: a real eigenvector per real
//! eigenvalue, Re v and Im v of the eigenvector of σ + iω per complex pair, the vectors of
//! `timeresp::modal`), the coordinates w = T⁻¹ x decouple the modes exactly. Keeping the
//! columns T_k of the chosen modes and the matching rows L_k of T⁻¹ (L_k T_k = I):
//!
//! ```text
//! A_k = L_k A T_k,   B_k = L_k B,   C_k = C T_k,   D_k = D,     x ≈ T_k w_k,  w_k = L_k x
//! ```
//!
//! The subspace spanned by T_k is A-invariant and L_k is its spectral projector, so the kept
//! modes' response to the inputs is that of the full system, and the dropped modes' is left
//! out: this is how a mode the inputs cannot move (an uncontrollable undamped pair, which no
//! Riccati solution can stabilise) is removed before an optimal design.
//!
//! A nearly defective matrix (two eigenvectors nearly parallel) has no well-conditioned modal
//! basis: refused when κ₁(T) = ‖T‖₁‖T⁻¹‖₁ exceeds [`MAX_MODAL_CONDITION`].

use crate::timeresp::modal::eigenvector;
use crate::{Complex64, LtiError, StateSpace};
use nalgebra::DMatrix;

/// Largest condition number of the modal basis accepted: its rounding, κ ε ≈ 2e−8 relative,
/// stays far below any modelling accuracy.
pub const MAX_MODAL_CONDITION: f64 = 1e8;

/// The part of a system on some of its modes (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct ModalPart {
    /// (A_k, B_k, C_k, D) in the kept modal coordinates.
    pub system: StateSpace,
    /// T_k, n × k: x ≈ T_k w.
    pub basis: DMatrix<f64>,
    /// L_k, k × n: w = L_k x.
    pub projector: DMatrix<f64>,
    /// The kept eigenvalues (one per real mode, both of each pair).
    pub kept: Vec<Complex64>,
    /// The dropped eigenvalues.
    pub dropped: Vec<Complex64>,
    /// κ₁(T) of the full modal basis.
    pub condition: f64,
}

fn norm1(m: &DMatrix<f64>) -> f64 {
    m.column_iter()
        .map(|c| c.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

impl StateSpace {
    /// The part of the system on the modes whose eigenvalue satisfies `keep` (asked once per
    /// real eigenvalue and once per complex pair, with its Im > 0 member).
    pub fn modal_part(&self, keep: impl Fn(Complex64) -> bool) -> Result<ModalPart, LtiError> {
        let a = self.a();
        let n = a.nrows();
        let poles = self.poles()?;
        let scale = a.norm().max(f64::MIN_POSITIVE);
        let mut t = DMatrix::zeros(n, n);
        let mut col = 0;
        let mut kept_cols = Vec::new();
        let (mut kept, mut dropped) = (Vec::new(), Vec::new());
        for lam in poles.iter().filter(|l| l.im >= 0.0) {
            let v = eigenvector(a, *lam, scale).ok_or(LtiError::InvalidArgument {
                what: "A",
                expected: "a matrix whose eigenvectors inverse iteration finds",
                found: format!("a singular shift at {lam}"),
            })?;
            let k = keep(*lam);
            let members: Vec<Complex64> = if lam.im > 0.0 {
                vec![*lam, lam.conj()]
            } else {
                vec![*lam]
            };
            if k {
                kept.extend(&members);
            } else {
                dropped.extend(&members);
            }
            let parts: Vec<Vec<f64>> = if lam.im > 0.0 {
                vec![
                    v.iter().map(|z| z.re).collect(),
                    v.iter().map(|z| z.im).collect(),
                ]
            } else {
                vec![v.iter().map(|z| z.re).collect()]
            };
            for p in parts {
                if col >= n {
                    break;
                }
                for (i, x) in p.iter().enumerate() {
                    t[(i, col)] = *x;
                }
                if k {
                    kept_cols.push(col);
                }
                col += 1;
            }
        }
        let t_inv = t.clone().try_inverse().ok_or(LtiError::InvalidArgument {
            what: "A",
            expected: "a diagonalisable matrix (independent eigenvectors)",
            found: "a singular modal basis".into(),
        })?;
        let condition = norm1(&t) * norm1(&t_inv);
        if !(col == n && condition <= MAX_MODAL_CONDITION) {
            return Err(LtiError::InvalidArgument {
                what: "A",
                expected: "a modal basis with condition number at most 1e8",
                found: format!("{condition:e}"),
            });
        }
        let basis = t.select_columns(&kept_cols);
        let projector = t_inv.select_rows(&kept_cols);
        let system = StateSpace::new(
            &projector * a * &basis,
            &projector * self.b(),
            self.c() * &basis,
            self.d().clone(),
        )?;
        Ok(ModalPart {
            system,
            basis,
            projector,
            kept,
            dropped,
            condition,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A block-diagonal system (an oscillator at 2 rad/s with damping 0.1 and a lone real mode
    /// at −3, mixed by a similarity): keeping the pair gives its 2 poles exactly, and the kept
    /// part's transfer function is the full one minus the dropped mode's residue term.
    #[test]
    fn keeps_the_chosen_modes() {
        let blocks =
            DMatrix::from_row_slice(3, 3, &[-0.1, 2.0, 0.0, -2.0, -0.1, 0.0, 0.0, 0.0, -3.0]);
        let s = DMatrix::from_row_slice(3, 3, &[1.0, 0.5, 0.2, 0.0, 1.0, 0.3, 0.4, 0.0, 1.0]);
        let si = s.clone().try_inverse().unwrap();
        let a = &s * blocks * &si;
        let b = &s * DMatrix::from_row_slice(3, 1, &[1.0, 0.0, 2.0]);
        let c = DMatrix::from_row_slice(1, 3, &[1.0, 1.0, 1.0]) * &si;
        let sys = StateSpace::new(a, b, c, DMatrix::zeros(1, 1)).unwrap();
        let part = sys.modal_part(|l| l.im.abs() > 0.0).unwrap();
        assert_eq!(part.system.n_states(), 2);
        let mut p = part.system.poles().unwrap();
        p.sort_by(|x, y| x.im.total_cmp(&y.im));
        // 1e-12: the similarity has κ ≈ 3.
        assert!((p[1] - Complex64::new(-0.1, 2.0)).norm() < 1e-12, "{p:?}");
        assert_eq!(part.dropped.len(), 1);
        // The dropped mode's term in modal coordinates is c_w b_w/(s + 3) = 1·2/(s + 3).
        for w in [0.3, 2.0, 7.0] {
            let full = sys.freq_response(w).unwrap()[(0, 0)];
            let kept = part.system.freq_response(w).unwrap()[(0, 0)];
            let dropped = Complex64::new(2.0, 0.0) / Complex64::new(3.0, w);
            assert!((full - kept - dropped).norm() < 1e-12, "{w}");
        }
    }
}
