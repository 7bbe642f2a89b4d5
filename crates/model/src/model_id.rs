//! Which attitude model a computation uses: one name per model, the same in scenario files,
//! on the command line and in every output header.

lti::choice! {
    /// The attitude models (docs/physics.md).
    pub enum ModelId("model") {
        /// The paper's printed Eq. 2 (no gravity gradient), 6 states.
        PaperEq2 = "paper_eq2",
        /// The paper's printed Eq. 6 (with gravity gradient), 6 states (also accepted: `paper`).
        PaperEq6 = "paper_eq6" | "paper",
        /// The physically consistent 7-state model.
        Physical = "physical",
        /// The nonlinear platform–rotor model (quaternion attitude, despin motor, exact gravity
        /// gradient); simulations only, it has no transfer function.
        Nonlinear = "nonlinear",
    }
}

impl ModelId {
    /// The linear models (those with a state space to close a loop around), in report order.
    pub const LINEAR: [ModelId; 3] = [ModelId::PaperEq2, ModelId::PaperEq6, ModelId::Physical];

    /// Whether the model is linear (has a state space).
    pub fn is_linear(self) -> bool {
        self != ModelId::Nonlinear
    }
}
