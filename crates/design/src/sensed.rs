//! The state a loop senses.

use serde::Serialize;

/// A sensed state of the attitude models. Indices follow [`model::states`]
/// (x = [p q r φ θ ψ (δΩ)]), the same in the paper-form and the consistent model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum SensedState {
    /// Roll rate p, rad/s.
    P,
    /// Pitch (spin-axis) rate q, rad/s.
    Q,
    /// Yaw rate r, rad/s.
    R,
    /// Roll angle φ_S, rad.
    Phi,
    /// Pitch angle θ_S, rad.
    Theta,
    /// Yaw angle ψ_S, rad.
    Psi,
}

impl SensedState {
    /// All sensed states in index order.
    pub const ALL: [SensedState; 6] = [
        SensedState::P,
        SensedState::Q,
        SensedState::R,
        SensedState::Phi,
        SensedState::Theta,
        SensedState::Psi,
    ];
    /// Names accepted in scenario files and on the command line.
    pub const NAMES: [&'static str; 6] = ["p", "q", "r", "phi", "theta", "psi"];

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

    /// The name used in files and JSON.
    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }

    /// Parses a name; `None` if unknown.
    pub fn parse(s: &str) -> Option<Self> {
        Self::NAMES
            .iter()
            .position(|n| *n == s)
            .map(|i| Self::ALL[i])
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
