//! Integrators, closed-loop simulation, metrics and sweeps.

pub mod closed_loop;
pub mod error;
pub mod floquet;
pub mod input;
pub mod integrate;
pub mod metrics;
pub mod nonlinear;
pub mod output;
pub mod sweep;

pub use error::SimError;
