//! The `dualspin report` content: the audit's data ([`audit`]) laid out with the figure
//! builders.

pub mod audit;
pub mod build;
pub mod catalog;
pub mod claims;
pub mod corrected;
pub mod corrected_orbits;
pub mod diagrams;
/// Number formats (the audit's, shared so tables and claims read alike).
pub use ::audit::fmt;
pub mod floquet;
pub mod header;
pub mod locus_view;
pub mod montecarlo;
pub mod responses;
pub mod rlocus_set;
pub mod runs_view;
pub mod simulation;
pub mod summary;
pub mod system;
pub mod system_diagram;
pub mod system_figures;
pub mod tuned;
