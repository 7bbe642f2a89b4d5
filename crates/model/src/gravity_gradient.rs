//! Gravity-gradient torque: exact form, its linearisation, and the inclined-orbit terms.
//!
//! # Torque (point-mass Earth)
//! T_gg = 3 (μ/R³) ĉ × J ĉ, with ĉ the unit nadir vector in platform body axes and J the total
//! inertia (docs/physics.md §6; Hughes, *Spacecraft Attitude Dynamics*, gravitational torques).
//! For a small rotation Θ = (φ, θ, ψ) of the body from a reference frame in which the nadir is ĉ₀,
//! ĉ = C ĉ₀ ≈ ĉ₀ + [ĉ₀×] Θ, so T ≈ T₀ + K Θ with
//! ```text
//! T₀ = 3 w2 ĉ₀ × J ĉ₀,     K = 3 w2 ([ĉ₀×] J − [(J ĉ₀)×]) [ĉ₀×]       (w2 = μ/R³)
//! ```
//! The LVLH case ĉ₀ = (0, 0, 1) gives T₀ = (−3w2 I_YZ, 0, 0) and
//! K = 3w2 [[J_z − J_y, 0, 0], [0, J_z − J_x, 0], [0, −I_YZ, 0]] (columns φ, θ, ψ): the entries of
//! [`crate::consistent`] and [`crate::params::GravityGradientCoeffs::textbook`].
//!
//! # Inclined orbit, equatorially referenced S frame (docs/physics.md §5)
//! Spin axis kept parallel to Earth's polar axis: Y_S = +pole (the +orbit normal at i = 0), Z_S the
//! nadir's projection on the equatorial plane, X_S = Y_S × Z_S. At geocentric latitude β
//! (sin β = R_Z,I / R, north positive) the nadir is −R̂, so in S
//! ```text
//! ĉ₀ = (0, −sin β, cos β)
//! ```
//! The reconstruction note (docs/physics.md §9, item 1) wrote ĉ₀ = (0, sβ, cβ) with
//! sβ = sin β = R_Z,I/R, which points the nadir north of the equator for a satellite north of it:
//! its formulas hold with sβ = −sin β (the terms odd in β change sign: T₀ₓ's (J_z − J_y) sβ cβ,
//! K_xx's I_YZ sin 2β, K_yθ's I_YZ sβ, K_zθ's (J_x − J_y) sβ, and K_yψ, K_zψ), which is how
//! docs/physics.md §5.5 writes them. [`inclined_nadir`] uses the physical sign; the tests check
//! those closed forms and the stiffness against a finite difference of the exact torque.

use crate::params::PhysicalParams;
use nalgebra::{Matrix3, Vector3};

/// The total inertia in platform axes, J = [[J_x, 0, 0], [0, I_Y + I_S, I_YZ], [0, I_YZ, J_z]],
/// kg·m² (the rotor is axisymmetric, so J is constant in the platform frame).
pub fn total_inertia_kgm2(params: &PhysicalParams) -> Matrix3<f64> {
    let iyz = params.iyz_platform_kgm2();
    Matrix3::new(
        params.jx_kgm2(),
        0.0,
        0.0,
        0.0,
        params.jy_total_kgm2(),
        iyz,
        0.0,
        iyz,
        params.jz_kgm2(),
    )
}

/// The exact torque 3 w2 ĉ × J ĉ, N·m, for nadir unit vector `nadir_body` in body axes and
/// `w2_rad2_s2` = μ/R³.
pub fn torque_nm(
    inertia_kgm2: &Matrix3<f64>,
    nadir_body: &Vector3<f64>,
    w2_rad2_s2: f64,
) -> Vector3<f64> {
    3.0 * w2_rad2_s2 * nadir_body.cross(&(inertia_kgm2 * nadir_body))
}

/// T₀ and K of the linearisation T ≈ T₀ + K Θ about the reference nadir `nadir_ref` (module
/// docs). K in N·m/rad, columns (φ, θ, ψ).
pub fn linearised(
    inertia_kgm2: &Matrix3<f64>,
    nadir_ref: &Vector3<f64>,
    w2_rad2_s2: f64,
) -> (Vector3<f64>, Matrix3<f64>) {
    let c = nadir_ref.cross_matrix();
    let jc = (inertia_kgm2 * nadir_ref).cross_matrix();
    let k = 3.0 * w2_rad2_s2 * (c * inertia_kgm2 - jc) * c;
    (torque_nm(inertia_kgm2, nadir_ref, w2_rad2_s2), k)
}

/// The nadir in the equatorially referenced S frame at geocentric latitude `latitude_rad`
/// (north positive): ĉ₀ = (0, −sin β, cos β).
pub fn inclined_nadir(latitude_rad: f64) -> Vector3<f64> {
    Vector3::new(0.0, -latitude_rad.sin(), latitude_rad.cos())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::identify::dimensional_example;
    use nalgebra::Rotation3;

    fn j() -> Matrix3<f64> {
        total_inertia_kgm2(&dimensional_example().expect("example parameters"))
    }

    #[test]
    fn stiffness_matches_finite_difference_of_exact_torque() {
        let j = j();
        let w2 = 7.5614e-7;
        for beta in [0.0, 0.3, -0.45, 1.0] {
            let c0 = inclined_nadir(beta);
            let (t0, k) = linearised(&j, &c0, w2);
            assert!((t0 - torque_nm(&j, &c0, w2)).norm() == 0.0);
            // Central difference with step 1e-6 rad: truncation ~ h² |T''| ~ 1e-12 |T|, rounding
            // ~ eps |T| / h ~ 1e-10 |T|; compare to 1e-7 of the stiffness scale.
            let h = 1e-6;
            let scale = k.norm().max(1e-30);
            for col in 0..3 {
                let mut d = Vector3::zeros();
                d[col] = h;
                // Body rotated by Θ from S: ĉ_B = C_BS ĉ₀ with C_BS = exp(−[Θ×]).
                let cp = Rotation3::new(-d) * c0;
                let cm = Rotation3::new(d) * c0;
                let fd = (torque_nm(&j, &cp, w2) - torque_nm(&j, &cm, w2)) / (2.0 * h);
                for row in 0..3 {
                    assert!(
                        (fd[row] - k[(row, col)]).abs() < 1e-7 * scale,
                        "beta {beta} K[{row}][{col}]: fd {} vs {}",
                        fd[row],
                        k[(row, col)]
                    );
                }
            }
        }
    }

    #[test]
    fn lvlh_case_is_the_textbook_stiffness() {
        let j = j();
        let w2 = 2.0;
        let (t0, k) = linearised(&j, &Vector3::z(), w2);
        let (jx, jy, jz, iyz) = (j[(0, 0)], j[(1, 1)], j[(2, 2)], j[(1, 2)]);
        // Exact in floating point up to a few roundings: 1e-12 relative.
        let want = 3.0 * w2 * Matrix3::new(jz - jy, 0.0, 0.0, 0.0, jz - jx, 0.0, 0.0, -iyz, 0.0);
        assert!((k - want).norm() < 1e-12 * want.norm());
        assert!((t0 - Vector3::new(-3.0 * w2 * iyz, 0.0, 0.0)).norm() < 1e-12 * iyz.abs() * w2);
    }

    #[test]
    fn physics_note_closed_forms_hold_with_the_nadir_sign_corrected() {
        let j = j();
        let (jx, jy, jz, iyz) = (j[(0, 0)], j[(1, 1)], j[(2, 2)], j[(1, 2)]);
        let w2 = 1.0;
        let beta: f64 = 0.4;
        let (t0, k) = linearised(&j, &inclined_nadir(beta), w2);
        // docs/physics.md §5 formulas with sβ = −sin β, cβ = cos β.
        let (s, c) = (-beta.sin(), beta.cos());
        let (s2, c2) = (2.0 * s * c, c * c - s * s);
        let tol = 1e-12 * j.norm();
        assert!((t0[0] - 3.0 * ((jz - jy) * s * c - iyz * c2)).abs() < tol);
        assert!((k[(0, 0)] - 3.0 * ((jz - jy) * c2 + 2.0 * iyz * s2)).abs() < tol);
        let kyt = 3.0 * c * (iyz * s + (jz - jx) * c);
        assert!((k[(1, 1)] - kyt).abs() < tol);
        assert!((k[(1, 2)] + s / c * kyt).abs() < tol);
        let kzt = 3.0 * c * ((jx - jy) * s - iyz * c);
        assert!((k[(2, 1)] - kzt).abs() < tol);
        assert!((k[(2, 2)] + s / c * kzt).abs() < tol);
        // With the reconstruction note's literal sign (sβ = +sin β, docs/physics.md §9) the roll
        // bias differs: the sign matters.
        let lit = 3.0 * ((jz - jy) * beta.sin() * c - iyz * c2);
        assert!((t0[0] - lit).abs() > 1e-3 * t0[0].abs());
    }

    #[test]
    fn nadir_points_south_when_north_of_the_equator() {
        // Y_S is the north pole; a satellite at +30° latitude sees the Earth's centre southward.
        let c = inclined_nadir(30f64.to_radians());
        assert!(c[1] < 0.0 && c[2] > 0.0);
        assert!((c.norm() - 1.0).abs() < 1e-15);
    }
}
