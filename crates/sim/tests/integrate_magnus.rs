//! Magnus 4 on linear time-varying systems: exactness, order, and accuracy on a model with
//! the closed loop's time scales against DOP853.

use nalgebra::{DMatrix, DVector};
use sim::integrate::{
    AdaptiveConfig, AdaptiveRk, DOP853, LinearTimeVarying, LtvOde, Magnus4, Output,
};

/// A(t) = (1 + 0.5 sin t) M: all A(t) commute, so x(t) = exp((t + 0.5(1 − cos t)) M) x0.
struct Commuting {
    m: DMatrix<f64>,
}
impl LinearTimeVarying for Commuting {
    fn dim(&self) -> usize {
        2
    }
    fn eval(&mut self, t: f64, a: &mut DMatrix<f64>, g: &mut [f64]) {
        a.copy_from(&(&self.m * (1.0 + 0.5 * t.sin())));
        g.fill(0.0);
    }
}

fn commuting() -> Commuting {
    Commuting {
        m: DMatrix::from_row_slice(2, 2, &[-0.1, 1.0, -1.0, -0.1]),
    }
}

/// A Mathieu-type oscillator with forcing: A(t) = [[0, 1], [−(1 + 0.3 sin 0.5t), −0.1]],
/// g = (0, cos t). The A(t) do not commute.
struct Mathieu;
impl LinearTimeVarying for Mathieu {
    fn dim(&self) -> usize {
        2
    }
    fn eval(&mut self, t: f64, a: &mut DMatrix<f64>, g: &mut [f64]) {
        a.copy_from_slice(&[0.0, -(1.0 + 0.3 * (0.5 * t).sin()), 1.0, -0.1]);
        g[0] = 0.0;
        g[1] = t.cos();
    }
}

fn magnus_final<S: LinearTimeVarying>(sys: &mut S, x0: &[f64], t_end: f64, n: u64) -> Vec<f64> {
    let mut x = x0.to_vec();
    Magnus4::new(x0.len())
        .integrate(sys, 0.0, &mut x, t_end / n as f64, n, |_, _| {})
        .unwrap();
    x
}

fn slope(pts: &[(f64, f64)]) -> f64 {
    let m = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / m;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / m;
    let num: f64 = pts.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    num / pts.iter().map(|(x, _)| (x - mx).powi(2)).sum::<f64>()
}

#[test]
fn commuting_case_converges_at_order_four() {
    let t_end: f64 = 10.0;
    let x0 = [1.0, 0.5];
    let mut sys = commuting();
    let exact =
        (&sys.m * (t_end + 0.5 * (1.0 - t_end.cos()))).exp() * DVector::from_column_slice(&x0);
    let pts: Vec<(f64, f64)> = [10u64, 20, 40]
        .iter()
        .map(|&n| {
            let x = magnus_final(&mut sys, &x0, t_end, n);
            let err = ((x[0] - exact[0]).powi(2) + (x[1] - exact[1]).powi(2)).sqrt();
            ((t_end / n as f64).ln(), err.ln())
        })
        .collect();
    let p = slope(&pts);
    assert!((p - 4.0).abs() < 0.3, "slope {p}");
}

#[test]
fn non_commuting_case_converges_at_order_four() {
    let t_end = 20.0;
    let x0 = [1.0, 0.0];
    // Reference: DOP853 at rtol 1e-13 (global error ~1e-12, far below the Magnus errors
    // of 1e-5..1e-7 fitted here).
    let mut ode = LtvOde::new(Mathieu);
    let mut xr = x0;
    AdaptiveRk::new(DOP853, 2, AdaptiveConfig::new(1e-13, 1e-15))
        .unwrap()
        .integrate(&mut ode, 0.0, &mut xr, t_end, Output::Ends, |_, _| {})
        .unwrap();
    let pts: Vec<(f64, f64)> = [40u64, 80, 160]
        .iter()
        .map(|&n| {
            let x = magnus_final(&mut Mathieu, &x0, t_end, n);
            let err = ((x[0] - xr[0]).powi(2) + (x[1] - xr[1]).powi(2)).sqrt();
            ((t_end / n as f64).ln(), err.ln())
        })
        .collect();
    let p = slope(&pts);
    assert!((p - 4.0).abs() < 0.3, "slope {p}");
}

/// Constant A and g: one step of any size is exact,
/// x(t) = e^{At} x0 + A⁻¹(e^{At} − I) g.
#[test]
fn constant_system_is_exact_for_any_step() {
    struct Const;
    impl LinearTimeVarying for Const {
        fn dim(&self) -> usize {
            2
        }
        fn eval(&mut self, _t: f64, a: &mut DMatrix<f64>, g: &mut [f64]) {
            a.copy_from_slice(&[-0.2, -3.9, 3.9, -0.2]);
            g.copy_from_slice(&[0.1, -0.05]);
        }
    }
    let a = DMatrix::from_column_slice(2, 2, &[-0.2, -3.9, 3.9, -0.2]);
    let g = DVector::from_column_slice(&[0.1, -0.05]);
    let x0 = DVector::from_column_slice(&[1.0, 0.0]);
    let t = 37.3;
    let e = (&a * t).exp();
    let exact = &e * &x0 + a.clone().try_inverse().unwrap() * (&e - DMatrix::identity(2, 2)) * &g;
    for n in [1u64, 3, 10] {
        let x = magnus_final(&mut Const, x0.as_slice(), t, n);
        // ‖At‖ ≈ 145 per single step: the exponential's rounding, ~1e-14 relative.
        assert!(
            (x[0] - exact[0]).abs() < 1e-12 && (x[1] - exact[1]).abs() < 1e-12,
            "n={n}"
        );
    }
}

#[test]
fn rejects_bad_arguments() {
    let mut m = Magnus4::new(2);
    assert!(
        m.integrate(&mut Mathieu, 0.0, &mut [1.0, 0.0], 0.0, 10, |_, _| {})
            .is_err()
    );
    assert!(
        m.integrate(&mut Mathieu, 0.0, &mut [1.0], 0.1, 10, |_, _| {})
            .is_err()
    );
    let mut m3 = Magnus4::new(3);
    assert!(
        m3.integrate(&mut Mathieu, 0.0, &mut [1.0, 0.0, 0.0], 0.1, 10, |_, _| {})
            .is_err()
    );
}
