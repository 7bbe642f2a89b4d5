//! The nonlinear dual-spin model (docs/physics.md §6): platform attitude quaternion, platform
//! inertial rate and relative rotor rate; coupled platform–rotor equations with the despin
//! motor's electrical model and the full gravity-gradient torque of the Keplerian orbit; Euler
//! angles relative to a chosen stability frame; nutation angle; linearisation; energy-sink
//! analysis.
//!
//! * [`attitude`]: quaternion (scalar first, Hamilton, R(q) = C_IB), DCMs, Euler sequences.
//! * [`motor`]: a split of the identifiable b, k into N, K_V, R_dc, c.
//! * [`frame`]: the stability frame (LVLH or equatorial) and the orbit sample of one time.
//! * [`model`]: the equations of motion and outputs.
//! * [`mod@linearize`]: Ridders finite-difference Jacobian about the circular nominal.
//! * [`energy_sink`]: passive nutation damping against the energy-sink criterion, and DANDE.
//!
//! Time integration, orbit propagation and the closed loop live in the `sim` crate.

pub mod attitude;
pub mod energy_sink;
pub mod frame;
pub mod linearize;
pub mod model;
pub mod motor;
pub mod thrusters;

pub use attitude::EulerSequence;
pub use energy_sink::{EnergySink, EnergySinkMode, closed_loop_energy_sink, passive_energy_sink};
pub use frame::{OrbitSample, ReferenceFrame};
pub use linearize::{Linearization, linearize};
pub use model::{MotorDrive, NONLINEAR_STATES, NonlinearModel, NonlinearOptions, NonlinearState};
pub use motor::split_motor;
pub use thrusters::Thrusters;
