//! The state a loop senses.

lti::choice! {
    /// A sensed state of the attitude models. Indices follow [`model::states`]
    /// (x = [p q r φ θ ψ (δΩ)]), the same in the paper-form and the consistent model.
    pub enum SensedState("sensed state") {
        /// Roll rate p, rad/s.
        P = "p",
        /// Pitch (spin-axis) rate q, rad/s.
        Q = "q",
        /// Yaw rate r, rad/s.
        R = "r",
        /// Roll angle φ_S, rad.
        Phi = "phi",
        /// Pitch angle θ_S, rad.
        Theta = "theta",
        /// Yaw angle ψ_S, rad.
        Psi = "psi",
    }
}

impl SensedState {
    /// The state index in the models.
    pub fn index(self) -> usize {
        use model::states as s;
        match self {
            SensedState::P => s::P,
            SensedState::Q => s::Q,
            SensedState::R => s::R,
            SensedState::Phi => s::PHI,
            SensedState::Theta => s::THETA,
            SensedState::Psi => s::PSI,
        }
    }

    /// Whether the state is an angle (rad) rather than a rate (rad/s).
    pub fn is_angle(self) -> bool {
        matches!(
            self,
            SensedState::Phi | SensedState::Theta | SensedState::Psi
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_indices_match_the_models() {
        for s in SensedState::ALL {
            assert_eq!(SensedState::parse(s.name()), Some(s));
        }
        assert_eq!(SensedState::Theta.index(), model::states::THETA);
        assert_eq!(SensedState::parse("omega"), None);
    }
}
