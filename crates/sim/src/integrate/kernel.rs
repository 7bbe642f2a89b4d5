//! The weighted stage sums of DOP853 and RK4 with the state's dimension and the tableau's
//! weights known at compile time (issue 16).
//!
//! The general engine forms `y = x + h Σ_j a_ij k_j` from weights read at run time
//! ([`super::combine`], [`super::combine_sparse`]): per term a weight (and an index) is loaded,
//! tested for zero and the stage's bounds checked. Here each stage row of DOP853 and RK4 (and
//! DOP853's error sums) is its own function for each dimension 1–16, so the weights are
//! constants, the zero weights are skipped at compile time and the stages are indexed without
//! checks; the dimension is chosen by a `match` at each call site, the row is a constant of the
//! call site. The sums are the same, term for term and in the same order as the general path
//! (accumulated from 0 over the nonzero weights in increasing stage order, then `x + h·acc`), so
//! the results are identical to the bit (`tests::kernel_equals_the_general_sums`).

use super::dop853_coeffs as d8;
use super::tableau::RK4;

/// The sums for one dimension n (1–16), chosen by a `match` on n at each call site: with the
/// stage as a constant of the call site, every site's branch always goes the same way (a table
/// of function pointers indexed by the stage made one indirect call change target at every
/// stage, and measured slower than the run-time weight lists).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Kernel {
    n: usize,
}

macro_rules! by_dim {
    ($n:expr, $f:ident :: <_ $(, $c:tt)*> ($($arg:expr),*)) => {
        match $n {
            1 => $f::<1 $(, $c)*>($($arg),*),
            2 => $f::<2 $(, $c)*>($($arg),*),
            3 => $f::<3 $(, $c)*>($($arg),*),
            4 => $f::<4 $(, $c)*>($($arg),*),
            5 => $f::<5 $(, $c)*>($($arg),*),
            6 => $f::<6 $(, $c)*>($($arg),*),
            7 => $f::<7 $(, $c)*>($($arg),*),
            8 => $f::<8 $(, $c)*>($($arg),*),
            9 => $f::<9 $(, $c)*>($($arg),*),
            10 => $f::<10 $(, $c)*>($($arg),*),
            11 => $f::<11 $(, $c)*>($($arg),*),
            12 => $f::<12 $(, $c)*>($($arg),*),
            13 => $f::<13 $(, $c)*>($($arg),*),
            14 => $f::<14 $(, $c)*>($($arg),*),
            15 => $f::<15 $(, $c)*>($($arg),*),
            16 => $f::<16 $(, $c)*>($($arg),*),
            _ => unreachable!("Kernel::for_dim admits 1..=16"),
        }
    };
}

impl Kernel {
    /// The kernel of dimension `n`, if 1 ≤ n ≤ 16.
    pub(crate) fn for_dim(n: usize) -> Option<Self> {
        (1..=16).contains(&n).then_some(Self { n })
    }

    /// `y = x + h Σ_j a_Ij k_j` for stage row I (I = 12: the solution weights b), with `k` the
    /// stages one after another ([`super::combine`]).
    #[inline(always)]
    pub(crate) fn stage<const I: usize>(&self, y: &mut [f64], x: &[f64], h: f64, k: &[f64]) {
        by_dim!(self.n, stage::<_, I>(y, x, h, k))
    }

    /// RK4's `y = x + h Σ_j a_Ij k_j` for stage row I = 1…3, and I = 4 the weights b.
    #[inline(always)]
    pub(crate) fn rk4<const I: usize>(&self, y: &mut [f64], x: &[f64], h: f64, k: &[f64]) {
        by_dim!(self.n, rk4::<_, I>(y, x, h, k))
    }

    /// `(Σ_i (e5_i/sc_i)², Σ_i (e3_i/sc_i)²)` of DOP853's two error estimates
    /// e5 = Σ_j E5_j k_j and e3 = Σ_j B3_j k_j, with `sc_i = atol + rtol·max(|x_i|, |y_i|)`.
    #[inline(always)]
    pub(crate) fn error(
        &self,
        x: &[f64],
        y: &[f64],
        k: &[f64],
        atol: f64,
        rtol: f64,
    ) -> (f64, f64) {
        by_dim!(self.n, error::<_>(x, y, k, atol, rtol))
    }
}

#[inline(never)]
fn stage<const N: usize, const I: usize>(y: &mut [f64], x: &[f64], h: f64, k: &[f64]) {
    weighted_sum::<N>(y, x, h, d8::A[I], k);
}

#[inline(never)]
fn rk4<const N: usize, const I: usize>(y: &mut [f64], x: &[f64], h: f64, k: &[f64]) {
    weighted_sum::<N>(y, x, h, if I < 4 { RK4.a[I] } else { RK4.b }, k);
}

/// `y = x + h Σ_j a_j k_j`; inlined into callers whose `a` is a constant, so that the zero
/// weights and the loop over the stages vanish at compile time.
#[inline(always)]
fn weighted_sum<const N: usize>(y: &mut [f64], x: &[f64], h: f64, a: &[f64], k: &[f64]) {
    let (k, _) = k.as_chunks::<N>();
    let k = &k[..a.len()];
    let mut acc = [0.0; N];
    for j in 0..a.len() {
        if a[j] != 0.0 {
            for i in 0..N {
                acc[i] += a[j] * k[j][i];
            }
        }
    }
    let x: &[f64; N] = x.try_into().expect("x has the state's dimension");
    let y: &mut [f64; N] = y.try_into().expect("y has the state's dimension");
    for i in 0..N {
        y[i] = x[i] + h * acc[i];
    }
}

#[inline(never)]
fn error<const N: usize>(x: &[f64], y: &[f64], k: &[f64], atol: f64, rtol: f64) -> (f64, f64) {
    let (k, _) = k.as_chunks::<N>();
    let k = &k[..12];
    let (mut a5, mut a3) = ([0.0; N], [0.0; N]);
    // An index loop on purpose: written as a zip over the weight arrays it was not unrolled,
    // and the weights were loaded and tested at run time (callgrind: 62 against 55
    // instructions per right-hand side).
    #[allow(clippy::needless_range_loop)]
    for j in 0..12 {
        let (e5, e3) = (d8::E5[j], d8::B3[j]);
        if e5 != 0.0 {
            for i in 0..N {
                a5[i] += e5 * k[j][i];
            }
        }
        if e3 != 0.0 {
            for i in 0..N {
                a3[i] += e3 * k[j][i];
            }
        }
    }
    let x: &[f64; N] = x.try_into().expect("x has the state's dimension");
    let y: &[f64; N] = y.try_into().expect("y has the state's dimension");
    let (mut s5, mut s3) = (0.0, 0.0);
    for i in 0..N {
        let sc = atol + rtol * x[i].abs().max(y[i].abs());
        s5 += (a5[i] / sc).powi(2);
        s3 += (a3[i] / sc).powi(2);
    }
    (s5, s3)
}

#[cfg(test)]
mod tests {
    use super::super::{combine, combine_sparse, nonzeros};
    use super::*;

    #[test]
    fn kernel_equals_the_general_sums() {
        // Every row and the error sums, every dimension, against the run-time weight lists of
        // the general engine: the same bits (same terms, same order).
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut u = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for n in 1..=16 {
            let kern = Kernel::for_dim(n).expect("1..=16");
            let k: Vec<f64> = (0..16 * n)
                .map(|_| u() * 10f64.powi((u() * 6.0) as i32))
                .collect();
            let x: Vec<f64> = (0..n).map(|_| u()).collect();
            let h = 0.37 * (1.0 + u());
            macro_rules! rows {
                ($($row:literal)*) => {$({
                    let (mut got, mut want) = (vec![0.0; n], vec![0.0; n]);
                    kern.stage::<$row>(&mut got, &x, h, &k);
                    combine_sparse(&mut want, &x, h, &nonzeros(d8::A[$row]), &k);
                    assert_eq!(got, want, "n = {n}, row {}", $row);
                })*};
            }
            rows!(1 2 3 4 5 6 7 8 9 10 11 12);
            macro_rules! rk4_rows {
                ($($row:literal)*) => {$({
                    let (mut got, mut want) = (vec![0.0; n], vec![0.0; n]);
                    kern.rk4::<$row>(&mut got, &x, h, &k);
                    let a = if $row < 4 { RK4.a[$row] } else { RK4.b };
                    combine(&mut want, &x, h, a, &k);
                    assert_eq!(got, want, "RK4, n = {n}, row {}", $row);
                })*};
            }
            rk4_rows!(1 2 3 4);
            let y: Vec<f64> = (0..n).map(|_| u()).collect();
            let (atol, rtol) = (1e-14, 1e-12);
            let zeros = vec![0.0; n];
            let (mut e5, mut e3) = (vec![0.0; n], vec![0.0; n]);
            combine_sparse(&mut e5, &zeros, 1.0, &nonzeros(&d8::E5), &k);
            combine_sparse(&mut e3, &zeros, 1.0, &nonzeros(&d8::B3), &k);
            let (mut s5, mut s3) = (0.0, 0.0);
            for i in 0..n {
                let sc = atol + rtol * x[i].abs().max(y[i].abs());
                s5 += (e5[i] / sc).powi(2);
                s3 += (e3[i] / sc).powi(2);
            }
            assert_eq!(kern.error(&x, &y, &k, atol, rtol), (s5, s3), "n = {n}");
        }
        assert!(Kernel::for_dim(0).is_none() && Kernel::for_dim(17).is_none());
    }
}
