//! Euler sequences and quaternion conventions of the nonlinear model.

use model::nonlinear::EulerSequence;
use model::nonlinear::attitude::{
    frame_rotation, inertial_from_body, quaternion_from_inertial_from_body, quaternion_rate,
};
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 256,
        rng_seed: proptest::test_runner::RngSeed::Fixed(5),
        ..ProptestConfig::default()
    }
}

/// The sequences' definitions written out with the elementary rotations (module docs).
fn by_definition(seq: EulerSequence, a: &Vector3<f64>) -> Matrix3<f64> {
    let (phi, theta, psi) = (a[0], a[1], a[2]);
    match seq {
        EulerSequence::Euler321 => {
            frame_rotation(0, phi) * frame_rotation(1, theta) * frame_rotation(2, psi)
        }
        EulerSequence::Euler123 => {
            frame_rotation(2, psi) * frame_rotation(1, theta) * frame_rotation(0, phi)
        }
        EulerSequence::PitchFirst213 => {
            frame_rotation(2, psi) * frame_rotation(0, phi) * frame_rotation(1, theta)
        }
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn angles_round_trip_through_the_dcm(
        outer1 in -3.0f64..3.0, middle in -1.5f64..1.5, outer2 in -3.0f64..3.0, s in 0usize..3
    ) {
        let seq = EulerSequence::ALL[s];
        // The middle rotation (θ, or φ for pitch-first) is the one confined to ±90°.
        let a = match seq {
            EulerSequence::PitchFirst213 => Vector3::new(middle, outer1, outer2),
            _ => Vector3::new(outer1, middle, outer2),
        };
        let c = seq.dcm(&a);
        // The DCM is the written-out product and orthonormal (rounding: 1e-14).
        prop_assert!((c - by_definition(seq, &a)).norm() < 1e-14);
        prop_assert!((c * c.transpose() - Matrix3::identity()).norm() < 1e-14);
        // Extraction inverts it; near the middle angle's ±90° the outer angles lose
        // conditioning as 1/cos, hence 1e-10 at |middle| ≤ 1.5 (cos ≥ 0.07).
        let back = seq.angles_from_dcm(&c);
        prop_assert!((back - a).norm() < 1e-10, "{:?}: {} vs {}", seq, back, a);
        // The single-angle extraction is the same computation.
        for n in 0..3 {
            prop_assert_eq!(seq.angle_from_dcm(&c, n), back[n]);
        }
    }

    #[test]
    fn angle_rates_match_a_finite_difference_of_the_dcm(
        phi in -1.0f64..1.0, theta in -1.0f64..1.0, psi in -1.0f64..1.0,
        w in prop::array::uniform3(-1.0f64..1.0), s in 0usize..3
    ) {
        let seq = EulerSequence::ALL[s];
        let a = Vector3::new(phi, theta, psi);
        let omega = Vector3::from(w);
        let rates = seq.angle_rates(&a, &omega).expect("no gimbal lock at |θ| ≤ 1");
        // Ċ_BS = −[ω_B/S ×] C_BS (Hughes eq. 2.3.x): compare by central differences of the
        // angles along the rates, step 1e-5 (truncation 1e-10, rounding 1e-11).
        let h = 1e-5;
        let cdot = (seq.dcm(&(a + rates * h)) - seq.dcm(&(a - rates * h))) / (2.0 * h);
        let want = -omega.cross_matrix() * seq.dcm(&a);
        prop_assert!((cdot - want).norm() < 1e-8, "{:?}", seq);
    }

    #[test]
    fn quaternion_kinematics_rotate_body_vectors(
        axis in prop::array::uniform3(-1.0f64..1.0), angle in 0.0f64..3.0,
        w in prop::array::uniform3(-1.0f64..1.0)
    ) {
        let ax = Vector3::from(axis);
        prop_assume!(ax.norm() > 1e-3);
        let c = nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(ax), angle)
            .into_inner();
        let q = quaternion_from_inertial_from_body(&c);
        prop_assert!((inertial_from_body(&q) - c).norm() < 1e-13);
        // q̇ = ½ q ⊗ (0, ω) gives Ċ_IB = C_IB [ω×] (body rates).
        let omega = Vector3::from(w);
        let qd = quaternion_rate(&q, &omega);
        let h = 1e-6;
        let step = |s: f64| {
            let qs = [q[0] + s * qd[0], q[1] + s * qd[1], q[2] + s * qd[2], q[3] + s * qd[3]];
            inertial_from_body(&qs)
        };
        let cdot = (step(h) - step(-h)) / (2.0 * h);
        prop_assert!((cdot - c * omega.cross_matrix()).norm() < 1e-8);
    }
}

#[test]
fn only_the_linearised_dcm_angles_have_no_exact_sequence() {
    use model::AttitudeAngles;
    for a in AttitudeAngles::ALL {
        match a.sequence() {
            Some(s) => assert_eq!(AttitudeAngles::from(s), a),
            None => assert_eq!(a, AttitudeAngles::LinearizedDcm),
        }
    }
}
