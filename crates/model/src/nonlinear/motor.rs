//! A split of the identifiable motor constants b, k into the despin motor's physical constants
//! ([`crate::motor::DespinMotor`]: N, K_V, R_dc, c).
//!
//! Only b = N/R_dc and k = N K_V/R_dc + c are identifiable (docs/physics.md §3). [`split_motor`]
//! chooses the bearing friction c (0 ≤ c < k) and N = K_V (in SI units an ideal machine's torque
//! constant in N·m/A and back-EMF constant in V·s/rad are the same number), so
//! K_V = N = (k − c)/b and R_dc = N/b. For the paper's vehicle with c = 0: N = K_V = 1.352,
//! R_dc = 18.7 Ω (docs/physics.md §3). The motor torque on the rotor is then
//! T_m = b (e − K_V Ω) − c Ω = b e − k Ω whatever c, so the split changes no trajectory; it fixes
//! the armature current and how the dissipation divides between winding and bearing.

use crate::DualspinError;
use crate::motor::DespinMotor;
use crate::params::PhysicalParams;

/// The split of `params`' b, k with bearing friction `friction_nms_per_rad` = c and N = K_V
/// (module docs). Errors if c is negative, not finite, or not below k.
pub fn split_motor(
    params: &PhysicalParams,
    friction_nms_per_rad: f64,
) -> Result<DespinMotor, DualspinError> {
    if !friction_nms_per_rad.is_finite() {
        return Err(DualspinError::NotFinite {
            what: "friction_nms_per_rad",
            value: friction_nms_per_rad,
        });
    }
    if friction_nms_per_rad < 0.0 {
        return Err(DualspinError::Negative {
            what: "friction_nms_per_rad",
            value: friction_nms_per_rad,
        });
    }
    let b = params.motor_gain_nm_per_v();
    let electrical = params.motor_damping_nms_per_rad() - friction_nms_per_rad;
    if electrical <= 0.0 {
        return Err(DualspinError::NotPositive {
            what: "motor_damping_nms_per_rad - friction_nms_per_rad",
            value: electrical,
        });
    }
    let kv = electrical / b;
    DespinMotor {
        torque_const_nm_per_a: kv,
        back_emf_v_s_per_rad: kv,
        resistance_ohm: kv / b,
        friction_nms_per_rad,
    }
    .validated()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::identify::dimensional_example;

    #[test]
    fn split_reproduces_b_and_k_and_physics_md_numbers() {
        let p = dimensional_example().expect("example identifies");
        let m = split_motor(&p, 0.0).expect("c = 0 valid");
        // docs/physics.md §3 quotes N = K_V = 1.352 and R_dc = 18.7 Ω (3-4 digits).
        assert!((m.torque_const_nm_per_a - 1.352).abs() < 1e-3);
        assert!((m.resistance_ohm - 18.7).abs() < 0.05);
        // Round trip of the grouped parameters: rounding only (1e-14 relative).
        assert!((m.gain_nm_per_v() / p.motor_gain_nm_per_v() - 1.0).abs() < 1e-14);
        assert!((m.damping_nms_per_rad() / p.motor_damping_nms_per_rad() - 1.0).abs() < 1e-14);
        let with_friction = split_motor(&p, 0.02).expect("c < k");
        assert!(
            (with_friction.damping_nms_per_rad() / p.motor_damping_nms_per_rad() - 1.0).abs()
                < 1e-14
        );
        // Zero torque at the nominal voltage and rate (1e-12 N·m: rounding of ~1e-1 N·m terms).
        let om = p.rotor_rate_rel_platform_rad_s();
        let e0 = with_friction.nominal_voltage_v(om);
        assert!(with_friction.torque_nm(e0, om).abs() < 1e-12);
        // T_m = b e − k Ω for any e, Ω.
        let t = with_friction.torque_nm(3.0, 2.0);
        let expect = p.motor_gain_nm_per_v() * 3.0 - p.motor_damping_nms_per_rad() * 2.0;
        assert!((t - expect).abs() < 1e-14);
    }

    #[test]
    fn friction_must_stay_below_k() {
        let p = dimensional_example().expect("example identifies");
        assert!(split_motor(&p, -1.0).is_err());
        assert!(split_motor(&p, p.motor_damping_nms_per_rad()).is_err());
        assert!(split_motor(&p, f64::NAN).is_err());
    }
}
