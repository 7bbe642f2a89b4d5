//! Nonlinear closed-loop simulation of the dual-spin satellite and its comparison with the
//! linear runs.
//!
//! * [`controller`]: a [`design::Loop`]'s compensator realised as a state space.
//! * [`orbit_table`]: the orbit at stage times by Hermite interpolation of exact Kepler nodes.
//! * [`plant`]: the nonlinear plant, the analytic orbit and the compensator as one ODE system.
//! * [`report`]: a run measured with the linear runs' metrics (`dualspin simulate --model nonlinear`).
//! * [`run`]: integrator choice and sampled trajectories (kept, or streamed to a sink).
//! * [`sensor`]: the sensor's bias and band-limited noise between the plant and the controller.
//! * [`summary`]: a run's pointing, nutation damping and peak voltage with no trajectory kept
//!   (a Monte Carlo case).
//! * [`compare`]: nutation frequency, decay rate and long-period motion of nonlinear and linear
//!   runs side by side.
//!
//! The plant is [`model::nonlinear::NonlinearModel`] (platform quaternion, platform rate,
//! relative rotor rate; despin motor; full gravity gradient of the Keplerian orbit).

pub mod compare;
pub mod controller;
pub mod orbit_table;
pub mod plant;
pub mod report;
pub mod run;
pub mod sensor;
pub mod summary;

pub use compare::{
    ModelComparison, OscillationFit, OscillationTracker, compare_models, fit_oscillation,
};
pub use controller::RealisedCompensator;
pub use plant::{NonlinearClosedLoop, NonlinearSetup};
pub use run::{
    NonlinearIntegrator, NonlinearRun, NonlinearSample, NonlinearStart, NonlinearTrajectory,
    simulate_nonlinear, simulate_nonlinear_from, simulate_nonlinear_sensed,
    simulate_nonlinear_streaming,
};
pub use sensor::Sensor;
pub use summary::NonlinearSummary;
