//! Attitude conventions of the nonlinear model: the quaternion, direction-cosine matrices and
//! Euler angles of the body relative to the stability axes.
//!
//! # Quaternion
//! Hamilton product, **scalar first**, q = (q0, q1, q2, q3) = (cos(α/2), sin(α/2) â). The state
//! quaternion `q_inertial_from_body` rotates body coordinates into inertial ones,
//! v_I = q ⊗ v_B ⊗ q*, so R(q) = C_IB and C_BI = R(q)ᵀ. Kinematics with the body-axis inertial
//! rate ω: q̇ = ½ q ⊗ (0, ω) (Markley & Crassidis 2014, eq. 3.20 in Hamilton form).
//!
//! # Direction cosines and elementary rotations
//! C_XY maps Y-coordinates to X-coordinates. The elementary *frame* rotations are
//! R_n(a) = C of a frame turned by a about axis n, e.g. `R1(a) = [[1,0,0],[0,c,s],[0,−s,c]]`
//! (Hughes 1986, eq. 2.2.12).
//!
//! # Euler angles (body B relative to stability axes S)
//! C_BS = R_i(a) R_j(b) R_k(c) with (i, j, k) distinct (Tait–Bryan). [`EulerSequence`] lists the
//! three sequences of [`crate::AttitudeAngles`] that are exact parametrisations; the fourth,
//! `LinearizedDcm`, is only a first-order approximation and has no exact counterpart.
//! Extraction, with ε = +1 for a cyclic (i, j, k) and −1 otherwise:
//! ```text
//! b = asin(−ε C_ik),   a = atan2(ε C_jk, C_kk),   c = atan2(ε C_ij, C_ii)
//! ```
//! Kinematics (Hughes 1986, §2.3): ω_B/S in body axes = ȧ e_i + ḃ R_i(a) e_j + ċ R_i(a) R_j(b) e_k,
//! solved for the angle rates. Singular at b = ±90° (gimbal lock), far from this vehicle's
//! small angles.

use nalgebra::{Matrix3, Quaternion, Vector3};
use serde::{Deserialize, Serialize};

/// An exact Tait–Bryan sequence for (φ, θ, ψ) of the body relative to S.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EulerSequence {
    /// 3-2-1: C_BS = R1(φ) R2(θ) R3(ψ) (the default of [`crate::AttitudeAngles`]).
    #[default]
    Euler321,
    /// 1-2-3: C_BS = R3(ψ) R2(θ) R1(φ).
    Euler123,
    /// 2-1-3, pitch first: C_BS = R3(ψ) R1(φ) R2(θ).
    PitchFirst213,
}

impl EulerSequence {
    /// All sequences.
    pub const ALL: [EulerSequence; 3] = [
        EulerSequence::Euler321,
        EulerSequence::Euler123,
        EulerSequence::PitchFirst213,
    ];

    /// Axes (i, j, k), 0-based, of C = R_i(a) R_j(b) R_k(c), and which of (φ, θ, ψ) (indices
    /// 0, 1, 2) are a, b, c.
    fn layout(self) -> ([usize; 3], [usize; 3]) {
        match self {
            EulerSequence::Euler321 => ([0, 1, 2], [0, 1, 2]),
            EulerSequence::Euler123 => ([2, 1, 0], [2, 1, 0]),
            EulerSequence::PitchFirst213 => ([2, 0, 1], [2, 0, 1]),
        }
    }

    /// C_BS from (φ, θ, ψ), rad.
    pub fn dcm(self, angles_rad: &Vector3<f64>) -> Matrix3<f64> {
        let (axes, which) = self.layout();
        let r = |n: usize, x: f64| frame_rotation(n, x);
        r(axes[0], angles_rad[which[0]])
            * r(axes[1], angles_rad[which[1]])
            * r(axes[2], angles_rad[which[2]])
    }

    /// (φ, θ, ψ), rad, from C_BS (module docs); the middle angle in [−90°, 90°].
    pub fn angles_from_dcm(self, c: &Matrix3<f64>) -> Vector3<f64> {
        let (ax, which) = self.layout();
        let (i, j, k) = (ax[0], ax[1], ax[2]);
        let eps = cyclic_sign(ax);
        let a = (eps * c[(j, k)]).atan2(c[(k, k)]);
        let b = (-eps * c[(i, k)]).clamp(-1.0, 1.0).asin();
        let cc = (eps * c[(i, j)]).atan2(c[(i, i)]);
        let mut out = Vector3::zeros();
        out[which[0]] = a;
        out[which[1]] = b;
        out[which[2]] = cc;
        out
    }

    /// One angle of [`Self::angles_from_dcm`] (`index` 0 = φ, 1 = θ, 2 = ψ), rad, computing only
    /// that one (one asin or atan2).
    pub fn angle_from_dcm(self, c: &Matrix3<f64>, index: usize) -> f64 {
        let (ax, which) = self.layout();
        let (i, j, k) = (ax[0], ax[1], ax[2]);
        let eps = cyclic_sign(ax);
        if which[1] == index {
            (-eps * c[(i, k)]).clamp(-1.0, 1.0).asin()
        } else if which[0] == index {
            (eps * c[(j, k)]).atan2(c[(k, k)])
        } else {
            (eps * c[(i, j)]).atan2(c[(i, i)])
        }
    }

    /// [`Self::angle_from_dcm`] of the product `a · b` (C_BS = C_BI C_IS), forming only the one
    /// or two entries that angle reads instead of the whole product (a nonlinear closed loop
    /// reads its sensed angle at every right-hand side).
    #[inline]
    pub fn angle_from_product(self, a: &Matrix3<f64>, b: &Matrix3<f64>, index: usize) -> f64 {
        self.angle_reader(index).from_product(a, b)
    }

    /// What [`Self::angle_from_product`] reads for angle `index` (0 = φ, 1 = θ, 2 = ψ), decided
    /// once: a closed loop that reads the same angle at every right-hand side keeps this.
    pub fn angle_reader(self, index: usize) -> AngleReader {
        let (ax, which) = self.layout();
        let (i, j, k) = (ax[0], ax[1], ax[2]);
        let eps = cyclic_sign(ax);
        let kind = if which[1] == index {
            AngleKind::Asin { entry: (i, k) }
        } else if which[0] == index {
            AngleKind::Atan2 {
                num: (j, k),
                den: (k, k),
            }
        } else {
            AngleKind::Atan2 {
                num: (i, j),
                den: (i, i),
            }
        };
        AngleReader { kind, eps }
    }

    /// Angle rates (φ̇, θ̇, ψ̇), rad/s, from the body-axis rate of B relative to S, ω_B/S
    /// (module docs); `None` at gimbal lock.
    pub fn angle_rates(
        self,
        angles_rad: &Vector3<f64>,
        omega_bs_rad_s: &Vector3<f64>,
    ) -> Option<Vector3<f64>> {
        let (axes, which) = self.layout();
        let e = |n: usize| Vector3::ith(n, 1.0);
        let ri = frame_rotation(axes[0], angles_rad[which[0]]);
        let rj = frame_rotation(axes[1], angles_rad[which[1]]);
        let m = Matrix3::from_columns(&[e(axes[0]), ri * e(axes[1]), ri * rj * e(axes[2])]);
        let abc = m.lu().solve(omega_bs_rad_s)?;
        let mut out = Vector3::zeros();
        for n in 0..3 {
            out[which[n]] = abc[n];
        }
        Some(out)
    }
}

/// One Euler angle of a product of two DCMs, its entries chosen once
/// ([`EulerSequence::angle_reader`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AngleReader {
    kind: AngleKind,
    eps: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum AngleKind {
    /// The middle angle, asin(−ε C_rs).
    Asin { entry: (usize, usize) },
    /// An outer angle, atan2(ε C_num, C_den).
    Atan2 {
        num: (usize, usize),
        den: (usize, usize),
    },
}

impl AngleReader {
    /// The angle of C = `a · b`, rad ([`EulerSequence::angle_from_dcm`] of the product).
    #[inline]
    pub fn from_product(&self, a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
        let c = |(r, s): (usize, usize)| {
            a[(r, 0)] * b[(0, s)] + a[(r, 1)] * b[(1, s)] + a[(r, 2)] * b[(2, s)]
        };
        match self.kind {
            AngleKind::Asin { entry } => asin_clamped(-self.eps * c(entry)),
            AngleKind::Atan2 { num, den } => (self.eps * c(num)).atan2(c(den)),
        }
    }
}

/// Below this |x|, [`asin_clamped`] sums the series (its truncation bound).
pub const ASIN_SERIES_BELOW: f64 = 1e-3;

/// asin of `x` clamped to [−1, 1] (a DCM entry a rounding beyond ±1 still reads ±90°).
///
/// For |x| < [`ASIN_SERIES_BELOW`] (the small angles a sensed attitude takes) the series
/// x + x³/6 + 3x⁵/40 replaces the library call, which sits on the closed loop's critical path
/// at every right-hand side: the next term, (15/336) x⁷, is below 4.5e-20 |x| (2e-4 of the last
/// bit), and the correction x³ (1/6 + 3x²/40) < 1.7e-7 |x| carries its own few roundings at
/// 1e-7 of an ulp of x, so the sum is asin(x) rounded once: within 1 ulp of the library's
/// value (test `series_asin_is_the_library_asin`).
#[inline(always)]
pub fn asin_clamped(x: f64) -> f64 {
    if x.abs() < ASIN_SERIES_BELOW {
        let x2 = x * x;
        x + x * x2 * (1.0 / 6.0 + x2 * (3.0 / 40.0))
    } else {
        x.clamp(-1.0, 1.0).asin()
    }
}

/// +1 for a cyclic permutation of (0, 1, 2), −1 otherwise.
fn cyclic_sign(axes: [usize; 3]) -> f64 {
    if (axes[1] + 3 - axes[0]) % 3 == 1 {
        1.0
    } else {
        -1.0
    }
}

/// The elementary frame rotation R_n(x) (module docs), n = 0, 1, 2 for axes 1, 2, 3.
pub fn frame_rotation(axis: usize, x_rad: f64) -> Matrix3<f64> {
    let (s, c) = x_rad.sin_cos();
    match axis {
        0 => Matrix3::new(1.0, 0.0, 0.0, 0.0, c, s, 0.0, -s, c),
        1 => Matrix3::new(c, 0.0, -s, 0.0, 1.0, 0.0, s, 0.0, c),
        _ => Matrix3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0),
    }
}

/// C_IB = R(q) of a scalar-first Hamilton quaternion (normalised here, so a state whose norm
/// has drifted still gives a rotation).
#[inline]
pub fn inertial_from_body(q: &[f64; 4]) -> Matrix3<f64> {
    let n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    let s = 2.0 / n2;
    let (w, x, y, z) = (q[0], q[1], q[2], q[3]);
    Matrix3::new(
        1.0 - s * (y * y + z * z),
        s * (x * y - w * z),
        s * (x * z + w * y),
        s * (x * y + w * z),
        1.0 - s * (x * x + z * z),
        s * (y * z - w * x),
        s * (x * z - w * y),
        s * (y * z + w * x),
        1.0 - s * (x * x + y * y),
    )
}

/// The scalar-first unit quaternion with R(q) = `c_ib` (C_IB), scalar part ≥ 0
/// (Shepperd's method via nalgebra).
pub fn quaternion_from_inertial_from_body(c_ib: &Matrix3<f64>) -> [f64; 4] {
    let rot = nalgebra::Rotation3::from_matrix_unchecked(*c_ib);
    let uq = nalgebra::UnitQuaternion::from_rotation_matrix(&rot);
    let q: &Quaternion<f64> = uq.as_ref();
    let sign = if q.w < 0.0 { -1.0 } else { 1.0 };
    [sign * q.w, sign * q.i, sign * q.j, sign * q.k]
}

/// q̇ = ½ q ⊗ (0, ω) (module docs).
#[inline]
pub fn quaternion_rate(q: &[f64; 4], omega_rad_s: &Vector3<f64>) -> [f64; 4] {
    let (w, v) = (q[0], Vector3::new(q[1], q[2], q[3]));
    let vd = w * omega_rad_s + v.cross(omega_rad_s);
    [
        -0.5 * v.dot(omega_rad_s),
        0.5 * vd.x,
        0.5 * vd.y,
        0.5 * vd.z,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quaternion_dcm_matches_nalgebra_active_rotation() {
        // A rotation by 0.7 rad about (1, 2, 3)/√14: R(q) maps body to inertial coordinates.
        let axis = nalgebra::Unit::new_normalize(Vector3::new(1.0, 2.0, 3.0));
        let uq = nalgebra::UnitQuaternion::from_axis_angle(&axis, 0.7);
        let q = [uq.w, uq.i, uq.j, uq.k];
        let m = inertial_from_body(&q);
        // Tolerance: a few ulps of unit entries.
        assert!((m - uq.to_rotation_matrix().into_inner()).norm() < 1e-14);
        let back = quaternion_from_inertial_from_body(&m);
        for n in 0..4 {
            assert!((back[n] - q[n]).abs() < 1e-14);
        }
    }

    #[test]
    fn angle_from_product_is_the_angle_of_the_product() {
        let a = EulerSequence::Euler321.dcm(&Vector3::new(0.3, -0.2, 1.1));
        let b = EulerSequence::Euler123.dcm(&Vector3::new(-0.7, 0.4, 0.05));
        for seq in [
            EulerSequence::Euler321,
            EulerSequence::Euler123,
            EulerSequence::PitchFirst213,
        ] {
            for index in 0..3 {
                let want = seq.angle_from_dcm(&(a * b), index);
                // The same three-term sums, maybe added in another order: a few ulps.
                assert!((seq.angle_from_product(&a, &b, index) - want).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn series_asin_is_the_library_asin() {
        // Within 1 ulp of the library (both are asin(x) rounded to nearest, the library's
        // correctly rounded, the series' rounded once after an error below 1e-3 ulp: they can
        // differ only when asin(x) lies within that of a rounding midpoint). Log-spaced
        // magnitudes from 1e-300 to the threshold, both signs, and the threshold's neighbours.
        let mut differ = 0;
        let n = 200_000;
        for k in 0..=n {
            let e = -300.0 + 297.0 * f64::from(k) / f64::from(n);
            for x in [10f64.powf(e), -(10f64.powf(e) * 0.987_654_321)] {
                let (got, want) = (asin_clamped(x), x.asin());
                let ulp = want.abs() * f64::EPSILON;
                assert!((got - want).abs() <= ulp, "x = {x:e}: {got:e} vs {want:e}");
                differ += usize::from(got != want);
            }
        }
        // Nearly always the same bits (measured: 0 of 400,002 on glibc 2.36).
        assert!(differ < 40, "{differ} of {} differ", 2 * (n + 1));
        for x in [
            ASIN_SERIES_BELOW,
            -ASIN_SERIES_BELOW,
            0.5,
            -1.0,
            1.0 + 1e-15,
            2.0,
        ] {
            assert_eq!(asin_clamped(x), x.clamp(-1.0, 1.0).asin());
        }
        let below = ASIN_SERIES_BELOW * (1.0 - f64::EPSILON);
        assert!((asin_clamped(below) - below.asin()).abs() <= below * f64::EPSILON);
        assert!(asin_clamped(f64::NAN).is_nan());
        assert_eq!(asin_clamped(0.0), 0.0);
    }

    #[test]
    fn frame_rotation_is_the_transpose_of_the_active_rotation() {
        let r = frame_rotation(0, 0.3);
        let active = nalgebra::Rotation3::from_axis_angle(&Vector3::x_axis(), 0.3);
        assert!((r - active.into_inner().transpose()).norm() < 1e-15);
        // R2(θ): third row (sin θ, 0, cos θ) (Hughes eq. 2.2.12).
        let r2 = frame_rotation(1, 0.2);
        assert!((r2[(2, 0)] - 0.2f64.sin()).abs() < 1e-16);
    }

    #[test]
    fn euler321_dcm_has_the_textbook_entries() {
        // C13 = −sin θ, C23 = sin φ cos θ, C12 = cos θ sin ψ (Hughes Table 2.1, 3-2-1 body).
        let (phi, theta, psi) = (0.1, -0.2, 0.3);
        let c = EulerSequence::Euler321.dcm(&Vector3::new(phi, theta, psi));
        assert!((c[(0, 2)] + f64::sin(theta)).abs() < 1e-15);
        assert!((c[(1, 2)] - phi.sin() * theta.cos()).abs() < 1e-15);
        assert!((c[(0, 1)] - theta.cos() * psi.sin()).abs() < 1e-15);
    }
}
