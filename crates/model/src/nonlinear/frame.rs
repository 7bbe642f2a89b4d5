//! The reference (stability) frame S and the orbit quantities the nonlinear model needs at one
//! time.
//!
//! * [`ReferenceFrame::Lvlh`]: the local-horizon frame of docs/physics.md §1 (Z_S nadir,
//!   Y_S = +orbit normal, X_S = Y_S × Z_S), turning at ν̇ about +Y_S
//!   ([`orbit::OrbitState::eci_from_lvlh`]).
//! * [`ReferenceFrame::Equatorial`]: spin axis kept parallel to Earth's pole (Y_S = +Z_ECI, Z_S
//!   = nadir projected on the equator), turning at α̇ about +Y_S
//!   ([`orbit::OrbitState::eci_from_equatorial_stability`], docs/physics.md §5).
//!
//! Both coincide for an equatorial orbit (i = 0).

pub use crate::frame::ReferenceFrame;
use nalgebra::{Matrix3, Vector3};
use orbit::OrbitState;

/// Orbit quantities at one time, in the form the right-hand side uses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitSample {
    /// w2 = μ/R³, rad²/s² (the gravity-gradient scale).
    pub w2_rad2_s2: f64,
    /// Unit position vector R/|R| in ECI.
    pub r_hat_eci: Vector3<f64>,
    /// C_IS: columns X_S, Y_S, Z_S in ECI.
    pub eci_from_stability: Matrix3<f64>,
    /// Rate of S about +Y_S relative to ECI (ν̇ or α̇), rad/s.
    pub frame_rate_rad_s: f64,
}

impl OrbitSample {
    /// The sample of `state` for `frame`.
    pub fn new(state: &OrbitState, frame: ReferenceFrame) -> Self {
        let (eci_from_stability, frame_rate_rad_s) = match frame {
            ReferenceFrame::Lvlh => (state.eci_from_lvlh(), state.nu_dot_rad_s),
            ReferenceFrame::Equatorial => {
                (state.eci_from_equatorial_stability(), state.alpha_dot_rad_s)
            }
        };
        Self {
            w2_rad2_s2: state.w2_rad2_s2,
            r_hat_eci: state.position_eci_km / state.radius_km,
            eci_from_stability,
            frame_rate_rad_s,
        }
    }

    /// The same sample with another frame rate (the δn input of linearisation: ν̇ = n0 − δn).
    pub fn with_frame_rate(&self, frame_rate_rad_s: f64) -> Self {
        Self {
            frame_rate_rad_s,
            ..*self
        }
    }
}
