//! The attitude stability system on the nonlinear model: short flights (the 30-orbit
//! evaluation runs in release, `dualspin simulate --system`), and the physics it rests on.

use design::system::design_despin;
use model::nonlinear::model::{NonlinearOptions, RATE};
use model::nonlinear::{MotorDrive, NonlinearModel, OrbitSample, Thrusters};
use nalgebra::{Matrix3, Vector3};
use scenario::{Fault, ModelId, OrbitPreset, Scenario};
use sim::integrate::{FixedRk, OdeSystem};
use sim::system::SystemResult;
use sim::{Span, Study, SystemOverrides};

fn fly_with(sc: &Scenario, orbit: OrbitPreset, fault: Fault, duration_s: f64) -> SystemResult {
    let plant = sc.plant(ModelId::Physical).expect("plant");
    let d = design_despin(&plant, &sc.system.despin, &sc.system.requirements).expect("design");
    Study::system(
        sc,
        &SystemOverrides {
            orbit: Some(orbit),
            fault: Some(fault),
            span: Some(Span::Seconds(duration_s)),
            design: Some(d),
            ..SystemOverrides::default()
        },
    )
    .expect("a valid flight")
    .run()
}

#[test]
fn dande_damps_the_initial_nutation_and_the_pointing_holds() {
    let r = fly_with(
        &Scenario::paper_default(),
        OrbitPreset::Paper,
        Fault::None,
        1500.0,
    );
    assert!(!r.diverged);
    // The linear design's 2 % time is ln 50 / 0.2 = 19.56 s. DANDE is linear at 0.01° (its
    // command peaks at 10.9 V, inside its ±16.2 V share) and the start-up precession manoeuvre
    // waits until DANDE has damped the nutation (sim::system::QUIET_NUTATION_FRACTION_OF_BIT),
    // so the run's 2 % time is the design's: within 1 s (the ripple of |h_n| at the beat of the
    // nutation and filter pairs, read at the 0.02 s step; 19.94 s measured), and < 30 s.
    let t2 = r
        .nutation
        .settling_2pct_s
        .expect("settles before the first pulse");
    assert!((t2 - 50f64.ln() / 0.2).abs() < 1.0, "{t2}");
    // The manoeuvre's pulses each start a new nutation (one minimum bit: ≈ 0.01°), which DANDE
    // damps alone: its 2 % time is the design's too (20.2 s measured), within the same 1 s.
    assert!(r.thrusters.pulses >= 1, "{:?}", r.thrusters);
    let tp = r
        .nutation
        .after_pulse_2pct_max_s
        .expect("every pulse's nutation settles");
    assert!((tp - 50f64.ln() / 0.2).abs() < 1.0, "{tp}");
    // After the transient, no pulse has fired (the roll drifts 1e-3°/orbit towards the 0.02°
    // deadband): the nutation is DANDE-damped to the I_YZ-coupled residue.
    assert!(
        r.nutation.after_transient_max_deg < 1e-4,
        "{:?}",
        r.nutation
    );
    assert!(r.pointing.within_budget_after_transient, "{:?}", r.pointing);
    assert!(r.max_abs_voltage_v <= r.voltage_limit_v + 1e-12);
}

#[test]
fn anc_takes_over_when_dande_fails_at_the_start() {
    let mut sc = Scenario::paper_default();
    sc.system.faults.at_s = 0.0;
    sc.system.evaluation.transient_s = 100.0;
    // No initial pointing error: no precession manoeuvre, whose phased pulses would do ANC's
    // work.
    sc.system.evaluation.initial_pointing_deg = 0.0;
    let r = fly_with(&sc, OrbitPreset::Paper, Fault::DandeFails, 300.0);
    assert!(!r.diverged);
    assert!(r.thrusters.anc_pulses >= 1, "{:?}", r.thrusters);
    // ANC leaves at most the threshold plus half a minimum angular impulse bit
    // (0.44 N m s / 2034 N m s = 0.0124°, half: 0.0062°) of nutation.
    let mib_deg = sc.system.thrusters.min_angular_impulse_nms() / 2034.0_f64 * 57.29577951308232;
    let after = r.nutation.after_transient_max_deg;
    assert!(after > 0.0, "{:?}", r.nutation);
    assert!(
        after <= sc.system.anc.threshold_deg + 0.5 * mib_deg,
        "{:?}",
        r.nutation
    );
    // Without ANC (and without DANDE) the nutation stays: the pitch loop alone damps it at
    // 3.2e-5 1/s (design::system), 1 % in 300 s.
    assert!(r.nutation.initial_deg > 0.0099);
    // Impulse is counted pulse by pulse: whole multiples of the 0.02 s quantum at 22 N.
    let quanta = r.thrusters.impulse_n_s / (22.0 * 0.02);
    assert!((quanta - quanta.round()).abs() < 1e-9, "{quanta}");
}

/// The despin motor is internal: with gravity gradient off and no thruster, the inertial
/// angular momentum C_IB H stays constant whatever δe does (here a 20 V square wave at 0.5 Hz
/// plus a 3.87 rad/s sine), to the RK4 truncation over 200 s at 5 ms (|ΔH|/|H| < 1e-11).
/// A thruster pulse changes it by exactly ∫ C_IB T dt.
#[test]
fn internal_motor_torque_conserves_h_and_a_pulse_changes_it_by_its_impulse() {
    let sc = Scenario::paper_default();
    let p = sc.spacecraft.physical;
    let model = NonlinearModel::from_params(&p)
        .expect("model")
        .with_options(NonlinearOptions {
            gravity_gradient: false,
            motor: MotorDrive::Driven,
        });
    struct Ode {
        m: NonlinearModel,
        orbit: OrbitSample,
        torque: Vector3<f64>,
    }
    impl OdeSystem for Ode {
        fn dim(&self) -> usize {
            8
        }
        fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
            let mut s = [0.0; 8];
            s.copy_from_slice(x);
            let de = if (t * 0.5).fract() < 0.5 { 20.0 } else { -20.0 } + 5.0 * (3.87 * t).sin();
            let c_bi = model::nonlinear::attitude::inertial_from_body(&[s[0], s[1], s[2], s[3]])
                .transpose();
            let f = self
                .m
                .rhs_with_torques(&s, &c_bi, &self.orbit, de, &self.torque, 0.0);
            dx.copy_from_slice(&f);
        }
    }
    let orbit = OrbitSample {
        w2_rad2_s2: 0.0,
        r_hat_eci: Vector3::new(1.0, 0.0, 0.0),
        eci_from_stability: Matrix3::identity(),
        frame_rate_rad_s: 0.0,
    };
    let mut x = [0.0; 8];
    x[0] = 1.0;
    x[RATE] = 1e-3;
    x[RATE + 1] = p.mean_motion_rad_s();
    x[RATE + 2] = -5e-4;
    x[7] = p.rotor_rate_rel_platform_rad_s();
    let mut ode = Ode {
        m: model.clone(),
        orbit,
        torque: Vector3::zeros(),
    };
    let h0 = model.angular_momentum_inertial(&x);
    let mut rk = FixedRk::rk4(8);
    let mut t = 0.0;
    for _ in 0..40_000 {
        rk.step(&mut ode, t, &mut x, 0.005);
        t += 0.005;
    }
    let h1 = model.angular_momentum_inertial(&x);
    assert!(
        (h1 - h0).norm() / h0.norm() < 1e-11,
        "{}",
        (h1 - h0).norm() / h0.norm()
    );
    // A constant inertial-frame torque is not what a body torque is; instead check a short
    // body-fixed pulse of 22 N m over 0.02 s: ΔH_I = ∫ C_IB T dt ≈ C_IB T Δt (the body turns by
    // |ω| Δt ≈ 1e-4 rad during it, so to 1e-4 relative).
    let th = Thrusters::default();
    let (tq, _) = th.torque_nm(1.0, 0.0);
    ode.torque = tq;
    let c_ib = model::nonlinear::attitude::inertial_from_body(&[x[0], x[1], x[2], x[3]]);
    let want = c_ib * tq * 0.02;
    let before = model.angular_momentum_inertial(&x);
    for _ in 0..4 {
        rk.step(&mut ode, t, &mut x, 0.005);
        t += 0.005;
    }
    let dh = model.angular_momentum_inertial(&x) - before;
    assert!((dh - want).norm() / want.norm() < 1e-3, "{dh} vs {want}");
}

/// In DANDE's linear range (0.005°; its ±16.2 V share is reached near 0.015°) and with no precession pulse, the nonlinear
/// model's nutation 2 % time is the linear design's ln 50 / 0.2 = 19.56 s: measured 19.94 s (the
/// nutation angle |h_n|/|H| has a ripple at the beat of the nutation and filter pairs, and the
/// last 2 % exceedance is read at the 0.02 s step), so within 1 s.
#[test]
fn in_the_linear_range_the_nonlinear_2pct_time_is_the_designs() {
    let mut sc = Scenario::paper_default();
    sc.system.evaluation.initial_nutation_deg = 0.005;
    sc.system.evaluation.initial_pointing_deg = 0.0;
    let r = fly_with(&sc, OrbitPreset::Paper, Fault::None, 700.0);
    let t2 = r.nutation.settling_2pct_s.expect("settles");
    assert!((t2 - 50f64.ln() / 0.2).abs() < 1.0, "{t2}");
    assert_eq!(r.thrusters.pulses, 0);
    assert!(r.saturated_s == 0.0 && r.max_abs_voltage_v < 28.0);
}

/// The samples' values, bit for bit.
fn sample_bits(r: &SystemResult) -> Vec<[u64; 6]> {
    r.samples
        .iter()
        .map(|s| {
            [
                s.t_s,
                s.roll_deg,
                s.pitch_deg,
                s.nutation_deg,
                s.delta_e_v,
                s.impulse_n_s,
            ]
            .map(f64::to_bits)
        })
        .collect()
}

fn pair(sc: &Scenario, duration_s: f64) -> (sim::SystemStudy, sim::SystemStudy) {
    let plant = sc.plant(ModelId::Physical).expect("plant");
    let d = design_despin(&plant, &sc.system.despin, &sc.system.requirements).expect("design");
    let study = |fault| {
        Study::system(
            sc,
            &SystemOverrides {
                fault: Some(fault),
                span: Some(Span::Seconds(duration_s)),
                design: Some(d.clone()),
                ..SystemOverrides::default()
            },
        )
        .expect("a valid flight")
    };
    (study(Fault::None), study(Fault::MotorSaturated))
}

#[test]
fn a_saturated_drive_whose_clips_never_act_shares_the_flight_without_fault() {
    // At the defaults the drive peaks at 22.5 V in the start-up transient, before the fault at
    // 600 s, and its commands after it stay far inside the 10 V drive's clips.
    let sc = Scenario::paper_default();
    let (none, saturated) = pair(&sc, 1000.0);
    let (a, b) = none.run_with_saturated(&saturated);
    let flown = saturated.run();
    assert_eq!(b, flown, "the shared flight is the saturated flight");
    assert_eq!(sample_bits(&b), sample_bits(&flown));
    assert_eq!(b.case.fault, Fault::MotorSaturated);
    assert_eq!(sample_bits(&a), sample_bits(&b), "one flight for both");
    let c = a
        .commands_after_fault_time
        .expect("the flight passes the fault time");
    let e0 = none.model().nominal_voltage_v();
    assert!(
        c.within_saturated(sc.system.faults.saturated_limit_v, e0),
        "{c:?}"
    );
    assert!(
        !c.within_saturated(e0 - 0.1, e0),
        "a drive below e0 clips every command"
    );
    // Before the fault time nothing is measured, and nothing can differ.
    let (short_none, short_saturated) = pair(&sc, 500.0);
    let (a, b) = short_none.run_with_saturated(&short_saturated);
    assert_eq!(a.commands_after_fault_time, None);
    assert_eq!(b, short_saturated.run());
}

#[test]
fn a_saturated_drive_whose_clips_act_is_flown() {
    // A drive saturating below the stationary voltage e0 (7.79 V) clips every command: the
    // flight differs from the one without fault, and is flown.
    let mut sc = Scenario::paper_default();
    sc.system.faults.saturated_limit_v = 7.5;
    let (none, saturated) = pair(&sc, 1000.0);
    let (a, b) = none.run_with_saturated(&saturated);
    let flown = saturated.run();
    assert_eq!(b, flown);
    assert_eq!(sample_bits(&b), sample_bits(&flown));
    assert_ne!(
        sample_bits(&a),
        sample_bits(&b),
        "the clips changed the flight"
    );
    assert!(b.saturated_s > 0.0);
}
