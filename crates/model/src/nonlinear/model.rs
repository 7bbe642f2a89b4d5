//! The nonlinear platform–rotor equations of motion (docs/physics.md §6).
//!
//! # State (8 numbers, [`NonlinearState`] indices)
//! x = [q0 q1 q2 q3 | ω_x ω_y ω_z | Ω]: the platform attitude quaternion `q_inertial_from_body`
//! (scalar first, Hamilton, R(q) = C_IB; [`super::attitude`]), the platform's inertial angular
//! rate ω in platform body axes (rad/s) and the rotor rate Ω relative to the platform (rad/s,
//! about +Y; the rate the despin motor's back-EMF sees, docs/physics.md §4.12 "relative" reading).
//!
//! # Equations
//! With J the total inertia in platform axes (constant: the rotor is axisymmetric about Y),
//! J = [[J_x, 0, 0], [0, I_Y + I_S, I_YZ], [0, I_YZ, J_z]], and H = J ω + I_S Ω ŷ:
//! ```text
//! [ J       I_S ŷ ] [ω̇]   [ −ω × H + T_gg ]
//! [ I_S ŷᵀ  I_S  ] [Ω̇] = [  T_m           ]        T_m = b (e − K_V Ω) − c Ω   ([`crate::motor`])
//! T_gg = 3 (μ/R³) ĉ × J ĉ,   ĉ = C_BI R_I/|R|        (Hughes 1986 §8.1; docs/physics.md §6)
//! q̇ = ½ q ⊗ (0, ω) + κ (1 − |q|²) q
//! ```
//! The 4×4 mass matrix is solved by eliminating Ω̇ = T_m/I_S − ω̇_y, which leaves
//! J_p ω̇ = −ω × H + T_gg − T_m ŷ with `J_p = J − I_S ŷŷᵀ = [[J_x,0,0],[0,I_Y,I_YZ],[0,I_YZ,J_z]]`
//! (positive definite by the invariant Δ > 0), inverted once. The rotor's share of T_gg about
//! its own axis is zero (axisymmetric rotor), so the rotor row carries only T_m.
//! κ = [`QUATERNION_NORM_GAIN_PER_S`] pulls |q| back to 1; the term vanishes on |q| = 1, so exact
//! solutions are unchanged.
//!
//! Energy: T = ½ ωᵀ J ω + I_S Ω ω_y + ½ I_S Ω². Torque-free with the motor off (T_m = 0) both T and
//! the inertial H_I = C_IB H are constant.

use super::attitude::{EulerSequence, inertial_from_body, quaternion_from_inertial_from_body};
use super::frame::OrbitSample;
use super::motor::split_motor;
use crate::DualspinError;
use crate::gravity_gradient;
use crate::motor::DespinMotor;
use crate::params::PhysicalParams;
use crate::states::{CONSISTENT_STATES, DELTA_OMEGA, P, PHI, PSI, Q, R, THETA};
use nalgebra::{Matrix3, SVector, Vector3};
use serde::Serialize;

/// Number of states of the nonlinear model.
pub const NONLINEAR_STATES: usize = 8;
/// Index of q0 (the quaternion's scalar part); q1..q3 follow.
pub const QUAT: usize = 0;
/// Index of ω_x; ω_y, ω_z follow.
pub const RATE: usize = 4;
/// Index of the relative rotor rate Ω.
pub const ROTOR: usize = 7;

/// Gain κ of the quaternion-norm restoring term, 1/s. Any κ > 0 keeps |q| at 1 without touching
/// the exact solution; 1/s makes drift decay within seconds while its eigenvalue −2κ stays far
/// inside every explicit method's stability region at the 0.01–0.2 s steps used here.
pub const QUATERNION_NORM_GAIN_PER_S: f64 = 1.0;

/// A nonlinear state as an array (indices [`QUAT`], [`RATE`], [`ROTOR`]).
pub type NonlinearState = [f64; NONLINEAR_STATES];

/// What the despin motor and bearing do.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MotorDrive {
    /// Armature voltage e0 + δe: T_m = b (e − K_V Ω) − c Ω.
    #[default]
    Driven,
    /// Motor circuit open (no current), bearing friction only: T_m = −c Ω. The rotor spins down
    /// and the platform spins up at c Ω / I rates; nutation is damped by c alone.
    OpenCircuit,
    /// No torque at all (T_m = 0): the torque-free gyrostat.
    Off,
}

/// Which torques act.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct NonlinearOptions {
    /// Gravity-gradient torque of the point-mass Earth on (default true).
    pub gravity_gradient: bool,
    /// The motor (default [`MotorDrive::Driven`]).
    pub motor: MotorDrive,
}

impl Default for NonlinearOptions {
    fn default() -> Self {
        Self {
            gravity_gradient: true,
            motor: MotorDrive::Driven,
        }
    }
}

/// The nonlinear model: inertias, motor and options, with the constant matrices precomputed.
#[derive(Debug, Clone, PartialEq)]
pub struct NonlinearModel {
    params: PhysicalParams,
    motor: DespinMotor,
    options: NonlinearOptions,
    inertia_kgm2: Matrix3<f64>,
    platform_inertia_inv: Matrix3<f64>,
    nominal_voltage_v: f64,
    /// b = N/R_dc of `motor`, formed once ([`DespinMotor::gain_nm_per_v`] divides per call).
    motor_gain_nm_per_v: f64,
    /// `inertia_kgm2` and `platform_inertia_inv` by their nonzero entries (X is a principal
    /// axis of both), for the right-hand side.
    inertia: XPrincipal,
    platform_inv: XPrincipal,
}

/// A symmetric 3×3 matrix with X a principal axis, [[xx, 0, 0], [0, yy, yz], [0, yz, zz]],
/// by its four nonzero entries: the products skip the zeros. m·v is then (xx v0, yy v1 + yz v2,
/// yz v1 + zz v2), the full product's value (its terms 0·v_j are zeros added exactly; only a
/// zero's sign, or a NaN from 0·∞ in a state that is no longer finite anyway, can differ).
#[derive(Debug, Clone, Copy, PartialEq)]
struct XPrincipal {
    xx: f64,
    yy: f64,
    yz: f64,
    zz: f64,
}

impl XPrincipal {
    /// The nonzero entries of `m`, which must have the structure (checked in debug builds).
    fn of(m: &Matrix3<f64>) -> Self {
        debug_assert!(
            m[(0, 1)] == 0.0 && m[(0, 2)] == 0.0 && m[(1, 0)] == 0.0 && m[(2, 0)] == 0.0,
            "X must be a principal axis"
        );
        debug_assert_eq!(m[(1, 2)], m[(2, 1)], "symmetric");
        Self {
            xx: m[(0, 0)],
            yy: m[(1, 1)],
            yz: m[(1, 2)],
            zz: m[(2, 2)],
        }
    }

    /// m·v (type docs).
    #[inline(always)]
    fn apply(&self, v: [f64; 3]) -> [f64; 3] {
        [
            self.xx * v[0],
            self.yy * v[1] + self.yz * v[2],
            self.yz * v[1] + self.zz * v[2],
        ]
    }
}

impl NonlinearModel {
    /// The model of `params` with motor constants `motor` (e.g. [`split_motor`]).
    pub fn new(params: &PhysicalParams, motor: DespinMotor, options: NonlinearOptions) -> Self {
        let (jx, jz, iy, iyz) = (
            params.jx_kgm2(),
            params.jz_kgm2(),
            params.iy_platform_kgm2(),
            params.iyz_platform_kgm2(),
        );
        let inertia = gravity_gradient::total_inertia_kgm2(params);
        let d = params.delta_kgm4();
        // Closed-form inverse of [[J_x,0,0],[0,I_Y,I_YZ],[0,I_YZ,J_z]] (Δ > 0 by invariant).
        let platform_inv = Matrix3::new(
            1.0 / jx,
            0.0,
            0.0,
            0.0,
            jz / d,
            -iyz / d,
            0.0,
            -iyz / d,
            iy / d,
        );
        Self {
            params: *params,
            motor,
            options,
            inertia_kgm2: inertia,
            platform_inertia_inv: platform_inv,
            nominal_voltage_v: motor.nominal_voltage_v(params.rotor_rate_rel_platform_rad_s()),
            motor_gain_nm_per_v: motor.gain_nm_per_v(),
            inertia: XPrincipal::of(&inertia),
            platform_inv: XPrincipal::of(&platform_inv),
        }
    }

    /// The model with the c = 0 split of docs/physics.md §3 ([`split_motor`]) and default options.
    /// Errors if k = 0 (no back-EMF constant can be split off).
    pub fn from_params(params: &PhysicalParams) -> Result<Self, DualspinError> {
        let motor = split_motor(params, 0.0)?;
        Ok(Self::new(params, motor, NonlinearOptions::default()))
    }

    /// The same model with other options.
    pub fn with_options(&self, options: NonlinearOptions) -> Self {
        Self {
            options,
            ..self.clone()
        }
    }

    /// Parameters.
    pub fn params(&self) -> &PhysicalParams {
        &self.params
    }
    /// Motor constants.
    pub fn motor(&self) -> &DespinMotor {
        &self.motor
    }
    /// Options.
    pub fn options(&self) -> NonlinearOptions {
        self.options
    }
    /// Total inertia J in platform axes, kg·m².
    pub fn inertia_kgm2(&self) -> &Matrix3<f64> {
        &self.inertia_kgm2
    }
    /// e0, the armature voltage that holds Ω = Ω_R0 with zero torque, V.
    pub fn nominal_voltage_v(&self) -> f64 {
        self.nominal_voltage_v
    }

    /// Motor torque on the rotor at armature-voltage deviation `delta_e_v` and relative rate
    /// `rotor_rate_rad_s`, N·m (per [`MotorDrive`]).
    #[inline]
    pub fn motor_torque_nm(&self, delta_e_v: f64, rotor_rate_rad_s: f64) -> f64 {
        match self.options.motor {
            // DespinMotor::torque_nm with b formed once: the same expression, the same value.
            MotorDrive::Driven => {
                self.motor_gain_nm_per_v
                    * (self.nominal_voltage_v + delta_e_v
                        - self.motor.back_emf_v_s_per_rad * rotor_rate_rad_s)
                    - self.motor.friction_nms_per_rad * rotor_rate_rad_s
            }
            MotorDrive::OpenCircuit => -self.motor.friction_nms_per_rad * rotor_rate_rad_s,
            MotorDrive::Off => 0.0,
        }
    }

    /// Gravity-gradient torque in body axes, N·m, at attitude C_BI.
    #[inline]
    pub fn gravity_gradient_nm(
        &self,
        body_from_inertial: &Matrix3<f64>,
        orbit: &OrbitSample,
    ) -> Vector3<f64> {
        if !self.options.gravity_gradient {
            return Vector3::zeros();
        }
        let c = body_from_inertial * orbit.r_hat_eci;
        gravity_gradient::torque_nm(&self.inertia_kgm2, &c, orbit.w2_rad2_s2)
    }

    /// H = J ω + I_S Ω ŷ, body axes, N·m·s.
    #[inline]
    pub fn angular_momentum_body(&self, x: &NonlinearState) -> Vector3<f64> {
        let w = Vector3::new(x[RATE], x[RATE + 1], x[RATE + 2]);
        let mut h = self.inertia_kgm2 * w;
        h.y += self.params.is_rotor_kgm2() * x[ROTOR];
        h
    }

    /// The inertial angular momentum C_IB H, ECI axes, N·m·s.
    pub fn angular_momentum_inertial(&self, x: &NonlinearState) -> Vector3<f64> {
        inertial_from_body(&quat(x)) * self.angular_momentum_body(x)
    }

    /// Kinetic energy T = ½ ωᵀ J ω + I_S Ω ω_y + ½ I_S Ω², J.
    pub fn kinetic_energy_j(&self, x: &NonlinearState) -> f64 {
        let w = Vector3::new(x[RATE], x[RATE + 1], x[RATE + 2]);
        let is = self.params.is_rotor_kgm2();
        0.5 * w.dot(&(self.inertia_kgm2 * w)) + is * x[ROTOR] * (w.y + 0.5 * x[ROTOR])
    }

    /// Nutation angle atan(|H_⊥| / H_y) of the body-axis momentum (H_⊥ = (H_x, H_z)), rad.
    pub fn nutation_angle_rad(&self, x: &NonlinearState) -> f64 {
        let h = self.angular_momentum_body(x);
        h.x.hypot(h.z).atan2(h.y)
    }

    /// The right-hand side ẋ at armature-voltage deviation `delta_e_v` (module docs). No
    /// allocation.
    #[inline]
    pub fn rhs(&self, x: &NonlinearState, orbit: &OrbitSample, delta_e_v: f64) -> NonlinearState {
        let c_bi = inertial_from_body(&quat(x)).transpose();
        self.rhs_with_attitude(x, &c_bi, orbit, delta_e_v)
    }

    /// [`Self::rhs`] with C_BI = `body_from_inertial` of `x`'s quaternion already computed
    /// (callers that also need the attitude for sensing compute it once).
    #[inline(always)]
    pub fn rhs_with_attitude(
        &self,
        x: &NonlinearState,
        body_from_inertial: &Matrix3<f64>,
        orbit: &OrbitSample,
        delta_e_v: f64,
    ) -> NonlinearState {
        self.rhs_with_torques(
            x,
            body_from_inertial,
            orbit,
            delta_e_v,
            &Vector3::zeros(),
            0.0,
        )
    }

    /// [`Self::rhs_with_attitude`] with an external torque: `external_nm` on the whole vehicle
    /// (body axes) of which `rotor_axial_nm` about +Y acts on the rotor (a rotor-mounted
    /// thruster's spin-axis component, [`super::thrusters`]). The whole-vehicle row gains
    /// T_ext and the rotor row T_ra, so after the elimination of Ω̇ (module docs)
    /// `J_p ω̇ = −ω × H + T_gg + T_ext − (T_m + T_ra) ŷ` and `Ω̇ = (T_m + T_ra)/I_S − ω̇_y`.
    #[inline(always)]
    pub fn rhs_with_torques(
        &self,
        x: &NonlinearState,
        body_from_inertial: &Matrix3<f64>,
        orbit: &OrbitSample,
        delta_e_v: f64,
        external_nm: &Vector3<f64>,
        rotor_axial_nm: f64,
    ) -> NonlinearState {
        // Scalar arithmetic on values in registers (the 3-vectors as arrays, every product
        // in nalgebra's order: m·v = Σ_j m_{:,j} v_j, j = 0, 1, 2, the inertias' zeros
        // skipped, `XPrincipal`): the same sums as the nalgebra form (`tests::rhs_reference`),
        // without the temporaries it passes through memory between separate functions.
        let [q0, q1, q2, q3, wx, wy, wz, om] = *x;
        let w = [wx, wy, wz];
        let tm = self.motor_torque_nm(delta_e_v, om) + rotor_axial_nm;
        let j = &self.inertia;
        let mut h = j.apply(w);
        h[1] += self.params.is_rotor_kgm2() * om;
        let wxh = cross(w, h);
        let mut torque = [
            -wxh[0] + external_nm.x,
            -wxh[1] + external_nm.y,
            -wxh[2] + external_nm.z,
        ];
        if self.options.gravity_gradient {
            // T_gg = 3 w2 ĉ × J ĉ, ĉ = C_BI R̂ (gravity_gradient::torque_nm).
            let r = &orbit.r_hat_eci;
            let c = mat_vec(body_from_inertial, [r.x, r.y, r.z]);
            let g = cross(c, j.apply(c));
            let k = 3.0 * orbit.w2_rad2_s2;
            for n in 0..3 {
                torque[n] += k * g[n];
            }
        }
        torque[1] -= tm;
        let wdot = self.platform_inv.apply(torque);
        let omega_dot = tm / self.params.is_rotor_kgm2() - wdot[1];
        // q̇ = ½ q ⊗ (0, ω) (attitude::quaternion_rate) + κ (1 − |q|²) q.
        let vd = cross([q1, q2, q3], w);
        let vdot = q1 * wx + q2 * wy + q3 * wz;
        let n2 = q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3;
        let restore = QUATERNION_NORM_GAIN_PER_S * (1.0 - n2);
        [
            -0.5 * vdot + restore * q0,
            0.5 * (q0 * wx + vd[0]) + restore * q1,
            0.5 * (q0 * wy + vd[1]) + restore * q2,
            0.5 * (q0 * wz + vd[2]) + restore * q3,
            wdot[0],
            wdot[1],
            wdot[2],
            omega_dot,
        ]
    }

    /// C_BS = C_BI C_IS at attitude `x` and orbit sample `orbit`.
    pub fn body_from_stability(x: &NonlinearState, orbit: &OrbitSample) -> Matrix3<f64> {
        inertial_from_body(&quat(x)).transpose() * orbit.eci_from_stability
    }

    /// Euler angles (φ, θ, ψ) of the body relative to S, rad.
    pub fn euler_angles_rad(
        x: &NonlinearState,
        orbit: &OrbitSample,
        seq: EulerSequence,
    ) -> Vector3<f64> {
        seq.angles_from_dcm(&Self::body_from_stability(x, orbit))
    }

    /// The linear models' state [p q r φ θ ψ δΩ] of `x`: p, r = ω_x, ω_z; q = ω_y − n0;
    /// angles relative to S; δΩ = Ω − Ω_R0.
    pub fn linear_state(
        &self,
        x: &NonlinearState,
        orbit: &OrbitSample,
        seq: EulerSequence,
    ) -> SVector<f64, CONSISTENT_STATES> {
        let a = Self::euler_angles_rad(x, orbit, seq);
        let mut out = SVector::<f64, CONSISTENT_STATES>::zeros();
        out[P] = x[RATE];
        out[Q] = x[RATE + 1] - self.params.mean_motion_rad_s();
        out[R] = x[RATE + 2];
        out[PHI] = a[0];
        out[THETA] = a[1];
        out[PSI] = a[2];
        out[DELTA_OMEGA] = x[ROTOR] - self.params.rotor_rate_rel_platform_rad_s();
        out
    }

    /// The nonlinear state whose [`Self::linear_state`] is `lin` (the inverse map).
    pub fn state_from_linear(
        &self,
        lin: &SVector<f64, CONSISTENT_STATES>,
        orbit: &OrbitSample,
        seq: EulerSequence,
    ) -> NonlinearState {
        let c_bs = seq.dcm(&Vector3::new(lin[PHI], lin[THETA], lin[PSI]));
        let c_ib = orbit.eci_from_stability * c_bs.transpose();
        let q = quaternion_from_inertial_from_body(&c_ib);
        [
            q[0],
            q[1],
            q[2],
            q[3],
            lin[P],
            lin[Q] + self.params.mean_motion_rad_s(),
            lin[R],
            lin[DELTA_OMEGA] + self.params.rotor_rate_rel_platform_rad_s(),
        ]
    }

    /// ẋ of the linear models' state at nonlinear state `x`: [ω̇, (φ̇, θ̇, ψ̇), Ω̇], with the angle
    /// rates from ω_B/S = ω − C_BS (0, frame rate, 0). `None` at gimbal lock.
    pub fn linear_state_rate(
        &self,
        x: &NonlinearState,
        orbit: &OrbitSample,
        seq: EulerSequence,
        delta_e_v: f64,
    ) -> Option<SVector<f64, CONSISTENT_STATES>> {
        let f = self.rhs(x, orbit, delta_e_v);
        let c_bs = Self::body_from_stability(x, orbit);
        let angles = seq.angles_from_dcm(&c_bs);
        let w = Vector3::new(x[RATE], x[RATE + 1], x[RATE + 2]);
        let w_bs = w - c_bs * Vector3::new(0.0, orbit.frame_rate_rad_s, 0.0);
        let rates = seq.angle_rates(&angles, &w_bs)?;
        let mut out = SVector::<f64, CONSISTENT_STATES>::zeros();
        out[P] = f[RATE];
        out[Q] = f[RATE + 1];
        out[R] = f[RATE + 2];
        out[PHI] = rates[0];
        out[THETA] = rates[1];
        out[PSI] = rates[2];
        out[DELTA_OMEGA] = f[ROTOR];
        Some(out)
    }
}

#[inline]
fn quat(x: &NonlinearState) -> [f64; 4] {
    [x[QUAT], x[QUAT + 1], x[QUAT + 2], x[QUAT + 3]]
}

/// m·v summed as nalgebra does (column by column): (m_i0 v0 + m_i1 v1) + m_i2 v2.
#[inline(always)]
fn mat_vec(m: &Matrix3<f64>, v: [f64; 3]) -> [f64; 3] {
    let row = |i: usize| m[(i, 0)] * v[0] + m[(i, 1)] * v[1] + m[(i, 2)] * v[2];
    [row(0), row(1), row(2)]
}

/// a × b as nalgebra forms it.
#[inline(always)]
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::identify::dimensional_example;
    use crate::nonlinear::attitude::quaternion_rate;

    /// The right-hand side as first written (nalgebra vectors, `gravity_gradient::torque_nm`,
    /// `DespinMotor::torque_nm`, `quaternion_rate`): the reference of the scalar form.
    fn rhs_reference(
        m: &NonlinearModel,
        x: &NonlinearState,
        c_bi: &Matrix3<f64>,
        orbit: &OrbitSample,
        delta_e_v: f64,
        external_nm: &Vector3<f64>,
        rotor_axial_nm: f64,
    ) -> NonlinearState {
        let q = quat(x);
        let w = Vector3::new(x[RATE], x[RATE + 1], x[RATE + 2]);
        let motor = match m.options.motor {
            MotorDrive::Driven => m.motor.torque_nm(m.nominal_voltage_v + delta_e_v, x[ROTOR]),
            MotorDrive::OpenCircuit => -m.motor.friction_nms_per_rad * x[ROTOR],
            MotorDrive::Off => 0.0,
        };
        let tm = motor + rotor_axial_nm;
        let mut torque = -w.cross(&m.angular_momentum_body(x)) + external_nm;
        if m.options.gravity_gradient {
            let c = c_bi * orbit.r_hat_eci;
            torque += gravity_gradient::torque_nm(&m.inertia_kgm2, &c, orbit.w2_rad2_s2);
        }
        torque.y -= tm;
        let wdot = m.platform_inertia_inv * torque;
        let omega_dot = tm / m.params.is_rotor_kgm2() - wdot.y;
        let mut qd = quaternion_rate(&q, &w);
        let n2 = q.iter().map(|v| v * v).sum::<f64>();
        let restore = QUATERNION_NORM_GAIN_PER_S * (1.0 - n2);
        for n in 0..4 {
            qd[n] += restore * q[n];
        }
        [
            qd[0], qd[1], qd[2], qd[3], wdot.x, wdot.y, wdot.z, omega_dot,
        ]
    }

    #[test]
    fn scalar_rhs_equals_the_nalgebra_form() {
        // The same operations in the same order (Rust neither reassociates nor contracts
        // floating-point expressions), so the same bits: asserted exactly. Should nalgebra
        // ever reorder its sums, the difference would be rounding (a few ulps of each
        // component's terms) and this tolerance would have to say so.
        let p = dimensional_example().expect("identifies");
        let base = NonlinearModel::new(
            &p,
            split_motor(&p, 0.02).expect("c < k"),
            NonlinearOptions::default(),
        );
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut u = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for motor in [MotorDrive::Driven, MotorDrive::OpenCircuit, MotorDrive::Off] {
            for gravity_gradient in [true, false] {
                let m = base.with_options(NonlinearOptions {
                    gravity_gradient,
                    motor,
                });
                for _ in 0..200 {
                    // A quaternion off the unit sphere by up to 1e-3 (the restoring term acts),
                    // rates up to 0.1 rad/s, the rotor near Ω_R0.
                    let q = [1.0 + 1e-3 * u(), 0.3 * u(), 0.3 * u(), 0.3 * u()];
                    let x = [
                        q[0],
                        q[1],
                        q[2],
                        q[3],
                        0.1 * u(),
                        1e-3 + 0.1 * u(),
                        0.1 * u(),
                        p.rotor_rate_rel_platform_rad_s() + 0.1 * u(),
                    ];
                    let c_bi = inertial_from_body(&q).transpose();
                    let r = Vector3::new(u(), u(), u()).normalize();
                    let orbit = OrbitSample {
                        w2_rad2_s2: 1.3e-6 * (1.0 + 0.5 * u()),
                        r_hat_eci: r,
                        eci_from_stability: Matrix3::identity(),
                        frame_rate_rad_s: 1e-3,
                    };
                    let ext = Vector3::new(u(), u(), u());
                    let (de, axial) = (2.0 * u(), 0.5 * u());
                    let want = rhs_reference(&m, &x, &c_bi, &orbit, de, &ext, axial);
                    let got = m.rhs_with_torques(&x, &c_bi, &orbit, de, &ext, axial);
                    assert_eq!(got, want, "{motor:?}, gravity gradient {gravity_gradient}");
                }
            }
        }
    }

    #[test]
    fn motor_drives_give_their_torques() {
        let p = dimensional_example().expect("identifies");
        let motor = split_motor(&p, 0.03).expect("c < k");
        let m = NonlinearModel::new(&p, motor, NonlinearOptions::default());
        let om = p.rotor_rate_rel_platform_rad_s();
        // Driven at e0: zero torque at Ω_R0; b δe − k δΩ nearby (rounding of ~1 N·m terms).
        assert!(m.motor_torque_nm(0.0, om).abs() < 1e-13);
        let t = m.motor_torque_nm(2.0, om + 0.1);
        let want = p.motor_gain_nm_per_v() * 2.0 - p.motor_damping_nms_per_rad() * 0.1;
        assert!((t - want).abs() < 1e-13);
        let open = m.with_options(NonlinearOptions {
            motor: MotorDrive::OpenCircuit,
            ..NonlinearOptions::default()
        });
        assert_eq!(open.motor_torque_nm(5.0, om), -0.03 * om);
        let off = m.with_options(NonlinearOptions {
            motor: MotorDrive::Off,
            ..NonlinearOptions::default()
        });
        assert_eq!(off.motor_torque_nm(5.0, om), 0.0);
    }

    #[test]
    fn nominal_state_has_the_roll_bias_and_zero_nutation_momentum_but_i_yz() {
        let p = dimensional_example().expect("identifies");
        let m = NonlinearModel::from_params(&p).expect("k > 0");
        let x = [
            1.0,
            0.0,
            0.0,
            0.0,
            0.0,
            p.mean_motion_rad_s(),
            0.0,
            p.rotor_rate_rel_platform_rad_s(),
        ];
        // H = (0, J_y n0 + h, I_YZ n0): nutation angle atan(I_YZ n0 / (J_y n0 + h)).
        let n0 = p.mean_motion_rad_s();
        let want =
            (p.iyz_platform_kgm2() * n0).atan2(p.jy_total_kgm2() * n0 + p.rotor_momentum_rel_nms());
        assert!((m.nutation_angle_rad(&x) - want).abs() < 1e-18);
    }
}
