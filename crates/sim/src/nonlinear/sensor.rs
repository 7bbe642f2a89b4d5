//! The sensor between the nonlinear plant and the controller: the controller sees
//! ```text
//! y_sensed(t) = y(t) + b + σ·w(t)
//! ```
//! with y the true sensed state ([`super::plant::sensed_value`]), b a constant bias and w a
//! band-limited unit noise: independent standard normals w_j at t_j = j·Δ, linearly
//! interpolated between them (continuous, so the adaptive integrator follows it by step-size
//! control rather than by rejecting steps at jumps). The w_j come from a counter-based stream
//! ([`crate::random::Key`]): w(t) is a pure function of the key and t, the same at every
//! evaluation, in any order, on any thread. Units: those of the sensed state (rad/s for p, q, r;
//! rad for φ, θ, ψ). [`Sensor::IDEAL`] (b = 0, σ = 0) is the default: y_sensed = y.

use crate::random::Key;
use serde::Serialize;

/// A sensor's bias and noise (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sensor {
    /// Constant bias b, in the sensed state's unit.
    pub bias: f64,
    /// Noise standard deviation σ at the sample times, in the sensed state's unit (0: none).
    pub noise_sigma: f64,
    /// Noise-sample spacing Δ, s (> 0).
    pub noise_step_s: f64,
    /// The noise stream.
    pub noise_key: Key,
}

impl Default for Sensor {
    fn default() -> Self {
        Self::IDEAL
    }
}

impl Sensor {
    /// No bias, no noise.
    pub const IDEAL: Sensor = Sensor {
        bias: 0.0,
        noise_sigma: 0.0,
        noise_step_s: 1.0,
        noise_key: Key(0),
    };

    /// Whether the sensor changes nothing.
    pub fn is_ideal(&self) -> bool {
        self.bias == 0.0 && self.noise_sigma == 0.0
    }

    /// The unit noise w(t) (module docs); t < 0 reads the noise at 0.
    #[inline]
    pub fn unit_noise(&self, t_s: f64) -> f64 {
        let x = (t_s / self.noise_step_s).max(0.0);
        let j = x.floor();
        let s = x - j;
        let j = j as u64;
        let (a, b) = (self.noise_key.normal(j), self.noise_key.normal(j + 1));
        a + s * (b - a)
    }

    /// What the controller reads at `t_s` when the true value is `y`.
    #[inline]
    pub fn reading(&self, t_s: f64, y: f64) -> f64 {
        if self.noise_sigma == 0.0 {
            y + self.bias
        } else {
            y + self.bias + self.noise_sigma * self.unit_noise(t_s)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ideal_reads_the_truth_and_bias_adds() {
        assert_eq!(Sensor::IDEAL.reading(3.0, 0.25), 0.25);
        let s = Sensor {
            bias: 1e-3,
            ..Sensor::IDEAL
        };
        assert_eq!(s.reading(3.0, 0.25), 0.25 + 1e-3);
    }

    #[test]
    fn noise_hits_its_samples_and_interpolates() {
        let s = Sensor {
            bias: 0.0,
            noise_sigma: 2.0,
            noise_step_s: 0.5,
            noise_key: Key::from_seed(9).child(1),
        };
        let (w3, w4) = (s.noise_key.normal(3), s.noise_key.normal(4));
        assert_eq!(s.reading(1.5, 0.0), 2.0 * w3);
        let mid = s.reading(1.75, 0.0);
        assert!((mid - (w3 + w4)).abs() < 1e-12, "{mid}");
        // Pure function of t: the same value again, after other evaluations.
        let _ = s.reading(100.0, 0.0);
        assert_eq!(s.reading(1.75, 0.0), mid);
    }
}
