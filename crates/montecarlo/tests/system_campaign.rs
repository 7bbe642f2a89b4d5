//! Monte Carlo campaigns of the complete attitude system (`CampaignSpec::system`): the thruster
//! dispersions reach the thrusters as the closed form of `model::nonlinear::thrusters` says,
//! cases depend on (seed, k) only whatever the split, and dispersions that do not exist in what
//! is flown are refused, named.
//!
//! The flights are short (0.025 of the paper orbit, 180.6 s, with the transient cut to 100 s so
//! that the pointing is measured), enough for the first precession manoeuvre's pulses: the
//! start's 0.02° roll error is at the spin-axis deadband.

use montecarlo::merge::merge_dir;
use montecarlo::sample::deviation;
use montecarlo::table;
use montecarlo::{
    Campaign, CampaignSpec, DesignChoice, MonteCarloError, Shard, Status, SystemTarget, run_shard,
};
use nalgebra::Vector3;
use scenario::{Dispersed, Fault, LoopId, OrbitPreset, Scenario};

const SEED: u64 = 11;

fn scenario(dispersions: &str) -> Scenario {
    let toml = format!(
        "{}\n[montecarlo]\nseed = {SEED}\n[montecarlo.dispersions]\n{dispersions}\n",
        scenario::DEFAULT_TOML
    );
    let mut sc = Scenario::from_toml(&toml).expect("valid scenario");
    sc.system.evaluation.transient_s = 100.0;
    sc
}

const THRUSTERS: &str = r#"
thruster_misalignment_deg = { distribution = "normal", sigma = 2.0 }
thruster_impulse_error = { distribution = "uniform", lo = -0.1, hi = 0.1 }
jx_kgm2 = { distribution = "normal", sigma = 10.0 }
"#;

fn spec(cases: u64, system: bool) -> CampaignSpec {
    CampaignSpec {
        loop_id: LoopId::Lateral,
        design: DesignChoice::Paper,
        seed: SEED,
        cases,
        orbits: 0.025,
        dt_s: 0.1,
        e: None,
        i_deg: None,
        system: system.then_some(SystemTarget {
            orbit: OrbitPreset::Paper,
            fault: Fault::None,
        }),
    }
}

fn system_campaign(dispersions: &str, cases: u64) -> Campaign {
    Campaign::new(&scenario(dispersions), spec(cases, true)).expect("a valid system campaign")
}

/// T = s F (1 + ε) l (cos δ sin χ, 0, cos δ cos χ) on the vehicle and s F (1 + ε) l sin δ on the
/// rotor (module docs of `model::nonlinear::thrusters`), with δ and ε the nominal plus the
/// deviation drawn from (seed, k) for each parameter's own stream.
#[test]
fn a_dispersed_misalignment_and_impulse_error_deliver_the_closed_form_torque() {
    let c = system_campaign(THRUSTERS, 16);
    let mc = &c.scenario().montecarlo;
    let nominal = c.scenario().system.thrusters;
    let (f, l) = (nominal.thrust_n, nominal.moment_arm_m);
    let dist = |p| mc.of(p).expect("dispersed");
    let mut misalignments = Vec::new();
    for k in 0..16 {
        let d = c.draw(k);
        let delta_deg = nominal.misalignment_deg
            + deviation(
                SEED,
                k,
                Dispersed::ThrusterMisalignmentDeg,
                &dist(Dispersed::ThrusterMisalignmentDeg),
            );
        let eps = nominal.impulse_scale - 1.0
            + deviation(
                SEED,
                k,
                Dispersed::ThrusterImpulseError,
                &dist(Dispersed::ThrusterImpulseError),
            );
        // The values column holds δ and ε as drawn (the spec's order: Dispersed::ALL's).
        assert_eq!(d.used[1], delta_deg);
        assert_eq!(d.used[2], eps);
        misalignments.push(delta_deg);
        let delta = delta_deg.to_radians();
        for (sign, chi) in [(1.0, 0.3), (-1.0, 2.1), (1.0, -1.2)] {
            let (tq, axial) = d.thrusters.torque_nm(sign, chi);
            let fl = sign * f * (1.0 + eps) * l;
            let want = fl * Vector3::new(delta.cos() * chi.sin(), 0.0, delta.cos() * chi.cos());
            // Rounding of a 22 N m product: a few ulps (2.2e-16 × 22 × a few).
            assert!((tq - want).norm() < 1e-13, "k {k}: {tq} vs {want}");
            assert!((axial - fl * delta.sin()).abs() < 1e-13, "k {k}: {axial}");
        }
    }
    // The draws spread: sample standard deviation of 16 N(0, 2²) draws within 1 to 3.2 deg
    // (a 99.9 % interval of χ²₁₅: 4.0 to 37.7, times 4/15).
    let m = misalignments.iter().sum::<f64>() / 16.0;
    let sd = (misalignments.iter().map(|x| (x - m).powi(2)).sum::<f64>() / 15.0).sqrt();
    assert!((1.0..3.2).contains(&sd), "{sd}");
}

#[test]
fn the_impulse_error_reaches_the_flight_and_the_impulse_is_counted_pulse_by_pulse() {
    let c = system_campaign(THRUSTERS, 6);
    let q = c.scenario().system.thrusters.quantum_s;
    let f = c.scenario().system.thrusters.thrust_n;
    let mut pulsed = 0;
    for k in 0..6 {
        let r = c.case(k);
        assert_eq!(r.status, Status::Ok, "{r:?}");
        assert!(!r.metrics.diverged);
        let eps = c.draw(k).thrusters.impulse_scale - 1.0;
        // Whole quanta of F (1 + ε) q: the delivered thrust is the dispersed one.
        let quanta = r.metrics.thruster_impulse_n_s / (f * (1.0 + eps) * q);
        assert!((quanta - quanta.round()).abs() < 1e-9, "k {k}: {quanta}");
        if quanta.round() >= 1.0 {
            pulsed += 1;
        }
        // The rest of the row is measured: pointing after the 100 s transient, nutation.
        assert!(r.metrics.ns_deg.is_finite() && r.metrics.ew_deg.is_finite());
        assert!(r.metrics.nutation_angle_max_deg > 0.0);
        assert!(r.metrics.peak_voltage_v > 0.0);
    }
    // The 0.02° start sits at the deadband: every case's manoeuvre fires.
    assert_eq!(pulsed, 6);
}

#[test]
fn a_misalignment_changes_the_flight() {
    // Same seed, same jx draws (each parameter has its own stream); only δ differs.
    let tilted = system_campaign(
        "thruster_misalignment_deg = { distribution = \"uniform\", lo = 8.0, hi = 9.0 }\n\
         jx_kgm2 = { distribution = \"normal\", sigma = 10.0 }",
        2,
    );
    let aligned = system_campaign(
        "thruster_misalignment_deg = { distribution = \"uniform\", lo = 0.0, hi = 1e-9 }\n\
         jx_kgm2 = { distribution = \"normal\", sigma = 10.0 }",
        2,
    );
    for k in 0..2 {
        assert_eq!(tilted.draw(k).values, aligned.draw(k).values);
        let (a, b) = (tilted.case(k).metrics, aligned.case(k).metrics);
        // cos 8.5° = 0.989: the precession pulses move the spin axis 1.1 % less and spin the
        // rotor: the pointing differs.
        assert_ne!(a.ns_deg, b.ns_deg, "k {k}");
    }
}

#[test]
fn system_cases_depend_on_seed_and_k_only_whatever_the_split() {
    let c = system_campaign(THRUSTERS, 6);
    let dir = |name: &str| {
        let d = std::env::temp_dir().join(format!("dualspin-mcsys-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    };
    let (one, three) = (dir("one"), dir("three"));
    run_shard(&c, &one, Shard::new("t", 0, 1).unwrap(), 32, "", &|_| {}).unwrap();
    for k in 0..3 {
        run_shard(&c, &three, Shard::new("t", k, 3).unwrap(), 1, "", &|_| {}).unwrap();
    }
    let (a, b) = (merge_dir(&one).unwrap(), merge_dir(&three).unwrap());
    assert_eq!(table::to_bytes(&a).unwrap(), table::to_bytes(&b).unwrap());
    // Case 4 alone, from a campaign of 5 cases, is the same row bit for bit.
    let alone = system_campaign(THRUSTERS, 5).case(4);
    assert_eq!(
        table::to_bytes(&table::Table {
            rows: vec![alone],
            ..a.clone()
        })
        .unwrap(),
        table::to_bytes(&table::Table {
            rows: vec![a.rows[4].clone()],
            ..a.clone()
        })
        .unwrap()
    );
    assert!(a.rows.iter().all(|r| r.metrics.thruster_impulse_n_s > 0.0));
    for d in [one, three] {
        std::fs::remove_dir_all(d).unwrap();
    }
}

#[test]
fn a_draw_beyond_the_thrusters_limits_is_rejected_and_counted() {
    // |δ| > 10° for a third of N(0, 10²)'s draws.
    let c = system_campaign(
        "thruster_misalignment_deg = { distribution = \"normal\", sigma = 10.0 }",
        12,
    );
    let mut rejected = 0;
    for k in 0..12 {
        let d = c.draw(k);
        if d.thrusters.misalignment_deg.abs() > 10.0 {
            let r = c.case(k);
            assert_eq!(r.status, Status::Rejected);
            assert!(r.reason.contains("misalignment_deg"), "{}", r.reason);
            rejected += 1;
        }
    }
    assert!(rejected >= 1, "seed {SEED} draws no |δ| > 10° in 12 cases");
}

fn refusal(dispersions: &str, system: bool) -> MonteCarloError {
    Campaign::new(&scenario(dispersions), spec(4, system)).expect_err("refused")
}

#[test]
fn dispersions_that_do_not_exist_in_what_is_flown_are_refused_by_name() {
    let e = refusal(THRUSTERS, false).to_string();
    assert!(
        e.starts_with("montecarlo.dispersions.thruster_misalignment_deg:"),
        "{e}"
    );
    let e = refusal(
        "sensor_bias = { distribution = \"normal\", sigma = 1e-6 }",
        true,
    )
    .to_string();
    assert!(e.starts_with("montecarlo.dispersions.sensor_bias:"), "{e}");
    // A span inside the transient measures no pointing: refused, naming --orbits.
    let mut sp = spec(4, true);
    sp.orbits = 0.01;
    let e = Campaign::new(&scenario(THRUSTERS), sp)
        .expect_err("refused")
        .to_string();
    assert!(
        e.starts_with("--orbits:") && e.contains("transient_s"),
        "{e}"
    );
    // A nominal e whose perigee is under the surface names --e.
    let mut sp = spec(4, true);
    sp.e = Some(0.5);
    let e = Campaign::new(&scenario(THRUSTERS), sp)
        .expect_err("refused")
        .to_string();
    assert!(e.starts_with("--e:"), "{e}");
}
