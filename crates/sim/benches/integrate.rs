//! Integrators on a 7-state linear system over 1000 s (the closed loop's time scales:
//! a lightly damped 3.9 rad/s nutation pair, a second pair, poles at −26, −2.6 and −0.5 s⁻¹).

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::DMatrix;
use sim::integrate::{
    AdaptiveConfig, AdaptiveRk, DOP853, DP54, FixedRk, LinearTimeVarying, Magnus4, OdeSystem,
    Output,
};
use std::hint::black_box;

const N: usize = 7;

fn matrix() -> DMatrix<f64> {
    let mut a = DMatrix::zeros(N, N);
    let blocks = [(-0.01, 3.9), (-0.12, 3.83)];
    for (b, (re, im)) in blocks.iter().enumerate() {
        let i = 2 * b;
        a[(i, i)] = *re;
        a[(i + 1, i + 1)] = *re;
        a[(i, i + 1)] = *im;
        a[(i + 1, i)] = -*im;
    }
    a[(4, 4)] = -26.0;
    a[(5, 5)] = -2.6;
    a[(6, 6)] = -0.5;
    // Upper-triangular couplings between blocks: eigenvalues unchanged, dynamics coupled.
    for i in 0..N {
        for j in (i + 2)..N {
            a[(i, j)] += 0.3 / (1.0 + (i + j) as f64);
        }
    }
    a
}

struct Linear7 {
    a: DMatrix<f64>,
}

impl OdeSystem for Linear7 {
    fn dim(&self) -> usize {
        N
    }
    fn rhs(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) {
        dx.fill(0.0);
        let a = self.a.as_slice();
        for (j, xj) in x.iter().enumerate() {
            for (d, aij) in dx.iter_mut().zip(&a[j * N..(j + 1) * N]) {
                *d += aij * xj;
            }
        }
        dx[6] += 1.0; // constant forcing
    }
}

impl LinearTimeVarying for Linear7 {
    fn dim(&self) -> usize {
        N
    }
    fn eval(&mut self, _t: f64, a: &mut DMatrix<f64>, g: &mut [f64]) {
        a.copy_from(&self.a);
        g.fill(0.0);
        g[6] = 1.0;
    }
}

fn x0() -> [f64; N] {
    [1e-3, 0.0, 5e-4, 0.0, 0.1, 0.0, 0.0]
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("linear7_1000s");
    g.sample_size(10);
    let mut sys = Linear7 { a: matrix() };
    g.bench_function("rk4_h5ms", |b| {
        let mut rk = FixedRk::rk4(N);
        b.iter(|| {
            let mut x = x0();
            rk.integrate(&mut sys, 0.0, &mut x, 0.005, 200_000, |_, _| {})
                .unwrap();
            black_box(x)
        })
    });
    for (name, tab) in [("dp54_rtol1e-10", DP54), ("dop853_rtol1e-10", DOP853)] {
        let mut rk = AdaptiveRk::new(tab, N, AdaptiveConfig::new(1e-10, 1e-14)).unwrap();
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut x = x0();
                rk.integrate(&mut sys, 0.0, &mut x, 1000.0, Output::Ends, |_, _| {})
                    .unwrap();
                black_box(x)
            })
        });
    }
    g.bench_function("dop853_rtol1e-10_out100ms", |b| {
        let mut rk = AdaptiveRk::new(DOP853, N, AdaptiveConfig::new(1e-10, 1e-14)).unwrap();
        b.iter(|| {
            let mut acc = 0.0;
            let mut x = x0();
            rk.integrate(
                &mut sys,
                0.0,
                &mut x,
                1000.0,
                Output::Uniform { step_s: 0.1 },
                |_, x| acc += x[0],
            )
            .unwrap();
            black_box(acc)
        })
    });
    g.bench_function("magnus4_h1s", |b| {
        let mut m = Magnus4::new(N);
        b.iter(|| {
            let mut x = x0();
            m.integrate(&mut sys, 0.0, &mut x, 1.0, 1000, |_, _| {})
                .unwrap();
            black_box(x)
        })
    });
    g.bench_function("lti_discretized_h10ms", |b| {
        // The exact ZOH/FOH recurrence of lti::timeresp: 100,000 matrix-vector steps.
        let sys = lti::StateSpace::new(
            matrix(),
            DMatrix::from_fn(N, 1, |i, _| if i == 6 { 1.0 } else { 0.0 }),
            DMatrix::identity(N, N),
            DMatrix::zeros(N, 1),
        )
        .unwrap();
        let d = lti::timeresp::Discretized::new(&sys, 0.01).unwrap();
        b.iter(|| {
            let mut acc = 0.0;
            d.run_sampled(&x0(), 100_001, |_, u| u[0] = 1.0, |_, x, _| acc += x[0])
                .unwrap();
            black_box(acc)
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
