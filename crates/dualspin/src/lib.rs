//! dualspin: the attitude stability system of a prolate dual-spin satellite in an inclined
//! elliptical orbit (Palapa B2R, a Hughes HS-376, after Muliadi, Jenie & Budiyono).
//!
//! This is the crate to depend on. It re-exports the library crates (each also usable alone),
//! gathers what a first program needs in [`prelude`], and has one error type, [`Error`], into
//! which every library crate's error converts (so `?` works across them).
//!
//! | module | what |
//! |---|---|
//! | [`lti`] | polynomials, transfer functions, state space, time responses, root locus |
//! | [`orbit`] | Keplerian orbits, Kepler's equation, frames |
//! | [`model`] | the satellite: the paper's matrices, the consistent and nonlinear models |
//! | [`design`] | compensators, loops, classical design, the tuner |
//! | [`scenario`] | the validated TOML scenario (the paper's embedded) |
//! | [`sim`] | integrators, closed-loop runs, [`sim::Study`], sweeps |
//! | [`report`] | figures (SVG) and documents |
//!
//! Conventions (docs/physics.md): stability axes Z nadir, Y = +orbit normal (spin axis),
//! X = Y × Z; states x = [p q r φ θ ψ (δΩ)], inputs u = [δe (V), δn (rad/s)]; negative feedback
//! means δe = δe_ref − C(s)·y, and the root-locus parameter of 1 + k·C0(s)·G(s) = 0 is k = K
//! (negative) or −K (positive feedback).
//!
//! # Example: the paper's θ-loop, its closed-loop poles and a 500 s run
//! ```
//! use dualspin::prelude::*;
//!
//! # fn main() -> dualspin::Result<()> {
//! let scenario = Scenario::paper_default();
//! let lp = scenario.loop_named("longitudinal")?;
//! let poles = lp.closed_loop()?.poles()?;
//! assert_eq!(poles.len(), 7);
//! let study = Study::new(&scenario, LoopId::Longitudinal, &Overrides::default())?;
//! let run = study.run(None, &|_| {})?;
//! assert!(!run.diverged());
//! # Ok(())
//! # }
//! ```

pub use audit;
pub use design;
pub use lti;
pub use model;
pub use montecarlo;
pub use orbit;
pub use report;
pub use scenario;
pub use sim;

/// What a first program needs: `use dualspin::prelude::*;`.
///
/// ```
/// use dualspin::prelude::*;
///
/// # fn main() -> dualspin::Result<()> {
/// // The paper's lateral loop: K (s + 4.1)/((s + 25.9)(s + 2.63)) on the roll rate, positive
/// // feedback; its root locus and the closed-loop poles at the paper's gain.
/// let lp = Scenario::paper_default().loop_named("lateral")?;
/// let locus = lp.root_locus(GainSign::Both)?;
/// let poles = locus.closed_loop_poles(lp.root_locus_gain())?;
/// // The unstable real pole the paper's design keeps (docs/physics.md §4): +1.17e-3 1/s.
/// assert!(poles.iter().any(|p| (p.re - 1.1721e-3).abs() < 1e-6 && p.im == 0.0));
/// # Ok(())
/// # }
/// ```
pub mod prelude {
    pub use crate::{Error, Result};
    pub use design::{Compensator, Loop, SensedState};
    pub use lti::rlocus::{GainSign, RootLocus};
    pub use lti::{Complex64, FeedbackSign, Polynomial, StateSpace, TransferFunction};
    pub use model::{ModelId, ReferenceFrame};
    pub use orbit::Orbit;
    pub use scenario::{InputChoice, InputKind, LoopId, ReferenceInput, Scenario};
    pub use sim::{InitialKind, IntegratorKind, Overrides, Span, Study, StudyResult};
    // The complete attitude stability system (docs/attitude-system.md).
    pub use design::system::{DespinDesign, DespinSpec, Requirements, design_despin};
    pub use model::nonlinear::Thrusters;
    pub use scenario::{Fault, OrbitPreset, SystemSpec};
    pub use sim::system::{SystemCase, SystemResult};
    pub use sim::{SystemOverrides, SystemStudy};
}

/// Any dualspin error: one variant per library crate, each converted by `?`. Every message
/// names the field or argument at fault:
///
/// ```
/// use dualspin::prelude::*;
///
/// let bad = Study::new(
///     &Scenario::paper_default(),
///     LoopId::Lateral,
///     &Overrides { e: Some(1.5), ..Overrides::default() },
/// );
/// let err = dualspin::Error::from(bad.unwrap_err());
/// assert_eq!(err.to_string(), "e: expected an eccentricity 0 <= e < 1, found 1.5");
/// ```
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Linear systems.
    #[error(transparent)]
    Lti(#[from] lti::LtiError),
    /// Orbits.
    #[error(transparent)]
    Orbit(#[from] orbit::OrbitError),
    /// The satellite models.
    #[error(transparent)]
    Model(#[from] model::DualspinError),
    /// Design.
    #[error(transparent)]
    Design(#[from] design::DesignError),
    /// Scenarios.
    #[error(transparent)]
    Scenario(#[from] scenario::ScenarioError),
    /// Simulation.
    #[error(transparent)]
    Sim(#[from] sim::SimError),
    /// Figures and documents.
    #[error(transparent)]
    Report(#[from] report::ReportError),
    /// Monte Carlo campaigns.
    #[error(transparent)]
    MonteCarlo(#[from] montecarlo::MonteCarloError),
}

/// `Result` with [`Error`].
pub type Result<T> = std::result::Result<T, Error>;
