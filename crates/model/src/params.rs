//! Physical parameters of the dual-spin vehicle, in the identifiable grouped form.
//!
//! # Axes and inertias (docs/physics.md §1, §6)
//! Platform body axes coincide with the stability axes S at the nominal: Z nadir, Y = +orbit
//! normal (the rotor's spin axis and the pitch axis), X = Y × Z (against the velocity).
//! The total inertia in platform axes (constant, the rotor being axisymmetric) is
//! ```text
//! J = [[J_x, 0, 0], [0, I_Y + I_S, I_YZ], [0, I_YZ, J_z]],   J_x = I_X + I_T,  J_z = I_Z + I_T
//! ```
//! with I_T the rotor's transverse inertia, I_Y the *platform-only* spin-axis inertia, I_S the
//! rotor's spin inertia and I_YZ the platform's product of inertia (the paper's sign: I_YZ > 0
//! for Palapa B2R). Δ = I_Y J_z − I_YZ² (the paper's Δ_I = I_Y I_Z + I_Y I_T − I_YZ²).
//! I_T cannot be separated from I_X, I_Z by the linear model, so only J_x, J_z are stored.
//!
//! # Rotor rate reading (docs/physics.md §4.12)
//! `rotor_rate_rel_platform_rad_s` is Ω_R0, the rotor rate **relative to the platform** (what a
//! despin-motor tachometer measures and what the back-EMF depends on). The rotor momentum used
//! in every model is h = I_S Ω_R0. A rotor whose *inertial* axial momentum is given instead
//! converts with [`rotor_rate_rel_from_inertial_momentum`]: Ω_R0 = h_inertial / I_S − ω_y.
//!
//! # Motor (docs/physics.md §1)
//! Torque on the rotor (the platform receives −T_m): T_m = b (e − K_V Ω) − c Ω with
//! b = N / R_dc and k = N K_V / R_dc + c; linearised δT_m = b δe − k δΩ. Only b and k are
//! identifiable.
//!
//! # Gravity-gradient coefficients as the paper uses them
//! The paper's G_X, G_Y, G_Z (N·m/rad) enter as the torque T = −(G_X φ, G_Y θ, G_Z θ)
//! (docs/physics.md §2). Their textbook values for a circular orbit with μ/R³ = w2 follow from
//! T_gg = 3 w2 ĉ × J ĉ linearised about ĉ = (0, 0, 1):
//! G_X = 3 w2 (J_y − J_z), G_Y = 3 w2 (J_x − J_z), G_Z = 3 w2 I_YZ, with J_y = I_Y + I_S the
//! *total* spin-axis inertia ([`GravityGradientCoeffs::textbook`]).

use crate::DualspinError;
use serde::{Deserialize, Serialize};

/// The paper's gravity-gradient coefficients, torque T = −(G_X φ, G_Y θ, G_Z θ), N·m/rad.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct GravityGradientCoeffs {
    /// G_X: roll stiffness, N·m/rad.
    pub gx_nm_per_rad: f64,
    /// G_Y: pitch stiffness, N·m/rad.
    pub gy_nm_per_rad: f64,
    /// G_Z: yaw torque per pitch angle, N·m/rad.
    pub gz_nm_per_rad: f64,
}

impl GravityGradientCoeffs {
    /// Textbook coefficients for μ/R³ = `w2_rad2_s2` (circular orbit: w2 = n0²), from
    /// T_gg = 3 w2 ĉ × J ĉ linearised (module docs).
    pub fn textbook(params: &PhysicalParams, w2_rad2_s2: f64) -> Self {
        let v = &params.values;
        Self {
            gx_nm_per_rad: 3.0 * w2_rad2_s2 * (params.jy_total_kgm2() - v.jz_kgm2),
            gy_nm_per_rad: 3.0 * w2_rad2_s2 * (v.jx_kgm2 - v.jz_kgm2),
            gz_nm_per_rad: 3.0 * w2_rad2_s2 * v.iyz_platform_kgm2,
        }
    }

    /// All coefficients multiplied by `factor` (scaling of an inertia set, or w2/n0²).
    pub fn scaled(&self, factor: f64) -> Self {
        Self {
            gx_nm_per_rad: self.gx_nm_per_rad * factor,
            gy_nm_per_rad: self.gy_nm_per_rad * factor,
            gz_nm_per_rad: self.gz_nm_per_rad * factor,
        }
    }
}

/// Unvalidated parameter values (e.g. parsed from a scenario file); validate with
/// [`PhysicalParams::new`]. Field docs give symbol and units; see the module docs for meaning.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ParamValues {
    /// J_x = I_X + I_T, roll-axis total inertia, kg·m².
    pub jx_kgm2: f64,
    /// J_z = I_Z + I_T, yaw-axis total inertia, kg·m².
    pub jz_kgm2: f64,
    /// I_Y, platform-only spin-axis inertia, kg·m².
    pub iy_platform_kgm2: f64,
    /// I_S, rotor spin inertia, kg·m².
    pub is_rotor_kgm2: f64,
    /// I_YZ, platform product of inertia, kg·m² (any sign).
    pub iyz_platform_kgm2: f64,
    /// Ω_R0, nominal rotor rate **relative to the platform**, rad/s (any sign; positive spins
    /// along +Y_S, the sense of the orbit rate).
    pub rotor_rate_rel_platform_rad_s: f64,
    /// b = N / R_dc, motor torque per armature volt, N·m/V.
    pub motor_gain_nm_per_v: f64,
    /// k = N K_V / R_dc + c, motor torque per rad/s of relative rotor rate, N·m·s/rad.
    pub motor_damping_nms_per_rad: f64,
    /// The paper's gravity-gradient coefficients (used by the paper-form model only).
    pub paper_gg: GravityGradientCoeffs,
    /// n0, orbital mean motion, rad/s (the nominal platform pitch rate).
    pub mean_motion_rad_s: f64,
}

/// Validated physical parameters. Invariants: all values finite; J_x, J_z, I_Y, I_S, b > 0;
/// k ≥ 0; n0 ≥ 0; Δ = I_Y J_z − I_YZ² > 0 (hence the total inertia J is positive definite).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PhysicalParams {
    values: ParamValues,
}

/// Largest rotor rate relative to the platform accepted, rad/s: ten times the HS-376 class's
/// 5.8 rad/s (55 rpm) rounded; beyond it the nutation frequency (≈ I_S Ω_R0/√(J_x J_z)) passes
/// 30 rad/s, where the scenario's output steps and the report's runs no longer resolve it.
pub const MAX_ROTOR_RATE_RAD_S: f64 = 50.0;

/// The vehicle's principal moments of inertia, ascending: the eigenvalues of the total inertia
/// in body axes (x roll, y spin, z yaw), diag(J_x, I_Y + I_S, J_z) with the product I_YZ
/// coupling y and z (the rotor is axisymmetric about y, so it adds I_S to the y moment only).
pub fn principal_moments_kgm2(v: &ParamValues) -> [f64; 3] {
    let (iy, jz, iyz) = (
        v.iy_platform_kgm2 + v.is_rotor_kgm2,
        v.jz_kgm2,
        v.iyz_platform_kgm2,
    );
    // The y–z block's eigenvalues in closed form.
    let mean = 0.5 * (iy + jz);
    let half = (0.25 * (iy - jz).powi(2) + iyz * iyz).sqrt();
    let mut m = [v.jx_kgm2, mean - half, mean + half];
    m.sort_by(f64::total_cmp);
    m
}

impl PhysicalParams {
    /// Validates `values`, naming the first bad field.
    pub fn new(values: ParamValues) -> Result<Self, DualspinError> {
        let v = &values;
        let all = [
            ("jx_kgm2", v.jx_kgm2),
            ("jz_kgm2", v.jz_kgm2),
            ("iy_platform_kgm2", v.iy_platform_kgm2),
            ("is_rotor_kgm2", v.is_rotor_kgm2),
            ("iyz_platform_kgm2", v.iyz_platform_kgm2),
            (
                "rotor_rate_rel_platform_rad_s",
                v.rotor_rate_rel_platform_rad_s,
            ),
            ("motor_gain_nm_per_v", v.motor_gain_nm_per_v),
            ("motor_damping_nms_per_rad", v.motor_damping_nms_per_rad),
            ("paper_gg.gx_nm_per_rad", v.paper_gg.gx_nm_per_rad),
            ("paper_gg.gy_nm_per_rad", v.paper_gg.gy_nm_per_rad),
            ("paper_gg.gz_nm_per_rad", v.paper_gg.gz_nm_per_rad),
            ("mean_motion_rad_s", v.mean_motion_rad_s),
        ];
        if let Some(&(what, value)) = all.iter().find(|(_, x)| !x.is_finite()) {
            return Err(DualspinError::NotFinite { what, value });
        }
        for (what, value) in [
            ("jx_kgm2", v.jx_kgm2),
            ("jz_kgm2", v.jz_kgm2),
            ("iy_platform_kgm2", v.iy_platform_kgm2),
            ("is_rotor_kgm2", v.is_rotor_kgm2),
            ("motor_gain_nm_per_v", v.motor_gain_nm_per_v),
        ] {
            if value <= 0.0 {
                return Err(DualspinError::NotPositive { what, value });
            }
        }
        for (what, value) in [
            ("motor_damping_nms_per_rad", v.motor_damping_nms_per_rad),
            ("mean_motion_rad_s", v.mean_motion_rad_s),
        ] {
            if value < 0.0 {
                return Err(DualspinError::Negative { what, value });
            }
        }
        let delta_kgm4 = v.iy_platform_kgm2 * v.jz_kgm2 - v.iyz_platform_kgm2.powi(2);
        if delta_kgm4 <= 0.0 {
            return Err(DualspinError::InertiaNotPositiveDefinite { delta_kgm4 });
        }
        let moments_kgm2 = principal_moments_kgm2(v);
        if moments_kgm2[2] > (moments_kgm2[0] + moments_kgm2[1]) * (1.0 + 1e-12) {
            return Err(DualspinError::NotARigidBody { moments_kgm2 });
        }
        if v.rotor_rate_rel_platform_rad_s.abs() > MAX_ROTOR_RATE_RAD_S {
            return Err(DualspinError::OutOfRange {
                what: "rotor_rate_rel_platform_rad_s",
                expected: "a rotor rate of at most 50 rad/s in magnitude relative to the platform (HS-376 class: 50-55 rpm = 5.2-5.8 rad/s)",
                value: v.rotor_rate_rel_platform_rad_s,
            });
        }
        Ok(Self { values })
    }

    /// The validated values.
    pub fn values(&self) -> &ParamValues {
        &self.values
    }
    /// J_x, kg·m².
    pub fn jx_kgm2(&self) -> f64 {
        self.values.jx_kgm2
    }
    /// J_z, kg·m².
    pub fn jz_kgm2(&self) -> f64 {
        self.values.jz_kgm2
    }
    /// I_Y (platform only), kg·m².
    pub fn iy_platform_kgm2(&self) -> f64 {
        self.values.iy_platform_kgm2
    }
    /// I_S, kg·m².
    pub fn is_rotor_kgm2(&self) -> f64 {
        self.values.is_rotor_kgm2
    }
    /// I_YZ, kg·m².
    pub fn iyz_platform_kgm2(&self) -> f64 {
        self.values.iyz_platform_kgm2
    }
    /// Ω_R0 relative to the platform, rad/s.
    pub fn rotor_rate_rel_platform_rad_s(&self) -> f64 {
        self.values.rotor_rate_rel_platform_rad_s
    }
    /// b = N/R_dc, N·m/V.
    pub fn motor_gain_nm_per_v(&self) -> f64 {
        self.values.motor_gain_nm_per_v
    }
    /// k = N K_V/R_dc + c, N·m·s/rad.
    pub fn motor_damping_nms_per_rad(&self) -> f64 {
        self.values.motor_damping_nms_per_rad
    }
    /// The paper's G_X, G_Y, G_Z.
    pub fn paper_gg(&self) -> GravityGradientCoeffs {
        self.values.paper_gg
    }
    /// n0, rad/s.
    pub fn mean_motion_rad_s(&self) -> f64 {
        self.values.mean_motion_rad_s
    }

    /// J_y = I_Y + I_S, total spin-axis inertia, kg·m².
    pub fn jy_total_kgm2(&self) -> f64 {
        self.values.iy_platform_kgm2 + self.values.is_rotor_kgm2
    }
    /// Δ = I_Y J_z − I_YZ², kg²·m⁴ (positive by invariant).
    pub fn delta_kgm4(&self) -> f64 {
        self.values.iy_platform_kgm2 * self.values.jz_kgm2 - self.values.iyz_platform_kgm2.powi(2)
    }
    /// f = (I_Y + I_S)/I_S, dimensionless.
    pub fn f_ratio(&self) -> f64 {
        self.jy_total_kgm2() / self.values.is_rotor_kgm2
    }
    /// h = I_S Ω_R0, rotor momentum relative to the platform, N·m·s.
    pub fn rotor_momentum_rel_nms(&self) -> f64 {
        self.values.is_rotor_kgm2 * self.values.rotor_rate_rel_platform_rad_s
    }
    /// The rotor's inertial spin rate at the orbital nominal, Ω_R0 + n0, rad/s.
    pub fn rotor_rate_inertial_rad_s(&self) -> f64 {
        self.values.rotor_rate_rel_platform_rad_s + self.values.mean_motion_rad_s
    }
    /// e0 = k Ω_R0 / b, the armature voltage holding the nominal rotor rate, V
    /// ([`crate::motor`]; δe is measured from it).
    pub fn nominal_voltage_v(&self) -> f64 {
        self.values.motor_damping_nms_per_rad * self.values.rotor_rate_rel_platform_rad_s
            / self.values.motor_gain_nm_per_v
    }
    /// Rotor rate in revolutions per minute (relative to the platform).
    pub fn rotor_rate_rel_platform_rpm(&self) -> f64 {
        self.values.rotor_rate_rel_platform_rad_s * 60.0 / std::f64::consts::TAU
    }

    /// The same vehicle with every inertia, the rotor momentum, b, k and the paper's G's
    /// multiplied by `factor` (> 0). Rates (Ω_R0, n0) are unchanged, so every A and B matrix of
    /// this crate is unchanged: they depend only on ratios.
    pub fn scaled(&self, factor: f64) -> Result<Self, DualspinError> {
        if !(factor.is_finite() && factor > 0.0) {
            return Err(DualspinError::NotPositive {
                what: "scale factor",
                value: factor,
            });
        }
        let v = self.values;
        Self::new(ParamValues {
            jx_kgm2: v.jx_kgm2 * factor,
            jz_kgm2: v.jz_kgm2 * factor,
            iy_platform_kgm2: v.iy_platform_kgm2 * factor,
            is_rotor_kgm2: v.is_rotor_kgm2 * factor,
            iyz_platform_kgm2: v.iyz_platform_kgm2 * factor,
            motor_gain_nm_per_v: v.motor_gain_nm_per_v * factor,
            motor_damping_nms_per_rad: v.motor_damping_nms_per_rad * factor,
            paper_gg: v.paper_gg.scaled(factor),
            ..v
        })
    }

    /// The same vehicle in a circular orbit of period `period_s` (> 0): n0 = 2π / period.
    pub fn with_orbit_period_s(&self, period_s: f64) -> Result<Self, DualspinError> {
        if !(period_s.is_finite() && period_s > 0.0) {
            return Err(DualspinError::NotPositive {
                what: "period_s",
                value: period_s,
            });
        }
        self.with_mean_motion(std::f64::consts::TAU / period_s)
    }

    /// The same vehicle with a different mean motion n0 (rad/s, ≥ 0).
    pub fn with_mean_motion(&self, mean_motion_rad_s: f64) -> Result<Self, DualspinError> {
        Self::new(ParamValues {
            mean_motion_rad_s,
            ..self.values
        })
    }
}

impl TryFrom<ParamValues> for PhysicalParams {
    type Error = DualspinError;
    fn try_from(values: ParamValues) -> Result<Self, Self::Error> {
        Self::new(values)
    }
}

/// Ω_R0 (relative to the platform) for a rotor whose inertial axial momentum is
/// `h_inertial_nms` = I_S (Ω_R0 + ω_y) while the platform spins at `platform_rate_rad_s` = ω_y
/// about Y (docs/physics.md §4.12): Ω_R0 = h_inertial / I_S − ω_y.
pub fn rotor_rate_rel_from_inertial_momentum(
    h_inertial_nms: f64,
    is_rotor_kgm2: f64,
    platform_rate_rad_s: f64,
) -> f64 {
    h_inertial_nms / is_rotor_kgm2 - platform_rate_rad_s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn good() -> ParamValues {
        ParamValues {
            jx_kgm2: 548.0,
            jz_kgm2: 506.0,
            iy_platform_kgm2: 142.0,
            is_rotor_kgm2: 353.0,
            iyz_platform_kgm2: 17.5,
            rotor_rate_rel_platform_rad_s: 5.76,
            motor_gain_nm_per_v: 0.0725,
            motor_damping_nms_per_rad: 0.098,
            paper_gg: GravityGradientCoeffs::default(),
            mean_motion_rad_s: 8.7e-4,
        }
    }

    #[test]
    fn validation_names_the_bad_field() {
        assert!(PhysicalParams::new(good()).is_ok());
        let e = PhysicalParams::new(ParamValues {
            is_rotor_kgm2: 0.0,
            ..good()
        });
        assert_eq!(
            e,
            Err(DualspinError::NotPositive {
                what: "is_rotor_kgm2",
                value: 0.0
            })
        );
        let e = PhysicalParams::new(ParamValues {
            jx_kgm2: f64::NAN,
            ..good()
        });
        assert!(matches!(
            e,
            Err(DualspinError::NotFinite {
                what: "jx_kgm2",
                ..
            })
        ));
        let e = PhysicalParams::new(ParamValues {
            motor_damping_nms_per_rad: -1.0,
            ..good()
        });
        assert!(matches!(
            e,
            Err(DualspinError::Negative {
                what: "motor_damping_nms_per_rad",
                ..
            })
        ));
        // I_YZ² = 142·506 + 1 > I_Y J_z: Δ = −1.
        let iyz = (142.0f64 * 506.0 + 1.0).sqrt();
        let e = PhysicalParams::new(ParamValues {
            iyz_platform_kgm2: iyz,
            ..good()
        });
        assert!(matches!(
            e,
            Err(DualspinError::InertiaNotPositiveDefinite { .. })
        ));
    }

    #[test]
    fn derived_quantities_follow_their_definitions() {
        let p = PhysicalParams::new(good()).expect("valid by construction");
        assert_eq!(p.jy_total_kgm2(), 142.0 + 353.0);
        assert_eq!(p.delta_kgm4(), 142.0 * 506.0 - 17.5 * 17.5);
        assert_eq!(p.rotor_momentum_rel_nms(), 353.0 * 5.76);
        assert_eq!(p.rotor_rate_inertial_rad_s(), 5.76 + 8.7e-4);
        // 2π rad/s is 60 rpm; tolerance: a few ulps of 60.
        let p60 = PhysicalParams::new(ParamValues {
            rotor_rate_rel_platform_rad_s: std::f64::consts::TAU,
            ..good()
        })
        .expect("valid");
        assert!((p60.rotor_rate_rel_platform_rpm() - 60.0).abs() < 1e-12);
    }

    #[test]
    fn inertial_momentum_reading_round_trips() {
        // h_inertial = I_S (Ω_rel + ω_y) inverted; exact up to rounding (1e-12 relative).
        let (is, w, om) = (353.0, 8.7e-4, 5.76);
        let h = is * (om + w);
        let back = rotor_rate_rel_from_inertial_momentum(h, is, w);
        assert!((back - om).abs() < 1e-12 * om);
    }

    #[test]
    fn textbook_gravity_gradient_coefficients() {
        let p = PhysicalParams::new(good()).expect("valid");
        let g = GravityGradientCoeffs::textbook(&p, 2.0);
        assert_eq!(g.gx_nm_per_rad, 6.0 * (495.0 - 506.0));
        assert_eq!(g.gy_nm_per_rad, 6.0 * (548.0 - 506.0));
        assert_eq!(g.gz_nm_per_rad, 6.0 * 17.5);
    }

    #[test]
    fn scaling_rejects_nonpositive_factor() {
        let p = PhysicalParams::new(good()).expect("valid");
        assert!(p.scaled(0.0).is_err());
        assert!(p.scaled(f64::INFINITY).is_err());
        assert!(p.with_orbit_period_s(0.0).is_err());
        let o = p.with_orbit_period_s(7225.67).expect("positive period");
        // n0 = 2π/T; 1e-15 relative is rounding.
        assert!((o.mean_motion_rad_s() * 7225.67 / std::f64::consts::TAU - 1.0).abs() < 1e-15);
        assert_eq!(
            PhysicalParams::try_from(good()),
            PhysicalParams::new(good())
        );
        let s = p.scaled(2.0).expect("positive factor");
        assert_eq!(s.rotor_momentum_rel_nms(), 2.0 * p.rotor_momentum_rel_nms());
    }
}
