//! Continuous-time state-space systems `x' = A x + B u`, `y = C x + D u`.

use crate::LtiError;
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
