//! The finite-difference Jacobian of the nonlinear model against the consistent 7-state model
//! and, reduced as the paper reduces it, against the paper-form model.

use model::nonlinear::{
    EulerSequence, MotorDrive, NonlinearModel, NonlinearOptions, OrbitSample, ReferenceFrame,
    linearize,
};
use model::paper_form::PaperElements;
use model::{ConsistentModel, PaperGravityGradient, dimensional_example};
use nalgebra::{Matrix3, Vector3};
use orbit::{AnomalyAtEpoch, Orbit};

/// Relative tolerance of the brief: each entry within 1e-6 of the consistent model's, relative
/// to the entry's own size or, for entries that vanish, to the largest entry of its row (a
/// finite-difference zero is ~1e-15 of the row scale, not exactly 0).
const REL_TOL: f64 = 1e-6;

fn circular_sample(n0: f64, t_s: f64, frame: ReferenceFrame) -> OrbitSample {
    let orbit = Orbit::from_period(
        std::f64::consts::TAU / n0,
        0.0,
        0.0,
        0.0,
        0.0,
        AnomalyAtEpoch::Mean(0.0),
    )
    .expect("valid circular orbit");
    OrbitSample::new(&orbit.state_at(t_s), frame)
}

fn assert_close<const R: usize, const C: usize>(
    what: &str,
    got: &nalgebra::SMatrix<f64, R, C>,
    want: &nalgebra::SMatrix<f64, R, C>,
    row_scale: &[f64],
) {
    for i in 0..R {
        for j in 0..C {
            let (g, w) = (got[(i, j)], want[(i, j)]);
            let scale = if w != 0.0 { w.abs() } else { row_scale[i] };
            assert!(
                (g - w).abs() <= REL_TOL * scale,
                "{what}[{i},{j}]: finite difference {g:e}, model {w:e}"
            );
        }
    }
}

fn row_scales<const R: usize, const C: usize>(m: &nalgebra::SMatrix<f64, R, C>) -> Vec<f64> {
    (0..R)
        .map(|i| m.row(i).iter().fold(0.0f64, |a, v| a.max(v.abs())))
        .collect()
}

#[test]
fn jacobian_equals_the_consistent_model_for_every_euler_sequence() {
    let p = dimensional_example().expect("identifies");
    let n0 = p.mean_motion_rad_s();
    let model = NonlinearModel::from_params(&p).expect("k > 0");
    // An arbitrary time on the circular orbit: the model is time-invariant in S.
    let sample = circular_sample(n0, 1234.5, ReferenceFrame::Lvlh);
    for seq in EulerSequence::ALL {
        let lin = linearize(&model, &sample, seq).expect("nominal far from gimbal lock");
        let cm = ConsistentModel::with_angles(&p, seq.into()).circular();
        assert_close("A", &lin.a, &cm.a, &row_scales(&cm.a));
        assert_close("B", &lin.b, &cm.b, &row_scales(&cm.b));
        // The bias: −(n0² + 3 n0²) I_YZ/J_x in ṗ, zero elsewhere (row scale: the bias itself).
        let bias_scale = vec![cm.bias.norm(); 7];
        let lin_bias = nalgebra::SMatrix::<f64, 7, 1>::from_column_slice(lin.bias.as_slice());
        let cm_bias = nalgebra::SMatrix::<f64, 7, 1>::from_column_slice(cm.bias.as_slice());
        assert_close("bias", &lin_bias, &cm_bias, &bias_scale);
        // Ridders' error estimates are themselves far below the tolerance.
        assert!(
            lin.a_error.amax() < 1e-10,
            "{seq:?}: {}",
            lin.a_error.amax()
        );
    }
}

#[test]
fn equatorial_frame_equals_lvlh_in_an_equatorial_orbit() {
    let p = dimensional_example().expect("identifies");
    let model = NonlinearModel::from_params(&p).expect("k > 0");
    let n0 = p.mean_motion_rad_s();
    let a = linearize(
        &model,
        &circular_sample(n0, 500.0, ReferenceFrame::Lvlh),
        EulerSequence::Euler321,
    )
    .expect("regular");
    let b = linearize(
        &model,
        &circular_sample(n0, 500.0, ReferenceFrame::Equatorial),
        EulerSequence::Euler321,
    )
    .expect("regular");
    // Same frame up to rounding of the two constructions (1e-9 of the largest entry, 1).
    assert!((a.a - b.a).amax() < 1e-9);
}

#[test]
fn paper_reduction_gives_the_paper_form_rows() {
    // The paper's reduction: n0 → 0, no gravity gradient, δΩ eliminated by δH_Y = 0.
    let p = dimensional_example()
        .expect("identifies")
        .with_mean_motion(0.0)
        .expect("n0 = 0 valid");
    let model = NonlinearModel::from_params(&p)
        .expect("k > 0")
        .with_options(NonlinearOptions {
            gravity_gradient: false,
            motor: MotorDrive::Driven,
        });
    // n0 = 0: S is inertial; any orientation (identity) and no gravity gradient.
    let sample = OrbitSample {
        w2_rad2_s2: 0.0,
        r_hat_eci: Vector3::new(0.0, 0.0, -1.0),
        eci_from_stability: Matrix3::identity(),
        frame_rate_rad_s: 0.0,
    };
    let lin = linearize(&model, &sample, EulerSequence::Euler321).expect("regular");
    let (a6, b6) =
        lin.eliminate_rotor_rate(p.jy_total_kgm2(), p.iyz_platform_kgm2(), p.is_rotor_kgm2());
    let pe = PaperElements::from_params(&p, PaperGravityGradient::None);
    let want_a = pe.a_matrix(0.0);
    let want_b = pe.b_matrix();
    assert_close("A6", &a6, &want_a, &row_scales(&want_a));
    assert_close("B6", &b6, &want_b, &row_scales(&want_b));
    // Against the paper's printed Eq. 2 (5 significant digits, so 1e-4 relative), every entry
    // but A33, printed with the wrong sign (docs/physics.md §4.2).
    let printed = model::paper::EQ2;
    let reduced = PaperElements {
        a13: a6[(0, 2)],
        a14: a6[(0, 3)],
        a21: a6[(1, 0)],
        a22: a6[(1, 1)],
        a23: a6[(1, 2)],
        a25: a6[(1, 4)],
        a31: a6[(2, 0)],
        a32: a6[(2, 1)],
        a33: a6[(2, 2)],
        a35: a6[(2, 4)],
        b21: b6[(1, 0)],
        b31: b6[(2, 0)],
    };
    for ((name, got), (_, want)) in reduced.entries().iter().zip(printed.entries().iter()) {
        if *want == 0.0 {
            assert!(got.abs() < 1e-12, "{name}: {got}");
        } else if *name == "A33" {
            assert!(
                (got + want).abs() < 1e-4 * want.abs(),
                "A33: {got} vs printed {want}"
            );
        } else {
            assert!(
                (got - want).abs() < 1e-4 * want.abs(),
                "{name}: {got} vs printed {want}"
            );
        }
    }
}
