//! Orbit construction: the paper's orbit numbers (docs/physics.md §4.8), constructors, validation.

use std::f64::consts::PI;

use orbit::{
    AnomalyAtEpoch, EARTH_MU_KM3_S2, Elements, Orbit, OrbitError, OrbitSize, PAPER_PERIOD_S,
};

#[test]
fn paper_orbit_is_1700_km_circular_and_84_km_perigee_at_e_0_2() {
    // docs/physics.md §4.8: T = 7225.67 s is a circular orbit at 1700.0 km altitude,
    // a = 8078.1 km; with e = 0.2 the perigee altitude is 84 km.
    let circ = Orbit::paper(0.0, 0.0).expect("valid");
    assert!((circ.semi_major_axis_km() - 8078.1).abs() < 0.05);
    assert!((circ.perigee_altitude_km() - 1700.0).abs() < 0.05);
    // n0 = 2π/7225.67 exactly (the paper's definition).
    assert_eq!(circ.mean_motion_rad_s(), 2.0 * PI / 7225.67);
    assert!((circ.period_s() - PAPER_PERIOD_S).abs() < 1e-9);
    let ell = Orbit::paper(0.2, 30f64.to_radians()).expect("valid");
    assert!((ell.perigee_altitude_km() - 84.0).abs() < 0.5);
    assert_eq!(ell.semi_major_axis_km(), circ.semi_major_axis_km());
    // Kepler's third law by hand: a³ n² = μ.
    let a = ell.semi_major_axis_km();
    let n = ell.mean_motion_rad_s();
    assert!((a * a * a * n * n / EARTH_MU_KM3_S2 - 1.0).abs() < 1e-14);
}

#[test]
fn period_and_semi_major_axis_constructors_agree() {
    let anomaly = AnomalyAtEpoch::Mean(0.3);
    let a = Orbit::from_period(7225.67, 0.2, 0.5, 1.0, 2.0, anomaly).expect("valid");
    let b = Orbit::from_semi_major_axis(a.semi_major_axis_km(), 0.2, 0.5, 1.0, 2.0, anomaly)
        .expect("valid");
    assert!((b.period_s() - 7225.67).abs() < 1e-9);
    assert!((b.mean_motion_rad_s() / a.mean_motion_rad_s() - 1.0).abs() < 1e-15);
    // elements() round trip.
    let c = Orbit::new(&a.elements()).expect("valid");
    assert_eq!(c.elements(), a.elements());
    // Derived constants: p = a(1-e²), h = sqrt(μp), ε = -μ/2a, apsides.
    let p = a.semi_major_axis_km() * (1.0 - 0.04);
    assert!((a.semi_latus_rectum_km() / p - 1.0).abs() < 1e-15);
    assert!((a.angular_momentum_km2_s() / (EARTH_MU_KM3_S2 * p).sqrt() - 1.0).abs() < 1e-15);
    assert!(
        (a.specific_energy_km2_s2() + EARTH_MU_KM3_S2 / (2.0 * a.semi_major_axis_km())).abs()
            < 1e-14
    );
    assert!(
        (a.perigee_radius_km() + a.apogee_radius_km() - 2.0 * a.semi_major_axis_km()).abs() < 1e-9
    );
}

#[test]
fn true_anomaly_at_epoch_places_the_satellite_there() {
    let nu0 = 100f64.to_radians();
    let o =
        Orbit::from_period(7225.67, 0.6, 0.3, 0.0, 0.0, AnomalyAtEpoch::True(nu0)).expect("valid");
    let s = o.state_at(0.0);
    assert!((s.true_anomaly_rad - nu0).abs() < 1e-14);
    // Closed form M0 for ν0 (Vallado §2.2): E0 = 2 atan(sqrt((1-e)/(1+e)) tan(ν0/2)).
    let e0 = 2.0 * ((0.4f64 / 1.6).sqrt() * (nu0 / 2.0).tan()).atan();
    assert!((o.mean_anomaly_at_epoch_rad() - (e0 - 0.6 * e0.sin())).abs() < 1e-14);
}

#[test]
fn other_central_bodies_via_elements() {
    // The Moon: μ = 4902.8 km³/s², a = 2000 km, T = 2π sqrt(a³/μ) = 8026.07 s.
    let o = Orbit::new(&Elements {
        size: OrbitSize::SemiMajorAxisKm(2000.0),
        e: 0.1,
        i_rad: 0.0,
        raan_rad: 0.0,
        argp_rad: 0.0,
        anomaly_at_epoch: AnomalyAtEpoch::Mean(0.0),
        mu_km3_s2: 4902.8,
    })
    .expect("valid");
    let t = 2.0 * PI * (2000f64.powi(3) / 4902.8).sqrt();
    assert!((o.period_s() - t).abs() < 1e-9);
    assert!((t - 8026.07).abs() < 0.01);
}

#[test]
fn invalid_elements_are_rejected_naming_the_field() {
    let m0 = AnomalyAtEpoch::Mean(0.0);
    let err = Orbit::from_period(7225.67, 1.0, 0.0, 0.0, 0.0, m0).expect_err("e = 1");
    assert_eq!(err, OrbitError::EccentricityOutOfRange { e: 1.0 });
    assert!(err.to_string().contains("`e`"), "{err}");
    assert!(matches!(
        Orbit::from_period(7225.67, 1.2, 0.0, 0.0, 0.0, m0),
        Err(OrbitError::EccentricityOutOfRange { .. })
    ));
    assert!(matches!(
        Orbit::from_period(7225.67, -0.01, 0.0, 0.0, 0.0, m0),
        Err(OrbitError::EccentricityOutOfRange { .. })
    ));
    assert_eq!(
        Orbit::from_period(0.0, 0.1, 0.0, 0.0, 0.0, m0),
        Err(OrbitError::NonPositivePeriod { period_s: 0.0 })
    );
    assert!(matches!(
        Orbit::from_period(-5.0, 0.1, 0.0, 0.0, 0.0, m0),
        Err(OrbitError::NonPositivePeriod { .. })
    ));
    assert!(matches!(
        Orbit::from_semi_major_axis(-1.0, 0.1, 0.0, 0.0, 0.0, m0),
        Err(OrbitError::NonPositiveSemiMajorAxis { .. })
    ));
    assert!(matches!(
        Orbit::from_semi_major_axis(7000.0, 0.1, 4.0, 0.0, 0.0, m0),
        Err(OrbitError::InclinationOutOfRange { .. })
    ));
    assert!(matches!(
        Orbit::from_period(f64::NAN, 0.1, 0.0, 0.0, 0.0, m0),
        Err(OrbitError::NonFinite {
            name: "period_s",
            ..
        })
    ));
    assert!(matches!(
        Orbit::from_period(7225.67, 0.1, 0.0, f64::INFINITY, 0.0, m0),
        Err(OrbitError::NonFinite {
            name: "raan_rad",
            ..
        })
    ));
    assert!(matches!(
        Orbit::from_period(7225.67, 0.1, 0.0, 0.0, 0.0, AnomalyAtEpoch::True(f64::NAN)),
        Err(OrbitError::NonFinite {
            name: "true_anomaly_at_epoch_rad",
            ..
        })
    ));
    let mut el = Orbit::paper(0.1, 0.0).expect("valid").elements();
    el.mu_km3_s2 = 0.0;
    assert!(matches!(
        Orbit::new(&el),
        Err(OrbitError::NonPositiveMu { .. })
    ));
}
