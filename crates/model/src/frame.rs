//! Which stability frame S the attitude angles are measured from: one type for the linear
//! time-varying models ([`crate::timevarying`]) and the nonlinear model ([`crate::nonlinear`]).
//!
//! * [`ReferenceFrame::Lvlh`]: the local-horizon frame (docs/physics.md §1: Z_S nadir, Y_S =
//!   +orbit normal, X_S = Y_S × Z_S), turning at ν̇ about +Y_S; the paper's frame.
//! * [`ReferenceFrame::Equatorial`]: spin axis kept parallel to Earth's pole (Y_S = +Z_ECI, Z_S =
//!   nadir projected on the equator), turning at α̇ about +Y_S (docs/physics.md §5).
//!
//! Both coincide for an equatorial orbit (i = 0).

lti::choice! {
    /// Which stability frame the attitude angles are measured from (module docs).
    pub enum ReferenceFrame("frame") {
        /// Orbit-referenced LVLH axes (Y_S = +orbit normal), turning at ν̇ (the paper's frame).
        Lvlh = "lvlh",
        /// Equatorially referenced axes (Y_S = +pole, spin axis parallel to the pole), turning at α̇.
        Equatorial = "equatorial",
    }
}

impl Default for ReferenceFrame {
    /// The paper's frame, LVLH.
    fn default() -> Self {
        ReferenceFrame::Lvlh
    }
}
