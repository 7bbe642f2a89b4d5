//! The crate's one error type.

/// Errors of the dual-spin satellite crate. Each variant names the offending quantity.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DualspinError {
    /// A parameter that must be finite was NaN or infinite.
    #[error("{what}: expected a finite number, found {value}")]
    NotFinite {
        /// Which parameter (field name, with units).
        what: &'static str,
        /// The value found.
        value: f64,
    },
    /// A parameter that must be strictly positive was zero or negative.
    #[error("{what}: expected a positive value, found {value}")]
    NotPositive {
        /// Which parameter (field name, with units).
        what: &'static str,
        /// The value found.
        value: f64,
    },
    /// A parameter that must be non-negative was negative.
    #[error("{what}: expected a non-negative value, found {value}")]
    Negative {
        /// Which parameter (field name, with units).
        what: &'static str,
        /// The value found.
        value: f64,
    },
    /// The platform's spin-plane inertia determinant Δ = I_Y J_z − I_YZ² is not positive, so the
    /// platform inertia matrix [[I_Y, I_YZ], [I_YZ, J_z]] is not positive definite.
    #[error("Δ = I_Y J_z − I_YZ² must be positive, found {delta_kgm4} kg²m⁴")]
    InertiaNotPositiveDefinite {
        /// The determinant found, kg²·m⁴.
        delta_kgm4: f64,
    },
    /// The vehicle's principal moments of inertia break the triangle inequality (each at most
    /// the sum of the other two): no rigid body has them.
    #[error(
        "the vehicle's principal moments of inertia {moments_kgm2:?} kg·m² (from jx_kgm2, iy_platform_kgm2 + is_rotor_kgm2, jz_kgm2 and iyz_platform_kgm2) break the triangle inequality (each must be at most the sum of the other two): no rigid body has them"
    )]
    NotARigidBody {
        /// The principal moments, ascending, kg·m².
        moments_kgm2: [f64; 3],
    },
    /// A parameter outside the range where the models and their integrators mean something.
    #[error("{what}: expected {expected}, found {value}")]
    OutOfRange {
        /// Which parameter (field name, with units).
        what: &'static str,
        /// The accepted range and why.
        expected: &'static str,
        /// The value found.
        value: f64,
    },
    /// An identification step of [`crate::identify`] divided by a printed number that is zero.
    #[error("identification step `{step}` divides by a zero coefficient")]
    Unidentifiable {
        /// The identification step.
        step: &'static str,
    },
    /// An orbit could not be built.
    #[error(transparent)]
    Orbit(#[from] orbit::OrbitError),
    /// A parameter outside its valid range.
    #[error("{name}: {reason}")]
    InvalidParameter {
        /// Which parameter (field name, with units).
        name: &'static str,
        /// What was expected and found.
        reason: String,
    },
    /// The nonlinear model's angles reached gimbal lock (±90° of the middle angle).
    #[error("gimbal lock of the Euler angles at the linearisation point")]
    GimbalLock,
    /// A linear-systems construction failed.
    #[error(transparent)]
    Lti(#[from] lti::LtiError),
}
