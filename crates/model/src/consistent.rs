//! The consistent 7-state linear model in orbit (docs/physics.md §5, re-derived).
//!
//! x = [p q r φ θ ψ δΩ], u = [δe δn] ([`crate::states`]).
//!
//! # Axes, nominal and assumptions
//! Stability (LVLH) axes S: Z_S nadir, Y_S = +orbit normal (spin/pitch axis), X_S = Y_S × Z_S;
//! S rotates at ν̇ about +Y_S. The nominal is the circular orbit: platform body axes on S,
//! platform inertial rate (0, n0, 0) in body axes, rotor rate Ω_R0 **relative to the platform**
//! (h = I_S Ω_R0), μ/R³ = w2 = n0². Point-mass Earth, no disturbance torque.
//!
//! # Equations linearised (docs/physics.md §6)
//! ```text
//! [ J       I_S ŷ ] [ω̇]   [ −ω × (J ω + I_S Ω ŷ) + T_gg ]      T_gg = 3 w2 ĉ × J ĉ,
//! [ I_S ŷᵀ  I_S  ] [Ω̇] = [  b (e − K_V Ω) − c Ω          ]      ĉ = C_BS (0,0,1) ≈ (−θ, φ, 1)
//! ω_B/S = ω − C_BS (0, ν̇, 0)  ⇒  φ̇ = p − c_φψ ψ,  θ̇ = q + δn,  ψ̇ = r + c_ψφ φ,   δn = n0 − ν̇
//! ```
//! with (c_φψ, c_ψφ) from the chosen [`AttitudeAngles`] (default 3-2-1: (ν̇, n0); the linearised
//! DCM form of docs/physics.md §1.3: (ν̇, ν̇)); all equal n0 in a circular orbit
//! ([`crate::kinematics`]).
//! Linearising about the nominal (J_y = I_Y + I_S, Δ = I_Y J_z − I_YZ², h = I_S Ω_R0):
//! ```text
//! ṗ  = [−2 I_YZ n0 q + (h + n0(J_y − J_z)) r + 3w2 (J_z − J_y) φ − (n0² + 3w2) I_YZ] / J_x
//! q̇  = [I_YZ (h + n0(J_y − J_x + J_z)) p + 3w2 (I_YZ² + J_z² − J_x J_z) θ + J_z k δΩ − J_z b δe] / Δ
//! ṙ  = [−(I_Y h + n0(I_Y J_y − I_Y J_x + I_YZ²)) p − 3w2 I_YZ (I_Y − J_x + J_z) θ
//!        − I_YZ k δΩ + I_YZ b δe] / Δ
//! δΩ̇ = (b δe − k δΩ)/I_S − q̇
//! ```
//! The constant −(n0² + 3w2) I_YZ / J_x is the roll torque bias (gyroscopic ω0 × H0 with
//! H0 = (0, J_y n0 + h, I_YZ n0), plus the gravity-gradient torque at the nominal); it is
//! returned separately by [`ConsistentModel::bias`] (ẋ = A x + B u + bias).
//! Checked against the sympy Jacobian of the exact nonlinear model
//! (tests/oracles/dualspin_consistent.py) and, by reduction (n0 = 0, w2 = 0, δH_Y = 0), against
//! the paper-form rows of [`crate::paper_form`].
//!
//! # Inputs
//! δe (V) enters through the motor. δn enters only θ̇ = q + δn in the linear model: its products
//! with ψ and φ in φ̇, ψ̇ are second order about the circular nominal. For an elliptic orbit the
//! orbit terms are not inputs but coefficients: [`ConsistentModel::a`] takes w2 = μ/R³ and ν̇, and
//! [`ConsistentModel::bias`] takes w2, with the gyroscopic n0 terms at the mean motion (the
//! linearisation point x = 0); δn(t) = n0 − ν̇(t) then drives the δn column. That linearisation
//! misses first-order-in-e terms when the platform is held on S; use
//! [`ConsistentModel::a_about_reference`] and [`ConsistentModel::bias_about_reference`] (next
//! section) for eccentric orbits.
//!
//! Differences from the reconstruction note (docs/physics.md §9, item 3): about the circular
//! nominal the kinematic rows for an elliptic orbit depend on the angle definition (the note used
//! ν̇ in both; exact only for the linearised-DCM approximation). About the frame-following
//! reference they are the note's (ν̇ in both) for every Euler sequence, but the note's gyroscopic
//! entries kept n0 where the reference has ν̇, and its roll bias lacked the +I_YZ δn²/J_x term.
//!
//! Eigenvalues for the reconstructed parameters (period 7225.67 s): −4.2565e−4,
//! −2.7079e−4 ± 5.9885e−4j, −1.4811e−6 ± 3.868568j, ±8.69558e−4j (the orbital roll–yaw mode).
//!
//! # Eccentric orbits: linearisation about the frame-following reference
//! [`ConsistentModel::a`] is the Jacobian at the circular nominal x = 0 (body on S, inertial
//! pitch rate n0, rotor at Ω_R0) evaluated with the orbit's w2(t), ν̇(t). In an eccentric orbit the
//! vehicle does not stay near that point: a despun platform held on S (the θ loop) pitches at the
//! frame rate, so q = ν̇ − n0 = −δn, first order in e (up to 0.53 n0 at e = 0.2), and the rotor
//! takes up the platform's axial momentum change through the motor (axial momentum
//! H_y = J_y ω_y + I_S Ω is conserved: the motor torque is internal and the gravity-gradient
//! pitch torque vanishes on S). The products of that orbit-driven motion with the roll/yaw
//! perturbations — the kinematic q·φ, q·ψ and the gyroscopic q·p, q·r, δΩ·p, δΩ·r — are then
//! *first* order in e times the perturbation, and the nominal linearisation drops them. The
//! largest, q·φ at the roll-bias offset φ_eq, forces the undamped orbital roll–yaw mode (±i n0)
//! at resonance (sim's tests/nonlinear_eccentric.rs: 4.6× the nonlinear yaw after one orbit at
//! e = 0.01 from rest, 3.6× from the circular equilibrium; about the reference below the
//! remaining gap is 2–3e-9 rad, the circular model's own O(φ_eq²), for e = 0 … 0.2 and 1–10
//! orbits: sim's tests/eccentric_linear_vs_nonlinear.rs).
//!
//! [`ConsistentModel::a_about_reference`] linearises instead about the **frame-following
//! reference** ([`ConsistentModel::reference_state`]) at frame rate ν̇ (α̇ for the equatorial
//! frame):
//! ```text
//! Θ_ref = 0,  ω_ref = (0, ν̇, 0)  (q_ref = ν̇ − n0 = −δn),
//! δΩ_ref = −J_y q_ref / I_S       (H_y,ref = J_y n0 + h, the nominal axial momentum)
//! ```
//! a periodic state that follows the orbit and is x = 0 at e = 0. The affine model is the
//! first-order Taylor expansion f(x) ≈ f(x_ref) + A_ref (x − x_ref), written in the same state x
//! (perturbation from the circular nominal) so that it keeps the form ẋ = A x + B u + bias:
//! A = A_ref, bias = f(x_ref) − A_ref x_ref − B_δn δn. Its neglected terms are quadratic in
//! x − x_ref (which excludes the O(e) orbit-driven pitch motion), instead of in x.
//!
//! Derivation. Dynamics: J_p ω̇ = −ω × H + T_gg − T_m ŷ, H = J ω + I_S Ω ŷ, so
//! ∂(−ω × H)/∂ω = −[ω×] J + [H×] and ∂(−ω × H)/∂Ω = −I_S ω × ŷ. At ω_ref = ν̇ ŷ,
//! H_ref = (0, H_y, I_YZ ν̇) with H_y = J_y n0 + h; ω_ref × ŷ = 0 (the δΩ column keeps only the
//! motor's k). With J_p⁻¹ = [[1/J_x, 0, 0], [0, J_z/Δ, −I_YZ/Δ], [0, −I_YZ/Δ, I_Y/Δ]]:
//! ```text
//! ṗ:  A_pq = −2 I_YZ ν̇ / J_x,                 A_pr = (h + J_y n0 − J_z ν̇) / J_x
//! q̇:  A_qp = I_YZ (h + J_y n0 + (J_z − J_x) ν̇) / Δ
//! ṙ:  A_rp = −(I_Y (h + J_y n0) + (I_YZ² − I_Y J_x) ν̇) / Δ,      δΩ̇: A_Ωp = −A_qp
//! ```
//! (at ν̇ = n0 these are the nominal entries). Gravity gradient: Θ_ref = 0, so the stiffness is
//! the nominal one at w2. Kinematics: Θ̇ = E(Θ)⁻¹ ω_B/S, ω_B/S = ω − C_BS(Θ) ŷ ν̇; on the
//! reference ω_B/S = 0, so the sequence-dependent ∂E⁻¹/∂Θ terms (the δn·angle products of
//! [`crate::kinematics`]) vanish; with C_BS ≈ I − [Θ×] for every sequence, only
//! −ν̇ ∂(C_BS ŷ)/∂Θ = ν̇ (Θ × ŷ)-terms remain: φ̇ = p − ν̇ ψ, θ̇ = q + δn, ψ̇ = r + ν̇ φ for **every**
//! Euler sequence. Bias: −ω_ref × H_ref = (−I_YZ ν̇², 0, 0);
//! the motor torque −k δΩ_ref on the reference cancels against A_qΩ δΩ_ref, and θ̇'s q_ref
//! against δn, so only the roll row remains:
//! ```text
//! bias_p = −I_YZ (ν̇² − 2 ν̇ q_ref + 3 w2) / J_x = −I_YZ (n0² − δn² + 3 w2) / J_x
//! ```
//! (for the equatorial frame the gravity-gradient part 3 w2 I_YZ is replaced by −T₀ₓ(β)).
//! Checked against the finite-difference Jacobian of the nonlinear model at the reference
//! (tests/eccentric_reference.rs).

use crate::DualspinError;
use crate::kinematics::AttitudeAngles;
use crate::paper_form::{PaperA, PaperB};
use crate::params::PhysicalParams;
use crate::states::{
    CONSISTENT_STATES, DELTA_E, DELTA_N, DELTA_OMEGA, INPUTS, P, PAPER_STATES, PHI, PSI, Q, R,
    THETA,
};
use lti::StateSpace;
use nalgebra::{DMatrix, SMatrix, SVector};

/// 7×7 state matrix.
pub type ConsistentA = SMatrix<f64, CONSISTENT_STATES, CONSISTENT_STATES>;
/// 7×2 input matrix.
pub type ConsistentB = SMatrix<f64, CONSISTENT_STATES, INPUTS>;
/// 7-vector (state, bias).
pub type ConsistentVector = SVector<f64, CONSISTENT_STATES>;

/// The consistent 7-state model, A(w2, ν̇) = A₀ + w2 A_w2 + (kinematic ν̇ entries), precomputed
/// for cheap evaluation in a simulator's hot path.
#[derive(Debug, Clone, PartialEq)]
pub struct ConsistentModel {
    params: PhysicalParams,
    angles: AttitudeAngles,
    a_fixed: ConsistentA,
    a_per_w2: ConsistentA,
    b: ConsistentB,
    bias_fixed: ConsistentVector,
    bias_per_w2: ConsistentVector,
    rate_fixed: ConsistentA,
    rate_per_nu_dot: ConsistentA,
}

/// The entries of A about the frame-following reference that depend on the frame rate (module
/// docs): the gyroscopic p, q, r couplings and the two kinematic entries.
pub const REFERENCE_RATE_ENTRIES: [(usize, usize); 7] = [
    (P, Q),
    (P, R),
    (Q, P),
    (R, P),
    (DELTA_OMEGA, P),
    (PHI, PSI),
    (PSI, PHI),
];

/// A linear model with an affine term: ẋ = A x + B u + bias.
#[derive(Debug, Clone, PartialEq)]
pub struct AffineModel {
    /// State matrix.
    pub a: ConsistentA,
    /// Input matrix (columns δe, δn).
    pub b: ConsistentB,
    /// Constant term (roll torque bias / J_x in the p row), rad/s².
    pub bias: ConsistentVector,
}

impl ConsistentModel {
    /// Builds the model for `params` (n0 = `params.mean_motion_rad_s()`) with the default
    /// 3-2-1 attitude angles.
    pub fn new(params: &PhysicalParams) -> Self {
        Self::with_angles(params, AttitudeAngles::default())
    }

    /// Builds the model with the kinematic rows of the given attitude angles.
    pub fn with_angles(params: &PhysicalParams, angles: AttitudeAngles) -> Self {
        let jx = params.jx_kgm2();
        let jz = params.jz_kgm2();
        let iy = params.iy_platform_kgm2();
        let is = params.is_rotor_kgm2();
        let iyz = params.iyz_platform_kgm2();
        let jy = params.jy_total_kgm2();
        let d = params.delta_kgm4();
        let h = params.rotor_momentum_rel_nms();
        let k = params.motor_damping_nms_per_rad();
        let bm = params.motor_gain_nm_per_v();
        let n0 = params.mean_motion_rad_s();

        let mut a = ConsistentA::zeros();
        a[(P, Q)] = -2.0 * iyz * n0 / jx;
        a[(P, R)] = (h + n0 * (jy - jz)) / jx;
        a[(Q, P)] = iyz * (h + n0 * (jy - jx + jz)) / d;
        a[(Q, DELTA_OMEGA)] = jz * k / d;
        a[(R, P)] = -(iy * h + n0 * (iy * jy - iy * jx + iyz * iyz)) / d;
        a[(R, DELTA_OMEGA)] = -iyz * k / d;
        a[(PHI, P)] = 1.0;
        a[(THETA, Q)] = 1.0;
        a[(PSI, R)] = 1.0;
        a[(DELTA_OMEGA, P)] = -a[(Q, P)];
        a[(DELTA_OMEGA, DELTA_OMEGA)] = -k / is - jz * k / d;

        let mut aw = ConsistentA::zeros();
        aw[(P, PHI)] = 3.0 * (jz - jy) / jx;
        aw[(Q, THETA)] = 3.0 * (iyz * iyz + jz * jz - jx * jz) / d;
        aw[(R, THETA)] = -3.0 * iyz * (iy - jx + jz) / d;
        aw[(DELTA_OMEGA, THETA)] = -aw[(Q, THETA)];

        let mut b = ConsistentB::zeros();
        b[(Q, DELTA_E)] = -jz * bm / d;
        b[(R, DELTA_E)] = iyz * bm / d;
        b[(DELTA_OMEGA, DELTA_E)] = bm / is + jz * bm / d;
        b[(THETA, DELTA_N)] = 1.0;

        // Entries of A about the frame-following reference that are affine in the frame rate ν̇
        // (module docs): value = rate_fixed + ν̇ · rate_per_nu_dot.
        let hy = h + jy * n0;
        let mut rate_fixed = ConsistentA::zeros();
        let mut rate_per_nu_dot = ConsistentA::zeros();
        rate_per_nu_dot[(P, Q)] = -2.0 * iyz / jx;
        rate_fixed[(P, R)] = hy / jx;
        rate_per_nu_dot[(P, R)] = -jz / jx;
        rate_fixed[(Q, P)] = iyz * hy / d;
        rate_per_nu_dot[(Q, P)] = iyz * (jz - jx) / d;
        rate_fixed[(R, P)] = -iy * hy / d;
        rate_per_nu_dot[(R, P)] = -(iyz * iyz - iy * jx) / d;
        rate_fixed[(DELTA_OMEGA, P)] = -rate_fixed[(Q, P)];
        rate_per_nu_dot[(DELTA_OMEGA, P)] = -rate_per_nu_dot[(Q, P)];
        rate_per_nu_dot[(PHI, PSI)] = -1.0;
        rate_per_nu_dot[(PSI, PHI)] = 1.0;

        let mut bias_fixed = ConsistentVector::zeros();
        bias_fixed[P] = -n0 * n0 * iyz / jx;
        let mut bias_per_w2 = ConsistentVector::zeros();
        bias_per_w2[P] = -3.0 * iyz / jx;

        Self {
            params: *params,
            angles,
            a_fixed: a,
            a_per_w2: aw,
            b,
            bias_fixed,
            bias_per_w2,
            rate_fixed,
            rate_per_nu_dot,
        }
    }

    /// The parameters the model was built from.
    pub fn params(&self) -> &PhysicalParams {
        &self.params
    }

    /// The attitude angles of the kinematic rows.
    pub fn angles(&self) -> AttitudeAngles {
        self.angles
    }

    /// A(w2, ν̇): `w2_rad2_s2` = μ/R³ scales the gravity-gradient stiffness, `nu_dot_rad_s` the
    /// frame rate in the roll/yaw kinematics. Circular orbit: w2 = n0², ν̇ = n0.
    pub fn a(&self, w2_rad2_s2: f64, nu_dot_rad_s: f64) -> ConsistentA {
        let mut a = self.a_fixed + self.a_per_w2 * w2_rad2_s2;
        let (c_phi_psi, c_psi_phi) = self
            .angles
            .frame_rate_coefficients(self.params.mean_motion_rad_s(), nu_dot_rad_s);
        a[(PHI, PSI)] = -c_phi_psi;
        a[(PSI, PHI)] = c_psi_phi;
        a
    }

    /// The frame-following reference at frame rate `frame_rate_rad_s` (module docs):
    /// q_ref = ν̇ − n0, δΩ_ref = −J_y q_ref / I_S, all else 0.
    pub fn reference_state(&self, frame_rate_rad_s: f64) -> ConsistentVector {
        let p = &self.params;
        let q_ref = frame_rate_rad_s - p.mean_motion_rad_s();
        let mut x = ConsistentVector::zeros();
        x[Q] = q_ref;
        x[DELTA_OMEGA] = -p.jy_total_kgm2() * q_ref / p.is_rotor_kgm2();
        x
    }

    /// A linearised about the frame-following reference (module docs): the nominal model's
    /// motor and gravity-gradient entries at `w2_rad2_s2`, with the frame rate
    /// `frame_rate_rad_s` (ν̇ or α̇) in the gyroscopic entries of the p column and the q, r
    /// columns of ṗ, and in both kinematic entries (φ̇ = p − ν̇ ψ, ψ̇ = r + ν̇ φ, whatever the
    /// attitude angles). Equal to [`Self::a`] in a circular orbit.
    pub fn a_about_reference(&self, w2_rad2_s2: f64, frame_rate_rad_s: f64) -> ConsistentA {
        let mut a = self.a_fixed + self.a_per_w2 * w2_rad2_s2;
        let v = self.reference_rate_entries(frame_rate_rad_s);
        for (&(i, j), v) in REFERENCE_RATE_ENTRIES.iter().zip(v) {
            a[(i, j)] = v;
        }
        a
    }

    /// The values of A about the frame-following reference at [`REFERENCE_RATE_ENTRIES`] for
    /// frame rate `frame_rate_rad_s` (each affine in it; module docs).
    #[inline]
    pub fn reference_rate_entries(&self, frame_rate_rad_s: f64) -> [f64; 7] {
        REFERENCE_RATE_ENTRIES
            .map(|(i, j)| self.rate_fixed[(i, j)] + self.rate_per_nu_dot[(i, j)] * frame_rate_rad_s)
    }

    /// The affine term about the frame-following reference at μ/R³ = `w2_rad2_s2` and frame rate
    /// `frame_rate_rad_s`: −I_YZ (n0² − δn² + 3 w2) / J_x in the p row (module docs).
    pub fn bias_about_reference(&self, w2_rad2_s2: f64, frame_rate_rad_s: f64) -> ConsistentVector {
        let mut b = self.bias(w2_rad2_s2);
        b[P] += self.gyro_bias_correction(frame_rate_rad_s);
        b
    }

    /// ∂A/∂ν̇ at [`REFERENCE_RATE_ENTRIES`] (each entry is affine in the frame rate, and equals
    /// the nominal entry at ν̇ = n0): A_ref = A(w2, n0) + (ν̇ − n0) · slope at those entries.
    pub fn reference_rate_slopes(&self) -> [f64; 7] {
        REFERENCE_RATE_ENTRIES.map(|(i, j)| self.rate_per_nu_dot[(i, j)])
    }

    /// The part of the reference's roll bias that depends on the frame rate:
    /// +I_YZ δn² / J_x, δn = n0 − `frame_rate_rad_s` (zero on the circular nominal).
    pub fn gyro_bias_correction(&self, frame_rate_rad_s: f64) -> f64 {
        let dn = self.params.mean_motion_rad_s() - frame_rate_rad_s;
        self.params.iyz_platform_kgm2() * dn * dn / self.params.jx_kgm2()
    }

    /// B (constant): columns δe (V) and δn (rad/s).
    pub fn b(&self) -> ConsistentB {
        self.b
    }

    /// The affine term at μ/R³ = `w2_rad2_s2`: −(n0² + 3 w2) I_YZ / J_x in the p row.
    pub fn bias(&self, w2_rad2_s2: f64) -> ConsistentVector {
        self.bias_fixed + self.bias_per_w2 * w2_rad2_s2
    }

    /// The model at the circular nominal (w2 = n0², ν̇ = n0).
    pub fn circular(&self) -> AffineModel {
        let n0 = self.params.mean_motion_rad_s();
        AffineModel {
            a: self.a(n0 * n0, n0),
            b: self.b,
            bias: self.bias(n0 * n0),
        }
    }

    /// The circular-orbit model as a [`StateSpace`] with C = I₇, D = 0 (the bias is not part of
    /// a `StateSpace`; see [`ConsistentModel::bias`]).
    pub fn circular_state_space(&self) -> Result<StateSpace, DualspinError> {
        let m = self.circular();
        let n = CONSISTENT_STATES;
        Ok(StateSpace::new(
            DMatrix::from_column_slice(n, n, m.a.as_slice()),
            DMatrix::from_column_slice(n, INPUTS, m.b.as_slice()),
            DMatrix::identity(n, n),
            DMatrix::zeros(n, INPUTS),
        )?)
    }

    /// The map G from an external body torque T (N·m, body axes) to the state derivative,
    /// ẋ += G T: ṗ = T_x/J_x, (q̇, ṙ) = Δ⁻¹ [[J_z, −I_YZ], [−I_YZ, I_Y]] (T_y, T_z) (the platform's
    /// spin-plane inertia, because the rotor's axial torque is internal), δΩ̇ = −q̇ (rotor
    /// inertial rate unchanged by an external torque). For disturbance torques, and for
    /// gravity-gradient linearisations other than LVLH ([`crate::gravity_gradient`]).
    pub fn torque_input(&self) -> SMatrix<f64, CONSISTENT_STATES, 3> {
        let p = &self.params;
        let d = p.delta_kgm4();
        let (jz, iy, iyz) = (p.jz_kgm2(), p.iy_platform_kgm2(), p.iyz_platform_kgm2());
        let mut g = SMatrix::<f64, CONSISTENT_STATES, 3>::zeros();
        g[(P, 0)] = 1.0 / p.jx_kgm2();
        g[(Q, 1)] = jz / d;
        g[(Q, 2)] = -iyz / d;
        g[(R, 1)] = -iyz / d;
        g[(R, 2)] = iy / d;
        g[(DELTA_OMEGA, 1)] = -jz / d;
        g[(DELTA_OMEGA, 2)] = iyz / d;
        g
    }

    /// A with a general gravity-gradient stiffness instead of the LVLH one: `stiffness_nm_per_rad`
    /// K (T ≈ T₀ + K (φ, θ, ψ), e.g. from [`crate::gravity_gradient::linearised`] for an inclined
    /// orbit) and frame rate `nu_dot_rad_s`.
    pub fn a_with_stiffness(
        &self,
        stiffness_nm_per_rad: &nalgebra::Matrix3<f64>,
        nu_dot_rad_s: f64,
    ) -> ConsistentA {
        let mut a = self.a(0.0, nu_dot_rad_s);
        let gk = self.torque_input() * stiffness_nm_per_rad;
        for i in 0..CONSISTENT_STATES {
            for (col, state) in [PHI, THETA, PSI].into_iter().enumerate() {
                a[(i, state)] += gk[(i, col)];
            }
        }
        a
    }

    /// The affine term with a general gravity-gradient torque at zero attitude `t0_nm` (T₀):
    /// the gyroscopic −n0² I_YZ/J_x in ṗ plus G T₀.
    pub fn bias_with_torque(&self, t0_nm: &nalgebra::Vector3<f64>) -> ConsistentVector {
        self.bias_fixed + self.torque_input() * t0_nm
    }

    /// The steady state of the circular model with u = 0: x_eq solving A x + bias = 0 (a small
    /// roll offset with the matching yaw rate r = −n0 φ), or `None` if A is singular (n0 = 0).
    pub fn circular_equilibrium(&self) -> Option<ConsistentVector> {
        let m = self.circular();
        m.a.lu().solve(&(-m.bias))
    }

    /// Eliminates δΩ with the paper's constraint δH_Y = 0, δΩ = −[(I_Y+I_S) q + I_YZ r]/I_S,
    /// from A(w2, ν̇) and B, giving 6-state matrices. For n0 = 0, w2 = 0 this is exactly the
    /// paper form (physically valid only without axial torque: finding F8).
    pub fn eliminate_rotor_rate(&self, w2_rad2_s2: f64, nu_dot_rad_s: f64) -> (PaperA, PaperB) {
        let a7 = self.a(w2_rad2_s2, nu_dot_rad_s);
        let is = self.params.is_rotor_kgm2();
        let mut c = [0.0; PAPER_STATES];
        c[Q] = -self.params.jy_total_kgm2() / is;
        c[R] = -self.params.iyz_platform_kgm2() / is;
        let a6 = PaperA::from_fn(|i, j| a7[(i, j)] + a7[(i, DELTA_OMEGA)] * c[j]);
        let b6 = PaperB::from_fn(|i, j| self.b[(i, j)]);
        (a6, b6)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::identify::identify_from_paper;

    #[test]
    fn equilibrium_solves_the_affine_model() {
        let id = identify_from_paper().expect("printed numbers identify");
        let m = ConsistentModel::new(&id.params);
        let x = m.circular_equilibrium().expect("A is regular for n0 > 0");
        let c = m.circular();
        let res = c.a * x + c.bias;
        // Residual relative to the bias (9.7e-8 rad/s²): LU in double, 1e-9 is ample.
        assert!(res.norm() < 1e-9 * c.bias.norm(), "{res}");
        // r = −n0 φ makes ψ̇ = 0; φ̇ = p − n0 ψ = 0.
        let n0 = id.params.mean_motion_rad_s();
        assert!((x[R] + n0 * x[PHI]).abs() < 1e-9 * x[PHI].abs().max(1e-30));
        assert!(x[PHI] != 0.0);
    }

    #[test]
    fn without_orbit_rate_the_model_is_singular() {
        let id = identify_from_paper().expect("identifies");
        let p0 = id.params.with_mean_motion(0.0).expect("n0 = 0 valid");
        assert!(ConsistentModel::new(&p0).circular_equilibrium().is_none());
    }
}
