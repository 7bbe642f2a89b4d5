//! Keplerian orbits: elements, Kepler's equation, propagation, frames.
//!
//! # Units
//! km, s and rad everywhere; μ in km³/s² (Earth default [`EARTH_MU_KM3_S2`] =
//! 398600.4418). Names carry units (`a_km`, `period_s`, `nu_dot_rad_s`).
//!
//! # Frames
//! * **ECI** (I): Earth-centred inertial, X to the vernal equinox, Z to the north pole
//!   (Vallado §3.3 "GCRF/IJK"). Positions and velocities are given in ECI.
//! * **Perifocal** (PQW): P toward perigee, Q 90° ahead in the orbit plane, W = P × Q along
//!   the orbit normal r × v (Vallado §2.6; Curtis §4.5). ECI from perifocal is the 3-1-3
//!   rotation `C = R3(-Ω) R1(-i) R3(-ω)` ([`Orbit::eci_from_perifocal`]), with
//!   `R1`, `R3` the frame rotations of Vallado eq. 3-15.
//! * **LVLH stability frame** (S, docs/physics.md §1): Z_S to nadir, Y_S = +orbit normal,
//!   X_S = Y_S × Z_S (against the velocity in a circular orbit); it turns at ν̇ about +Y_S
//!   ([`OrbitState::eci_from_lvlh`]). Note this is *not* the Vallado RSW/Curtis LVLH
//!   ordering.
//! * **Equatorial stability frame** (docs/physics.md §5, spin axis kept parallel to the pole):
//!   Y_S = +Z_ECI, Z_S = nadir projected on the equator; it turns at
//!   α̇ = sqrt(μp) cos i/(R² cos²β) about +Y_S ([`OrbitState::eci_from_equatorial_stability`]).
//!
//! # Model
//! Two-body point-mass gravity, no perturbations: the elements are constant and the only
//! time dependence is the mean anomaly `M(t) = M0 + n0 t`. Formulas with sources are in
//! [`kepler`], [`elements`] and [`state`].
//!
//! # Use
//! ```
//! use orbit::{Orbit, Propagator};
//! let orbit = Orbit::paper(0.2, 30f64.to_radians()).unwrap();
//! let n0 = orbit.mean_motion_rad_s();
//! let at_perigee = orbit.state_at(0.0);
//! assert!((at_perigee.nu_dot_rad_s / n0 - 1.531).abs() < 1e-3);
//! let mut prop = Propagator::new(orbit);
//! let rates = prop.rates_at(10.0);
//! assert!(rates.w2_rad2_s2 > 0.0);
//! ```

pub mod elements;
mod error;
pub mod kepler;
pub mod state;

pub use elements::{
    AnomalyAtEpoch, EARTH_EQUATORIAL_RADIUS_KM, EARTH_MU_KM3_S2, Elements, Orbit, OrbitSize,
    PAPER_PERIOD_S,
};
pub use error::OrbitError;
pub use kepler::{
    KeplerSolution, eccentric_from_mean, eccentric_from_true, mean_from_eccentric, mean_from_true,
    solve_kepler, true_from_eccentric, true_from_mean,
};
pub use state::{OrbitRates, OrbitState, Propagator};
