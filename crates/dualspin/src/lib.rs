//! dualspin: the attitude stability system of a prolate dual-spin satellite in an inclined
//! elliptical orbit (Palapa B2R, after Muliadi, Jenie & Budiyono).
//!
//! This is the crate to depend on: it re-exports the library crates and gathers what a first
//! program needs in [`prelude`].

pub use audit;
pub use design;
pub use lti;
pub use model;
pub use orbit;
pub use report;
pub use scenario;
pub use sim;
