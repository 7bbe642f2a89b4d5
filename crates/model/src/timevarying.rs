//! Time-varying attitude models for inclined elliptical orbits, cheap to evaluate per
//! right-hand-side call.
//!
//! Every model is written as a constant **nominal** (the circular equatorial orbit of mean
//! motion n0) plus a few time-varying entries:
//! ```text
//! ẋ = (A0 + ΔA(t)) x + B [δe, δn(t)] + bias(t),     ΔA(t) = Σ_e v_e(t) · E_(row_e, col_e)
//! ```
//! [`TimeVaryingModel::varying_entries`] lists the fixed positions `(row_e, col_e)`;
//! [`TimeVaryingModel::eval`] writes their values `v_e(t)`, the drift rate δn(t) driving the
//! second input and the affine term from the orbit's cheap rates ([`orbit::OrbitRates`]: w2 = μ/R³,
//! ν̇, δn = n0 − ν̇, sin β, α̇). No allocation, no trigonometry beyond one square root.
//!
//! # Paper fidelity ([`PaperTimeVarying`]; Muliadi–Jenie–Budiyono Eq. 1 and Eq. 6, Section 6)
//! Reference frame: the orbit-referenced stability axes S (LVLH: Z_S nadir, Y_S = +orbit normal,
//! X_S = Y_S × Z_S), 6 states x = [p q r φ_S θ_S ψ_S]. The paper states (Section 5) that A14, A25,
//! A35 and δn are the time-varying elements, and (Section 6) that eccentricity acts through δn and
//! R, and inclination "through the variation of R_ZI". Implemented:
//! ```text
//! A14(t) = A14 · w2(t)/n0²,  A25(t) = A25 · w2(t)/n0²,  A35(t) = A35 · w2(t)/n0²   (G ∝ μ/R³)
//! A46(t) = +δn(t),  A64(t) = −δn(t)          (Eq. 1 rows 4 and 6: φ̇ = p + δn ψ, ψ̇ = r − δn φ)
//! B52 = 1: θ̇ = q + δn(t)                    (Eq. 1, second input)
//! δn(t) = n0 − ν̇(t), n0 the mean motion (docs/physics.md §4.7: zero mean, no secular drift)
//! ```
//! with the printed elements (A14, A25, A35 as printed are the circular values at w2 = n0²).
//! **Inclination:** R_ZI enters only through R = |(R_XI, R_YI, R_ZI)|, the satellite's distance,
//! which for a Keplerian orbit is R = a(1 − e cos E) whatever the inclination; ν̇ = V_θ/R likewise.
//! In the LVLH frame with a point-mass Earth the inclination therefore has **no effect**
//! (docs/physics.md §4.9): the model here uses R from Kepler's equation, and the paper's reported
//! inclination effects (1e-8 to 1e-12 deg) are at the level of the rounding of |R_I| computed from
//! its components. [`PaperTimeVarying::eval_from_position`] evaluates the literal form
//! R = |R_I| from the ECI position for checking that claim.
//!
//! # Physically consistent ([`PhysicalTimeVarying`]; docs/physics.md §5, [`crate::consistent`])
//! 7 states x = [p q r φ θ ψ δΩ], linearised about the **frame-following reference** of the
//! eccentric orbit ([`ConsistentModel::a_about_reference`], derived in [`crate::consistent`]):
//! body on S, platform pitching at the frame rate (q_ref = −δn(t)), rotor carrying the axial
//! momentum change (δΩ_ref = −J_y q_ref / I_S). The frame rate enters the gyroscopic entries
//! A_pq, A_pr, A_qp, A_rp, A_Ωp and both kinematic entries (φ̇ = p − ν̇ ψ, ψ̇ = r + ν̇ φ), and the
//! roll bias gains +I_YZ δn² / J_x. A linearisation about the circular nominal instead
//! ([`ConsistentModel::a`] with the orbit's w2, ν̇) drops the products of the O(e) orbit-driven
//! pitch motion with roll and yaw — q·φ in ψ̇ above all, which at the roll-bias offset forces the
//! orbital roll–yaw mode at resonance — and overestimates the long-period yaw several-fold
//! (sim's tests/eccentric_linear_vs_nonlinear.rs). In a circular orbit the two coincide.
//! [`Linearisation::CircularNominal`] keeps that older linearisation for comparison. The
//! frame-following reference assumes the pitch is held on S: a loop that leaves the pitch free
//! (the paper's p and r loops alone) lets the platform keep its inertial pitch rate, so θ follows
//! ∫δn (up to ±2e rad) and neither linearisation about θ = 0 holds at first order in e.
//! Two reference frames ([`ReferenceFrame`]):
//! * [`ReferenceFrame::Lvlh`]: w2(t), ν̇(t), δn(t) = n0 − ν̇(t). The inclination has no effect
//!   (as above).
//! * [`ReferenceFrame::Equatorial`] (spin axis kept parallel to Earth's pole): S has Y_S = +pole,
//!   Z_S = the nadir projected on the equator, and turns at α̇(t) about Y_S. The nadir in S is
//!   ĉ₀ = (0, −sin β, cos β) at geocentric latitude β (sin β = R_ZI/R), so the gravity-gradient
//!   torque is T ≈ T₀(β) + K(β) Θ ([`crate::gravity_gradient`], which also documents the sign
//!   correction of the reconstruction note's ĉ₀ = (0, sβ, cβ), docs/physics.md §9). The frame rate
//!   α̇ replaces ν̇ in the reference and δn = n0 − α̇ drives θ̇ (docs/physics.md §5 "fully
//!   consistent version"). At i = 0 (β ≡ 0, α̇ = ν̇) this is exactly the LVLH model.
//!
//! Torques map to rates as in [`crate::consistent`]: with J' = [[J_x, 0, 0], [0, I_Y, I_YZ],
//! [0, I_YZ, J_z]] (the platform's inertia about its own spin axis, the rotor's spin inertia taken
//! by δΩ), (ṗ, q̇, ṙ) += J'⁻¹ T and δΩ̇ −= q̇'s torque part. Because ĉ₀ is quadratic in (sin β,
//! cos β), K = 3 w2 (s² K_ss + s c K_sc + c² K_cc) and T₀ likewise, with s = −sin β, c = cos β
//! and the three constant matrices precomputed; `eval` only combines them.

use crate::consistent::{ConsistentModel, REFERENCE_RATE_ENTRIES};
use crate::gravity_gradient::{linearised, total_inertia_kgm2};
use crate::paper_form::PaperElements;
use crate::params::PhysicalParams;
use crate::states::{
    CONSISTENT_STATES, DELTA_OMEGA, INPUTS, P, PAPER_STATES, PHI, PSI, Q, R, THETA,
};
use crate::{DualspinError, ModelId};
use lti::StateSpace;
use nalgebra::{DMatrix, Matrix3, Vector3};
use orbit::OrbitRates;
use serde::Serialize;

/// Largest number of time-varying entries of any model here (the equatorial model: 12
/// gravity-gradient entries and the 7 frame-rate entries of [`REFERENCE_RATE_ENTRIES`]).
pub const MAX_VARYING: usize = 20;

/// Largest number of states of any model here.
pub const MAX_STATES: usize = CONSISTENT_STATES;

/// The time-varying quantities of a model at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variation {
    /// Values of A(t) − A0 at [`TimeVaryingModel::varying_entries`] (the rest unused).
    pub delta_a: [f64; MAX_VARYING],
    /// The drift rate δn(t) driving the second input column of B, rad/s.
    pub delta_n_rad_s: f64,
    /// The affine term, rad/s² in the rate rows (first [`TimeVaryingModel::n_states`] used).
    pub bias: [f64; MAX_STATES],
}

impl Default for Variation {
    fn default() -> Self {
        Self {
            delta_a: [0.0; MAX_VARYING],
            delta_n_rad_s: 0.0,
            bias: [0.0; MAX_STATES],
        }
    }
}

pub use crate::frame::ReferenceFrame;

/// A linear attitude model whose coefficients follow the orbit (module docs).
pub trait TimeVaryingModel {
    /// Which model this is (recorded in every output header).
    fn model_id(&self) -> ModelId;
    /// The reference frame of the angles.
    fn frame(&self) -> ReferenceFrame;
    /// Number of states.
    fn n_states(&self) -> usize;
    /// The nominal (circular equatorial orbit) model: A0, B (columns δe, δn), C = I, D = 0.
    fn nominal(&self) -> Result<StateSpace, DualspinError>;
    /// The affine term of the nominal model (zero for the paper form).
    fn nominal_bias(&self) -> [f64; MAX_STATES];
    /// The fixed positions (row, column) of the entries of A(t) − A0.
    fn varying_entries(&self) -> &[(usize, usize)];
    /// The time-varying quantities at the orbit's state `rates`.
    fn eval(&self, rates: &OrbitRates, out: &mut Variation);
}

/// The paper-fidelity model (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct PaperTimeVarying {
    id: ModelId,
    elements: PaperElements,
    n0_rad_s: f64,
    mu_km3_s2: f64,
    entries: [(usize, usize); 5],
}

impl PaperTimeVarying {
    /// The model for the printed (or derived) `elements`, whose gravity-gradient entries are the
    /// circular-orbit values at mean motion `n0_rad_s` (> 0). `mu_km3_s2` is used only by
    /// [`PaperTimeVarying::eval_from_position`]. The model is [`ModelId::PaperEq2`] when the
    /// gravity-gradient entries A14, A25, A35 are all zero (Eq. 2 is Eq. 6 without them), else
    /// [`ModelId::PaperEq6`].
    pub fn new(
        elements: &PaperElements,
        n0_rad_s: f64,
        mu_km3_s2: f64,
    ) -> Result<Self, DualspinError> {
        for (what, v) in [("n0_rad_s", n0_rad_s), ("mu_km3_s2", mu_km3_s2)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(DualspinError::NotPositive { what, value: v });
            }
        }
        let no_gravity_gradient = [elements.a14, elements.a25, elements.a35]
            .iter()
            .all(|v| *v == 0.0);
        Ok(Self {
            id: if no_gravity_gradient {
                ModelId::PaperEq2
            } else {
                ModelId::PaperEq6
            },
            elements: *elements,
            n0_rad_s,
            mu_km3_s2,
            entries: [(P, PHI), (Q, THETA), (R, THETA), (PHI, PSI), (PSI, PHI)],
        })
    }

    /// The elements.
    pub fn elements(&self) -> &PaperElements {
        &self.elements
    }

    fn fill(&self, w2_rad2_s2: f64, delta_n_rad_s: f64, out: &mut Variation) {
        let ds = w2_rad2_s2 / (self.n0_rad_s * self.n0_rad_s) - 1.0;
        let e = &self.elements;
        out.delta_a[0] = e.a14 * ds;
        out.delta_a[1] = e.a25 * ds;
        out.delta_a[2] = e.a35 * ds;
        out.delta_a[3] = delta_n_rad_s;
        out.delta_a[4] = -delta_n_rad_s;
        out.delta_n_rad_s = delta_n_rad_s;
        out.bias = [0.0; MAX_STATES];
    }

    /// The literal form of the paper's Section 6: R = sqrt(R_XI² + R_YI² + R_ZI²) from the ECI
    /// position (km), w2 = μ/R³, and ν̇ = |R × V|/R² from the ECI velocity (km/s). Equal to
    /// [`TimeVaryingModel::eval`] up to rounding (the inclination has no effect).
    pub fn eval_from_position(
        &self,
        position_eci_km: &Vector3<f64>,
        velocity_eci_km_s: &Vector3<f64>,
        out: &mut Variation,
    ) {
        let r = position_eci_km.norm();
        let nu_dot = position_eci_km.cross(velocity_eci_km_s).norm() / (r * r);
        self.fill(self.mu_km3_s2 / (r * r * r), self.n0_rad_s - nu_dot, out);
    }
}

impl TimeVaryingModel for PaperTimeVarying {
    fn model_id(&self) -> ModelId {
        self.id
    }
    fn frame(&self) -> ReferenceFrame {
        ReferenceFrame::Lvlh
    }
    fn n_states(&self) -> usize {
        PAPER_STATES
    }
    fn nominal(&self) -> Result<StateSpace, DualspinError> {
        self.elements.state_space()
    }
    fn nominal_bias(&self) -> [f64; MAX_STATES] {
        [0.0; MAX_STATES]
    }
    fn varying_entries(&self) -> &[(usize, usize)] {
        &self.entries
    }
    fn eval(&self, rates: &OrbitRates, out: &mut Variation) {
        self.fill(rates.w2_rad2_s2, rates.delta_n_rad_s, out);
    }
}

/// Gravity-gradient rate terms per unit 3·w2, split by powers of (s, c) = (−sin β, cos β):
/// the 4×3 block (rows p, q, r, δΩ; columns φ, θ, ψ) and the p-row bias.
#[derive(Debug, Clone, Copy, PartialEq)]
struct GgParts {
    block: [[[f64; 3]; 4]; 3],
    bias_p: [f64; 3],
}

/// The physically consistent model (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct PhysicalTimeVarying {
    model: ConsistentModel,
    frame: ReferenceFrame,
    n0_rad_s: f64,
    a0: crate::consistent::ConsistentA,
    bias0: [f64; MAX_STATES],
    gg: GgParts,
    rate_slopes: [f64; 7],
    linearisation: Linearisation,
    entries: Vec<(usize, usize)>,
}

/// About which trajectory [`PhysicalTimeVarying`] is linearised (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Linearisation {
    /// The frame-following reference of the eccentric orbit: platform held on S, pitching at the
    /// frame rate (q_ref = −δn), rotor taking up the axial momentum
    /// ([`ConsistentModel::a_about_reference`]). Right when the pitch is held on S (the θ loop,
    /// an Earth-pointing despun platform). The default.
    #[default]
    FrameFollowing,
    /// The circular nominal x = 0 with the orbit's w2(t), ν̇(t) ([`ConsistentModel::a`]: inertial
    /// pitch rate n0, kinematic entries of the default 3-2-1 angles). The model before the
    /// frame-following correction; it drops the O(e) products of the pitch motion with roll and
    /// yaw when the pitch is held (kept for comparison).
    CircularNominal,
}

/// Rows of the 7-state model that gravity-gradient torques drive, in [`GgParts`] order.
const GG_ROWS: [usize; 4] = [P, Q, R, DELTA_OMEGA];
/// Angle columns, in [`GgParts`] order.
const GG_COLS: [usize; 3] = [PHI, THETA, PSI];

impl PhysicalTimeVarying {
    /// The model for `params` (n0 = `params.mean_motion_rad_s()`, > 0) with angles measured from
    /// `frame`.
    pub fn new(params: &PhysicalParams, frame: ReferenceFrame) -> Result<Self, DualspinError> {
        Self::with_linearisation(params, frame, Linearisation::default())
    }

    /// [`Self::new`] linearised about `linearisation`'s trajectory.
    pub fn with_linearisation(
        params: &PhysicalParams,
        frame: ReferenceFrame,
        linearisation: Linearisation,
    ) -> Result<Self, DualspinError> {
        let n0 = params.mean_motion_rad_s();
        if !(n0.is_finite() && n0 > 0.0) {
            return Err(DualspinError::NotPositive {
                what: "mean_motion_rad_s",
                value: n0,
            });
        }
        let model = ConsistentModel::new(params);
        let circ = model.circular();
        let mut bias0 = [0.0; MAX_STATES];
        bias0.copy_from_slice(circ.bias.as_slice());
        let mut entries: Vec<(usize, usize)> = match frame {
            ReferenceFrame::Lvlh => vec![(P, PHI), (Q, THETA), (R, THETA), (DELTA_OMEGA, THETA)],
            ReferenceFrame::Equatorial => GG_ROWS
                .iter()
                .flat_map(|&r| GG_COLS.iter().map(move |&c| (r, c)))
                .collect(),
        };
        entries.extend(REFERENCE_RATE_ENTRIES);
        debug_assert!(entries.len() <= MAX_VARYING);
        Ok(Self {
            gg: gg_parts(params),
            rate_slopes: model.reference_rate_slopes(),
            linearisation,
            model,
            frame,
            n0_rad_s: n0,
            a0: circ.a,
            bias0,
            entries,
        })
    }

    /// The underlying consistent model.
    pub fn consistent(&self) -> &ConsistentModel {
        &self.model
    }

    /// The trajectory the model is linearised about.
    pub fn linearisation(&self) -> Linearisation {
        self.linearisation
    }

    /// The gravity-gradient block (rows p, q, r, δΩ; columns φ, θ, ψ) and p-row bias at
    /// w2 = `w2_rad2_s2` and latitude sine `sin_beta`, for the equatorial frame.
    fn gg_at(&self, w2_rad2_s2: f64, sin_beta: f64) -> ([[f64; 3]; 4], f64) {
        let s = -sin_beta;
        // |β| < 90° away from the poles, so cos β = +sqrt(1 − sin²β).
        let c = ((1.0 - sin_beta) * (1.0 + sin_beta)).max(0.0).sqrt();
        let w = [s * s, s * c, c * c];
        let k3 = 3.0 * w2_rad2_s2;
        let mut block = [[0.0; 3]; 4];
        for (i, row) in block.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v = k3
                    * (w[0] * self.gg.block[0][i][j]
                        + w[1] * self.gg.block[1][i][j]
                        + w[2] * self.gg.block[2][i][j]);
            }
        }
        let bias_p =
            k3 * (w[0] * self.gg.bias_p[0] + w[1] * self.gg.bias_p[1] + w[2] * self.gg.bias_p[2]);
        (block, bias_p)
    }
}

/// Splits the gravity-gradient rate terms into their (s², sc, c²) parts by evaluating the
/// linearised torque at three nadir directions: (0,1,0) gives the s² part, (0,0,1) the c² part,
/// and (0,1,1)/√2 gives half their sum plus half the sc part.
fn gg_parts(params: &PhysicalParams) -> GgParts {
    let j = total_inertia_kgm2(params);
    let jp = {
        let mut m = j;
        m[(1, 1)] = params.iy_platform_kgm2();
        m
    };
    let jp_inv = jp
        .try_inverse()
        .expect("J' is positive definite: J_x > 0 and Δ = I_Y J_z − I_YZ² > 0 are validated");
    let rates = |c0: Vector3<f64>| -> ([[f64; 3]; 4], f64) {
        // Per unit 3·w2: linearised() multiplies by 3 w2, so pass w2 = 1/3.
        let (t0, k): (Vector3<f64>, Matrix3<f64>) = linearised(&j, &c0, 1.0 / 3.0);
        let m = jp_inv * k;
        let mut block = [[0.0; 3]; 4];
        for col in 0..3 {
            block[0][col] = m[(0, col)];
            block[1][col] = m[(1, col)];
            block[2][col] = m[(2, col)];
            block[3][col] = -m[(1, col)];
        }
        (block, (jp_inv * t0)[0])
    };
    let (bss, tss) = rates(Vector3::new(0.0, 1.0, 0.0));
    let (bcc, tcc) = rates(Vector3::new(0.0, 0.0, 1.0));
    let h = std::f64::consts::FRAC_1_SQRT_2;
    let (bmix, tmix) = rates(Vector3::new(0.0, h, h));
    let mut bsc = [[0.0; 3]; 4];
    for i in 0..4 {
        for k in 0..3 {
            bsc[i][k] = 2.0 * bmix[i][k] - bss[i][k] - bcc[i][k];
        }
    }
    GgParts {
        block: [bss, bsc, bcc],
        bias_p: [tss, 2.0 * tmix - tss - tcc, tcc],
    }
}

impl TimeVaryingModel for PhysicalTimeVarying {
    fn model_id(&self) -> ModelId {
        ModelId::Physical
    }
    fn frame(&self) -> ReferenceFrame {
        self.frame
    }
    fn n_states(&self) -> usize {
        CONSISTENT_STATES
    }
    fn nominal(&self) -> Result<StateSpace, DualspinError> {
        self.model.circular_state_space()
    }
    fn nominal_bias(&self) -> [f64; MAX_STATES] {
        self.bias0
    }
    fn varying_entries(&self) -> &[(usize, usize)] {
        &self.entries
    }
    fn eval(&self, rates: &OrbitRates, out: &mut Variation) {
        let n0 = self.n0_rad_s;
        let (frame_rate, n_gg) = match self.frame {
            ReferenceFrame::Lvlh => {
                // The gravity-gradient entries (the nominal ones at w2; Θ_ref = 0).
                let a = self.model.a(rates.w2_rad2_s2, n0);
                for (e, &(i, j)) in self.entries[..4].iter().enumerate() {
                    out.delta_a[e] = a[(i, j)] - self.a0[(i, j)];
                }
                let b = self.model.bias(rates.w2_rad2_s2);
                out.bias.copy_from_slice(b.as_slice());
                (rates.nu_dot_rad_s, 4)
            }
            ReferenceFrame::Equatorial => {
                let (block, bias_p) = self.gg_at(rates.w2_rad2_s2, rates.sin_beta);
                let mut e = 0;
                for (bi, &i) in GG_ROWS.iter().enumerate() {
                    for (bj, &j) in GG_COLS.iter().enumerate() {
                        out.delta_a[e] = block[bi][bj] - self.a0[(i, j)];
                        e += 1;
                    }
                }
                out.bias = [0.0; MAX_STATES];
                // Gyroscopic part of the nominal bias (ω0 × H0: −n0² I_YZ/J_x) plus T₀(β)/J_x.
                out.bias[P] = -n0 * n0 * self.params_iyz_over_jx() + bias_p;
                (rates.alpha_dot_rad_s, e)
            }
        };
        // The frame-rate entries of the reference linearisation and its roll-bias correction.
        match self.linearisation {
            Linearisation::FrameFollowing => {
                // A_ref − A0 = (ν̇ − n0) ∂A/∂ν̇ exactly (each entry affine in ν̇, nominal at
                // ν̇ = n0).
                let dr = frame_rate - n0;
                for (k, s) in self.rate_slopes.iter().enumerate() {
                    out.delta_a[n_gg + k] = s * dr;
                }
                out.bias[P] += self.model.gyro_bias_correction(frame_rate);
            }
            Linearisation::CircularNominal => {
                // Gyroscopic entries at n0; kinematic ones of the model's angles.
                let (c_phi_psi, c_psi_phi) =
                    self.model.angles().frame_rate_coefficients(n0, frame_rate);
                for (k, &(i, j)) in REFERENCE_RATE_ENTRIES.iter().enumerate() {
                    out.delta_a[n_gg + k] = match (i, j) {
                        (PHI, PSI) => -c_phi_psi - self.a0[(i, j)],
                        (PSI, PHI) => c_psi_phi - self.a0[(i, j)],
                        _ => 0.0,
                    };
                }
            }
        }
        out.delta_n_rad_s = n0 - frame_rate;
    }
}

impl PhysicalTimeVarying {
    fn params_iyz_over_jx(&self) -> f64 {
        let p = self.model.params();
        p.iyz_platform_kgm2() / p.jx_kgm2()
    }
}

/// The full A(t) of a model at `rates` (A0 plus the varying entries), for tests and checks.
pub fn a_matrix_at<M: TimeVaryingModel + ?Sized>(
    model: &M,
    rates: &OrbitRates,
) -> Result<(DMatrix<f64>, Variation), DualspinError> {
    let mut v = Variation::default();
    model.eval(rates, &mut v);
    let mut a = model.nominal()?.a().clone();
    for (e, &(i, j)) in model.varying_entries().iter().enumerate() {
        a[(i, j)] += v.delta_a[e];
    }
    Ok((a, v))
}

/// The inputs of every model: δe and δn.
pub const MODEL_INPUTS: usize = INPUTS;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::identify::identify_from_paper;

    fn rates(w2: f64, nu_dot: f64, n0: f64, sin_beta: f64, alpha_dot: f64) -> OrbitRates {
        OrbitRates {
            radius_km: 8000.0,
            nu_dot_rad_s: nu_dot,
            w2_rad2_s2: w2,
            delta_n_rad_s: n0 - nu_dot,
            sin_beta,
            alpha_dot_rad_s: alpha_dot,
        }
    }

    #[test]
    fn nominal_orbit_gives_zero_variation() {
        let id = identify_from_paper().expect("identifies");
        let n0 = id.params.mean_motion_rad_s();
        let r = rates(n0 * n0, n0, n0, 0.0, n0);
        for frame in [ReferenceFrame::Lvlh, ReferenceFrame::Equatorial] {
            let m = PhysicalTimeVarying::new(&id.params, frame).expect("valid");
            let mut v = Variation::default();
            m.eval(&r, &mut v);
            // Rounding of differences of O(1e-6) entries: 1e-18 absolute.
            for (e, d) in v.delta_a[..m.varying_entries().len()].iter().enumerate() {
                assert!(d.abs() < 1e-18, "{frame:?} entry {e}: {d}");
            }
            for (b, b0) in v.bias.iter().zip(m.nominal_bias()) {
                assert!((b - b0).abs() < 1e-20, "{frame:?} bias {b} vs {b0}");
            }
            assert_eq!(v.delta_n_rad_s, 0.0);
        }
    }

    #[test]
    fn equatorial_frame_at_zero_latitude_equals_lvlh() {
        let id = identify_from_paper().expect("identifies");
        let n0 = id.params.mean_motion_rad_s();
        // An eccentric-orbit instant: w2 = 1.9 n0², ν̇ = 1.5 n0, on the equator (α̇ = ν̇).
        let r = rates(1.9 * n0 * n0, 1.5 * n0, n0, 0.0, 1.5 * n0);
        let lv = PhysicalTimeVarying::new(&id.params, ReferenceFrame::Lvlh).expect("valid");
        let eq = PhysicalTimeVarying::new(&id.params, ReferenceFrame::Equatorial).expect("valid");
        let (a1, v1) = a_matrix_at(&lv, &r).expect("builds");
        let (a2, v2) = a_matrix_at(&eq, &r).expect("builds");
        // Same formulas through two routes (closed forms vs J'⁻¹K): 1e-12 of the largest entry.
        let scale = a1.amax();
        assert!((&a1 - &a2).amax() < 1e-12 * scale, "{a1} vs {a2}");
        for (b1, b2) in v1.bias.iter().zip(v2.bias) {
            assert!((b1 - b2).abs() < 1e-12 * v1.bias[P].abs());
        }
        assert_eq!(v1.delta_n_rad_s, v2.delta_n_rad_s);
    }

    #[test]
    fn equatorial_gravity_gradient_matches_the_direct_linearisation() {
        let id = identify_from_paper().expect("identifies");
        let p = &id.params;
        let n0 = p.mean_motion_rad_s();
        let eq = PhysicalTimeVarying::new(p, ReferenceFrame::Equatorial).expect("valid");
        let beta: f64 = -0.4;
        let w2 = 1.3 * n0 * n0;
        let r = rates(w2, n0, n0, beta.sin(), n0);
        let (a, v) = a_matrix_at(&eq, &r).expect("builds");
        let (t0, k) = linearised(
            &total_inertia_kgm2(p),
            &crate::gravity_gradient::inclined_nadir(beta),
            w2,
        );
        let (jx, jz, iy, iyz) = (
            p.jx_kgm2(),
            p.jz_kgm2(),
            p.iy_platform_kgm2(),
            p.iyz_platform_kgm2(),
        );
        let d = p.delta_kgm4();
        for (col, c) in GG_COLS.iter().enumerate() {
            let q = (jz * k[(1, col)] - iyz * k[(2, col)]) / d;
            let rr = (-iyz * k[(1, col)] + iy * k[(2, col)]) / d;
            let want = [k[(0, col)] / jx, q, rr, -q];
            for (row, w) in GG_ROWS.iter().zip(want) {
                // Two evaluation orders of the same products: 1e-12 relative to 3 w2.
                assert!((a[(*row, *c)] - w).abs() < 1e-12 * 3.0 * w2, "({row},{c})");
            }
        }
        let want_bias = t0[0] / jx - n0 * n0 * iyz / jx;
        assert!((v.bias[P] - want_bias).abs() < 1e-12 * want_bias.abs());
    }

    #[test]
    fn circular_nominal_linearisation_is_the_consistent_model_at_the_orbit_rates() {
        let id = identify_from_paper().expect("identifies");
        let n0 = id.params.mean_motion_rad_s();
        let (w2, nu_dot) = (1.9 * n0 * n0, 1.5 * n0);
        let r = rates(w2, nu_dot, n0, 0.0, nu_dot);
        let cm = ConsistentModel::new(&id.params);
        for (lin, want_a, want_b) in [
            (
                Linearisation::CircularNominal,
                cm.a(w2, nu_dot),
                cm.bias(w2),
            ),
            (
                Linearisation::FrameFollowing,
                cm.a_about_reference(w2, nu_dot),
                cm.bias_about_reference(w2, nu_dot),
            ),
        ] {
            let m = PhysicalTimeVarying::with_linearisation(&id.params, ReferenceFrame::Lvlh, lin)
                .expect("valid");
            let (a, v) = a_matrix_at(&m, &r).expect("builds");
            // A0 + ΔA against the direct evaluation: rounding of O(4) entries, 1e-15 relative.
            for i in 0..CONSISTENT_STATES {
                for j in 0..CONSISTENT_STATES {
                    let tol = 1e-15 * want_a.amax();
                    assert!(
                        (a[(i, j)] - want_a[(i, j)]).abs() < tol,
                        "{lin:?} ({i},{j})"
                    );
                }
            }
            assert!(
                (v.bias[P] - want_b[P]).abs() < 1e-12 * want_b[P].abs(),
                "{lin:?}"
            );
        }
    }

    #[test]
    fn paper_model_scales_gravity_gradient_and_carries_delta_n() {
        let e = crate::paper::EQ6;
        let n0 = std::f64::consts::TAU / 7225.67;
        let m = PaperTimeVarying::new(&e, n0, 398_600.441_8).expect("valid");
        let r = rates(2.0 * n0 * n0, 0.7 * n0, n0, 0.3, 0.0);
        let (a, v) = a_matrix_at(&m, &r).expect("builds");
        let (want, _) = e.time_varying(2.0, 0.3 * n0);
        // w2/n0² = 2 up to the rounding of the ratio: 1e-15 relative.
        for i in 0..PAPER_STATES {
            for j in 0..PAPER_STATES {
                assert!((a[(i, j)] - want[(i, j)]).abs() <= 1e-15 * want[(i, j)].abs().max(1e-30));
            }
        }
        assert!((v.delta_n_rad_s - 0.3 * n0).abs() < 1e-18);
    }
}
