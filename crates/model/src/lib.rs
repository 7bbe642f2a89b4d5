//! The dual-spin satellite (Palapa B2R, HS-376 class): parameters, the paper's model, consistent
//! linear models, time-varying terms, nonlinear equations of motion.
//!
//! # Axes and signs (docs/physics.md §1)
//! Stability axes S: Z_S points to nadir, Y_S = **+orbit normal** (the rotor's spin axis and the
//! pitch axis), X_S = Y_S × Z_S (against the velocity). S rotates at ν̇ about +Y_S. Platform
//! body axes coincide with S at the nominal. The paper's drift rate is δn = n0 − ν̇.
//!
//! # Modules
//! * [`params`]: validated physical parameters in identifiable grouped form.
//! * [`identify`]: recovering the parameters from the printed numbers; dimensional example.
//! * [`paper`]: the printed matrices of Muliadi–Jenie–Budiyono Eq. 2, 3, 6, verbatim.
//! * [`paper_form`]: the 6-state paper-form model from parameters, physically consistent signs;
//!   its paper-fidelity time-varying form.
//! * [`consistent`]: the 7-state model in orbit with textbook gravity gradient, orbit-rate
//!   coupling and the roll torque bias; A(w2, ν̇) for elliptic orbits.
//! * [`gravity_gradient`]: exact torque, its linearisation, inclined-orbit terms.
//! * [`mod@findings`]: the audited contradictions of the paper, as data.
//! * [`frame`]: the stability frame (LVLH or equatorial) of the angles.
//! * [`model_id`]: the names of the models.
//! * [`kinematics`]: which attitude angles; their effect on the kinematic rows.
//! * [`states`]: state and input names and indices.
//! * [`timevarying`]: paper-fidelity and consistent models with orbit-varying coefficients.
//! * [`motor`]: the despin motor's separate constants and their combinations b, k.
//! * [`modes`]: eigenvalues of the model matrices.
//! * [`nonlinear`]: the nonlinear platform–rotor model (quaternion attitude, despin motor, full
//!   gravity gradient), its finite-difference linearisation and the energy-sink analysis.

pub mod consistent;
pub mod error;
pub mod findings;
pub mod frame;
pub mod gravity_gradient;
pub mod identify;
pub mod kinematics;
pub mod model_id;
pub mod modes;
pub mod motor;
pub mod nonlinear;
pub mod paper;
pub mod paper_form;
pub mod params;
pub mod states;
pub mod timevarying;

pub use consistent::{AffineModel, ConsistentModel};
pub use error::DualspinError;
pub use findings::{Finding, findings};
pub use frame::ReferenceFrame;
pub use identify::{Identification, dimensional_example, identify_from_paper};
pub use kinematics::AttitudeAngles;
pub use model_id::ModelId;
pub use motor::DespinMotor;
pub use paper_form::{PaperElements, PaperGravityGradient};
pub use params::{GravityGradientCoeffs, ParamValues, PhysicalParams};
