//! The `dualspin report` content: computed from a scenario, handed to the figure builders.

pub mod audit;
pub mod build;
pub mod catalog;
pub mod claims;
pub mod corrected;
pub mod corrected_orbits;
pub mod diagrams;
pub mod floquet;
pub mod fmt;
pub mod header;
pub mod locus_view;
pub mod responses;
pub mod rlocus_set;
pub mod simulation;
pub mod tuned;
