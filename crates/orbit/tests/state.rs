//! State at time t: docs/physics.md §5 ranges for e = 0.2, zero-mean δn, conservation laws,
//! consistency of rates with finite differences, frames, and the warm-started propagator.

use nalgebra::Vector3;
use orbit::{AnomalyAtEpoch, EARTH_MU_KM3_S2, Orbit, Propagator};

fn inclined(e: f64) -> Orbit {
    Orbit::from_period(
        7225.67,
        e,
        30f64.to_radians(),
        40f64.to_radians(),
        60f64.to_radians(),
        AnomalyAtEpoch::Mean(0.7),
    )
    .expect("valid elements")
}

#[test]
fn e_0_2_ranges_match_physics_md() {
    // docs/physics.md §5, e = 0.2: ν̇/n0 in [0.680, 1.531], w2/n0² in [0.579, 1.953],
    // |ν - M| <= 23.0°. Printed to 3-4 digits: tolerance 5e-4 (resp. 0.05°).
    let o = Orbit::paper(0.2, 0.0).expect("valid");
    let n0 = o.mean_motion_rad_s();
    let (mut nd_min, mut nd_max, mut w_min, mut w_max, mut dev_max) =
        (f64::MAX, f64::MIN, f64::MAX, f64::MIN, 0.0f64);
    let steps = 20_000;
    for k in 0..=steps {
        let t = o.period_s() * k as f64 / steps as f64;
        let s = o.state_at(t);
        nd_min = nd_min.min(s.nu_dot_rad_s / n0);
        nd_max = nd_max.max(s.nu_dot_rad_s / n0);
        w_min = w_min.min(s.w2_rad2_s2 / (n0 * n0));
        w_max = w_max.max(s.w2_rad2_s2 / (n0 * n0));
        dev_max = dev_max.max((s.true_anomaly_rad - s.mean_anomaly_rad).abs());
    }
    assert!((nd_min - 0.680).abs() < 5e-4, "{nd_min}");
    assert!((nd_max - 1.531).abs() < 5e-4, "{nd_max}");
    assert!((w_min - 0.579).abs() < 5e-4, "{w_min}");
    assert!((w_max - 1.953).abs() < 5e-4, "{w_max}");
    assert!(
        (dev_max.to_degrees() - 23.0).abs() < 0.05,
        "{}",
        dev_max.to_degrees()
    );
}

#[test]
fn perigee_and_apogee_closed_forms() {
    // At perigee (t = 0 in the paper orbit) ν̇ = n0 (1+e)²/(1-e²)^{3/2},
    // w2 = n0² (1+e)³/(1-e²)³; at apogee (t = T/2) the same with -e.
    for e in [0.0, 0.2, 0.9] {
        let o = Orbit::paper(e, 0.3).expect("valid");
        let n0 = o.mean_motion_rad_s();
        let q = (1.0 - e * e).powf(1.5);
        for (t, sign) in [(0.0, 1.0), (0.5 * o.period_s(), -1.0)] {
            let s = o.state_at(t);
            let c = 1.0 + sign * e;
            assert!((s.nu_dot_rad_s / (n0 * c * c / q) - 1.0).abs() < 1e-14);
            assert!((s.w2_rad2_s2 / (n0 * n0 * c * c * c / (q * q)) - 1.0).abs() < 1e-14);
            let r = o.semi_major_axis_km() * (1.0 - sign * e);
            assert!((s.radius_km / r - 1.0).abs() < 1e-15);
            assert!(s.radial_velocity_km_s.abs() < 1e-12);
        }
    }
}

#[test]
fn delta_n_has_zero_mean_over_an_orbit() {
    // δn = n0 - ν̇ integrates to n0 T - 2π = 0 over one orbit. Trapezoid rule on a periodic
    // smooth integrand converges spectrally: with 4096 points the quadrature error is far
    // below the rounding floor (~1e-15 n0).
    for e in [0.2, 0.6] {
        let o = inclined(e);
        let n0 = o.mean_motion_rad_s();
        let steps = 4096;
        let mean: f64 = (0..steps)
            .map(|k| {
                o.rates_at(o.period_s() * k as f64 / steps as f64)
                    .delta_n_rad_s
            })
            .sum::<f64>()
            / steps as f64;
        assert!(mean.abs() < 1e-12 * n0, "e={e}: mean δn/n0 = {}", mean / n0);
        // Yet δn is not small pointwise: at perigee it is n0 - 1.531 n0 for e = 0.2.
        assert!(o.rates_at(-0.7 / n0).delta_n_rad_s.abs() > 0.5 * n0);
    }
}

#[test]
fn energy_and_angular_momentum_are_conserved_to_1e_12() {
    for e in [0.0, 0.2, 0.7, 0.99] {
        let o = inclined(e);
        let energy = -EARTH_MU_KM3_S2 / (2.0 * o.semi_major_axis_km());
        let h = (EARTH_MU_KM3_S2 * o.semi_latus_rectum_km()).sqrt();
        for k in 0..2000 {
            let t = -3.0 * o.period_s() + 6.0 * o.period_s() * k as f64 / 2000.0;
            let s = o.state_at(t);
            let r = s.position_eci_km;
            let v = s.velocity_eci_km_s;
            let en = 0.5 * v.norm_squared() - EARTH_MU_KM3_S2 / r.norm();
            assert!(
                (en / energy - 1.0).abs() < 1e-12,
                "e={e} t={t}: {en} vs {energy}"
            );
            let hv = r.cross(&v);
            assert!((hv.norm() / h - 1.0).abs() < 1e-12, "e={e} t={t}");
            // Direction: the orbit normal, closed form (sin Ω sin i, -cos Ω sin i, cos i).
            let (si, ci) = 30f64.to_radians().sin_cos();
            let (so, co) = 40f64.to_radians().sin_cos();
            let w = Vector3::new(so * si, -co * si, ci);
            assert!((hv / hv.norm() - w).norm() < 1e-12);
            assert!((s.normal_eci - w).norm() < 1e-15);
            // Scalars agree with the vectors.
            assert!((r.norm() / s.radius_km - 1.0).abs() < 1e-14);
            assert!((s.z_eci_km - r.z).abs() <= 1e-15 * s.radius_km);
            assert!((s.radial_velocity_km_s - r.dot(&v) / r.norm()).abs() < 1e-12);
            assert!((s.transverse_velocity_km_s - hv.norm() / r.norm()).abs() < 1e-12);
            // sin β = sin i sin(ω + ν) = R_ZI/R.
            assert!((s.sin_beta - si * s.arg_latitude_rad.sin()).abs() < 1e-14);
            assert!((s.sin_beta - r.z / r.norm()).abs() < 1e-14);
            // α̇ = sqrt(μp) cos i / (R² cos²β).
            let cb2 = 1.0 - s.sin_beta * s.sin_beta;
            assert!(
                (s.alpha_dot_rad_s / (h * ci / (s.radius_km.powi(2) * cb2)) - 1.0).abs() < 1e-12
            );
        }
    }
}

/// Five-point central difference, error O(dt⁴ f⁽⁵⁾).
fn derivative(f: impl Fn(f64) -> f64, t: f64, dt: f64) -> f64 {
    (f(t - 2.0 * dt) - 8.0 * f(t - dt) + 8.0 * f(t + dt) - f(t + 2.0 * dt)) / (12.0 * dt)
}

#[test]
fn rates_are_derivatives_of_the_angles_and_position() {
    // dt = 1 s (n0 dt ~ 1e-3): truncation ~ (n0 dt)⁴ relative ~ 1e-12, rounding ~
    // ε |x|/dt ~ 1e-12 km/s for 8000 km; tolerance 1e-9 relative.
    let o = inclined(0.2);
    for k in 0..50 {
        let t = 173.0 * k as f64;
        let s = o.state_at(t);
        let nu_dot = derivative(|t| o.state_at(t).true_anomaly_rad, t, 1.0);
        assert!((nu_dot / s.nu_dot_rad_s - 1.0).abs() < 1e-9);
        let r_dot = derivative(|t| o.state_at(t).radius_km, t, 1.0);
        assert!((r_dot - s.radial_velocity_km_s).abs() < 1e-9);
        for j in 0..3 {
            let v = derivative(|t| o.state_at(t).position_eci_km[j], t, 1.0);
            assert!((v - s.velocity_eci_km_s[j]).abs() < 1e-9, "t={t} axis {j}");
        }
        // α = right ascension of the satellite, unwrapped locally.
        let alpha = |tt: f64| {
            let r = o.state_at(tt).position_eci_km;
            let r0 = s.position_eci_km;
            (r0.x * r.y - r0.y * r.x).atan2(r0.x * r.x + r0.y * r.y)
        };
        let a_dot = derivative(alpha, t, 1.0);
        assert!((a_dot / s.alpha_dot_rad_s - 1.0).abs() < 1e-9);
        let nu_ddot = derivative(|t| o.state_at(t).nu_dot_rad_s, t, 1.0);
        assert!((nu_ddot - s.nu_ddot_rad_s2).abs() < 1e-9 * s.nu_dot_rad_s * o.mean_motion_rad_s());
        let alpha_ddot = derivative(|t| o.state_at(t).alpha_dot_rad_s, t, 1.0);
        assert!(
            (alpha_ddot - s.alpha_ddot_rad_s2).abs()
                < 1e-9 * s.alpha_dot_rad_s * o.mean_motion_rad_s()
        );
        // w2 = μ/R³ and ν̇ = h/R².
        assert!((s.w2_rad2_s2 / (EARTH_MU_KM3_S2 / s.radius_km.powi(3)) - 1.0).abs() < 1e-14);
        let h = o.angular_momentum_km2_s();
        assert!((s.nu_dot_rad_s / (h / s.radius_km.powi(2)) - 1.0).abs() < 1e-14);
        assert!((s.delta_n_rad_s - (o.mean_motion_rad_s() - s.nu_dot_rad_s)).abs() < 1e-20);
    }
}

#[test]
fn alpha_dot_equals_nu_dot_in_the_equatorial_plane_and_departs_when_inclined() {
    let eq = Orbit::paper(0.2, 0.0).expect("valid");
    let inc = Orbit::paper(0.2, 30f64.to_radians()).expect("valid");
    let mut max_dev = 0.0f64;
    for k in 0..100 {
        let t = 72.0 * k as f64;
        let s = eq.state_at(t);
        assert!((s.alpha_dot_rad_s / s.nu_dot_rad_s - 1.0).abs() < 1e-14);
        assert_eq!(s.sin_beta, 0.0);
        let si = inc.state_at(t);
        max_dev = max_dev.max((si.alpha_dot_rad_s / si.nu_dot_rad_s - 1.0).abs());
    }
    // At i = 30° α̇/ν̇ runs between cos i and 1/cos i: a departure of ~13-15 %.
    assert!(max_dev > 0.1 && max_dev < 1.0 / 30f64.to_radians().cos() - 1.0 + 1e-12);
}

#[test]
fn stability_frames_follow_the_conventions() {
    let o = inclined(0.2);
    for k in 0..40 {
        let s = o.state_at(181.0 * k as f64);
        let c = s.eci_from_lvlh();
        // Orthonormal and right-handed.
        assert!((c.transpose() * c - nalgebra::Matrix3::identity()).norm() < 1e-14);
        assert!((c.determinant() - 1.0).abs() < 1e-14);
        // Z_S = nadir, Y_S = orbit normal, X_S has negative along-track velocity component.
        let rhat = s.position_eci_km / s.radius_km;
        assert!((c.column(2) + rhat).norm() < 1e-15);
        assert!((c.column(1) - s.normal_eci).norm() < 1e-15);
        assert!(c.column(0).dot(&s.velocity_eci_km_s) < 0.0);
        assert!((c.column(0).dot(&s.velocity_eci_km_s) + s.transverse_velocity_km_s).abs() < 1e-12);
        let q = s.eci_from_equatorial_stability();
        assert!((q.transpose() * q - nalgebra::Matrix3::identity()).norm() < 1e-14);
        assert!((q.determinant() - 1.0).abs() < 1e-14);
        // Nadir in equatorial S axes is (0, -sin β, cos β).
        let nadir_s = q.transpose() * (-rhat);
        let cb = (1.0 - s.sin_beta * s.sin_beta).sqrt();
        assert!((nadir_s - Vector3::new(0.0, -s.sin_beta, cb)).norm() < 1e-14);
    }
}

#[test]
fn propagator_matches_cold_evaluation_for_any_call_order() {
    for e in [0.0, 0.2, 0.9, 0.999] {
        let o = inclined(e);
        let mut prop = Propagator::new(o);
        assert_eq!(prop.orbit(), &o);
        // Small forward steps through several perigee passes, then backward, then jumps.
        let mut times: Vec<f64> = (0..30_000).map(|k| k as f64 * 1.7).collect();
        times.extend((0..2000).map(|k| 5000.0 - k as f64 * 3.3));
        times.extend([1e6, -2e5, 3.0, 3.0, 7225.67 * 0.5, 0.0]);
        for &t in &times {
            let warm = prop.rates_at(t);
            let cold = o.rates_at(t);
            // Both solve to the residual floor; E then agrees to ~4 ulp·cond, and the rates
            // (smooth in E, amplified by at most 3/(1 - e cos E) ≤ 3000) to 1e-12 relative.
            assert!(
                (warm.w2_rad2_s2 / cold.w2_rad2_s2 - 1.0).abs() < 1e-12,
                "e={e} t={t}"
            );
            assert!((warm.nu_dot_rad_s / cold.nu_dot_rad_s - 1.0).abs() < 1e-12);
            assert!((warm.sin_beta - cold.sin_beta).abs() < 1e-12);
            assert!((warm.radius_km / cold.radius_km - 1.0).abs() < 1e-12);
            let ws = prop.state_at(t);
            let cs = o.state_at(t);
            assert!((ws.true_anomaly_rad - cs.true_anomaly_rad).abs() < 1e-12);
            assert!((ws.position_eci_km - cs.position_eci_km).norm() < 1e-8);
            // Repeating a time re-solves from an exact guess: same value to rounding.
            assert!((ws.rates().w2_rad2_s2 / prop.rates_at(t).w2_rad2_s2 - 1.0).abs() < 1e-14);
        }
    }
}

#[test]
fn non_finite_time_gives_nan_not_a_panic() {
    let o = inclined(0.2);
    assert!(o.state_at(f64::NAN).radius_km.is_nan());
    assert!(o.rates_at(f64::INFINITY).w2_rad2_s2.is_nan());
    let mut p = Propagator::new(o);
    assert!(p.rates_at(f64::NAN).w2_rad2_s2.is_nan());
    // And it recovers on the next finite time.
    assert!((p.rates_at(10.0).w2_rad2_s2 / o.rates_at(10.0).w2_rad2_s2 - 1.0).abs() < 1e-14);
}

#[test]
fn warm_start_needs_almost_no_iterations_in_time_stepping_loops() {
    // 10 ms steps over one paper orbit (e = 0.2): the third-order guess is within ~1e-20 rad
    // of the previous root's continuation, so the residual check passes with no Halley
    // iteration except when the previous root sat near the 4εm acceptance edge (0.4 % of calls
    // observed); allow 1 %.
    let o = Orbit::paper(0.2, 30f64.to_radians()).expect("valid");
    let mut prop = Propagator::new(o);
    let steps = (o.period_s() / 0.01) as usize;
    let mut iterating = 0;
    for k in 0..steps {
        prop.rates_at(k as f64 * 0.01);
        if prop.last_iterations() > 0 {
            iterating += 1;
        }
    }
    assert!(
        iterating * 100 < steps,
        "{iterating} of {steps} calls iterated"
    );
    // Worst case: large jumps (just under the 0.1 rad warm-start limit) at e = 0.999.
    let o = inclined(0.999);
    let mut prop = Propagator::new(o);
    let dt = 0.099 / o.mean_motion_rad_s();
    let mut worst = 0;
    for k in 0..2000 {
        prop.rates_at(k as f64 * dt);
        worst = worst.max(prop.last_iterations());
    }
    assert!(worst <= 8, "worst {worst}");
}

#[test]
fn equatorial_frame_angle_departs_from_argument_of_latitude_by_at_most_4_1_deg_at_i_30() {
    // docs/physics.md §5: |α - u| up to 4.1° at i = 30°, α measured from the node. Closed form:
    // tan(α - Ω) = cos i tan u, maximal departure atan(1/sqrt(cos i)) - atan(sqrt(cos i)) = 4.117°.
    let o = inclined(0.2);
    let c = 30f64.to_radians().cos();
    let bound = ((1.0 / c.sqrt()).atan() - c.sqrt().atan()).to_degrees();
    assert!((bound - 4.1).abs() < 0.05);
    let mut worst = 0.0f64;
    for k in 0..20_000 {
        let s = o.state_at(k as f64 * o.period_s() / 20_000.0);
        let d = s.right_ascension_rad - 40f64.to_radians() - s.arg_latitude_rad;
        let d = d.sin().atan2(d.cos()).to_degrees();
        worst = worst.max(d.abs());
    }
    assert!((worst - bound).abs() < 1e-3, "{worst} vs {bound}");
}

#[test]
fn stability_frames_rotate_about_plus_y_at_nu_dot_and_alpha_dot() {
    // Poisson's equation for C = C_IS: dC/dt = C [ω×] with ω_S = (0, rate, 0), so
    // Cᵀ dC/dt must be the skew matrix of (0, rate, 0). Five-point differences with dt = 1 s
    // are accurate to ~1e-12 rad/s here; tolerance 1e-9 of the rate.
    let o = inclined(0.2);
    let skew_y = |m: nalgebra::Matrix3<f64>| (m[(0, 2)] - m[(2, 0)]) / 2.0;
    for k in 0..30 {
        let t = 241.0 * k as f64;
        let s = o.state_at(t);
        for (frame, rate) in [(0, s.nu_dot_rad_s), (1, s.alpha_dot_rad_s)] {
            let c = |tt: f64| {
                let st = o.state_at(tt);
                if frame == 0 {
                    st.eci_from_lvlh()
                } else {
                    st.eci_from_equatorial_stability()
                }
            };
            let dc = (c(t - 2.0) - 8.0 * c(t - 1.0) + 8.0 * c(t + 1.0) - c(t + 2.0)) / 12.0;
            let w = c(t).transpose() * dc;
            // [ω×] for ω = (0, w_y, 0) has (0,2) = +w_y, (2,0) = -w_y and zeros elsewhere.
            assert!(
                (skew_y(w) - rate).abs() < 1e-9 * rate.abs(),
                "frame {frame} t={t}"
            );
            let off = w[(0, 1)].abs() + w[(1, 0)].abs() + w[(1, 2)].abs() + w[(2, 1)].abs();
            assert!(off < 1e-9 * rate.abs(), "frame {frame} t={t}: {off}");
        }
    }
}
