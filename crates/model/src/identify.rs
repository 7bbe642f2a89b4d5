//! Recovering Palapa B2R's grouped parameters from the paper's printed numbers
//! (docs/physics.md §3).
//!
//! Axes as in [`crate::params`]: Z nadir, Y = +orbit normal (spin/pitch), X = Y × Z; I_YZ and h
//! come out positive (rotor spinning along +Y, the sense of the orbit rate).
//!
//! A and B depend only on inertia ratios, so the identification normalises J_z = 1 kg·m². The
//! seven unknowns I_YZ, I_Y, h, J_x, I_S, b, k (over J_z) come from seven printed elements;
//! A32 and A33 are left over as checks. Each step inverts one formula of
//! [`crate::paper_form`] (physically consistent signs):
//! ```text
//! 1. I_YZ/J_z        = −B31/B21                      (check: −A32/A22)
//! 2. I_YZ/I_Y        = −A21/A31       → I_Y/J_z,  Δ/J_z² = I_Y/J_z − (I_YZ/J_z)²
//! 3. h/J_z           = −A31 (Δ/J_z²)/(I_Y/J_z)
//! 4. J_x/J_z         = (h/J_z)/A13
//! 5. (I_Y+I_S)/I_YZ  = A22/A23        → I_S/J_z
//! 6. Ω_R0            = h/I_S           (relative to the platform: the n0 → 0 model cannot tell)
//! 7. b/J_z           = −B21 Δ/J_z²
//! 8. k/J_z           = −A22 (Δ/J_z²)/f,   f = (I_Y+I_S)/I_S
//! 9. G_X/J_z         = −A14 J_x/J_z
//! 10. (G_Y, G_Z)/J_z from A25 = (−J_z G_Y + I_YZ G_Z)/Δ and A35 = (I_YZ G_Y ∓ I_Y G_Z)/Δ
//!     (− corrected, + as printed; the printed reading gives G_Z < 0, against the sign of the
//!     textbook 3n² I_YZ > 0: finding F3).
//! ```
//! Results for Eq. 6 / Eq. 3 (checked against tests/oracles/dualspin_consistent.json):
//! I_YZ/J_z = 0.034626, I_Y/J_z = 0.28054, h/J_z = 4.01537 s⁻¹, J_x/J_z = 1.08193,
//! I_S/J_z = 0.69718, Ω_R0 = 5.7595 rad/s = 55.0 rpm, b/J_z = 1.4307e−4, k/J_z = 1.9349e−4,
//! G_X/J_z = 6.694e−7 s⁻² = 0.885 n0², (G_Y, G_Z)/J_z = (−2.000e−7, +1.090e−7) corrected.

use crate::DualspinError;
use crate::paper::{EQ6, ORBIT_PERIOD_S};
use crate::paper_form::PaperElements;
use crate::params::{GravityGradientCoeffs, ParamValues, PhysicalParams};
use serde::Serialize;

/// Rotor momentum of the dimensional example, N·m·s: Smay (1981) gives about 1500 ft·lbf·s for
/// the Hughes gyrostat class (1500 × 1.35582 = 2033.7, rounded as in docs/physics.md §3).
pub const EXAMPLE_ROTOR_MOMENTUM_NMS: f64 = 2034.0;

/// How to read the printed A35 formula when identifying G_Y, G_Z.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum A35Reading {
    /// A35 = (I_YZ G_Y − I_Y G_Z)/Δ (the physically consistent form).
    Corrected,
    /// A35 = I_YZ/Δ·G_Y − (−I_Y/Δ)·G_Z, literally as printed.
    AsPrinted,
}

/// The outcome of an identification: the parameters (J_z = 1 kg·m²) and the left-over checks.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Identification {
    /// Identified parameters, normalised to J_z = 1 kg·m² (gravity-gradient G's from the
    /// requested A35 reading, n0 as given).
    pub params: PhysicalParams,
    /// Check of step 1: I_YZ/J_z from −A32/A22.
    pub iyz_over_jz_from_a32: f64,
    /// A32 predicted by the identified parameters (compare with the printed value).
    pub a32_predicted: f64,
    /// A33 predicted by the identified parameters (the printed value has the wrong sign).
    pub a33_predicted: f64,
}

/// Identifies the grouped parameters from printed elements (module docs, steps 1–10).
pub fn identify(
    printed: &PaperElements,
    mean_motion_rad_s: f64,
    a35: A35Reading,
) -> Result<Identification, DualspinError> {
    let div = |num: f64, den: f64, step: &'static str| {
        if den == 0.0 {
            Err(DualspinError::Unidentifiable { step })
        } else {
            Ok(num / den)
        }
    };
    let e = printed;
    let iyz = -div(e.b31, e.b21, "I_YZ/J_z = -B31/B21")?;
    let iyz_over_iy = -div(e.a21, e.a31, "I_YZ/I_Y = -A21/A31")?;
    let iy = div(iyz, iyz_over_iy, "I_Y/J_z")?;
    let delta = iy - iyz * iyz;
    let h = -div(e.a31 * delta, iy, "h/J_z")?;
    let jx = div(h, e.a13, "J_x/J_z = (h/J_z)/A13")?;
    let jy_over_iyz = div(e.a22, e.a23, "(I_Y+I_S)/I_YZ = A22/A23")?;
    let is = jy_over_iyz * iyz - iy;
    let omega = div(h, is, "Omega_R0 = h/I_S")?;
    let b = -e.b21 * delta;
    let f = div(iy + is, is, "f = (I_Y+I_S)/I_S")?;
    let k = -e.a22 * delta / f;
    let gx = -e.a14 * jx;
    // Solve [[−1, I_YZ], [I_YZ, s I_Y]] (G_Y, G_Z) = Δ (A25, A35), s = −1 corrected, +1 printed.
    let s = match a35 {
        A35Reading::Corrected => -1.0,
        A35Reading::AsPrinted => 1.0,
    };
    let det = -s * iy - iyz * iyz;
    let (r1, r2) = (delta * e.a25, delta * e.a35);
    let gy = div(s * iy * r1 - iyz * r2, det, "G_Y, G_Z from A25, A35")?;
    let gz = div(-r2 - iyz * r1, det, "G_Y, G_Z from A25, A35")?;
    let params = PhysicalParams::new(ParamValues {
        jx_kgm2: jx,
        jz_kgm2: 1.0,
        iy_platform_kgm2: iy,
        is_rotor_kgm2: is,
        iyz_platform_kgm2: iyz,
        rotor_rate_rel_platform_rad_s: omega,
        motor_gain_nm_per_v: b,
        motor_damping_nms_per_rad: k,
        paper_gg: GravityGradientCoeffs {
            gx_nm_per_rad: gx,
            gy_nm_per_rad: gy,
            gz_nm_per_rad: gz,
        },
        mean_motion_rad_s,
    })?;
    Ok(Identification {
        params,
        iyz_over_jz_from_a32: -div(e.a32, e.a22, "check -A32/A22")?,
        a32_predicted: iyz * k * f / delta,
        a33_predicted: iyz * iyz * k / (is * delta),
    })
}

/// The paper's orbit mean motion n0 = 2π / 7225.67 s, rad/s.
pub fn paper_mean_motion_rad_s() -> f64 {
    std::f64::consts::TAU / ORBIT_PERIOD_S
}

/// The reconstructed Palapa B2R set: [`identify`] applied to the printed Eq. 6 / Eq. 3 with the
/// corrected A35 and n0 = 2π/7225.67 s. Normalised to J_z = 1 kg·m².
pub fn identify_from_paper() -> Result<Identification, DualspinError> {
    identify(&EQ6, paper_mean_motion_rad_s(), A35Reading::Corrected)
}

/// The dimensional example of docs/physics.md §3: the reconstructed set scaled so that the rotor
/// momentum is h = [`EXAMPLE_ROTOR_MOMENTUM_NMS`] (J_z ≈ 506.5 kg·m², J_x ≈ 548 kg·m²,
/// I_Y ≈ 142 kg·m², I_S ≈ 353 kg·m², I_YZ ≈ 17.5 kg·m², b ≈ 0.0725 N·m/V, k ≈ 0.098 N·m·s/rad).
pub fn dimensional_example() -> Result<PhysicalParams, DualspinError> {
    let id = identify_from_paper()?;
    let h = id.params.rotor_momentum_rel_nms();
    id.params.scaled(EXAMPLE_ROTOR_MOMENTUM_NMS / h)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_coefficient_is_reported_not_divided() {
        let bad = PaperElements { b21: 0.0, ..EQ6 };
        assert_eq!(
            identify(&bad, 0.0, A35Reading::Corrected),
            Err(DualspinError::Unidentifiable {
                step: "I_YZ/J_z = -B31/B21"
            })
        );
    }
}
