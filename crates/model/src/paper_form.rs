//! The paper-form 6-state model (Muliadi–Jenie–Budiyono Eq. 1) from physical parameters.
//!
//! x = [p q r φ_S θ_S ψ_S], u = [δe δn] (see [`crate::states`]). Axes: Z_S nadir, Y_S = +orbit
//! normal (spin/pitch axis), X_S = Y_S × Z_S. The model is the n0 → 0 reduction of the
//! platform–rotor equations with the rotor rate eliminated by δH_Y = 0,
//! δΩ = −[(I_Y+I_S) q + I_YZ r]/I_S, plus the paper's gravity-gradient entries.
//!
//! # Element formulas with physically consistent signs (docs/physics.md §2, re-derived)
//! With h = I_S Ω_R0, b = N/R_dc, k = N K_V/R_dc + c, f = (I_Y+I_S)/I_S, Δ = I_Y J_z − I_YZ²:
//! ```text
//! A13 = h/J_x                      A14 = −G_X/J_x
//! A21 = I_YZ h/Δ   A22 = −J_z k f/Δ    A23 = −J_z k I_YZ/(I_S Δ)   A25 = (−J_z G_Y + I_YZ G_Z)/Δ
//! A31 = −I_Y h/Δ   A32 = +I_YZ k f/Δ   A33 = +I_YZ² k/(I_S Δ)     A35 = (I_YZ G_Y − I_Y G_Z)/Δ
//! B21 = −J_z b/Δ   B31 = +I_YZ b/Δ     B52 = 1
//! φ̇ = p + δn ψ,   θ̇ = q + δn,   ψ̇ = r − δn φ                   (paper Eq. 1, rows 4–6)
//! ```
//! Derivation: J_x ṗ = h r (from −ω × h ŷ); the platform's spin-axis and yaw equations
//! [[I_Y, I_YZ], [I_YZ, J_z]] (q̇, ṙ) = (k δΩ − b δe − G_Y θ, −h p − G_Z θ) (the platform
//! receives −δT_m = k δΩ − b δe), inverted with Δ⁻¹ [[J_z, −I_YZ], [−I_YZ, I_Y]]; then δΩ
//! eliminated. Gravity-gradient torque convention T = −(G_X φ, G_Y θ, G_Z θ).
//! The paper prints the gyroscopic and motor groups with the opposite overall sign, and A35 with a
//! typo; see [`mod@crate::findings`]. [`PaperElements::from_printed_formulas`] evaluates the printed
//! formulas literally.
//!
//! # δn entries
//! The paper's A has δn in rows 4 and 6 (A46 = δn, A64 = −δn). At the nominal (circular
//! equatorial orbit) δn = 0, so [`PaperElements::state_space`] has zeros there;
//! [`PaperElements::a_matrix`] takes δn for the time-varying form.

use crate::DualspinError;
use crate::params::{GravityGradientCoeffs, PhysicalParams};
use crate::states::{DELTA_N, INPUTS, PAPER_STATES, PHI, PSI, THETA};
use lti::StateSpace;
use nalgebra::{DMatrix, SMatrix};
use serde::Serialize;

/// 6×6 state matrix of the paper form.
pub type PaperA = SMatrix<f64, PAPER_STATES, PAPER_STATES>;
/// 6×2 input matrix of the paper form.
pub type PaperB = SMatrix<f64, PAPER_STATES, INPUTS>;

/// The twelve non-trivial elements of the paper's A and B (Eq. 1), 1-based names as printed.
/// Units: A13, A21, A31 in 1/s (rate per rate); A22, A23, A32, A33 in 1/s; A14, A25, A35 in
/// 1/s² (rate per angle); B21, B31 in rad/(s²·V).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PaperElements {
    /// ∂ṗ/∂r.
    pub a13: f64,
    /// ∂ṗ/∂φ (gravity gradient).
    pub a14: f64,
    /// ∂q̇/∂p.
    pub a21: f64,
    /// ∂q̇/∂q.
    pub a22: f64,
    /// ∂q̇/∂r.
    pub a23: f64,
    /// ∂q̇/∂θ (gravity gradient).
    pub a25: f64,
    /// ∂ṙ/∂p.
    pub a31: f64,
    /// ∂ṙ/∂q.
    pub a32: f64,
    /// ∂ṙ/∂r.
    pub a33: f64,
    /// ∂ṙ/∂θ (gravity gradient).
    pub a35: f64,
    /// ∂q̇/∂δe.
    pub b21: f64,
    /// ∂ṙ/∂δe.
    pub b31: f64,
}

/// Which gravity-gradient entries (A14, A25, A35) a paper-form model carries.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum PaperGravityGradient {
    /// None (the paper's Eq. 2).
    None,
    /// The paper's G_X, G_Y, G_Z from [`PhysicalParams::paper_gg`], corrected A35 formula.
    PaperCoefficients,
    /// Textbook values for μ/R³ = `w2_rad2_s2` ([`GravityGradientCoeffs::textbook`]):
    /// A14 = 3w2(J_z−I_Y−I_S)/J_x, A25 = 3w2[J_z(J_z−J_x)+I_YZ²]/Δ, A35 = 3w2 I_YZ(J_x−J_z−I_Y)/Δ.
    Textbook {
        /// μ/R³, rad²/s² (n0² for a circular orbit).
        w2_rad2_s2: f64,
    },
}

impl PaperElements {
    /// Elements from physical parameters with physically consistent signs (module docs).
    pub fn from_params(params: &PhysicalParams, gg: PaperGravityGradient) -> Self {
        let (jx, jz, iy, is, iyz) = inertias(params);
        let h = params.rotor_momentum_rel_nms();
        let k = params.motor_damping_nms_per_rad();
        let b = params.motor_gain_nm_per_v();
        let f = params.f_ratio();
        let d = params.delta_kgm4();
        let g = match gg {
            PaperGravityGradient::None => GravityGradientCoeffs::default(),
            PaperGravityGradient::PaperCoefficients => params.paper_gg(),
            PaperGravityGradient::Textbook { w2_rad2_s2 } => {
                GravityGradientCoeffs::textbook(params, w2_rad2_s2)
            }
        };
        Self {
            a13: h / jx,
            a14: -g.gx_nm_per_rad / jx,
            a21: iyz * h / d,
            a22: -jz * k * f / d,
            a23: -jz * k * iyz / (is * d),
            a25: (-jz * g.gy_nm_per_rad + iyz * g.gz_nm_per_rad) / d,
            a31: -iy * h / d,
            a32: iyz * k * f / d,
            a33: iyz * iyz * k / (is * d),
            a35: (iyz * g.gy_nm_per_rad - iy * g.gz_nm_per_rad) / d,
            b21: -jz * b / d,
            b31: iyz * b / d,
        }
    }

    /// The paper's printed formulas (Section 4) evaluated literally, with the paper's G's and
    /// its A35 as printed, `I_YZ/Δ·G_Y − (−I_Y/Δ)·G_Z`. With positive h, b, k this gives the
    /// wrong signs of the gyroscopic and motor groups (finding F1).
    pub fn from_printed_formulas(params: &PhysicalParams) -> Self {
        let (jx, jz, iy, is, iyz) = inertias(params);
        let h = params.rotor_momentum_rel_nms();
        let k = params.motor_damping_nms_per_rad();
        let b = params.motor_gain_nm_per_v();
        let d = params.delta_kgm4();
        let g = params.paper_gg();
        Self {
            a13: -h / jx,
            a14: -g.gx_nm_per_rad / jx,
            a21: -iyz / d * h,
            a22: jz / d * k * (iy / is + 1.0),
            a23: jz / d * k * (iyz / is),
            a25: -jz / d * g.gy_nm_per_rad + iyz / d * g.gz_nm_per_rad,
            a31: iy / d * h,
            a32: -iyz / d * k * (iy / is + 1.0),
            a33: -iyz * iyz / d * k / is,
            a35: iyz / d * g.gy_nm_per_rad - (-iy / d) * g.gz_nm_per_rad,
            b21: jz / d * b,
            b31: -iyz / d * b,
        }
    }

    /// The elements with their printed names, in the order A13 A14 A21 A22 A23 A25 A31 A32 A33
    /// A35 B21 B31.
    pub fn entries(&self) -> [(&'static str, f64); 12] {
        [
            ("A13", self.a13),
            ("A14", self.a14),
            ("A21", self.a21),
            ("A22", self.a22),
            ("A23", self.a23),
            ("A25", self.a25),
            ("A31", self.a31),
            ("A32", self.a32),
            ("A33", self.a33),
            ("A35", self.a35),
            ("B21", self.b21),
            ("B31", self.b31),
        ]
    }

    /// The same elements with the gravity-gradient entries A14, A25, A35 set to zero.
    pub fn without_gravity_gradient(&self) -> Self {
        self.with_gravity_gradient_scaled(0.0)
    }

    /// The same elements with A14, A25, A35 multiplied by `factor`.
    pub fn with_gravity_gradient_scaled(&self, factor: f64) -> Self {
        Self {
            a14: self.a14 * factor,
            a25: self.a25 * factor,
            a35: self.a35 * factor,
            ..*self
        }
    }

    /// The state matrix of Eq. 1 at drift rate `delta_n_rad_s` (A46 = δn, A64 = −δn).
    pub fn a_matrix(&self, delta_n_rad_s: f64) -> PaperA {
        let mut a = PaperA::zeros();
        a[(0, 2)] = self.a13;
        a[(0, 3)] = self.a14;
        a[(1, 0)] = self.a21;
        a[(1, 1)] = self.a22;
        a[(1, 2)] = self.a23;
        a[(1, 4)] = self.a25;
        a[(2, 0)] = self.a31;
        a[(2, 1)] = self.a32;
        a[(2, 2)] = self.a33;
        a[(2, 4)] = self.a35;
        a[(PHI, 0)] = 1.0;
        a[(PHI, PSI)] = delta_n_rad_s;
        a[(THETA, 1)] = 1.0;
        a[(PSI, 2)] = 1.0;
        a[(PSI, PHI)] = -delta_n_rad_s;
        a
    }

    /// The input matrix of Eq. 1: B21, B31 in the δe column, B52 = 1 (θ̇ = q + δn).
    pub fn b_matrix(&self) -> PaperB {
        let mut b = PaperB::zeros();
        b[(1, 0)] = self.b21;
        b[(2, 0)] = self.b31;
        b[(THETA, DELTA_N)] = 1.0;
        b
    }

    /// Paper-fidelity time-varying form (docs/physics.md §5): the gravity-gradient entries scaled
    /// by `w2_over_n0sq` = (μ/R³)/n0², δn in rows 4 and 6 of A; B unchanged (δn drives θ̇).
    pub fn time_varying(&self, w2_over_n0sq: f64, delta_n_rad_s: f64) -> (PaperA, PaperB) {
        let e = self.with_gravity_gradient_scaled(w2_over_n0sq);
        (e.a_matrix(delta_n_rad_s), e.b_matrix())
    }

    /// The model at the nominal δn = 0 as a [`StateSpace`] with C = I₆ (all states out), D = 0.
    pub fn state_space(&self) -> Result<StateSpace, DualspinError> {
        let a = self.a_matrix(0.0);
        let b = self.b_matrix();
        Ok(StateSpace::new(
            DMatrix::from_column_slice(PAPER_STATES, PAPER_STATES, a.as_slice()),
            DMatrix::from_column_slice(PAPER_STATES, INPUTS, b.as_slice()),
            DMatrix::identity(PAPER_STATES, PAPER_STATES),
            DMatrix::zeros(PAPER_STATES, INPUTS),
        )?)
    }
}

fn inertias(p: &PhysicalParams) -> (f64, f64, f64, f64, f64) {
    (
        p.jx_kgm2(),
        p.jz_kgm2(),
        p.iy_platform_kgm2(),
        p.is_rotor_kgm2(),
        p.iyz_platform_kgm2(),
    )
}
