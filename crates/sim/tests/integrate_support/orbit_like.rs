//! A 9-state linear time-varying model with the closed loop's time scales (physics note §4.10,
//! §5): modes −0.26±3.25i and −0.01±3.87i (damped and barely damped nutation), −25.76 s⁻¹
//! (controller pole), −2.7e-4±6e-4i and ±8.696e-4i (orbital roll–yaw, one undamped), mixed by
//! a fixed dense similarity; plus a gravity-gradient-like term `w2(t)/n0² · G` with
//! ‖G‖ ~ 7.5e-7 s⁻² and a roll bias, where `w2 = μ/R³` follows a Kepler orbit of
//! period 7225.67 s and eccentricity 0.2 (w2/n0² from 0.58 to 1.95).

use nalgebra::{DMatrix, DVector};
use sim::integrate::LinearTimeVarying;

pub const N: usize = 9;
pub const PERIOD_S: f64 = 7225.67;
const ECC: f64 = 0.2;

pub struct OrbitLike {
    a0: DMatrix<f64>,
    g: DMatrix<f64>,
    bias: DVector<f64>,
}

fn w2_over_n02(t: f64) -> f64 {
    let n0 = 2.0 * std::f64::consts::PI / PERIOD_S;
    let m = n0 * t;
    let mut e = m + ECC * m.sin();
    for _ in 0..8 {
        e -= (e - ECC * e.sin() - m) / (1.0 - ECC * e.cos());
    }
    let nu = 2.0 * (((1.0 + ECC) / (1.0 - ECC)).sqrt() * (e / 2.0).tan()).atan();
    (1.0 + ECC * nu.cos()).powi(3) / (1.0 - ECC * ECC).powi(3)
}

pub fn model() -> OrbitLike {
    let mut d = DMatrix::zeros(N, N);
    let pairs = [
        (-0.26, 3.25),
        (-0.01, 3.87),
        (-2.7e-4, 6e-4),
        (0.0, 8.696e-4),
    ];
    for (k, (re, im)) in pairs.iter().enumerate() {
        let i = 2 * k;
        d[(i, i)] = *re;
        d[(i + 1, i + 1)] = *re;
        d[(i, i + 1)] = *im;
        d[(i + 1, i)] = -*im;
    }
    d[(8, 8)] = -25.76;
    let t = DMatrix::from_fn(N, N, |i, j| {
        if i == j {
            1.0
        } else {
            0.3 * ((7 * i + 3 * j) as f64).sin()
        }
    });
    let ti = t
        .clone()
        .try_inverse()
        .expect("the mixing matrix is well conditioned");
    let mut a0 = &t * d * &ti;
    a0[(0, 0)] += -2.242e-3; // small extra damping on the first state
    let g = DMatrix::from_fn(N, N, |i, j| 7.5e-7 * ((i + 2 * j) as f64).cos());
    let mut bias = DVector::zeros(N);
    bias[0] = -1e-8;
    OrbitLike { a0, g, bias }
}

impl LinearTimeVarying for OrbitLike {
    fn dim(&self) -> usize {
        N
    }
    fn eval(&mut self, t: f64, a: &mut DMatrix<f64>, g: &mut [f64]) {
        let w = w2_over_n02(t);
        a.copy_from(&self.a0);
        for (ai, gi) in a.iter_mut().zip(self.g.iter()) {
            *ai += w * gi;
        }
        for (gi, bi) in g.iter_mut().zip(self.bias.iter()) {
            *gi = (1.0 + 3.0 * w) * bi;
        }
    }
}

pub fn x0() -> Vec<f64> {
    (0..N).map(|i| 1e-3 * (1.0 + 0.1 * i as f64)).collect()
}
