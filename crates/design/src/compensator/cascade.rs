//! The compensator as a cascade of first- and second-order sections: the state-space form the
//! closed-loop poles are computed from.
//!
//! The controllable-canonical form of `∏(s − p)` has the polynomial's coefficients in its last
//! row; for n poles they grow like binomials (50 poles at −1: 1.3e14), and the eigenvalues of the
//! closed loop built from it carry errors of ε‖A‖ ≈ 1e-2, so that most printed poles of a
//! high-order design were not roots. The cascade keeps every entry of the size of the poles and
//! zeros themselves:
//!
//! `C(s) = K · ∏_i N_i(s)/D_i(s)`, each `D_i` a real pole `(s − p)` or a complex pair
//! `s² − 2 Re p s + |p|²` (two real poles are merged when a complex zero pair needs a
//! second-order section), each `N_i` of degree at most that of `D_i`, realised in
//! controllable-canonical form and connected in series (`u_{i+1} = y_i`), the gain applied at
//! the output. The transfer function is the same as [`Compensator::tf`]'s (tested); the state
//! basis is not, so the simulators keep their own realisation.

use super::Compensator;
use crate::DesignError;
use lti::StateSpace;
use nalgebra::DMatrix;

/// A real monic polynomial of degree 1 or 2, lowest coefficient first (`[c0]` is `s + c0`,
/// `[c0, c1]` is `s² + c1 s + c0`).
type Factor = Vec<f64>;

fn real_factors(roots: &[lti::Complex64]) -> Vec<Factor> {
    let mut out = Vec::new();
    for r in roots {
        if r.im == 0.0 {
            out.push(vec![-r.re]);
        } else if r.im > 0.0 {
            out.push(vec![r.norm_sqr(), -2.0 * r.re]);
        }
    }
    out
}

/// Coefficients (lowest first, leading 1 included) of the product of monic factors.
fn multiply(factors: &[&Factor]) -> Vec<f64> {
    let mut p = vec![1.0];
    for f in factors {
        let pf = [f.as_slice(), &[1.0]].concat();
        let mut q = vec![0.0; p.len() + pf.len() - 1];
        for (i, x) in p.iter().enumerate() {
            for (j, y) in pf.iter().enumerate() {
                q[i + j] += x * y;
            }
        }
        p = q;
    }
    p
}

/// One section: denominator (monic) and the zero factors assigned to it.
struct Section {
    den: Factor,
    zeros: Vec<Factor>,
}

impl Section {
    fn free(&self) -> usize {
        self.den.len() - self.zeros.iter().map(Vec::len).sum::<usize>()
    }

    /// (A, B, C, D) of N/D in controllable-canonical form.
    fn realise(&self) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, f64) {
        let n = self.den.len();
        let mut num = multiply(&self.zeros.iter().collect::<Vec<_>>());
        num.resize(n + 1, 0.0);
        let d = num[n];
        let mut a = DMatrix::zeros(n, n);
        for i in 0..n.saturating_sub(1) {
            a[(i, i + 1)] = 1.0;
        }
        for j in 0..n {
            a[(n - 1, j)] = -self.den[j];
        }
        let mut b = DMatrix::zeros(n, 1);
        b[(n - 1, 0)] = 1.0;
        let c = DMatrix::from_fn(1, n, |_, j| num[j] - d * self.den[j]);
        (a, b, c, d)
    }
}

impl Compensator {
    /// The compensator as a cascade of first- and second-order sections (module docs).
    pub fn cascade_state_space(&self) -> Result<StateSpace, DesignError> {
        let mut sections: Vec<Section> = Vec::new();
        let mut real_poles: Vec<Factor> = Vec::new();
        for f in real_factors(self.poles()) {
            if f.len() == 2 {
                sections.push(Section {
                    den: f,
                    zeros: Vec::new(),
                });
            } else {
                real_poles.push(f);
            }
        }
        let mut zeros = real_factors(self.zeros());
        zeros.sort_by_key(|z| std::cmp::Reverse(z.len()));
        for z in zeros {
            let slot = match sections.iter().position(|s| s.free() >= z.len()) {
                Some(i) => Some(i),
                None if z.len() == 1 && !real_poles.is_empty() => {
                    sections.push(Section {
                        den: real_poles.remove(0),
                        zeros: Vec::new(),
                    });
                    Some(sections.len() - 1)
                }
                None if z.len() == 2 && real_poles.len() >= 2 => {
                    let (a, b) = (real_poles.remove(0), real_poles.remove(0));
                    let mut den = multiply(&[&a, &b]);
                    den.pop();
                    sections.push(Section {
                        den,
                        zeros: Vec::new(),
                    });
                    Some(sections.len() - 1)
                }
                None => None,
            };
            let i = slot.ok_or(DesignError::ImproperCompensator {
                zeros: self.zeros().len(),
                poles: self.poles().len(),
            })?;
            sections[i].zeros.push(z);
        }
        sections.extend(real_poles.into_iter().map(|den| Section {
            den,
            zeros: Vec::new(),
        }));
        // Series connection: x_i' = A_i x_i + B_i y_{i−1}, y_i = C_i x_i + D_i y_{i−1}, y_0 = u,
        // with the running output y = c_row · x + d · u.
        let n: usize = sections.iter().map(|s| s.den.len()).sum();
        let mut a = DMatrix::zeros(n, n);
        let mut b = DMatrix::zeros(n, 1);
        let mut c_row = DMatrix::zeros(1, n);
        let mut d = 1.0;
        let mut at = 0;
        for s in &sections {
            let (ai, bi, ci, di) = s.realise();
            let k = ai.nrows();
            let coupling = &bi * &c_row;
            let mut rows = a.rows_mut(at, k);
            rows += coupling;
            a.view_mut((at, at), (k, k)).copy_from(&ai);
            b.rows_mut(at, k).copy_from(&(&bi * d));
            c_row *= di;
            let mut block = c_row.columns_mut(at, k);
            block += &ci;
            d *= di;
            at += k;
        }
        let gain = self.gain();
        Ok(StateSpace::new(
            a,
            b,
            c_row * gain,
            DMatrix::from_element(1, 1, d * gain),
        )?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use lti::Complex64;

    /// C(s) from the cascade's state space, C (sI − A)^-1 B + D.
    fn eval_ss(ss: &StateSpace, s: Complex64) -> Complex64 {
        let n = ss.a().nrows();
        if n == 0 {
            return Complex64::new(ss.d()[(0, 0)], 0.0);
        }
        let m = DMatrix::from_fn(n, n, |i, j| {
            let id = if i == j { s } else { Complex64::new(0.0, 0.0) };
            id - Complex64::new(ss.a()[(i, j)], 0.0)
        });
        let b = ss.b().map(|x| Complex64::new(x, 0.0));
        let x = m.lu().solve(&b).expect("s is not a pole");
        let c = ss.c().map(|x| Complex64::new(x, 0.0));
        (c * x)[(0, 0)] + ss.d()[(0, 0)]
    }

    #[test]
    fn the_cascade_has_the_compensators_transfer_function() {
        let c = Complex64::new;
        let cases = [
            Compensator::real(1.5e6, &[-4.1], &[-25.9, -2.63]).unwrap(),
            Compensator::real(-29800.0, &[-0.498], &[-1.0]).unwrap(),
            Compensator::real(300000.0, &[], &[]).unwrap(),
            Compensator::new(
                2.0,
                vec![c(-1.0, 2.0), c(-1.0, -2.0), c(-0.5, 0.0)],
                vec![c(-3.0, 1.0), c(-3.0, -1.0), c(-7.0, 0.0), c(-0.2, 0.0)],
            )
            .unwrap(),
            // A complex zero pair over four real poles: two of them merged into one section.
            Compensator::new(
                1.0,
                vec![c(-1.0, 1.0), c(-1.0, -1.0)],
                vec![c(-2.0, 0.0), c(-3.0, 0.0), c(-4.0, 0.0), c(-5.0, 0.0)],
            )
            .unwrap(),
        ];
        for comp in cases {
            let ss = comp.cascade_state_space().unwrap();
            assert_eq!(ss.a().nrows(), comp.poles().len());
            for w in [0.01, 0.3, 1.0, 4.0, 50.0] {
                let s = c(0.1, w);
                let (x, y) = (eval_ss(&ss, s), comp.eval(s));
                // Both are a few roundings of the same product: 1e-12 relative.
                assert!(
                    (x - y).norm() <= 1e-12 * y.norm(),
                    "{comp:?} at {s}: {x} vs {y}"
                );
            }
        }
    }
}
