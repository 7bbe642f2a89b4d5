//! The audit crate's one error type.

/// Errors from computing the audit of a scenario.
#[derive(Debug, thiserror::Error)]
pub enum AuditError {
    /// A linear-systems computation failed.
    #[error("{what}: {source}")]
    Lti {
        /// What was being computed.
        what: String,
        /// The cause.
        #[source]
        source: lti::LtiError,
    },
    /// A loop or compensator computation failed.
    #[error("{what}: {source}")]
    Design {
        /// What was being computed.
        what: String,
        /// The cause.
        #[source]
        source: design::DesignError,
    },
    /// The scenario could not be built or analysed.
    #[error("scenario: {0}")]
    Scenario(#[from] scenario::ScenarioError),
    /// A satellite-model computation failed.
    #[error("{what}: {source}")]
    Model {
        /// What was being computed.
        what: String,
        /// The cause.
        #[source]
        source: model::DualspinError,
    },
    /// A simulation failed to start (bad settings or model).
    #[error("{what}: {source}")]
    Sim {
        /// Which run.
        what: String,
        /// The cause.
        #[source]
        source: sim::SimError,
    },
    /// An orbit could not be built from the scenario ([`scenario::Scenario::orbit_at`]).
    #[error("{what}: {source}")]
    Orbit {
        /// Which orbit.
        what: String,
        /// The cause.
        #[source]
        source: scenario::ScenarioError,
    },
    /// The scenario asks for something the audit cannot compute.
    #[error("unsupported: {what}")]
    Unsupported {
        /// What.
        what: &'static str,
    },
    /// The scenario lacks a loop the audit needs.
    #[error("the scenario has no {name} loop")]
    MissingLoop {
        /// The loop's name.
        name: String,
    },
    /// A gain whose closed-loop poles were not computed with its locus.
    #[error("closed-loop poles at k = {k} were not computed with the locus")]
    GainNotStudied {
        /// The gain asked for.
        k: f64,
    },
    /// A simulation run the audit needs was not made.
    #[error("{loop_name}: no run at e = {e}, i = {i_deg}° (long {long}, open loop {open_loop})")]
    MissingRun {
        /// The loop's name.
        loop_name: String,
        /// Eccentricity.
        e: f64,
        /// Inclination, deg.
        i_deg: f64,
        /// Whether the long (drift-only) run.
        long: bool,
        /// Whether the open loop (C = 0).
        open_loop: bool,
    },
}

impl AuditError {
    /// An [`AuditError::Lti`] naming what was computed.
    pub fn lti(what: impl Into<String>) -> impl FnOnce(lti::LtiError) -> Self {
        let what = what.into();
        move |source| AuditError::Lti { what, source }
    }

    /// An [`AuditError::Design`] naming what was computed.
    pub fn design(what: impl Into<String>) -> impl FnOnce(design::DesignError) -> Self {
        let what = what.into();
        move |source| AuditError::Design { what, source }
    }

    /// An [`AuditError::Model`] naming what was computed.
    pub fn model(what: impl Into<String>) -> impl FnOnce(model::DualspinError) -> Self {
        let what = what.into();
        move |source| AuditError::Model { what, source }
    }

    /// An [`AuditError::Sim`] naming the run.
    pub fn sim(what: impl Into<String>) -> impl FnOnce(sim::SimError) -> Self {
        let what = what.into();
        move |source| AuditError::Sim { what, source }
    }
}
