//! State-space interconnections: series, parallel, feedback, and feedback of one channel.
//!
//! Conventions (state order is always: first system's states, then the second's):
//! - `series(G1, G2)`: `u -> G1 -> G2 -> y`, i.e. `y = G2 G1 u`:
//!   `A = [[A1, 0], [B2 C1, A2]]`, `B = [[B1], [B2 D1]]`, `C = [D2 C1, C2]`, `D = D2 D1`.
//! - `parallel(G1, G2)`: `y = (G1 + G2) u`, block-diagonal `A`, stacked `B`, `C = [C1, C2]`,
//!   `D = D1 + D2`.
//! - `feedback(G, K, sign)`: forward path `G` (m inputs, p outputs), feedback path `K`
//!   (p inputs, m outputs), `u = r + sign.factor() K y`; negative feedback is `u = r - K y`,
//!   transfer `(I + G K)^-1 G`. With `s = sign.factor()` and `E = (I - s D1 D2)^-1` (the loop
//!   must be well posed: `E` exists) the closed loop has inputs `r`, outputs `y` and
//!   `y = E (C1 x1 + s D1 C2 x2 + D1 r)`, `u = r + s (C2 x2 + D2 y)`,
//!   `x1' = A1 x1 + B1 u`, `x2' = A2 x2 + B2 y`.
//! - `feedback_channel(G, K, input, output, sign)`: a SISO compensator `K` from output `output`
//!   of `G` to its input `input`, `u_input = r_input + sign.factor() K y_output`. The closed
//!   loop keeps all of `G`'s inputs (the others pass through unchanged) and all its outputs.
//!   This is the dualspin loop: plant with inputs (δe, δn), all states measured, compensator
//!   from θ to δe, δn still an input.

use crate::{FeedbackSign, LtiError, StateSpace, TransferFunction};
use nalgebra::DMatrix;

impl StateSpace {
    /// Series connection `u -> self -> next -> y` (`y = next · self · u`).
    pub fn series(&self, next: &StateSpace) -> Result<StateSpace, LtiError> {
        if next.n_inputs() != self.n_outputs() {
            return Err(LtiError::Dimension {
                what: "series: B of the next system (columns = outputs of the first)",
                expected_rows: next.n_states(),
                expected_cols: self.n_outputs(),
                rows: next.n_states(),
                cols: next.n_inputs(),
            });
        }
        let (n1, n2) = (self.n_states(), next.n_states());
        let mut a = DMatrix::zeros(n1 + n2, n1 + n2);
        a.view_mut((0, 0), (n1, n1)).copy_from(self.a());
        a.view_mut((n1, 0), (n2, n1))
            .copy_from(&(next.b() * self.c()));
        a.view_mut((n1, n1), (n2, n2)).copy_from(next.a());
        let b = stack(self.b(), &(next.b() * self.d()));
        let c = concat(&(next.d() * self.c()), next.c());
        StateSpace::new(a, b, c, next.d() * self.d())
    }

    /// Parallel connection `y = (self + other) u`.
    pub fn parallel(&self, other: &StateSpace) -> Result<StateSpace, LtiError> {
        if other.n_inputs() != self.n_inputs() || other.n_outputs() != self.n_outputs() {
            return Err(LtiError::Dimension {
                what: "parallel: D of the second system",
                expected_rows: self.n_outputs(),
                expected_cols: self.n_inputs(),
                rows: other.n_outputs(),
                cols: other.n_inputs(),
            });
        }
        let a = block_diag(self.a(), other.a());
        let b = stack(self.b(), other.b());
        let c = concat(self.c(), other.c());
        StateSpace::new(a, b, c, self.d() + other.d())
    }

    /// Closed loop with `self` forward and `k` in the feedback path (see the module docs).
    /// Errors: dimension mismatch; [`LtiError::InvalidArgument`] if `I - s D1 D2` is singular
    /// (algebraic loop not well posed).
    pub fn feedback(&self, k: &StateSpace, sign: FeedbackSign) -> Result<StateSpace, LtiError> {
        let (m, p) = (self.n_inputs(), self.n_outputs());
        if k.n_inputs() != p || k.n_outputs() != m {
            return Err(LtiError::Dimension {
                what: "feedback: D of the feedback system",
                expected_rows: m,
                expected_cols: p,
                rows: k.n_outputs(),
                cols: k.n_inputs(),
            });
        }
        let s = sign.factor();
        let (n1, n2) = (self.n_states(), k.n_states());
        let (a1, b1, c1, d1) = (self.a(), self.b(), self.c(), self.d());
        let (a2, b2, c2, d2) = (k.a(), k.b(), k.c(), k.d());
        let e = (DMatrix::identity(p, p) - d1 * d2 * s)
            .try_inverse()
            .ok_or_else(|| LtiError::InvalidArgument {
                what: "feedback: I - sign * D_forward * D_feedback",
                expected: "an invertible matrix (well-posed loop)",
                found: "a singular matrix".to_string(),
            })?;
        // y = Cy1 x1 + Cy2 x2 + Dy r
        let cy1 = &e * c1;
        let cy2 = &e * d1 * c2 * s;
        let dy = &e * d1;
        // u = Cu1 x1 + Cu2 x2 + Du r, with u = r + s (C2 x2 + D2 y)
        let cu1 = d2 * &cy1 * s;
        let cu2 = c2 * s + d2 * &cy2 * s;
        let du = DMatrix::identity(m, m) + d2 * &dy * s;
        let mut a = DMatrix::zeros(n1 + n2, n1 + n2);
        a.view_mut((0, 0), (n1, n1)).copy_from(&(a1 + b1 * &cu1));
        a.view_mut((0, n1), (n1, n2)).copy_from(&(b1 * &cu2));
        a.view_mut((n1, 0), (n2, n1)).copy_from(&(b2 * &cy1));
        a.view_mut((n1, n1), (n2, n2)).copy_from(&(a2 + b2 * &cy2));
        let b = stack(&(b1 * &du), &(b2 * &dy));
        let c = concat(&cy1, &cy2);
        StateSpace::new(a, b, c, dy)
    }

    /// Feedback of one channel through a SISO state-space compensator `k`:
    /// `u_input = r_input + sign.factor() k y_output` (see the module docs). The closed loop has
    /// the same inputs and outputs as `self`, and states `[x_self, x_k]`.
    pub fn feedback_channel(
        &self,
        k: &StateSpace,
        input: usize,
        output: usize,
        sign: FeedbackSign,
    ) -> Result<StateSpace, LtiError> {
        if k.n_inputs() != 1 || k.n_outputs() != 1 {
            return Err(LtiError::Dimension {
                what: "feedback_channel: D of the compensator (must be SISO)",
                expected_rows: 1,
                expected_cols: 1,
                rows: k.n_outputs(),
                cols: k.n_inputs(),
            });
        }
        let (m, p) = (self.n_inputs(), self.n_outputs());
        if input >= m {
            return Err(LtiError::IndexOutOfRange {
                what: "input",
                index: input,
                count: m,
            });
        }
        if output >= p {
            return Err(LtiError::IndexOutOfRange {
                what: "output",
                index: output,
                count: p,
            });
        }
        // Embed K as a p-input, m-output system that reads y_output and drives u_input.
        let mut pick = DMatrix::zeros(1, p);
        pick[(0, output)] = 1.0;
        let mut put = DMatrix::zeros(m, 1);
        put[(input, 0)] = 1.0;
        let full = StateSpace::new(
            k.a().clone(),
            k.b() * &pick,
            &put * k.c(),
            &put * k.d() * &pick,
        )?;
        self.feedback(&full, sign)
    }

    /// [`feedback_channel`](Self::feedback_channel) with a transfer-function compensator,
    /// realised in controllable canonical form ([`StateSpace::from_tf`]; must be proper).
    pub fn feedback_channel_tf(
        &self,
        k: &TransferFunction,
        input: usize,
        output: usize,
        sign: FeedbackSign,
    ) -> Result<StateSpace, LtiError> {
        self.feedback_channel(&StateSpace::from_tf(k)?, input, output, sign)
    }
}

fn stack(top: &DMatrix<f64>, bottom: &DMatrix<f64>) -> DMatrix<f64> {
    let mut out = DMatrix::zeros(top.nrows() + bottom.nrows(), top.ncols());
    out.rows_mut(0, top.nrows()).copy_from(top);
    out.rows_mut(top.nrows(), bottom.nrows()).copy_from(bottom);
    out
}

fn concat(left: &DMatrix<f64>, right: &DMatrix<f64>) -> DMatrix<f64> {
    let mut out = DMatrix::zeros(left.nrows(), left.ncols() + right.ncols());
    out.columns_mut(0, left.ncols()).copy_from(left);
    out.columns_mut(left.ncols(), right.ncols())
        .copy_from(right);
    out
}

fn block_diag(a: &DMatrix<f64>, b: &DMatrix<f64>) -> DMatrix<f64> {
    let (n1, n2) = (a.nrows(), b.nrows());
    let mut out = DMatrix::zeros(n1 + n2, n1 + n2);
    out.view_mut((0, 0), (n1, n1)).copy_from(a);
    out.view_mut((n1, n1), (n2, n2)).copy_from(b);
    out
}
