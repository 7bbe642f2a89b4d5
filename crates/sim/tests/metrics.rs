//! Metrics on synthetic signals with known answers.

use sim::metrics::{AngleTracker, MetricsConfig, POINTING_BUDGET_DEG, Pointing};

fn track(duration_s: f64, dt: f64, f: impl Fn(f64) -> f64) -> sim::metrics::AngleMetrics {
    let mut tr = AngleTracker::new(MetricsConfig::new(duration_s));
    let n = (duration_s / dt).round() as u64;
    for k in 0..=n {
        let t = k as f64 * dt;
        tr.push(t, f(t));
    }
    tr.finish()
}

#[test]
fn damped_sinusoid_damping_times_are_ln50_and_one_over_sigma() {
    for (sigma, omega) in [(0.1, 3.87), (0.2618, 3.2513), (0.03, 1.0)] {
        let m = track(400.0, 0.01, |t: f64| {
            1.5 * (-sigma * t).exp() * (omega * t).sin()
        });
        let t2 = m.damping_time_2pct_s.expect("decays within the run");
        let te = m.damping_time_1e_s.expect("decays within the run");
        // Turning points refined by a parabola at dt = 0.01 s: time error ~(ω dt)²·dt, so the
        // damping times agree to 1e-4 relative.
        assert!(
            (t2 - 50f64.ln() / sigma).abs() < 1e-4 * t2,
            "σ {sigma}: {t2} vs {}",
            50f64.ln() / sigma
        );
        assert!((te - 1.0 / sigma).abs() < 1e-4 * te, "σ {sigma}: {te}");
        let phi = (omega / sigma).atan();
        let t_peak = phi / omega;
        assert!(
            (m.peak_time_s - t_peak).abs() < 1e-4,
            "{} vs {t_peak}",
            m.peak_time_s
        );
        let peak = 1.5 * (-sigma * t_peak).exp() * phi.sin();
        assert!((m.peak_deg - peak).abs() < 1e-6 * peak);
        assert!(!m.diverged);
        assert!(
            m.transient_end_s.is_some(),
            "envelope fallback sets the end"
        );
    }
}

#[test]
fn long_period_oscillation_after_the_transient() {
    // A fast damped transient on a slow oscillation from −2e-6 to +6e-6 (the paper's θ_S
    // numbers): y = 2e-6 + 4e-6 sin(2π t / T) + transient.
    let period = 7225.67;
    let m = track(2.0 * period, 0.05, |t: f64| {
        2e-6 + 4e-6 * (std::f64::consts::TAU * t / period).sin()
            - 1.5 * (-0.08 * t).exp() * (3.9 * t).sin()
    });
    assert!(m.peak_deg < -1.0, "peak {}", m.peak_deg);
    let end = m.transient_end_s.expect("the transient ends");
    assert!(end < 300.0, "transient end {end}");
    // Long-period extremes to 1 % of the swing (transient residue < 1 % by construction).
    assert!(
        (m.long_period_min_deg + 2e-6).abs() < 8e-8,
        "{}",
        m.long_period_min_deg
    );
    assert!(
        (m.long_period_max_deg - 6e-6).abs() < 8e-8,
        "{}",
        m.long_period_max_deg
    );
    let t2 = m.damping_time_2pct_s.expect("damps");
    assert!((t2 - 50f64.ln() / 0.08).abs() < 1e-3 * t2, "{t2}");
}

#[test]
fn step_response_offset_does_not_hide_the_damping() {
    // y = 1 − e^{−σt} cos ωt: settles at 1, envelope e^{−σt} about it.
    let (sigma, omega) = (0.5, 4.0);
    let m = track(60.0, 0.01, |t: f64| {
        1.0 - (-sigma * t).exp() * (omega * t).cos()
    });
    let t2 = m.damping_time_2pct_s.expect("damps");
    assert!((t2 - 50f64.ln() / sigma).abs() < 2e-3 * t2, "{t2}");
    assert!((m.final_deg - 1.0).abs() < 1e-12);
    assert!((m.max_abs_deg - m.peak_deg.abs()).abs() < 1e-6);
}

#[test]
fn growth_and_non_finite_values_are_divergence() {
    let m = track(1000.0, 0.1, |t: f64| {
        1e-3 * (0.01 * t).exp() * (2.0 * t).sin()
    });
    assert!(m.diverged, "e^(0.01 t) over 1000 s grows 2.2e4-fold");
    assert!(m.damping_time_2pct_s.is_none());
    let m = track(10.0, 0.1, |t: f64| if t > 5.0 { f64::NAN } else { t });
    assert!(m.diverged);
    let m = track(10.0, 0.1, |t: f64| 100.0 * t);
    assert!(m.diverged, "beyond the 90 deg small-angle limit");
    let m = track(100.0, 0.1, |t: f64| {
        1e-3 * (-0.1 * t).exp() * (2.0 * t).sin()
    });
    assert!(!m.diverged);
}

#[test]
fn pointing_uses_roll_and_pitch_only() {
    let roll = track(100.0, 0.1, |t: f64| 0.01 * (0.1 * t).sin());
    let pitch = track(100.0, 0.1, |t: f64| 0.06 * (0.1 * t).sin());
    let p = Pointing::from_metrics(&roll, &pitch);
    assert_eq!(p.budget_deg, POINTING_BUDGET_DEG);
    assert!((p.ns_max_abs_deg - 0.01).abs() < 1e-6);
    assert!((p.ew_max_abs_deg - 0.06).abs() < 1e-6);
    assert!(!p.within_budget, "E-W 0.06 deg exceeds 0.047 deg");
    let p = Pointing::from_metrics(&roll, &roll);
    assert!(p.within_budget);
}

mod block_equals_samples {
    //! `AngleTracker::push_block` (the vectorised pass over a block that extends the trend)
    //! gives exactly the metrics of `push` sample by sample: on slow and fast oscillations,
    //! flat stretches (equal samples), blocks straddling the run's half, and non-finite samples.
    use super::*;
    use proptest::prelude::*;

    fn both(
        ys: &[f64],
        dt: f64,
        block: usize,
    ) -> (sim::metrics::AngleMetrics, sim::metrics::AngleMetrics) {
        let duration = (ys.len() - 1) as f64 * dt;
        let mut a = AngleTracker::new(MetricsConfig::new(duration));
        let mut b = AngleTracker::new(MetricsConfig::new(duration));
        for (k, y) in ys.iter().enumerate() {
            a.push(k as f64 * dt, *y);
        }
        for (i, blk) in ys.chunks(block).enumerate() {
            b.push_block((i * block) as u64, dt, blk);
        }
        (a.finish(), b.finish())
    }

    proptest! {
        #[test]
        fn push_block_is_push(
            amp in 1e-3f64..1e3,
            period_s in 0.05f64..500.0,
            decay in -0.01f64..0.05,
            flat_from in 0usize..3000,
            flat_len in 0usize..400,
            bad in proptest::option::of((0usize..3000, prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY)])),
            block in prop_oneof![Just(7usize), Just(32), Just(128)],
        ) {
            let dt = 0.01;
            let mut ys: Vec<f64> = (0..3000)
                .map(|k| {
                    let t = k as f64 * dt;
                    amp * (-decay * t).exp() * (std::f64::consts::TAU * t / period_s).sin()
                })
                .collect();
            let flat_end = (flat_from + flat_len).min(ys.len());
            let level = ys[flat_from];
            ys[flat_from..flat_end].fill(level);
            if let Some((at, v)) = bad {
                ys[at] = v;
            }
            let (a, b) = both(&ys, dt, block);
            // AngleMetrics holds f64s that may be NaN only where both paths agree on NaN:
            // compare their debug forms, which print NaN alike.
            prop_assert_eq!(format!("{a:?}"), format!("{b:?}"));
        }
    }
}
