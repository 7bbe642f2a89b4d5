//! Eigenvalues of the fixed-size model matrices, sorted for comparison and printing.
//!
//! Continuous time: Re λ < 0 is a decaying mode; for these models Im λ ≈ 3.87 rad/s is the
//! body-frame nutation, Im λ ≈ n0 the orbital roll–yaw mode.

use lti::Complex64;
use nalgebra::{DMatrix, SMatrix};

/// Eigenvalues of a square matrix (nalgebra's real Schur form), sorted by real part, then by
/// imaginary part.
pub fn eigenvalues<const N: usize>(a: &SMatrix<f64, N, N>) -> Vec<Complex64> {
    let d = DMatrix::from_column_slice(N, N, a.as_slice());
    let mut ev: Vec<Complex64> = d.complex_eigenvalues().iter().copied().collect();
    ev.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
    ev
}

/// The eigenvalue with the largest real part.
pub fn most_unstable<const N: usize>(a: &SMatrix<f64, N, N>) -> Complex64 {
    let ev = eigenvalues(a);
    *ev.last()
        .expect("an N×N matrix with N ≥ 1 has N eigenvalues")
}

/// The eigenvalue with the largest imaginary part (for these models: the nutation mode).
pub fn highest_frequency<const N: usize>(a: &SMatrix<f64, N, N>) -> Complex64 {
    eigenvalues(a)
        .into_iter()
        .max_by(|x, y| x.im.total_cmp(&y.im))
        .expect("an N×N matrix with N ≥ 1 has N eigenvalues")
}
