//! Property tests (deterministic seed): scale invariance, the reduction identity and the
//! paper-fidelity time-varying form, over random valid parameter sets.

use model::consistent::ConsistentModel;
use model::paper_form::{PaperElements, PaperGravityGradient};
use model::params::{GravityGradientCoeffs, ParamValues, PhysicalParams};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

fn config() -> Config {
    Config {
        cases: 128,
        rng_seed: RngSeed::Fixed(0x0d0a_1591),
        failure_persistence: None,
        ..Config::default()
    }
}

prop_compose! {
    /// Random vehicles around the reconstructed set: every inertia within a factor ~3, I_YZ
    /// small enough that Δ > 0, either rotor sense, orbit rate up to LEO values; candidates
    /// that are no rigid body (triangle inequality) are filtered out by [`vehicle`].
    fn vehicle_candidate()(
        jx in 0.5f64..3.0, jz in 0.5f64..3.0, iy in 0.1f64..1.0, is in 0.2f64..2.0,
        iyz_frac in -0.9f64..0.9, omega in prop_oneof![-10.0f64..-1.0, 1.0f64..10.0],
        b in 1e-5f64..1e-3, k in 0.0f64..1e-3, n0 in 0.0f64..1.2e-3,
        gx in -1e-6f64..1e-6, gy in -1e-6f64..1e-6, gz in -1e-6f64..1e-6,
    ) -> Option<PhysicalParams> {
        match PhysicalParams::new(ParamValues {
            jx_kgm2: jx,
            jz_kgm2: jz,
            iy_platform_kgm2: iy,
            is_rotor_kgm2: is,
            iyz_platform_kgm2: iyz_frac * (iy * jz).sqrt(),
            rotor_rate_rel_platform_rad_s: omega,
            motor_gain_nm_per_v: b,
            motor_damping_nms_per_rad: k,
            paper_gg: GravityGradientCoeffs { gx_nm_per_rad: gx, gy_nm_per_rad: gy, gz_nm_per_rad: gz },
            mean_motion_rad_s: n0,
        }) {
            Ok(p) => Some(p),
            Err(model::DualspinError::NotARigidBody { .. }) => None,
            Err(e) => panic!("the strategy only builds valid parameters (|iyz_frac| < 1 keeps Δ > 0): {e}"),
        }
    }
}

fn vehicle() -> impl Strategy<Value = PhysicalParams> {
    vehicle_candidate().prop_filter_map("a rigid body (triangle inequality)", |p| p)
}

proptest! {
    #![proptest_config(config())]

    /// A and B depend only on ratios: scaling every inertia, b, k and G by s changes nothing
    /// (1e-12 relative: a few roundings per entry).
    #[test]
    fn models_are_scale_invariant(p in vehicle(), s in 0.01f64..1000.0) {
        let q = p.scaled(s).expect("positive factor");
        let n0 = p.mean_motion_rad_s();
        for gg in [PaperGravityGradient::PaperCoefficients,
                   PaperGravityGradient::Textbook { w2_rad2_s2: n0 * n0 }] {
            let a = PaperElements::from_params(&p, gg);
            let b = PaperElements::from_params(&q, gg);
            for ((name, x), (_, y)) in a.entries().iter().zip(b.entries().iter()) {
                prop_assert!((x - y).abs() <= 1e-12 * x.abs() + 1e-300, "{} {} {}", name, x, y);
            }
        }
        let m = ConsistentModel::new(&p).circular();
        let ms = ConsistentModel::new(&q).circular();
        prop_assert!((m.a - ms.a).norm() <= 1e-12 * m.a.norm());
        prop_assert!((m.b - ms.b).norm() <= 1e-12 * m.b.norm());
        prop_assert!((m.bias - ms.bias).norm() <= 1e-12 * m.bias.norm() + 1e-300);
    }

    /// n0 = 0, w2 = 0 and δH_Y = 0 turn the 7-state model into the paper form, for any vehicle.
    #[test]
    fn reduction_gives_paper_form(p in vehicle()) {
        let p0 = p.with_mean_motion(0.0).expect("valid");
        let (a6, _) = ConsistentModel::new(&p0).eliminate_rotor_rate(0.0, 0.0);
        let a = PaperElements::from_params(&p0, PaperGravityGradient::None).a_matrix(0.0);
        let scale = a.norm();
        prop_assert!((a6 - a).norm() <= 1e-12 * scale, "{} vs {}", a6, a);
    }

    /// Textbook gravity gradient in the 7-state model's q̇, ṙ rows equals the paper form's
    /// A25, A35 with textbook G's (same torque, same platform inertia inversion).
    #[test]
    fn gravity_gradient_rows_agree(p in vehicle(), w2 in 0.0f64..2e-6) {
        let e = PaperElements::from_params(&p, PaperGravityGradient::Textbook { w2_rad2_s2: w2 });
        let m = ConsistentModel::new(&p);
        let d = m.a(w2, 0.0) - m.a(0.0, 0.0);
        let tol = 1e-12 * (e.a25.abs() + e.a35.abs() + e.a14.abs()) + 1e-300;
        prop_assert!((d[(1, 4)] - e.a25).abs() <= tol);
        prop_assert!((d[(2, 4)] - e.a35).abs() <= tol);
        prop_assert!((d[(0, 3)] - e.a14).abs() <= tol);
    }

    /// Paper-fidelity time-varying form: only A14, A25, A35 scale with w2/n0², δn sits at A46
    /// and −A64, and B is unchanged.
    #[test]
    fn paper_time_varying_form(p in vehicle(), ratio in 0.5f64..2.0, dn in -5e-4f64..5e-4) {
        let e = PaperElements::from_params(&p, PaperGravityGradient::PaperCoefficients);
        let (a, b) = e.time_varying(ratio, dn);
        let a0 = e.a_matrix(0.0);
        for i in 0..6 {
            for j in 0..6 {
                let want = match (i, j) {
                    (0, 3) | (1, 4) | (2, 4) => a0[(i, j)] * ratio,
                    (3, 5) => dn,
                    (5, 3) => -dn,
                    _ => a0[(i, j)],
                };
                prop_assert_eq!(a[(i, j)], want, "A[{}][{}]", i, j);
            }
        }
        prop_assert_eq!(b, e.b_matrix());
    }
}
