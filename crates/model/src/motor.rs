//! The despin motor's separate constants and their identifiable combinations (docs/physics.md §1).
//!
//! Torque on the rotor about +Y (the platform receives the opposite torque):
//! ```text
//! T_m = N i − c Ω,   i = (e − K_V Ω)/R_dc   ⇒   T_m = b (e − K_V Ω) − c Ω = b e − k Ω
//! b = N/R_dc (N·m/V),   k = N K_V/R_dc + c (N·m·s/rad)
//! ```
//! with Ω the rotor rate relative to the platform (the back-EMF and bearing friction see the
//! relative rate). At the nominal Ω = Ω_R0 the torque vanishes for e0 = Ω_R0 (K_V + c/b) = k Ω_R0/b.
//! Only b and k enter the models ([`crate::params::PhysicalParams`]); N, K_V, R_dc and c are not
//! separately identifiable from the paper (docs/physics.md §3 gives one consistent split: c = 0,
//! N = K_V = 1.352 N·m/A, R_dc = 18.7 Ω for the dimensional example).

use crate::DualspinError;
use serde::{Deserialize, Serialize};

/// The despin motor's physical constants.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DespinMotor {
    /// N, torque constant, N·m/A.
    pub torque_const_nm_per_a: f64,
    /// K_V, back-EMF constant, V·s/rad.
    pub back_emf_v_s_per_rad: f64,
    /// R_dc, armature resistance, Ω.
    pub resistance_ohm: f64,
    /// c, viscous friction, N·m·s/rad.
    pub friction_nms_per_rad: f64,
}

impl DespinMotor {
    /// Checks that N, K_V, R_dc are positive and c non-negative, all finite.
    pub fn validated(self) -> Result<Self, DualspinError> {
        for (what, value) in [
            ("torque_const_nm_per_a", self.torque_const_nm_per_a),
            ("back_emf_v_s_per_rad", self.back_emf_v_s_per_rad),
            ("resistance_ohm", self.resistance_ohm),
            ("friction_nms_per_rad", self.friction_nms_per_rad),
        ] {
            if !value.is_finite() {
                return Err(DualspinError::NotFinite { what, value });
            }
        }
        for (what, value) in [
            ("torque_const_nm_per_a", self.torque_const_nm_per_a),
            ("back_emf_v_s_per_rad", self.back_emf_v_s_per_rad),
            ("resistance_ohm", self.resistance_ohm),
        ] {
            if value <= 0.0 {
                return Err(DualspinError::NotPositive { what, value });
            }
        }
        if self.friction_nms_per_rad < 0.0 {
            return Err(DualspinError::Negative {
                what: "friction_nms_per_rad",
                value: self.friction_nms_per_rad,
            });
        }
        Ok(self)
    }

    /// b = N/R_dc, N·m/V.
    pub fn gain_nm_per_v(&self) -> f64 {
        self.torque_const_nm_per_a / self.resistance_ohm
    }

    /// k = N K_V/R_dc + c, N·m·s/rad.
    pub fn damping_nms_per_rad(&self) -> f64 {
        self.torque_const_nm_per_a * self.back_emf_v_s_per_rad / self.resistance_ohm
            + self.friction_nms_per_rad
    }

    /// e0 = Ω (K_V + c/b): the armature voltage that holds the relative rotor rate
    /// `rotor_rate_rel_platform_rad_s` with zero net torque, V.
    pub fn nominal_voltage_v(&self, rotor_rate_rel_platform_rad_s: f64) -> f64 {
        rotor_rate_rel_platform_rad_s
            * (self.back_emf_v_s_per_rad + self.friction_nms_per_rad / self.gain_nm_per_v())
    }

    /// Torque on the rotor, T_m = b (e − K_V Ω) − c Ω, N·m.
    pub fn torque_nm(&self, voltage_v: f64, rotor_rate_rel_platform_rad_s: f64) -> f64 {
        self.gain_nm_per_v()
            * (voltage_v - self.back_emf_v_s_per_rad * rotor_rate_rel_platform_rad_s)
            - self.friction_nms_per_rad * rotor_rate_rel_platform_rad_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn physics_note_split_reproduces_b_and_k() {
        // docs/physics.md §3: c = 0, N = K_V = 1.352, R_dc = 18.7 Ω give b ≈ 0.0725, k ≈ 0.0980
        // (the note rounds; within 0.5 % of its values).
        let m = DespinMotor {
            torque_const_nm_per_a: 1.352,
            back_emf_v_s_per_rad: 1.352,
            resistance_ohm: 18.7,
            friction_nms_per_rad: 0.0,
        }
        .validated()
        .expect("valid constants");
        assert!((m.gain_nm_per_v() / 0.0725 - 1.0).abs() < 5e-3);
        assert!((m.damping_nms_per_rad() / 0.0980 - 1.0).abs() < 5e-3);
    }

    #[test]
    fn params_nominal_voltage_agrees_with_the_motor() {
        use crate::params::{GravityGradientCoeffs, ParamValues, PhysicalParams};
        let m = DespinMotor {
            torque_const_nm_per_a: 0.9,
            back_emf_v_s_per_rad: 1.1,
            resistance_ohm: 12.0,
            friction_nms_per_rad: 0.02,
        };
        let p = PhysicalParams::new(ParamValues {
            jx_kgm2: 548.0,
            jz_kgm2: 506.0,
            iy_platform_kgm2: 142.0,
            is_rotor_kgm2: 353.0,
            iyz_platform_kgm2: 17.5,
            rotor_rate_rel_platform_rad_s: 5.76,
            motor_gain_nm_per_v: m.gain_nm_per_v(),
            motor_damping_nms_per_rad: m.damping_nms_per_rad(),
            paper_gg: GravityGradientCoeffs::default(),
            mean_motion_rad_s: 0.0,
        })
        .expect("valid");
        // Two algebraic routes to e0: 1e-12 relative.
        let (a, b) = (p.nominal_voltage_v(), m.nominal_voltage_v(5.76));
        assert!((a - b).abs() < 1e-12 * b, "{a} vs {b}");
    }

    #[test]
    fn nominal_voltage_zeroes_the_torque_and_linearisation_holds() {
        let m = DespinMotor {
            torque_const_nm_per_a: 0.9,
            back_emf_v_s_per_rad: 1.1,
            resistance_ohm: 12.0,
            friction_nms_per_rad: 0.02,
        };
        let om = 5.76;
        let e0 = m.nominal_voltage_v(om);
        assert!(m.torque_nm(e0, om).abs() < 1e-14);
        // T_m is affine: δT = b δe − k δΩ exactly (up to rounding, 1e-14 N·m).
        let (de, dw) = (0.3, -0.01);
        let dt = m.torque_nm(e0 + de, om + dw);
        let want = m.gain_nm_per_v() * de - m.damping_nms_per_rad() * dw;
        assert!((dt - want).abs() < 1e-14);
        assert!(
            DespinMotor {
                resistance_ohm: 0.0,
                ..m
            }
            .validated()
            .is_err()
        );
    }
}
