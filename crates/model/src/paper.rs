//! The paper's printed matrices, verbatim (Muliadi–Jenie–Budiyono, Section 5, Eq. 2, 3, 6).
//!
//! States [p q r φ_S θ_S ψ_S] (rad/s, rad), inputs [δe (V), δn (rad/s)], outputs all six states
//! (C = I₆, D = 0). Axes: Z_S nadir, Y_S = +orbit normal (spin/pitch axis), X_S = Y_S × Z_S.
//!
//! * Eq. 2: A without gravity gradient (A14 = A25 = A35 = 0).
//! * Eq. 6: A with gravity gradient (A14 = −6.1872e−7, A25 = 7.2937e−7, A35 = −1.3422e−7).
//! * Eq. 3: B, shared by both (B21 = −5.1218e−4, B31 = 1.7735e−5, B52 = 1).
//!
//! The general A of Eq. 1 has δn in rows 4 and 6 (A46 = δn, A64 = −δn). The printed numeric
//! matrices are at the nominal δn = 0, where those entries vanish; use
//! [`PaperElements::a_matrix`] with δn ≠ 0 for the time-varying form.
//! The printed numbers are reproduced here as printed, including A33 = −1.1912e−6, whose sign
//! contradicts the model's structure (finding F2, [`mod@crate::findings`]).

use crate::DualspinError;
use crate::paper_form::PaperElements;
use lti::StateSpace;

/// The printed elements of Eq. 2 and Eq. 3 (no gravity gradient).
pub const EQ2: PaperElements = PaperElements {
    a13: 3.7113,
    a14: 0.0,
    a21: 0.49773,
    a22: -9.7138e-4,
    a23: -3.4402e-5,
    a25: 0.0,
    a31: -4.0326,
    a32: 3.3636e-5,
    a33: -1.1912e-6,
    a35: 0.0,
    b21: -5.1218e-4,
    b31: 1.7735e-5,
};

/// The printed elements of Eq. 6 and Eq. 3 (with gravity gradient).
pub const EQ6: PaperElements = PaperElements {
    a14: -6.1872e-7,
    a25: 7.2937e-7,
    a35: -1.3422e-7,
    ..EQ2
};

/// The orbit period the paper's simulations use, s (10 orbits = 72 256.7 s, Section 6).
pub const ORBIT_PERIOD_S: f64 = 7225.67;

/// Eq. 2 with Eq. 3 as a state space (C = I₆, D = 0).
pub fn eq2_state_space() -> Result<StateSpace, DualspinError> {
    EQ2.state_space()
}

/// Eq. 6 with Eq. 3 as a state space (C = I₆, D = 0).
pub fn eq6_state_space() -> Result<StateSpace, DualspinError> {
    EQ6.state_space()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn printed_matrices_are_verbatim() {
        let s = eq6_state_space().expect("finite printed numbers");
        let a = s.a();
        // Row by row as printed in Eq. 6 (exact decimal literals, compared exactly).
        let want = [
            [0.0, 0.0, 3.7113, -6.1872e-7, 0.0, 0.0],
            [0.49773, -9.7138e-4, -3.4402e-5, 0.0, 7.2937e-7, 0.0],
            [-4.0326, 3.3636e-5, -1.1912e-6, 0.0, -1.3422e-7, 0.0],
            [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
        ];
        for (i, row) in want.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                assert_eq!(a[(i, j)], *v, "A{}{}", i + 1, j + 1);
            }
        }
        let b = s.b();
        let want_b = [
            [0.0, 0.0],
            [-5.1218e-4, 0.0],
            [1.7735e-5, 0.0],
            [0.0; 2],
            [0.0, 1.0],
            [0.0; 2],
        ];
        for (i, row) in want_b.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                assert_eq!(b[(i, j)], *v, "B{}{}", i + 1, j + 1);
            }
        }
        assert_eq!(s.c(), &nalgebra::DMatrix::<f64>::identity(6, 6));
        assert_eq!(s.n_inputs(), 2);
        let s2 = eq2_state_space().expect("finite");
        assert_eq!(s2.a()[(0, 3)], 0.0);
        assert_eq!(s2.a()[(1, 4)], 0.0);
        assert_eq!(s2.a()[(2, 4)], 0.0);
        assert_eq!(s2.a()[(2, 2)], -1.1912e-6);
    }

    #[test]
    fn delta_n_enters_rows_4_and_6() {
        let a = EQ2.a_matrix(1e-4);
        assert_eq!(a[(3, 5)], 1e-4);
        assert_eq!(a[(5, 3)], -1e-4);
        assert_eq!(EQ2.a_matrix(0.0)[(3, 5)], 0.0);
    }
}
