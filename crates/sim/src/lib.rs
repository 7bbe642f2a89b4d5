//! Integrators, closed-loop simulation, metrics and sweeps.

pub mod error;
pub mod integrate;

pub use error::SimError;
