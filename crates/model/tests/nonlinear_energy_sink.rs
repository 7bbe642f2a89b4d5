//! The despin motor as a nutation energy sink (model::nonlinear::energy_sink).

use model::nonlinear::passive_energy_sink;
use model::{ConsistentModel, dimensional_example, modes};

#[test]
fn motor_damping_is_a_platform_sink_that_damps_the_prolate_vehicle() {
    let p = dimensional_example().expect("identifies");
    let es = passive_energy_sink(&p, p.motor_damping_nms_per_rad()).expect("analyses");
    // Prolate: J_y/J_t = 495.268/sqrt(548.056·506.554) = 495.268/526.896 = 0.9400
    // (docs/physics.md §3 quotes 0.904 with J_x alone as J_t).
    assert!(es.prolate);
    assert!(
        (es.inertia_ratio - 0.9400).abs() < 1e-4,
        "{}",
        es.inertia_ratio
    );
    assert_eq!(es.modes.len(), 1, "one nutation mode");
    let m = es.modes[0];
    // docs/physics.md §5 prints the consistent model's nutation pair −1.48e-6 ± 3.8686j.
    assert!((m.eigenvalue.im - 3.8686).abs() < 1e-4);
    assert!((m.eigenvalue.re + 1.48e-6).abs() < 0.01e-6);
    // The energy-sink estimate (quasi-rigid, first order in k) equals the eigenvalue's real part
    // to 0.2 % (its neglected terms are O(k/(I ω_n)) ≈ 1e-4 and O(n0/ω_n) ≈ 2e-4).
    assert!(
        (m.predicted_rate_per_s / m.eigenvalue.re - 1.0).abs() < 2e-3,
        "{} vs {}",
        m.predicted_rate_per_s,
        m.eigenvalue.re
    );
    assert!(m.criterion_stable);
    // All the interface dissipation is drawn from the platform; the rotor's share vanishes
    // to the inverse iteration's rounding.
    assert!(m.platform_power_w_per_rad2 < 0.0);
    assert!(m.rotor_power_w_per_rad2.abs() < 1e-8 * m.platform_power_w_per_rad2.abs());
    // λ_p = −ω_n, λ_r = Ω_R0 − ω_n = 5.7595 − 3.8686.
    assert!((m.lambda_rotor_rad_s - (5.759474 - 3.868568)).abs() < 1e-5);
    // A rotor damper may dissipate up to λ_r/|λ_p| = 0.489 of the platform sink.
    let ratio = m.tolerable_rotor_dissipation_w_per_rad2 / -m.platform_power_w_per_rad2;
    assert!((ratio - 1.890906 / 3.868568).abs() < 1e-5);
}

#[test]
fn bearing_friction_alone_damps_in_proportion_to_c() {
    let p = dimensional_example().expect("identifies");
    let k = p.motor_damping_nms_per_rad();
    let with_k = passive_energy_sink(&p, k).expect("analyses").modes[0];
    let c = 0.02;
    let with_c = passive_energy_sink(&p, c).expect("analyses").modes[0];
    // First order in the damping: both the eigenvalue and the estimate scale with c/k
    // (to the O(k) curvature, 1e-3 relative).
    assert!((with_c.eigenvalue.re / with_k.eigenvalue.re - c / k).abs() < 1e-3 * c / k);
    assert!(
        (with_c.predicted_rate_per_s / with_k.predicted_rate_per_s - c / k).abs() < 1e-3 * c / k
    );
    // Independent check of the eigenvalue: the consistent model's own eigenvalues.
    let mut v = *p.values();
    v.motor_damping_nms_per_rad = c;
    let pc = model::PhysicalParams::new(v).expect("valid");
    let nut = modes::highest_frequency(&ConsistentModel::new(&pc).circular().a);
    assert!((nut.re - with_c.eigenvalue.re).abs() < 1e-12);
}
