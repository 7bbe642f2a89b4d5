//! Drawing case k of a campaign, and the physical checks a drawn case must pass.
//!
//! Case k's deviations depend on (seed, k) only: parameter P's deviation is drawn from the
//! counter-based stream `Key::from_seed(seed).child(k).child(index of P in Dispersed::ALL)`
//! ([`sim::random`]), so neither the other parameters, nor the other cases, nor the shard that
//! runs it change it. A normal is `mean + sigma·z` with z the stream's normal 0; a uniform
//! `lo + (hi − lo)·u` with u its uniform 0; a truncated normal the first of the stream's normals
//! `mean + sigma·z_n` (n = 0, 1, …) inside [lo, hi] (rejection sampling: exactly the truncated
//! distribution; the interval holds at least `scenario::montecarlo::MIN_TRUNCATED_MASS`, so
//! [`MAX_REJECTION_DRAWS`] draws fail with probability below e^-100).
//!
//! A drawn case is physical when (otherwise it is rejected, counted, and never run):
//! * every inertia is positive, and the principal moments of the total inertia (J_x and the
//!   eigenvalues of the y–z block [[J_y, I_YZ], [I_YZ, J_z]], J_y = I_Y + I_S) are positive and
//!   satisfy the triangle inequalities (each at most the sum of the other two);
//! * the motor gain and damping are positive;
//! * 0 ≤ e < 1, 0 ≤ i ≤ 180°, and the perigee a(1 − e) is above the Earth's equatorial radius;
//! * the sensor's noise standard deviation is ≥ 0, and |initial nutation| < 90°.

use scenario::{Dispersed, Distribution, MonteCarloSpec};
use sim::random::Key;

/// Most normal draws for one truncated-normal sample (module docs).
pub const MAX_REJECTION_DRAWS: u64 = 100_000;

/// The deviation of parameter `index` (in [`Dispersed::ALL`]) for case `k`.
pub fn deviation(seed: u64, k: u64, parameter: Dispersed, d: &Distribution) -> f64 {
    let index = Dispersed::ALL
        .iter()
        .position(|p| *p == parameter)
        .expect("every parameter is in ALL") as u64;
    let key = Key::from_seed(seed).child(k).child(index);
    match *d {
        Distribution::Normal { mean, sigma } => mean + sigma * key.normal(0),
        Distribution::Uniform { lo, hi } => lo + (hi - lo) * key.uniform(0),
        Distribution::TruncatedNormal {
            mean,
            sigma,
            lo,
            hi,
        } => (0..MAX_REJECTION_DRAWS)
            .map(|n| mean + sigma * key.normal(n))
            .find(|x| (lo..=hi).contains(x))
            // Unreachable in practice (module docs); the interval's midpoint keeps the case
            // inside the distribution's support.
            .unwrap_or(0.5 * (lo + hi)),
    }
}

/// The deviations of case `k`, one per dispersion of `spec`, in its order.
pub fn deviations(spec: &MonteCarloSpec, seed: u64, k: u64) -> Vec<f64> {
    spec.dispersions
        .iter()
        .map(|d| deviation(seed, k, d.parameter, &d.distribution))
        .collect()
}

/// The key of case k's sensor-noise stream (apart from every parameter's stream).
pub fn noise_key(seed: u64, k: u64) -> Key {
    Key::from_seed(seed).child(k).child(u64::MAX)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_case_depends_on_seed_and_k_only() {
        let d = Distribution::Normal {
            mean: 1.0,
            sigma: 2.0,
        };
        let a = deviation(5, 17, Dispersed::JxKgm2, &d);
        assert_eq!(a, deviation(5, 17, Dispersed::JxKgm2, &d));
        assert_ne!(a, deviation(5, 18, Dispersed::JxKgm2, &d));
        assert_ne!(a, deviation(6, 17, Dispersed::JxKgm2, &d));
        assert_ne!(a, deviation(5, 17, Dispersed::JzKgm2, &d));
    }

    #[test]
    fn truncated_normal_stays_inside_and_has_the_truncated_mean() {
        // N(0, 1) on [0.5, 3]: mean (φ(0.5) − φ(3))/(Φ(3) − Φ(0.5)) = 1.13166 (closed form).
        let d = Distribution::TruncatedNormal {
            mean: 0.0,
            sigma: 1.0,
            lo: 0.5,
            hi: 3.0,
        };
        let n = 20_000;
        let xs: Vec<f64> = (0..n).map(|k| deviation(1, k, Dispersed::E, &d)).collect();
        assert!(xs.iter().all(|x| (0.5..=3.0).contains(x)));
        let mean = xs.iter().sum::<f64>() / n as f64;
        // The truncated standard deviation is about 0.5: standard error 0.0035.
        assert!((mean - 1.13166).abs() < 0.02, "{mean}");
    }

    #[test]
    fn uniform_covers_its_interval() {
        let d = Distribution::Uniform { lo: -2.0, hi: 4.0 };
        let xs: Vec<f64> = (0..10_000)
            .map(|k| deviation(3, k, Dispersed::IDeg, &d))
            .collect();
        assert!(xs.iter().all(|x| (-2.0..4.0).contains(x)));
        let mean = xs.iter().sum::<f64>() / 1e4;
        // Standard error 6/√12/100 = 0.017.
        assert!((mean - 1.0).abs() < 0.08, "{mean}");
    }
}
