//! The despin controller's joint closed loop (`design::system`: pitch lead on θ and DANDE
//! band-pass on r, both on δe) on the time-varying consistent model in an eccentric orbit, as
//! a [`PeriodicSystem`] (docs/attitude-system.md §4, the Floquet verdict over e).
//!
//! The orbit enters the linear model only through the plant block: A_p(t) = A_p0 + ΔA(t)
//! (docs/physics.md §5; [`ClosedLoopPeriodic`] of the pitch loop gives the 8 × 8 pitch-closed
//! matrix with it). DANDE's coupling (its band-pass state driven by r, its output through the
//! constant δe column) does not vary, so with E the embedding of the pitch-closed states
//! [x, x_θ] as the first eight of the joint [x, x_θ, x_n]:
//!
//! ```text
//! A(t) = A_joint0 + E (A_pitch(t) − A_pitch0) Eᵀ
//! ```
//!
//! The joint A_joint0 and the pitch loop's A_pitch0 must share that block (checked to
//! [`BLOCK_MATCH_REL`]): both come from the same consistent plant and the same realisation of
//! the lead (`design::Loop::closed_loop`).

use super::system::{ClosedLoopPeriodic, PeriodicSystem};
use super::{FloquetAnalysis, FloquetOptions};
use crate::SimError;
use crate::closed_loop::ClosedLoop;
use lti::StateSpace;
use nalgebra::DMatrix;
use orbit::Orbit;

/// Largest relative difference ‖ΔB‖_F/‖A_pitch0‖_F accepted between the joint loop's first
/// 8 × 8 block and the pitch loop's: both are built by the same code from the same plant, so
/// they agree to rounding (measured 0 on the default design); 1e-12 rejects a different plant
/// (another frame, other parameters), whose entries differ by far more.
pub const BLOCK_MATCH_REL: f64 = 1e-12;

/// The despin loop in an orbit (module docs).
#[derive(Debug, Clone)]
pub struct DespinPeriodic<'a> {
    pitch: ClosedLoopPeriodic<'a>,
    joint0: DMatrix<f64>,
    pitch0: DMatrix<f64>,
    buf: DMatrix<f64>,
}

impl<'a> DespinPeriodic<'a> {
    /// The joint loop `joint` (its A: states [x, x_θ, x_n]) whose pitch loop, closed around
    /// the time-varying model, is `pitch`, in `orbit`.
    pub fn new(pitch: &'a ClosedLoop, joint: &StateSpace, orbit: Orbit) -> Result<Self, SimError> {
        let np = pitch.n_states();
        let nj = joint.n_states();
        if nj < np {
            return Err(SimError::Dimension {
                what: "despin joint loop (at least the pitch loop's states)",
                expected: np,
                found: nj,
            });
        }
        let pitch0 = DMatrix::from_column_slice(np, np, &pitch.a0);
        let joint0 = joint.a().clone();
        let diff = (joint0.view((0, 0), (np, np)) - &pitch0).norm() / pitch0.norm();
        if diff.is_nan() || diff > BLOCK_MATCH_REL {
            return Err(SimError::InvalidArgument {
                what: "despin joint loop",
                expected: "the pitch loop's closed-loop matrix as its first block (the same plant)",
                found: format!("a relative difference of {diff:e}"),
            });
        }
        Ok(Self {
            pitch: ClosedLoopPeriodic::new(pitch, orbit),
            joint0,
            pitch0,
            buf: DMatrix::zeros(np, np),
        })
    }
}

impl PeriodicSystem for DespinPeriodic<'_> {
    fn dim(&self) -> usize {
        self.joint0.nrows()
    }
    fn period_s(&self) -> f64 {
        self.pitch.period_s()
    }
    fn a_at(&mut self, t_s: f64, a: &mut DMatrix<f64>) {
        self.pitch.a_at(t_s, &mut self.buf);
        a.copy_from(&self.joint0);
        let np = self.pitch0.nrows();
        let mut block = a.view_mut((0, 0), (np, np));
        block += &self.buf - &self.pitch0;
    }
}

/// The Floquet analysis of the despin loop (module docs) in `orbit`, each exponent paired
/// with the pole of the joint loop in the circular orbit it continues (as
/// [`super::closed_loop_floquet`]: the step scaled down by the perigee's rate).
pub fn despin_floquet(
    pitch: &ClosedLoop,
    joint: &StateSpace,
    orbit: &Orbit,
    opts: &FloquetOptions,
) -> Result<FloquetAnalysis, SimError> {
    let sys = DespinPeriodic::new(pitch, joint, *orbit)?;
    super::in_orbit(&sys, orbit, opts, &joint.poles()?)
}
