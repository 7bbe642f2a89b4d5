//! Closed-loop attitude simulation as in the paper's diagrams (Figs 28, 33, 38).
//!
//! # The loop
//! ```text
//!   δe_ref ──(+)──▶ [ plant A(t), B ] ──▶ x ──▶ y = x[sensed]
//!             ▲ σ        ▲ δn(t), bias(t)          │
//!             └──────── C(s) ◀─────────────────────┘      σ = −1 negative, +1 positive feedback
//! ```
//! The plant is a [`TimeVaryingModel`] (paper fidelity or physically consistent,
//! [`model::timevarying`]); the compensator `C(s) = K ∏(s − z)/∏(s − p)` is realised in the
//! controllable canonical form of [`lti::StateSpace::from_tf`] (states x_C, output
//! `v = C_C x_C + D_C y`), and `δe = δe_ref + σ v` ([`design::Loop`]'s convention). The closed
//! loop's state is `z = [x, x_C]`:
//! ```text
//! ż = (A_cl0 + P ΔA(t) Pᵀ) z + b_ref δe_ref(t) + b_δn δn(t) + P bias(t)
//! ```
//! with `A_cl0`, `[b_ref b_δn]` the nominal closed loop of [`design::Loop::closed_loop`] (circular
//! equatorial orbit) and `P` the embedding of the plant's states. Only the plant block varies,
//! so each right-hand side costs one `n × n` product plus the few varying entries.
//!
//! # Integrators ([`run`])
//! * time-invariant runs (the coefficients do not vary: e = 0, and i = 0 or an LVLH frame):
//!   exact zero-/first-order-hold discretisation on the output grid ([`exact`]; in blocks of
//!   samples for the runs with metrics, [`modal`]: densely, the settled part by powers of Φ
//!   forming only the requested rows (`powers`), or in the loop's real modal basis);
//! * time-varying runs: adaptive DOP853 with dense output at the output step, the 4th-order
//!   Magnus method with an exact exponential ([`varying`]), or the periodic hold (one-step
//!   transitions tabulated over the orbit's phase, `periodic`); [`Integrator::Auto`] chooses
//!   (see [`run`]).

pub mod exact;
pub mod modal;
pub mod orbit_table;
pub mod periodic;
mod powers;
pub mod report;
pub mod run;
pub mod varying;

pub use run::{
    InitialState, Integrator, IntegratorInfo, RunConfig, RunFingerprint, RunInfo, Sample,
    fingerprint, simulate, simulate_states, simulate_while,
};

use crate::SimError;
use design::{Compensator, Loop, SensedState};
use lti::{FeedbackSign, StateSpace};
use model::ModelId;
use model::timevarying::{
    MAX_STATES, PaperTimeVarying, PhysicalTimeVarying, ReferenceFrame, TimeVaryingModel, Variation,
};
use nalgebra::DMatrix;
use orbit::OrbitRates;

/// The plant models a simulation can use. (One value per run, so the size difference of the
/// variants does not matter; not boxed, to keep matching on it plain.)
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum AttitudeModel {
    /// Paper fidelity (6 states, LVLH).
    Paper(PaperTimeVarying),
    /// Physically consistent (7 states), LVLH or equatorial frame.
    Physical(PhysicalTimeVarying),
}

impl TimeVaryingModel for AttitudeModel {
    fn model_id(&self) -> ModelId {
        match self {
            AttitudeModel::Paper(m) => m.model_id(),
            AttitudeModel::Physical(m) => m.model_id(),
        }
    }
    fn frame(&self) -> ReferenceFrame {
        match self {
            AttitudeModel::Paper(m) => m.frame(),
            AttitudeModel::Physical(m) => m.frame(),
        }
    }
    fn n_states(&self) -> usize {
        match self {
            AttitudeModel::Paper(m) => m.n_states(),
            AttitudeModel::Physical(m) => m.n_states(),
        }
    }
    fn nominal(&self) -> Result<StateSpace, model::DualspinError> {
        match self {
            AttitudeModel::Paper(m) => m.nominal(),
            AttitudeModel::Physical(m) => m.nominal(),
        }
    }
    fn nominal_bias(&self) -> [f64; MAX_STATES] {
        match self {
            AttitudeModel::Paper(m) => m.nominal_bias(),
            AttitudeModel::Physical(m) => m.nominal_bias(),
        }
    }
    fn varying_entries(&self) -> &[(usize, usize)] {
        match self {
            AttitudeModel::Paper(m) => m.varying_entries(),
            AttitudeModel::Physical(m) => m.varying_entries(),
        }
    }
    #[inline]
    fn eval(&self, rates: &OrbitRates, out: &mut Variation) {
        match self {
            AttitudeModel::Paper(m) => m.eval(rates, out),
            AttitudeModel::Physical(m) => m.eval(rates, out),
        }
    }
}

/// A loop closed around a time-varying plant (module docs): the [`design::Loop`] around the
/// model's nominal plant, the model, and the precomputed closed-loop matrices.
#[derive(Debug, Clone)]
pub struct ClosedLoop {
    design: Loop,
    model: AttitudeModel,
    nominal: StateSpace,
    n_plant: usize,
    /// A_cl0, column-major n × n.
    pub(crate) a0: Vec<f64>,
    pub(crate) b_ref: Vec<f64>,
    pub(crate) b_dn: Vec<f64>,
    pub(crate) entries: Vec<(usize, usize)>,
    comp_c: Vec<f64>,
    comp_d: f64,
}

impl ClosedLoop {
    /// Closes the loop `δe = δe_ref + σ C(s) y` around `model`.
    pub fn new(
        name: &str,
        model: AttitudeModel,
        sensed: SensedState,
        compensator: Compensator,
        feedback: FeedbackSign,
    ) -> Result<Self, SimError> {
        let plant = model.nominal()?;
        let design = Loop::new(
            name,
            model.model_id().name(),
            plant,
            sensed,
            compensator,
            feedback,
        )?;
        Self::around(model, design)
    }

    /// Closes the loop `lp` (its compensator, sensed state and sign) around `model`, whose
    /// nominal plant replaces `lp`'s.
    pub fn from_loop(model: AttitudeModel, lp: &Loop) -> Result<Self, SimError> {
        Self::new(
            lp.name(),
            model,
            lp.sensed(),
            lp.compensator().clone(),
            lp.feedback(),
        )
    }

    fn around(model: AttitudeModel, design: Loop) -> Result<Self, SimError> {
        let nominal = design.closed_loop()?;
        let n = nominal.n_states();
        let n_plant = model.n_states();
        let a0 = nominal.a().as_slice().to_vec();
        let b_ref = nominal.b().column(0).iter().copied().collect();
        let b_dn = nominal.b().column(1).iter().copied().collect();
        let comp = StateSpace::from_tf(&design.compensator().tf()?)?;
        let comp_c = comp.c().row(0).iter().copied().collect();
        let comp_d = comp.d()[(0, 0)];
        debug_assert_eq!(n, n_plant + comp.n_states());
        Ok(Self {
            entries: model.varying_entries().to_vec(),
            design,
            model,
            nominal,
            n_plant,
            a0,
            b_ref,
            b_dn,
            comp_c,
            comp_d,
        })
    }

    /// The loop (around the model's nominal plant).
    pub fn design_loop(&self) -> &Loop {
        &self.design
    }
    /// The loop's name.
    pub fn name(&self) -> &str {
        self.design.name()
    }
    /// The plant model.
    pub fn model(&self) -> &AttitudeModel {
        &self.model
    }
    /// The sensed state.
    pub fn sensed(&self) -> SensedState {
        self.design.sensed()
    }
    /// The compensator.
    pub fn compensator(&self) -> &Compensator {
        self.design.compensator()
    }
    /// The feedback sign.
    pub fn feedback(&self) -> FeedbackSign {
        self.design.feedback()
    }
    /// The nominal (circular equatorial) closed loop: inputs [δe_ref, δn], states [x, x_C].
    pub fn nominal(&self) -> &StateSpace {
        &self.nominal
    }
    /// Number of closed-loop states.
    pub fn n_states(&self) -> usize {
        self.a0.len().isqrt()
    }
    /// Number of plant states (the first ones of z).
    pub fn n_plant_states(&self) -> usize {
        self.n_plant
    }

    /// The armature voltage δe = δe_ref + σ (C_C x_C + D_C y) at closed-loop state `z`.
    pub fn delta_e_v(&self, z: &[f64], delta_e_ref_v: f64) -> f64 {
        let xc = &z[self.n_plant..];
        let v: f64 = self.comp_c.iter().zip(xc).map(|(c, x)| c * x).sum::<f64>()
            + self.comp_d * z[self.sensed().index()];
        delta_e_ref_v + self.feedback().factor() * v
    }

    /// The nominal bias embedded in the closed-loop state (zero in the compensator rows).
    pub fn nominal_bias(&self) -> Vec<f64> {
        let mut b = vec![0.0; self.n_states()];
        b[..self.n_plant].copy_from_slice(&self.model.nominal_bias()[..self.n_plant]);
        b
    }

    /// The steady state of the nominal closed loop with no inputs, A_cl0 z = −bias, or `None`
    /// if A_cl0 is singular.
    pub fn equilibrium(&self) -> Option<Vec<f64>> {
        let bias = self.nominal_bias();
        if bias.iter().all(|v| *v == 0.0) {
            return Some(vec![0.0; bias.len()]);
        }
        let n = self.n_states();
        let a = DMatrix::from_column_slice(n, n, &self.a0);
        let rhs = nalgebra::DVector::from_iterator(n, bias.iter().map(|v| -v));
        a.lu().solve(&rhs).map(|z| z.iter().copied().collect())
    }
}
