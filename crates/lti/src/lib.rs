//! Domain-independent linear time-invariant systems.
//!
//! Conventions used throughout the crate:
//! - Polynomials store coefficients in **ascending** powers: `c[0] + c[1] s + ... + c[n] s^n`.
//! - Complex numbers are [`num_complex::Complex64`].
//! - Feedback sign is always explicit ([`FeedbackSign`]): for a loop with forward path `G` and
//!   feedback path `H`, negative feedback means `u = r - H y`, closed loop `G / (1 + G H)`.
//! - State-space systems are continuous time `x' = A x + B u`, `y = C x + D u`.

pub mod choice;
pub mod controllability;
pub mod damp;
pub mod error;
pub mod interconnect;
mod linalg;
pub mod margins;
pub mod poly;
pub mod riccati;
pub mod rlocus;
pub mod serde_complex;
pub mod ss;
pub mod tf;
pub mod timeresp;

pub use controllability::{ModeTest, PBH_DEFAULT_TOL};
pub use damp::{Damp, ModeInfo};
pub use error::LtiError;
pub use num_complex::Complex64;
pub use poly::Polynomial;
pub use ss::StateSpace;
pub use tf::{Cancellation, MINREAL_DEFAULT_TOL, TransferFunction};

choice! {
    /// The sign with which a feedback path is summed into the reference.
    pub enum FeedbackSign("feedback sign") {
        /// `u = r - H y`; closed loop `G / (1 + G H)`.
        Negative = "negative",
        /// `u = r + H y`; closed loop `G / (1 - G H)`.
        Positive = "positive",
    }
}

impl FeedbackSign {
    /// `-1.0` for negative feedback, `+1.0` for positive: the factor multiplying `H y`.
    pub fn factor(self) -> f64 {
        match self {
            FeedbackSign::Negative => -1.0,
            FeedbackSign::Positive => 1.0,
        }
    }

    /// The other sign.
    pub fn flipped(self) -> Self {
        match self {
            FeedbackSign::Negative => FeedbackSign::Positive,
            FeedbackSign::Positive => FeedbackSign::Negative,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::FeedbackSign;

    #[test]
    fn feedback_sign_name_is_its_json_name() {
        for s in [FeedbackSign::Negative, FeedbackSign::Positive] {
            let json = serde_json::to_string(&s).expect("a unit variant serialises");
            assert_eq!(json, format!("\"{}\"", s.name()));
        }
    }
}
