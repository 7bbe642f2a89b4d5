//! The audit of Muliadi, Jenie & Budiyono's dual-spin attitude design as typed data: what the
//! report and `dualspin claims` show, computed here and laid out elsewhere.
//!
//! * [`claims`]: every claim of Sections 5–7 ([`Claim`]: stable id, section, claim, the
//!   paper's value, what we measure, how, and a [`Verdict`] with its reason);
//! * [`published`]: Part 2, the findings on the printed model, the loops' signs, every
//!   unstable or marginal mode and the three loops sharing δe;
//! * [`corrected`] and [`flights`]: Part 3, the paper's compensators on the consistent model,
//!   re-tuned, and flown in the paper's orbit on the linear time-varying and nonlinear models;
//! * [`loci`]: the root loci of the paper's figure set (loci, features, closed-loop poles at
//!   the design and best gains, the zero sweep);
//! * [`runs`]: the orbit simulations of Section 6;
//! * [`system`]: Part 4, the attitude stability system: the joint despin design, its loci and
//!   its flights in the three evaluation orbits.
//!
//! Conventions (ARCHITECTURE.md, physics.md §1): stability axes Z nadir, Y orbit normal,
//! states x = [p q r φ θ ψ (δΩ)], input δe (V); a loop `δe = δe_ref ∓ C(s)·y` (negative or
//! positive feedback) sits at `k = ±K` on the locus of `1 + k·C0(s)·G(s) = 0`
//! ([`loci`]); angles are reported in degrees, rates in rad/s, poles in 1/s. Compute takes
//! no axis limits, colours or paths.
//!
//! ```no_run
//! let sc = scenario::Scenario::paper_default();
//! let claims = audit::claims::all_claims(&sc, &audit::AuditOptions { quick: true })?;
//! for c in &claims {
//!     println!("{} {}: {}", c.id, c.verdict_name(), c.claim);
//! }
//! # Ok::<(), audit::AuditError>(())
//! ```

pub mod claim;
pub mod claims;
pub mod corrected;
pub mod error;
pub mod flights;
pub mod floquet;
pub mod fmt;
pub mod loci;
pub mod published;
pub mod responses;
pub mod runs;
pub mod summary;
pub mod system;
pub mod verdict;

pub use claim::Claim;
pub use error::AuditError;
pub use verdict::{Assessment, REPRODUCED_REL, Verdict, compare};

use corrected::CorrectedDesign;
use loci::PaperLoci;
use published::PublishedAudit;
use runs::SimulationRuns;
use scenario::Scenario;
use scenario::analysis::ScenarioAnalysis;

/// How much to compute.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct AuditOptions {
    /// Short simulation runs and a quicker tuner search: the same code paths, a smoke test.
    pub quick: bool,
}

/// The whole audit of a scenario.
#[derive(Debug, Clone)]
pub struct Audit {
    /// Open-loop modes, closed-loop verdicts and findings (`dualspin analyze`).
    pub analysis: ScenarioAnalysis,
    /// The root loci of the paper's figure set.
    pub loci: PaperLoci,
    /// The orbit simulations.
    pub runs: SimulationRuns,
    /// Every claim, C1 first.
    pub claims: Vec<Claim>,
    /// Part 2.
    pub published: PublishedAudit,
    /// Part 3.
    pub corrected: CorrectedDesign,
}

impl Audit {
    /// Computes everything.
    pub fn of(sc: &Scenario, options: &AuditOptions) -> Result<Self, AuditError> {
        let analysis = sc.analyze()?;
        let loci = PaperLoci::of(sc)?;
        let runs = SimulationRuns::of(sc, options)?;
        let mut claims = claims::linear_claims(sc, &analysis, &loci)?;
        claims.extend(claims::simulation_claims(&runs)?);
        let published = PublishedAudit::of(sc, &analysis)?;
        let corrected = CorrectedDesign::of(sc, options)?;
        Ok(Self {
            analysis,
            loci,
            runs,
            claims,
            published,
            corrected,
        })
    }
}
