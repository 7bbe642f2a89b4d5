//! Pulsed axial thrusters on the spinning rotor (docs/attitude-system.md §3).
//!
//! # Geometry and torque (platform body axes, docs/physics.md §1.1)
//! A pair of axial thrusters (one firing along +Y, one along −Y) sits on the rotor at radius l
//! (the moment arm) from the spin axis. The rotor turns relative to the platform by the angle χ
//! (χ̇ = Ω, the relative rotor rate; χ = 0 puts the thruster on the platform's +X axis). A
//! rotation by χ about +Y takes X̂ to (cos χ, 0, −sin χ), so the thruster is at
//! r = l (cos χ, 0, −sin χ) and a thrust s F ŷ (s = ±1) gives the transverse torque
//! ```text
//! T = r × (s F ŷ) = s F l (sin χ, 0, cos χ)
//! ```
//! turning with the rotor: a pulse of width w centred on χ_c acts along (sin χ_c, 0, cos χ_c)
//! with the efficiency sinc(Ω w / 2) (the smear of the direction over the pulse). A thrust
//! misalignment δ (tilt towards the rotor's tangential direction) adds the axial torque
//! s F l sin δ about +Y on the rotor (it spins the rotor up or down) and scales the transverse
//! part by cos δ. An impulse-scale error multiplies F.
//!
//! # Pulses
//! A requested on-time w is quantised: below half the minimum on-time t_min nothing fires;
//! otherwise w = max(t_min, q ⌊w/q + ½⌋) with q the quantum (valve electronics). The minimum
//! impulse bit is F t_min, the minimum angular impulse F l t_min. Propellant is I/(Isp g0) with
//! g0 = 9.80665 m/s² (the standard gravity of the Isp definition).
//!
//! The thrust's force on the orbit (a Δv of F w / m per pulse) is not modelled: the orbits are
//! Keplerian.
//!
//! # Source of the defaults
//! 22 N class hydrazine thrusters, two axial and four radial, are the published reaction control
//! of the HS-376's derivative HS-393 (public descriptions of the Hughes buses); HS-376-class
//! rotors are 2.16 m in diameter (docs/physics.md §8), so an arm of 1.0 m. A 20 ms minimum on-time
//! and Isp 220 s are typical of catalytic hydrazine thrusters in pulse mode; none of these is a
//! published Palapa B2R value.

use crate::DualspinError;
use nalgebra::Vector3;
use serde::Serialize;

/// Standard gravity g0 of the specific-impulse definition, m/s².
pub const STANDARD_GRAVITY_M_S2: f64 = 9.80665;

/// The thruster pair's parameters (one typed struct, so that a dispersion study can vary it).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Thrusters {
    /// Thrust of one thruster, N.
    pub thrust_n: f64,
    /// Distance from the spin axis, m.
    pub moment_arm_m: f64,
    /// Minimum on-time t_min, s.
    pub min_on_time_s: f64,
    /// On-time quantum q, s.
    pub quantum_s: f64,
    /// Specific impulse, s.
    pub isp_s: f64,
    /// Thrust misalignment δ towards the tangential direction, degrees.
    pub misalignment_deg: f64,
    /// Impulse scale (1: nominal; a dispersion's impulse error is `scale − 1`).
    pub impulse_scale: f64,
}

impl Default for Thrusters {
    /// 22 N, 1.0 m, 20 ms minimum and quantum, Isp 220 s, aligned, nominal (module docs).
    fn default() -> Self {
        Self {
            thrust_n: 22.0,
            moment_arm_m: 1.0,
            min_on_time_s: 0.02,
            quantum_s: 0.02,
            isp_s: 220.0,
            misalignment_deg: 0.0,
            impulse_scale: 1.0,
        }
    }
}

impl Thrusters {
    /// Checks every field, naming the first bad one.
    pub fn validate(&self) -> Result<(), DualspinError> {
        let check = |name: &'static str, v: f64, ok: bool, expected: &'static str| {
            if ok && v.is_finite() {
                Ok(())
            } else {
                Err(DualspinError::InvalidParameter {
                    name,
                    reason: format!("expected {expected}, found {v}"),
                })
            }
        };
        check(
            "thrust_n",
            self.thrust_n,
            self.thrust_n > 0.0 && self.thrust_n <= 1e4,
            "a thrust in (0, 1e4] N",
        )?;
        check(
            "moment_arm_m",
            self.moment_arm_m,
            self.moment_arm_m > 0.0 && self.moment_arm_m <= 10.0,
            "an arm in (0, 10] m",
        )?;
        check(
            "min_on_time_s",
            self.min_on_time_s,
            self.min_on_time_s > 0.0 && self.min_on_time_s <= 1.0,
            "a minimum on-time in (0, 1] s",
        )?;
        check(
            "quantum_s",
            self.quantum_s,
            self.quantum_s > 0.0 && self.quantum_s <= self.min_on_time_s,
            "a quantum in (0, min_on_time_s]",
        )?;
        check(
            "isp_s",
            self.isp_s,
            self.isp_s > 0.0 && self.isp_s <= 1e5,
            "a specific impulse in (0, 1e5] s",
        )?;
        check(
            "misalignment_deg",
            self.misalignment_deg,
            self.misalignment_deg.abs() <= 10.0,
            "a misalignment within ±10°",
        )?;
        check(
            "impulse_scale",
            self.impulse_scale,
            self.impulse_scale > 0.0 && self.impulse_scale <= 2.0,
            "an impulse scale in (0, 2]",
        )
    }

    /// The thrust actually delivered, F × impulse scale, N.
    pub fn effective_thrust_n(&self) -> f64 {
        self.thrust_n * self.impulse_scale
    }

    /// Minimum impulse bit F t_min, N·s (nominal thrust).
    pub fn min_impulse_bit_n_s(&self) -> f64 {
        self.thrust_n * self.min_on_time_s
    }

    /// Minimum angular impulse F l t_min, N·m·s (nominal thrust).
    pub fn min_angular_impulse_nms(&self) -> f64 {
        self.min_impulse_bit_n_s() * self.moment_arm_m
    }

    /// The on-time a request of `requested_s` gets (module docs): 0 below t_min/2.
    pub fn quantised_on_time_s(&self, requested_s: f64) -> f64 {
        if requested_s.is_nan() || requested_s < 0.5 * self.min_on_time_s {
            return 0.0;
        }
        let q = (requested_s / self.quantum_s + 0.5).floor() * self.quantum_s;
        q.max(self.min_on_time_s)
    }

    /// The on-time that gives angular impulse `nms` (before quantisation), s.
    pub fn on_time_for_angular_impulse_s(&self, nms: f64) -> f64 {
        nms / (self.effective_thrust_n() * self.moment_arm_m)
    }

    /// Propellant for total impulse `impulse_n_s`, kg.
    pub fn propellant_kg(&self, impulse_n_s: f64) -> f64 {
        impulse_n_s / (self.isp_s * STANDARD_GRAVITY_M_S2)
    }

    /// The torque of the thruster firing with sense `sign` (±1) at rotor angle `chi_rad`:
    /// (transverse torque on the vehicle in platform axes, axial torque on the rotor), N·m.
    pub fn torque_nm(&self, sign: f64, chi_rad: f64) -> (Vector3<f64>, f64) {
        let d = self.misalignment_deg.to_radians();
        let fl = sign * self.effective_thrust_n() * self.moment_arm_m;
        let (s, c) = chi_rad.sin_cos();
        (
            Vector3::new(fl * d.cos() * s, 0.0, fl * d.cos() * c),
            fl * d.sin(),
        )
    }

    /// The rotor angle at which the thruster of sense `sign` pushes along the transverse
    /// direction at angle `angle_rad` in the platform's x–z plane, measured from +Z towards +X
    /// (the direction (sin a, 0, cos a)), in [0, 2π).
    pub fn firing_angle_rad(sign: f64, angle_rad: f64) -> f64 {
        let a = if sign >= 0.0 {
            angle_rad
        } else {
            angle_rad + std::f64::consts::PI
        };
        a.rem_euclid(std::f64::consts::TAU)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn minimum_impulse_bit_and_propellant_arithmetic() {
        let t = Thrusters::default();
        // 22 N × 0.02 s = 0.44 N·s; × 1 m = 0.44 N·m·s; 0.44 / (220 × 9.80665) = 2.0395e-4 kg.
        assert!((t.min_impulse_bit_n_s() - 0.44).abs() < 1e-15);
        assert!((t.min_angular_impulse_nms() - 0.44).abs() < 1e-15);
        assert!((t.propellant_kg(0.44) - 0.44 / 2157.463).abs() < 1e-12);
    }

    #[test]
    fn on_times_are_quantised_with_a_minimum() {
        let t = Thrusters {
            min_on_time_s: 0.03,
            quantum_s: 0.01,
            ..Thrusters::default()
        };
        assert_eq!(t.quantised_on_time_s(0.0), 0.0);
        assert_eq!(t.quantised_on_time_s(0.0149), 0.0);
        assert!((t.quantised_on_time_s(0.015) - 0.03).abs() < 1e-15);
        assert!((t.quantised_on_time_s(0.044) - 0.04).abs() < 1e-15);
        assert!((t.quantised_on_time_s(0.046) - 0.05).abs() < 1e-15);
        assert_eq!(t.quantised_on_time_s(f64::NAN), 0.0);
    }

    #[test]
    fn the_torque_turns_with_the_rotor_and_the_firing_angle_aims_it() {
        let t = Thrusters::default();
        let fl = 22.0;
        for &(sign, target) in &[(1.0, 0.3), (-1.0, 2.0), (1.0, -1.0)] {
            let chi = Thrusters::firing_angle_rad(sign, target);
            let (tq, axial) = t.torque_nm(sign, chi);
            assert!((tq - fl * Vector3::new(target.sin(), 0.0, target.cos())).norm() < 1e-12);
            assert_eq!(axial, 0.0);
        }
        let tilted = Thrusters {
            misalignment_deg: 1.0,
            ..t
        };
        let (tq, axial) = tilted.torque_nm(1.0, 0.0);
        assert!((tq.z - fl * 1f64.to_radians().cos()).abs() < 1e-12);
        assert!((axial - fl * 1f64.to_radians().sin()).abs() < 1e-12);
    }

    #[test]
    fn a_bad_field_is_named() {
        let t = Thrusters {
            quantum_s: 0.05,
            ..Thrusters::default()
        };
        assert!(t.validate().unwrap_err().to_string().contains("quantum_s"));
    }
}
