//! Continuous-time state-space systems `x' = A x + B u`, `y = C x + D u`.
//!
//! Conversions: [`StateSpace::to_tf`] takes one SISO channel to a transfer function in
//! zero-pole-gain form (poles = eigenvalues of `A`, zeros = transmission zeros of the channel,
//! gain = first nonzero Markov parameter); [`StateSpace::from_tf`] builds the controllable
//! canonical realisation. Transmission zeros are in [`zeros`](mod@zeros), interconnections in
//! [`crate::interconnect`], controllability in [`crate::controllability`].

pub mod modal_part;
pub mod zeros;

use crate::{Complex64, LtiError, Polynomial, TransferFunction, linalg};
use nalgebra::DMatrix;

/// A continuous-time state-space system. Invariant: A is n×n, B is n×m, C is p×n, D is p×m.
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    c: DMatrix<f64>,
    d: DMatrix<f64>,
}

impl StateSpace {
    /// Builds a system, checking that the four matrices agree in dimension and are finite.
    pub fn new(
        a: DMatrix<f64>,
        b: DMatrix<f64>,
        c: DMatrix<f64>,
        d: DMatrix<f64>,
    ) -> Result<Self, LtiError> {
        let n = a.nrows();
        check("A", &a, n, n)?;
        check("B", &b, n, b.ncols())?;
        check("C", &c, c.nrows(), n)?;
        check("D", &d, c.nrows(), b.ncols())?;
        for (what, m) in [("A", &a), ("B", &b), ("C", &c), ("D", &d)] {
            if let Some(v) = m.iter().find(|v| !v.is_finite()) {
                return Err(LtiError::NotFinite { what, value: *v });
            }
        }
        Ok(Self { a, b, c, d })
    }

    /// State matrix.
    pub fn a(&self) -> &DMatrix<f64> {
        &self.a
    }
    /// Input matrix.
    pub fn b(&self) -> &DMatrix<f64> {
        &self.b
    }
    /// Output matrix.
    pub fn c(&self) -> &DMatrix<f64> {
        &self.c
    }
    /// Feedthrough matrix.
    pub fn d(&self) -> &DMatrix<f64> {
        &self.d
    }
    /// Number of states.
    pub fn n_states(&self) -> usize {
        self.a.nrows()
    }
    /// Number of inputs.
    pub fn n_inputs(&self) -> usize {
        self.b.ncols()
    }
    /// Number of outputs.
    pub fn n_outputs(&self) -> usize {
        self.c.nrows()
    }

    /// Poles: eigenvalues of `A` (balanced real Schur form), sorted by increasing real part then
    /// imaginary part; conjugate pairs are exactly conjugate.
    pub fn poles(&self) -> Result<Vec<Complex64>, LtiError> {
        linalg::eigenvalues(&self.a)
    }

    /// The rounding floor of [`poles`](Self::poles), 1/s: `n²·ε·‖Â‖_F` of the balanced part of `A`
    /// left after exact isolation (the backward error of the QR algorithm; 0 when every
    /// eigenvalue is isolated exactly). A pole whose real part is within it is on the axis as
    /// far as these matrices can tell.
    pub fn pole_noise_floor(&self) -> f64 {
        linalg::eigenvalue_noise_floor(&self.a)
    }

    /// The transfer matrix `G(s) = C (sI - A)^-1 B + D` at a complex point, by one LU solve
    /// (no transfer-function expansion). [`LtiError::InvalidArgument`] if `sI - A` is exactly
    /// singular in the LU factorisation (e.g. `s = 0` with an integrator state); near a pole the
    /// result is simply large.
    pub fn eval(&self, s: Complex64) -> Result<DMatrix<Complex64>, LtiError> {
        let n = self.n_states();
        let to_c = |m: &DMatrix<f64>| m.map(|v| Complex64::new(v, 0.0));
        let d = to_c(&self.d);
        if n == 0 {
            return Ok(d);
        }
        let si_a = DMatrix::from_diagonal_element(n, n, s) - to_c(&self.a);
        let x = si_a
            .lu()
            .solve(&to_c(&self.b))
            .ok_or_else(|| LtiError::InvalidArgument {
                what: "eval: s",
                expected: "a point that is not a pole",
                found: format!("{s}"),
            })?;
        Ok(to_c(&self.c) * x + d)
    }

    /// Frequency response `G(j w)` at angular frequency `w_rad_s` (see [`Self::eval`]).
    pub fn freq_response(&self, w_rad_s: f64) -> Result<DMatrix<Complex64>, LtiError> {
        self.eval(Complex64::new(0.0, w_rad_s))
    }

    /// The subsystem from the listed inputs to the listed outputs (in the order given; indices
    /// may repeat). The state is unchanged.
    pub fn subsystem(&self, inputs: &[usize], outputs: &[usize]) -> Result<Self, LtiError> {
        check_indices("input", inputs, self.n_inputs())?;
        check_indices("output", outputs, self.n_outputs())?;
        let b = self.b.select_columns(inputs);
        let c = self.c.select_rows(outputs);
        let d = self.d.select_rows(outputs).select_columns(inputs);
        Self::new(self.a.clone(), b, c, d)
    }

    /// The transfer function from input `input` to output `output`.
    ///
    /// Built in zero-pole-gain form, which avoids forming `det(sI - A)` by expansion: poles are
    /// the eigenvalues of `A` (all of them, so uncontrollable or unobservable modes of the
    /// channel appear as cancelling pole-zero pairs; use [`TransferFunction::minreal`]), zeros
    /// are the channel's transmission zeros ([`zeros`](mod@zeros)), and the gain is the first
    /// Markov parameter that can be nonzero, `C A^(r-1) B` with `r = n - (number of zeros)` the
    /// relative degree (`D` when `r = 0`). A channel that is identically zero gives `0 / det(sI-A)`.
    pub fn to_tf(&self, input: usize, output: usize) -> Result<TransferFunction, LtiError> {
        let sub = self.subsystem(&[input], &[output])?;
        let den = Polynomial::from_roots(&sub.poles()?);
        let zeros = match sub.zeros() {
            Ok(z) => z,
            Err(LtiError::SingularPencil) => {
                return TransferFunction::new(Polynomial::zero(), den);
            }
            Err(e) => return Err(e),
        };
        let n = sub.n_states();
        let relative_degree = n - zeros.len().min(n);
        let gain = if relative_degree == 0 {
            sub.d[(0, 0)]
        } else {
            let mut v = sub.b.clone();
            for _ in 1..relative_degree {
                v = &sub.a * v;
            }
            (&sub.c * v)[(0, 0)]
        };
        TransferFunction::new(Polynomial::from_roots(&zeros).scale(gain), den)
    }

    /// Controllable canonical realisation of a proper transfer function
    /// `(b_n s^n + ... + b_0) / (s^n + a_(n-1) s^(n-1) + ... + a_0)` (denominator made monic):
    /// `A` has first row `[-a_(n-1), ..., -a_0]` and ones on the subdiagonal, `B = e_1`,
    /// `C = [beta_(n-1), ..., beta_0]` with `beta = num - D den`, `D = b_n`. This is the form
    /// of MATLAB's and scipy's `tf2ss`. Improper input is [`LtiError::NotProper`]; a constant
    /// gives a static system with zero states.
    pub fn from_tf(tf: &TransferFunction) -> Result<Self, LtiError> {
        if !tf.is_proper() {
            return Err(tf.not_proper());
        }
        let tf = tf.normalized();
        let n = tf.den().degree();
        let d = if tf.num().degree() == n {
            tf.num().coeff(n)
        } else {
            0.0
        };
        let beta = tf.num() - tf.den().scale(d);
        let mut a = DMatrix::zeros(n, n);
        let mut b = DMatrix::zeros(n, 1);
        let mut c = DMatrix::zeros(1, n);
        for j in 0..n {
            // State x_(j+1) carries s^(n-1-j): first row holds -a_(n-1-j), C holds beta_(n-1-j).
            a[(0, j)] = -tf.den().coeff(n - 1 - j);
            c[(0, j)] = beta.coeff(n - 1 - j);
            if j + 1 < n {
                a[(j + 1, j)] = 1.0;
            }
        }
        if n > 0 {
            b[(0, 0)] = 1.0;
        }
        Self::new(a, b, c, DMatrix::from_element(1, 1, d))
    }
}

fn check_indices(what: &'static str, idx: &[usize], count: usize) -> Result<(), LtiError> {
    match idx.iter().find(|&&i| i >= count) {
        Some(&index) => Err(LtiError::IndexOutOfRange { what, index, count }),
        None => Ok(()),
    }
}

fn check(what: &'static str, m: &DMatrix<f64>, rows: usize, cols: usize) -> Result<(), LtiError> {
    if m.nrows() != rows || m.ncols() != cols {
        return Err(LtiError::Dimension {
            what,
            expected_rows: rows,
            expected_cols: cols,
            rows: m.nrows(),
            cols: m.ncols(),
        });
    }
    Ok(())
}
