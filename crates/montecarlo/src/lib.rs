//! Dispersion Monte Carlo campaigns of the nonlinear closed loop, on one machine or as a job
//! array.
//!
//! * [`sample`]: case k's deviations from (seed, k) alone (counter-based streams,
//!   [`sim::random`]), and the physical checks; the dispersions themselves are the scenario's
//!   `[montecarlo]` section ([`scenario::montecarlo`]).
//! * [`campaign`]: the validated campaign ([`Campaign`]) and one case run as a nonlinear
//!   [`sim::Study`] with no trajectory kept ([`CaseRecord`]).
//! * [`shard`]: shard K of M, from `--shard` or the scheduler's environment.
//! * [`execute`]: a shard run into a result directory in resumable chunks.
//! * [`table`]: the case table as Parquet.
//! * [`merge`]: the shards merged, checked complete, and summarised ([`Summary`]).
//! * [`stats`]: the Wilson interval and Spearman's rank correlation.
//!
//! Reproducibility: a case depends on (seed, k), the scenario and the campaign settings only,
//! so any split into shards, any thread count and any order give the same rows, bit for bit, on
//! one build and machine type (the normals use the platform's `ln`, `sqrt` and `cos`).

pub mod campaign;
pub mod error;
pub mod execute;
pub mod merge;
pub mod sample;
pub mod shard;
pub mod stats;
pub mod table;

pub use campaign::{
    Campaign, CampaignSpec, CaseMetrics, CaseRecord, DesignChoice, Draw, MAX_CASES, Status,
    SystemTarget,
};
pub use error::MonteCarloError;
pub use execute::{ShardOutcome, run_shard};
pub use merge::{Summary, merge_dir};
pub use shard::Shard;
