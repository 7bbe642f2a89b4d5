//! Compensators, feedback loops, root-locus design and automatic tuning.
//!
//! Loop convention (used everywhere in dualspin): a loop senses one state `y` of a plant with
//! inputs `[δe, δn]` and feeds it back into the armature voltage through a compensator
//! `C(s) = K·C0(s)`:
//! ```text
//! negative feedback:  δe = δe_ref − C(s)·y        positive feedback:  δe = δe_ref + C(s)·y
//! ```
//! The root-locus parameter of `1 + k·C0(s)·G(s) = 0` (G = y/δe) is therefore `k = K` for negative
//! and `k = −K` for positive feedback ([`Loop::root_locus_gain`]).

pub mod analysis;
pub mod compensator;
pub mod error;
pub mod evaluation;
pub mod gain_query;
pub mod loops;
pub mod lqg;
pub mod paper_designs;
pub mod sensed;
pub mod sweep;
pub mod system;
pub mod tune;

pub use compensator::Compensator;
pub use error::DesignError;
pub use evaluation::{Evaluation, EvaluationOptions, Requirements};
pub use gain_query::{GainAnswer, GainQuery};
pub use loops::Loop;
pub use sensed::SensedState;
