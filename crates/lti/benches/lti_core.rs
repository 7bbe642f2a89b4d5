//! Hot paths of the linear-systems core on the paper's Eq. 2/3 plant: polynomial roots (called
//! per gain step by root locus), transmission zeros, ss->tf, and closing the θ loop.

use criterion::{Criterion, criterion_group, criterion_main};
use lti::{FeedbackSign, Polynomial, StateSpace, TransferFunction};
use nalgebra::DMatrix;
use std::hint::black_box;

fn plant() -> StateSpace {
    #[rustfmt::skip]
    let a = DMatrix::from_row_slice(6, 6, &[
        0.0, 0.0, 3.7113, 0.0, 0.0, 0.0,
        0.49773, -9.7138e-4, -3.4402e-5, 0.0, 0.0, 0.0,
        -4.0326, 3.3636e-5, -1.1912e-6, 0.0, 0.0, 0.0,
        1.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        0.0, 1.0, 0.0, 0.0, 0.0, 0.0,
        0.0, 0.0, 1.0, 0.0, 0.0, 0.0,
    ]);
    #[rustfmt::skip]
    let b = DMatrix::from_row_slice(6, 2, &[
        0.0, 0.0, -5.1218e-4, 0.0, 1.7735e-5, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0,
    ]);
    StateSpace::new(a, b, DMatrix::identity(6, 6), DMatrix::zeros(6, 2))
        .expect("the reference matrices have consistent shapes")
}

fn bench(c: &mut Criterion) {
    let plant = plant();
    let k = TransferFunction::from_descending(&[-29800.0, -29800.0 * 0.498], &[1.0, 1.0])
        .expect("nonzero denominator");
    let g = plant.to_tf(0, 4).expect("θ/δe channel");
    let cl = g.feedback(&k, FeedbackSign::Negative).expect("well posed");
    let char_poly: Polynomial = cl.den().clone();
    c.bench_function("roots_theta_loop_degree7", |b| {
        b.iter(|| black_box(&char_poly).roots())
    });
    let channel = plant.subsystem(&[0], &[4]).expect("valid indices");
    c.bench_function("zeros_theta_de", |b| b.iter(|| black_box(&channel).zeros()));
    c.bench_function("to_tf_theta_de", |b| {
        b.iter(|| black_box(&plant).to_tf(0, 4))
    });
    c.bench_function("feedback_channel_and_poles", |b| {
        b.iter(|| {
            black_box(&plant)
                .feedback_channel_tf(&k, 0, 4, FeedbackSign::Negative)
                .and_then(|s| s.poles())
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
