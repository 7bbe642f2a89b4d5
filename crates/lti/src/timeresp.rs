//! Time responses by exact discretisation.
//!
//! A continuous system `x' = A x + B u`, `y = C x + D u` is stepped on a uniform grid with the
//! exact zero-/first-order-hold recurrence `x_{k+1} = Φ x_k + Γ0 u_k + Γ1 (u_{k+1} − u_k)`
//! ([`Discretized`], derivation in [`discretize`]); there is no truncation error, only the
//! rounding of one matrix exponential. Responses ([`response`]) stream one sample at a time
//! into a sink closure or collect into a [`Response`]; [`step_info`] computes the usual
//! step-response characteristics.

pub mod discretize;
pub mod response;
pub mod stepinfo;

pub use discretize::Discretized;
pub use response::{
    Breakpoint, Response, TimeGrid, doublet_response, doublet_stream, impulse_response,
    impulse_stream, lsim, lsim_stream, step_response, step_stream,
};
pub use stepinfo::{StepInfo, StepInfoOptions, step_info};
