//! A loop's compensator realised as a state space for the nonlinear closed loop.
//!
//! The compensator C(s) = K·∏(s − z)/∏(s − p) of a [`design::Loop`] is realised in controllable
//! canonical form ([`lti::StateSpace::from_tf`]): ẋ_C = A_C x_C + B_C y, u_C = C_C x_C + D_C y,
//! with y the sensed state. The armature-voltage deviation is
//! ```text
//! δe = δe_ref + σ u_C,    σ = −1 (negative feedback) or +1 (positive)   (design crate docs)
//! ```
//! The matrices are copied into flat arrays so that the hot path does not allocate, and σ is
//! folded into the output row once: σ (C_C x_C + D_C y) = (σ C_C) x_C + (σ D_C) y exactly, since
//! σ = ±1 and rounding is symmetric in sign (one multiplication less on the right-hand side's
//! critical path).

use crate::SimError;
use design::{Loop, SensedState};
use lti::{StateSpace, TransferFunction};

/// Largest compensator order supported (the paper's designs have at most 2 poles; 8 leaves room
/// for any lead–lag design).
pub const MAX_COMPENSATOR_ORDER: usize = 8;

/// A realised compensator with its sensed state and feedback sign.
#[derive(Debug, Clone, PartialEq)]
pub struct RealisedCompensator {
    n: usize,
    a: [[f64; MAX_COMPENSATOR_ORDER]; MAX_COMPENSATOR_ORDER],
    b: [f64; MAX_COMPENSATOR_ORDER],
    /// σ C_C.
    c: [f64; MAX_COMPENSATOR_ORDER],
    /// σ D_C.
    d: f64,
    sensed: SensedState,
}

impl RealisedCompensator {
    /// Realises `lp`'s compensator. Errors if its order exceeds [`MAX_COMPENSATOR_ORDER`].
    pub fn new(lp: &Loop) -> Result<Self, SimError> {
        let comp = lp.compensator();
        let (num, den) = comp.unit_polynomials();
        let tf = TransferFunction::new(num.scale(comp.gain()), den)?;
        let ss = StateSpace::from_tf(&tf)?;
        let n = ss.n_states();
        if n > MAX_COMPENSATOR_ORDER {
            return Err(SimError::Dimension {
                what: "compensator order",
                expected: MAX_COMPENSATOR_ORDER,
                found: n,
            });
        }
        let sign = lp.feedback().factor();
        let mut out = Self {
            n,
            a: [[0.0; MAX_COMPENSATOR_ORDER]; MAX_COMPENSATOR_ORDER],
            b: [0.0; MAX_COMPENSATOR_ORDER],
            c: [0.0; MAX_COMPENSATOR_ORDER],
            d: sign * ss.d()[(0, 0)],
            sensed: lp.sensed(),
        };
        for i in 0..n {
            for j in 0..n {
                out.a[i][j] = ss.a()[(i, j)];
            }
            out.b[i] = ss.b()[(i, 0)];
            out.c[i] = sign * ss.c()[(0, i)];
        }
        Ok(out)
    }

    /// Number of compensator states.
    pub fn order(&self) -> usize {
        self.n
    }

    /// The sensed state.
    pub fn sensed(&self) -> SensedState {
        self.sensed
    }

    /// σ u_C = σ (C_C x_C + D_C y): the feedback part of δe, V (σ folded in, module docs).
    #[inline]
    pub fn feedback_v(&self, xc: &[f64], y: f64) -> f64 {
        let u: f64 = self.c[..self.n].iter().zip(xc).map(|(c, x)| c * x).sum();
        u + self.d * y
    }

    /// ẋ_C = A_C x_C + B_C y, written into `dxc`.
    #[inline]
    pub fn state_rate(&self, xc: &[f64], y: f64, dxc: &mut [f64]) {
        for ((d, row), b) in dxc.iter_mut().zip(&self.a[..self.n]).zip(&self.b) {
            let ax: f64 = row[..self.n].iter().zip(xc).map(|(a, x)| a * x).sum();
            *d = ax + b * y;
        }
    }
}
