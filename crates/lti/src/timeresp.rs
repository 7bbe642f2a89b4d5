//! Time responses by exact discretisation.
//!
//! A continuous system `x' = A x + B u`, `y = C x + D u` is stepped on a uniform grid with the
//! exact zero-/first-order-hold recurrence `x_{k+1} = Φ x_k + Γ0 u_k + Γ1 (u_{k+1} − u_k)`
//! ([`Discretized`], derivation in [`discretize`]); there is no truncation error, only the
//! rounding of one matrix exponential; [`modal`] runs the same recurrence in a real
//! block-diagonal eigenbasis when `A` has a well-conditioned one. Responses ([`response`]) stream one sample at a time
//! into a sink closure or collect into a [`Response`]; [`step_info`] computes the usual
//! step-response characteristics.
//!
//! ```
//! use lti::StateSpace;
//! use lti::timeresp::{StepInfoOptions, TimeGrid, step_info, step_response};
//! use nalgebra::DMatrix;
//!
//! // 4/(s² + 1.2 s + 4): ωn = 2 rad/s, ζ = 0.3.
//! let sys = StateSpace::new(
//!     DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -4.0, -1.2]),
//!     DMatrix::from_row_slice(2, 1, &[0.0, 4.0]),
//!     DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
//!     DMatrix::zeros(1, 1),
//! )?;
//! let r = step_response(&sys, 0, &TimeGrid::until(20.0, 0.01)?)?;
//! let info = step_info(&r.t_s, &r.output(0), &StepInfoOptions::default())?;
//! assert!((info.overshoot_pct - 37.2).abs() < 0.1);
//! # Ok::<(), lti::LtiError>(())
//! ```

pub mod decimate;
pub mod discretize;
pub mod modal;
pub mod response;
pub mod stepinfo;

pub use discretize::Discretized;
pub use modal::{ModalBlock, ModalHold};
pub use response::{
    Breakpoint, Response, TimeGrid, doublet_response, doublet_stream, impulse_response,
    impulse_stream, lsim, lsim_stream, step_response, step_stream,
};
pub use stepinfo::{StepInfo, StepInfoOptions, step_info};
