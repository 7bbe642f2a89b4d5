//! Validation of identification, paper form and consistent model against
//! tests/oracles/dualspin_consistent.json (sympy Jacobian of the nonlinear equations, numpy
//! eigenvalues) and against the paper's printed numbers.

use lti::Complex64;
use model::AttitudeAngles;
use model::consistent::ConsistentModel;
use model::identify::{A35Reading, identify, identify_from_paper, paper_mean_motion_rad_s};
use model::modes::{eigenvalues, highest_frequency, most_unstable};
use model::nonlinear::EulerSequence;
use model::paper::{EQ2, EQ6};
use model::paper_form::{PaperElements, PaperGravityGradient};
use model::params::{ParamValues, PhysicalParams, rotor_rate_rel_from_inertial_momentum};
use serde_json::Value;

const ORACLE: &str = include_str!("../../../tests/oracles/dualspin_consistent.json");

fn oracle() -> Value {
    serde_json::from_str(ORACLE).expect("oracle JSON is valid")
}

fn num(v: &Value) -> f64 {
    v.as_f64().expect("oracle value is a number")
}

fn close(got: f64, want: f64, rel: f64, what: &str) {
    let scale = want.abs().max(1e-300);
    assert!(
        (got - want).abs() <= rel * scale,
        "{what}: got {got:e}, want {want:e}, rel err {:e} > {rel:e}",
        (got - want).abs() / scale
    );
}

fn eig_list(v: &Value) -> Vec<Complex64> {
    v.as_array()
        .expect("eigenvalue list")
        .iter()
        .map(|z| Complex64::new(num(&z[0]), num(&z[1])))
        .collect()
}

/// Every eigenvalue of `got` has a partner in `want` within `tol` (and the counts agree).
fn same_spectrum(got: &[Complex64], want: &[Complex64], tol: f64, what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: count");
    let mut used = vec![false; want.len()];
    for g in got {
        let (j, d) = want
            .iter()
            .enumerate()
            .filter(|(j, _)| !used[*j])
            .map(|(j, w)| (j, (g - w).norm()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .expect("a partner remains");
        assert!(
            d <= tol,
            "{what}: {g} has no partner within {tol:e} (nearest {d:e})"
        );
        used[j] = true;
    }
}

#[test]
fn identification_matches_oracle_arithmetic() {
    let o = oracle();
    let i = &o["identification"];
    let id = identify_from_paper().expect("printed numbers identify");
    let p = &id.params;
    // Same formulas in a different evaluation order (numpy): agreement to 1e-12 relative.
    let rel = 1e-12;
    close(
        p.iyz_platform_kgm2(),
        num(&i["iyz_over_jz"]),
        rel,
        "I_YZ/J_z",
    );
    close(p.iy_platform_kgm2(), num(&i["iy_over_jz"]), rel, "I_Y/J_z");
    close(
        p.delta_kgm4(),
        num(&i["delta_over_jz2"]),
        rel,
        "Delta/J_z^2",
    );
    close(
        p.rotor_momentum_rel_nms(),
        num(&i["h_over_jz"]),
        rel,
        "h/J_z",
    );
    close(p.jx_kgm2(), num(&i["jx_over_jz"]), rel, "J_x/J_z");
    close(p.is_rotor_kgm2(), num(&i["is_over_jz"]), rel, "I_S/J_z");
    close(
        p.rotor_rate_rel_platform_rad_s(),
        num(&i["omega0_rad_s"]),
        rel,
        "Omega_R0",
    );
    close(p.motor_gain_nm_per_v(), num(&i["b_over_jz"]), rel, "b/J_z");
    close(
        p.motor_damping_nms_per_rad(),
        num(&i["k_over_jz"]),
        rel,
        "k/J_z",
    );
    let g = p.paper_gg();
    close(g.gx_nm_per_rad, num(&i["gx_over_jz"]), rel, "G_X/J_z");
    close(
        g.gy_nm_per_rad,
        num(&i["gy_over_jz_corrected"]),
        rel,
        "G_Y/J_z",
    );
    close(
        g.gz_nm_per_rad,
        num(&i["gz_over_jz_corrected"]),
        rel,
        "G_Z/J_z",
    );
    let pr = identify(&EQ6, paper_mean_motion_rad_s(), A35Reading::AsPrinted).expect("identifies");
    close(
        pr.params.paper_gg().gy_nm_per_rad,
        num(&i["gy_over_jz_printed"]),
        rel,
        "G_Y printed",
    );
    close(
        pr.params.paper_gg().gz_nm_per_rad,
        num(&i["gz_over_jz_printed"]),
        rel,
        "G_Z printed",
    );
    close(
        id.iyz_over_jz_from_a32,
        num(&i["iyz_over_jz_from_a"]),
        rel,
        "-A32/A22",
    );
    close(id.a32_predicted, num(&i["a32_model"]), rel, "A32 predicted");
    close(id.a33_predicted, num(&i["a33_model"]), rel, "A33 predicted");
}

#[test]
fn identification_matches_physics_note_table() {
    // docs/physics.md §3, printed there to 4-5 significant digits: tolerance half a unit in the
    // last printed digit.
    let id = identify_from_paper().expect("identifies");
    let p = &id.params;
    close(p.iyz_platform_kgm2(), 0.034626, 2e-5, "I_YZ/J_z");
    close(p.iy_platform_kgm2(), 0.28054, 2e-5, "I_Y/J_z");
    close(p.delta_kgm4(), 0.27934, 2e-5, "Delta/J_z^2");
    close(p.rotor_momentum_rel_nms(), 4.01537, 2e-6, "h/J_z");
    close(p.jx_kgm2(), 1.08193, 5e-6, "J_x/J_z");
    close(p.is_rotor_kgm2(), 0.69718, 1e-5, "I_S/J_z");
    close(p.rotor_rate_rel_platform_rad_s(), 5.7595, 1e-5, "Omega_R0");
    close(p.rotor_rate_rel_platform_rpm(), 55.0, 1e-3, "rpm");
    close(p.motor_gain_nm_per_v(), 1.4307e-4, 5e-5, "b/J_z");
    close(p.motor_damping_nms_per_rad(), 1.9349e-4, 5e-5, "k/J_z");
    close(p.paper_gg().gx_nm_per_rad, 6.694e-7, 1e-4, "G_X/J_z");
    close(p.paper_gg().gy_nm_per_rad, -2.000e-7, 5e-4, "G_Y/J_z");
    close(p.paper_gg().gz_nm_per_rad, 1.090e-7, 5e-4, "G_Z/J_z");
    let n0 = paper_mean_motion_rad_s();
    close(
        p.paper_gg().gx_nm_per_rad / (n0 * n0),
        0.885,
        1e-3,
        "G_X/(J_z n0^2)",
    );
    // Prolate: total spin inertia over transverse 0.978/1.082 = 0.904.
    close(
        p.jy_total_kgm2() / p.jx_kgm2(),
        0.904,
        1e-3,
        "prolate ratio",
    );
}

#[test]
fn paper_form_from_reconstruction_reproduces_eq2_eq3_eq6() {
    let id = identify_from_paper().expect("identifies");
    let ours = PaperElements::from_params(&id.params, PaperGravityGradient::PaperCoefficients);
    // 4 significant digits (brief): 1e-4 relative. A32 is the real check (1.5e-5 off); A33 is
    // finding F2: same magnitude, opposite sign.
    for ((name, got), (_, printed)) in ours.entries().iter().zip(EQ6.entries().iter()) {
        if *name == "A33" {
            close(*got, -printed, 1e-4, "A33 magnitude (sign is finding F2)");
            assert!(*got > 0.0 && *printed < 0.0);
        } else {
            close(*got, *printed, 1e-4, name);
        }
    }
    close(ours.a32, EQ2.a32, 2e-5, "A32 residual 1.5e-5");
    let no_gg = PaperElements::from_params(&id.params, PaperGravityGradient::None);
    assert_eq!((no_gg.a14, no_gg.a25, no_gg.a35), (0.0, 0.0, 0.0));
    // The state-space form: B52 = 1, C = I.
    let ss = no_gg.state_space().expect("finite");
    assert_eq!(ss.b()[(4, 1)], 1.0);
    close(ss.b()[(1, 0)], -5.1218e-4, 1e-4, "B21");
}

#[test]
fn printed_formulas_are_the_negation_except_gravity_gradient() {
    let id = identify_from_paper().expect("identifies");
    let p = &id.params;
    let ours = PaperElements::from_params(p, PaperGravityGradient::PaperCoefficients);
    let lit = PaperElements::from_printed_formulas(p);
    for ((name, a), (_, b)) in ours.entries().iter().zip(lit.entries().iter()) {
        match *name {
            "A14" | "A25" => close(*b, *a, 1e-14, name),
            // Printed A35 adds I_Y G_Z instead of subtracting it.
            "A35" => {
                let g = p.paper_gg();
                let want = (p.iyz_platform_kgm2() * g.gy_nm_per_rad
                    + p.iy_platform_kgm2() * g.gz_nm_per_rad)
                    / p.delta_kgm4();
                close(*b, want, 1e-14, name)
            }
            _ => close(*b, -a, 1e-14, name),
        }
    }
}

#[test]
fn textbook_gravity_gradient_matches_section_4_4_table() {
    let o = oracle();
    let tb = &o["textbook_gg"];
    let id = identify_from_paper().expect("identifies");
    let n0 = paper_mean_motion_rad_s();
    let e = PaperElements::from_params(
        &id.params,
        PaperGravityGradient::Textbook {
            w2_rad2_s2: n0 * n0,
        },
    );
    close(e.a14, num(&tb["a14"]), 1e-12, "A14");
    close(e.a25, num(&tb["a25"]), 1e-12, "A25");
    close(e.a35, num(&tb["a35"]), 1e-12, "A35");
    // docs/physics.md §4.4 table (3 significant digits).
    close(e.a14, 4.67e-8, 2e-3, "A14 table");
    close(e.a25, -6.56e-7, 2e-3, "A25 table");
    close(e.a35, -5.58e-8, 2e-3, "A35 table");
    close(n0 * n0, 7.5614e-7, 1e-4, "n0^2");
}

#[test]
fn paper_eigenvalues_match_oracle() {
    let o = oracle();
    // numpy and nalgebra on the same matrix: 1e-9 absolute is far below every printed digit.
    same_spectrum(
        &eigenvalues(&EQ2.a_matrix(0.0)),
        &eig_list(&o["eig_eq2"]),
        1e-9,
        "Eq. 2",
    );
    same_spectrum(
        &eigenvalues(&EQ6.a_matrix(0.0)),
        &eig_list(&o["eig_eq6"]),
        1e-9,
        "Eq. 6",
    );
    let fixed = PaperElements {
        a33: -EQ6.a33,
        ..EQ6
    };
    same_spectrum(
        &eigenvalues(&fixed.a_matrix(0.0)),
        &eig_list(&o["eig_eq6_a33_corrected"]),
        1e-9,
        "Eq. 6, A33 corrected",
    );
    // The pitch divergence of Eq. 6 (docs/physics.md §4.4: +4.89e-4 1/s).
    let z = most_unstable(&EQ6.a_matrix(0.0));
    close(z.re, 4.8936e-4, 1e-4, "Eq. 6 divergence");
    assert!(z.im.abs() < 1e-12);
    // Nutation real part −2.67e-6 printed vs −1.48e-6 with A33 corrected.
    close(
        highest_frequency(&EQ2.a_matrix(0.0)).re,
        -2.6714e-6,
        1e-4,
        "Eq. 2 nutation re",
    );
    close(
        highest_frequency(&fixed.a_matrix(0.0)).re,
        -1.4802e-6,
        1e-4,
        "corrected re",
    );
}

fn matrix_close<const R: usize, const C: usize>(
    got: &nalgebra::SMatrix<f64, R, C>,
    want: &Value,
    what: &str,
) {
    for i in 0..R {
        for j in 0..C {
            let w = num(&want[i][j]);
            // Same closed forms, different rounding: 1e-12 relative, or 1e-20 absolute where the
            // oracle entry is (near) zero.
            assert!(
                (got[(i, j)] - w).abs() <= 1e-12 * w.abs() + 1e-20,
                "{what}[{i}][{j}]: {} vs {w}",
                got[(i, j)]
            );
        }
    }
}

#[test]
fn consistent_model_matches_sympy_jacobian() {
    let o = oracle();
    let c = &o["consistent"];
    let id = identify_from_paper().expect("identifies");
    let m = ConsistentModel::new(&id.params);
    let lin = m.circular();
    matrix_close(&lin.a, &c["a"], "A");
    matrix_close(&lin.b, &c["b"], "B");
    for i in 0..7 {
        let w = num(&c["bias"][i]);
        assert!(
            (lin.bias[i] - w).abs() <= 1e-12 * w.abs() + 1e-24,
            "bias[{i}]"
        );
    }
    same_spectrum(&eigenvalues(&lin.a), &eig_list(&c["eig"]), 1e-10, "7-state");
    // docs/physics.md §5 values to the printed digits.
    let ev = eigenvalues(&lin.a);
    let near = |z: Complex64| ev.iter().map(|e| (e - z).norm()).fold(f64::MAX, f64::min);
    assert!(near(Complex64::new(-4.26e-4, 0.0)) < 5e-7);
    assert!(near(Complex64::new(-2.71e-4, 5.99e-4)) < 5e-7);
    assert!(near(Complex64::new(-1.48e-6, 3.8686)) < 5e-5);
    assert!(near(Complex64::new(0.0, 8.696e-4)) < 5e-8);
    // Time-varying sample (perigee of e = 0.2): w2 = 1.953 n0², ν̇ = 1.531 n0.
    let tv = &o["consistent_tv_sample"];
    let n0 = paper_mean_motion_rad_s();
    let a = m.a(
        num(&tv["w2_over_n0sq"]) * n0 * n0,
        num(&tv["nu_dot_over_n0"]) * n0,
    );
    matrix_close(&a, &tv["a"], "A(w2, nu_dot), 3-2-1");
    // Kinematic rows (φ, θ, ψ) for each sequence the oracle derived.
    for (angles, key) in [
        (AttitudeAngles::Euler(EulerSequence::Euler321), "euler321"),
        (AttitudeAngles::Euler(EulerSequence::Euler123), "euler123"),
        (
            AttitudeAngles::Euler(EulerSequence::PitchFirst213),
            "pitch_first_213",
        ),
    ] {
        let a = ConsistentModel::with_angles(&id.params, angles).a(
            num(&tv["w2_over_n0sq"]) * n0 * n0,
            num(&tv["nu_dot_over_n0"]) * n0,
        );
        let rows = a.fixed_rows::<3>(3).into_owned();
        matrix_close(&rows, &tv["kinematic_rows"][key], key);
    }
    assert!(o["reduction_matches_paper_form"].as_bool().expect("bool"));
}

#[test]
fn consistent_model_reduces_to_paper_form() {
    // n0 → 0, no gravity gradient, δH_Y = 0 elimination: the §2 rows exactly.
    let id = identify_from_paper().expect("identifies");
    let p0 = id.params.with_mean_motion(0.0).expect("n0 = 0 is valid");
    let (a6, b6) = ConsistentModel::new(&p0).eliminate_rotor_rate(0.0, 0.0);
    let e = PaperElements::from_params(&p0, PaperGravityGradient::None);
    let (a_want, b_want) = (e.a_matrix(0.0), e.b_matrix());
    for i in 0..6 {
        for j in 0..6 {
            // Different algebraic paths (elimination vs closed form): 1e-12 relative + tiny abs.
            let w = a_want[(i, j)];
            assert!(
                (a6[(i, j)] - w).abs() <= 1e-12 * w.abs() + 1e-18,
                "A[{i}][{j}]"
            );
        }
        for j in 0..2 {
            assert_eq!(b6[(i, j)], b_want[(i, j)], "B[{i}][{j}]");
        }
    }
}

#[test]
fn rotor_rate_reading_relative_to_platform() {
    let o = oracle();
    let nut = &o["nutation_rad_s"];
    let id = identify_from_paper().expect("identifies");
    let p = id.params;
    // The field is the relative rate: h = I_S Ω_R0 in the model.
    let m = ConsistentModel::new(&p).circular();
    close(
        highest_frequency(&m.a).im,
        num(&nut["relative"]),
        1e-10,
        "relative reading",
    );
    close(
        highest_frequency(&m.a).im,
        3.86857,
        2e-6,
        "physics.md 3.86857",
    );
    // Inertial-fixed reading: I_S(Ω + n0) = h.
    let v = *p.values();
    let rel = rotor_rate_rel_from_inertial_momentum(
        p.rotor_momentum_rel_nms(),
        v.is_rotor_kgm2,
        v.mean_motion_rad_s,
    );
    let q = PhysicalParams::new(ParamValues {
        rotor_rate_rel_platform_rad_s: rel,
        ..v
    })
    .expect("valid");
    let mi = ConsistentModel::new(&q).circular();
    close(
        highest_frequency(&mi.a).im,
        num(&nut["inertial_fixed"]),
        1e-10,
        "inertial reading",
    );
    close(
        highest_frequency(&mi.a).im,
        3.86798,
        2e-6,
        "physics.md 3.86798",
    );
    // The difference is about I_S n0 / J_t (docs/physics.md: 5.8e-4 rad/s).
    let diff = highest_frequency(&m.a).im - highest_frequency(&mi.a).im;
    close(diff, 5.84e-4, 1e-2, "reading difference");
}

#[test]
fn dimensional_example_matches_physics_note() {
    let p = model::dimensional_example().expect("scales");
    close(p.rotor_momentum_rel_nms(), 2034.0, 1e-12, "h");
    // The reconstruction note's rounded values (docs/physics.md §3 prints more digits): within one
    // unit of the last digit the note printed (it truncated some, e.g. J_z = 506.5 as 506).
    let within = |got: f64, want: f64, unit: f64, what: &str| {
        assert!(
            (got - want).abs() <= unit,
            "{what}: {got} vs {want} ± {unit}"
        );
    };
    within(p.jz_kgm2(), 506.0, 1.0, "J_z");
    within(p.jx_kgm2(), 548.0, 1.0, "J_x");
    within(p.iy_platform_kgm2(), 142.0, 1.0, "I_Y");
    within(p.is_rotor_kgm2(), 353.0, 1.0, "I_S");
    within(p.jy_total_kgm2(), 495.0, 1.0, "I_Y + I_S");
    within(p.iyz_platform_kgm2(), 17.5, 0.1, "I_YZ");
    within(p.motor_gain_nm_per_v(), 0.0725, 1e-4, "b");
    within(p.motor_damping_nms_per_rad(), 0.0980, 1e-4, "k");
    within(
        p.motor_damping_nms_per_rad() / p.motor_gain_nm_per_v(),
        1.352,
        1e-3,
        "k/b",
    );
    // Same A, B as the normalised set (ratios only).
    let id = identify_from_paper().expect("identifies");
    let a = ConsistentModel::new(&p).circular();
    let a0 = ConsistentModel::new(&id.params).circular();
    assert!((a.a - a0.a).norm() < 1e-12 * a0.a.norm());
    assert!((a.b - a0.b).norm() < 1e-12 * a0.b.norm());
}

#[test]
fn general_stiffness_path_reproduces_the_lvlh_model() {
    // The LVLH stiffness and torque from gravity_gradient, mapped by torque_input, equal the
    // closed-form entries (itself checked against sympy above): 1e-12 relative.
    use model::gravity_gradient::{linearised, total_inertia_kgm2};
    let id = identify_from_paper().expect("identifies");
    let m = ConsistentModel::new(&id.params);
    let n0 = paper_mean_motion_rad_s();
    let (t0, k) = linearised(
        &total_inertia_kgm2(&id.params),
        &nalgebra::Vector3::z(),
        n0 * n0,
    );
    let a = m.a_with_stiffness(&k, n0);
    let want = m.circular();
    assert!((a - want.a).norm() < 1e-12 * want.a.norm());
    let bias = m.bias_with_torque(&t0);
    assert!((bias - want.bias).norm() < 1e-12 * want.bias.norm());
    // δe enters like a torque −b δe on the platform's spin axis plus b δe/I_S on the rotor.
    let g = m.torque_input();
    let bm = id.params.motor_gain_nm_per_v();
    for i in 0..6 {
        let via_torque = -bm * g[(i, 1)];
        assert!((m.b()[(i, 0)] - via_torque).abs() < 1e-12 * m.b()[(i, 0)].abs() + 1e-300);
    }
}
