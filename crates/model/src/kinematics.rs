//! Which attitude angles the linear models use, and what that does to the kinematic rows.
//!
//! Axes: S with Z_S nadir, Y_S = +orbit normal, X_S = Y_S × Z_S, rotating at ν̇ about +Y_S;
//! body rate ω = (p, n0 + q, r) (inertial, body axes); δn = n0 − ν̇.
//!
//! To first order in the angles, every parametrisation has C_BS ≈ I − [Θ×] and
//! ω_B/S = ω − C_BS (0, ν̇, 0) ≈ (p − ν̇ψ, q + δn, r + ν̇φ). But ω_B/S has the zeroth-order part
//! θ̇ ≈ δn, so the Euler-rate kinematics add products δn·angle whose coefficients depend on the
//! rotation sequence (derived with sympy in tests/oracles/dualspin_consistent.py):
//! ```text
//! sequence (C_BS)                          φ̇ =           ψ̇ =
//! 3-2-1, R1(φ)R2(θ)R3(ψ)                  p − ν̇ ψ       r + n0 φ
//! 1-2-3, R3(ψ)R2(θ)R1(φ)                  p − n0 ψ      r + ν̇ φ
//! pitch first 2-1-3, R3(ψ)R1(φ)R2(θ)      p − n0 ψ      r + n0 φ
//! linearised DCM, Θ̇ ≈ ω_B/S               p − ν̇ ψ       r + ν̇ φ     (docs/physics.md §5; the
//!                                                                      paper's δn terms, Eq. 1)
//! ```
//! All four agree in a circular orbit (ν̇ = n0) and to first order in δn. The products are second
//! order (δn·angle), but δn is not small in an eccentric orbit (|δn| up to 0.53 n0 at e = 0.2), so
//! a time-varying linear model must use the same angles as the simulation it is compared with.
//! The paper's pair (+δnψ in φ̇, −δnφ in ψ̇) is the linearised-DCM form, which matches **no**
//! Euler sequence (finding F10): the reconstruction note's "the paper's δn parts are exactly those
//! of the correct kinematics" (docs/physics.md §9) holds only for that approximation.

pub use crate::nonlinear::EulerSequence;

/// The attitude angles (φ, θ, ψ) of the body relative to the stability axes: an exact Euler
/// (Tait–Bryan) sequence, the one type the nonlinear model also uses, or the linearised
/// direction-cosine form of the paper's Eq. 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum AttitudeAngles {
    /// An exact sequence ([`EulerSequence`]; the default is 3-2-1, the aerospace standard and
    /// the sequence of the sympy oracle). [`EulerSequence::PitchFirst213`] measures roll and yaw
    /// in the pitched frame, so the kinematics see only the platform's pitch rate n0.
    Euler(EulerSequence),
    /// Linearised direction-cosine form Θ̇ = ω_B/S with C_BS ≈ I − [Θ×] (docs/physics.md §5 and
    /// the paper's Eq. 1 δn terms); not an exact parametrisation.
    LinearizedDcm,
}

impl Default for AttitudeAngles {
    fn default() -> Self {
        AttitudeAngles::Euler(EulerSequence::default())
    }
}

impl From<EulerSequence> for AttitudeAngles {
    fn from(seq: EulerSequence) -> Self {
        AttitudeAngles::Euler(seq)
    }
}

impl AttitudeAngles {
    /// The coefficients (c_φψ, c_ψφ) of the kinematic rows φ̇ = p − c_φψ ψ, ψ̇ = r + c_ψφ φ,
    /// for mean motion `n0_rad_s` and frame rate `nu_dot_rad_s` (module docs table).
    pub fn frame_rate_coefficients(self, n0_rad_s: f64, nu_dot_rad_s: f64) -> (f64, f64) {
        match self {
            AttitudeAngles::Euler(EulerSequence::Euler321) => (nu_dot_rad_s, n0_rad_s),
            AttitudeAngles::Euler(EulerSequence::Euler123) => (n0_rad_s, nu_dot_rad_s),
            AttitudeAngles::Euler(EulerSequence::PitchFirst213) => (n0_rad_s, n0_rad_s),
            AttitudeAngles::LinearizedDcm => (nu_dot_rad_s, nu_dot_rad_s),
        }
    }

    /// All variants, for iteration.
    pub const ALL: [AttitudeAngles; 4] = [
        AttitudeAngles::Euler(EulerSequence::Euler321),
        AttitudeAngles::Euler(EulerSequence::Euler123),
        AttitudeAngles::Euler(EulerSequence::PitchFirst213),
        AttitudeAngles::LinearizedDcm,
    ];

    /// The exact sequence, or `None` for the linearised form.
    pub fn sequence(self) -> Option<EulerSequence> {
        match self {
            AttitudeAngles::Euler(s) => Some(s),
            AttitudeAngles::LinearizedDcm => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn all_agree_in_a_circular_orbit() {
        for a in AttitudeAngles::ALL {
            assert_eq!(a.frame_rate_coefficients(2.0, 2.0), (2.0, 2.0), "{a:?}");
        }
    }
}
