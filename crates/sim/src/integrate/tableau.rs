//! Butcher tableaux held as constants: the data that drives the one Runge–Kutta engine.
//!
//! An explicit s-stage method advances `y' = f(t, y)` by
//!
//! ```text
//! k_i = f(t + c_i h, y + h Σ_{j<i} a_ij k_j),   y_{n+1} = y + h Σ_i b_i k_i.
//! ```
//!
//! The adaptive pairs are FSAL ("first same as last"): the engine always evaluates
//! `k_s = f(t + h, y_{n+1})`, which is the next step's `k_0` and enters the error estimate and
//! the dense output.

use super::dop853_coeffs as d8;

/// How a method estimates its local error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ErrorEstimator {
    /// No estimate: fixed-step use only.
    None,
    /// An embedded solution: `err = h Σ_i e_i k_i` over the `s + 1` stages (FSAL included),
    /// with `e = b − b̂`.
    Embedded {
        /// The weights `e_i` (length s + 1).
        e: &'static [f64],
    },
    /// Hairer's DOP853 estimate that blends the 5th-order (`e5`) and 3rd-order (`b − bhh`)
    /// embedded errors: `err = h ‖e5‖² / sqrt(‖e5‖² + 0.01 ‖e3‖²)` (Hairer–Nørsett–Wanner I,
    /// §II.10, eq. (10.17)); it behaves like an 8th-order estimate.
    Dop853,
}

/// Which continuous extension ("dense output") a method has.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DenseOutput {
    /// None: outputs only at step ends.
    None,
    /// `y(t + θh) = y + h Σ_i k_i Σ_p P_ip θ^{p+1}` over the `s + 1` stages; for DP5 this is
    /// Shampine's 4th-order interpolant (Math. Comp. 46, 1986), scipy's `RK45.P`.
    Polynomial {
        /// `P`, one row per stage.
        p: &'static [&'static [f64]],
    },
    /// Hairer's 7th-order extension of DOP853 with three extra stages (stages 13–15 of
    /// [`dop853_coeffs`](super::dop853_coeffs)).
    Dop853,
}

/// An explicit Runge–Kutta method as data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tableau {
    /// Short name, e.g. `"DOP853"`, recorded in trajectory headers.
    pub name: &'static str,
    /// Nodes `c_i`, one per stage.
    pub c: &'static [f64],
    /// Row `i` holds `a_i0 … a_i(i-1)`.
    pub a: &'static [&'static [f64]],
    /// Weights `b_i` of the propagated solution.
    pub b: &'static [f64],
    /// Classical order of the propagated solution.
    pub order: u32,
    /// Local error estimate.
    pub error: ErrorEstimator,
    /// Exponent order `q` of the step controller, `h_new ∝ err^{-1/q}`: the order of the error
    /// estimate plus one (5 for DP5(4), 8 for DOP853, whose blended estimate scales as h^8).
    pub controller_order: u32,
    /// Continuous extension.
    pub dense: DenseOutput,
}

impl Tableau {
    /// Number of stages of one step (without the FSAL evaluation).
    pub fn stages(&self) -> usize {
        self.b.len()
    }
}

/// The classical 4th-order Runge–Kutta method (Kutta 1901).
pub const RK4: Tableau = Tableau {
    name: "RK4",
    c: &[0.0, 0.5, 0.5, 1.0],
    a: &[&[], &[0.5], &[0.0, 0.5], &[0.0, 0.0, 1.0]],
    b: &[1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0],
    order: 4,
    error: ErrorEstimator::None,
    controller_order: 4,
    dense: DenseOutput::None,
};

/// Dormand & Prince's 5(4) pair, "DOPRI5" (J. Comput. Appl. Math. 6, 1980, Table 2), local
/// extrapolation (5th order propagated), with Shampine's 4th-order dense output.
pub const DP54: Tableau = Tableau {
    name: "DP5(4)",
    c: &[0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0],
    a: &[
        &[],
        &[1.0 / 5.0],
        &[3.0 / 40.0, 9.0 / 40.0],
        &[44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0],
        &[
            19372.0 / 6561.0,
            -25360.0 / 2187.0,
            64448.0 / 6561.0,
            -212.0 / 729.0,
        ],
        &[
            9017.0 / 3168.0,
            -355.0 / 33.0,
            46732.0 / 5247.0,
            49.0 / 176.0,
            -5103.0 / 18656.0,
        ],
    ],
    b: &[
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
    order: 5,
    error: ErrorEstimator::Embedded {
        e: &[
            -71.0 / 57600.0,
            0.0,
            71.0 / 16695.0,
            -71.0 / 1920.0,
            17253.0 / 339200.0,
            -22.0 / 525.0,
            1.0 / 40.0,
        ],
    },
    controller_order: 5,
    dense: DenseOutput::Polynomial {
        p: &[
            &[
                1.0,
                -8048581381.0 / 2820520608.0,
                8663915743.0 / 2820520608.0,
                -12715105075.0 / 11282082432.0,
            ],
            &[0.0, 0.0, 0.0, 0.0],
            &[
                0.0,
                131558114200.0 / 32700410799.0,
                -68118460800.0 / 10900136933.0,
                87487479700.0 / 32700410799.0,
            ],
            &[
                0.0,
                -1754552775.0 / 470086768.0,
                14199869525.0 / 1410260304.0,
                -10690763975.0 / 1880347072.0,
            ],
            &[
                0.0,
                127303824393.0 / 49829197408.0,
                -318862633887.0 / 49829197408.0,
                701980252875.0 / 199316789632.0,
            ],
            &[
                0.0,
                -282668133.0 / 205662961.0,
                2019193451.0 / 616988883.0,
                -1453857185.0 / 822651844.0,
            ],
            &[
                0.0,
                40617522.0 / 29380423.0,
                -110615467.0 / 29380423.0,
                69997945.0 / 29380423.0,
            ],
        ],
    },
};

/// Dormand & Prince's 8(5,3) pair as in Hairer's DOP853 (12 stages + FSAL), with the blended
/// error estimator and the 7th-order dense output.
pub const DOP853: Tableau = Tableau {
    name: "DOP853",
    c: &[
        d8::C[0],
        d8::C[1],
        d8::C[2],
        d8::C[3],
        d8::C[4],
        d8::C[5],
        d8::C[6],
        d8::C[7],
        d8::C[8],
        d8::C[9],
        d8::C[10],
        d8::C[11],
    ],
    a: &[
        d8::A[0],
        d8::A[1],
        d8::A[2],
        d8::A[3],
        d8::A[4],
        d8::A[5],
        d8::A[6],
        d8::A[7],
        d8::A[8],
        d8::A[9],
        d8::A[10],
        d8::A[11],
    ],
    b: &d8::B,
    order: 8,
    error: ErrorEstimator::Dop853,
    controller_order: 8,
    dense: DenseOutput::Dop853,
};

#[cfg(test)]
mod tests {
    use super::*;

    /// Row sums of `a` equal `c` and the weights sum to one: the consistency conditions
    /// every tableau must satisfy (to 1e-14: Hairer's 30-digit literals rounded to f64).
    #[test]
    fn tableaux_are_consistent() {
        for t in [RK4, DP54, DOP853] {
            assert_eq!(t.a.len(), t.stages(), "{}", t.name);
            assert_eq!(t.c.len(), t.stages(), "{}", t.name);
            for (i, row) in t.a.iter().enumerate() {
                assert_eq!(row.len(), i);
                let s: f64 = row.iter().sum();
                assert!((s - t.c[i]).abs() < 1e-14, "{} row {i}", t.name);
            }
            assert!((t.b.iter().sum::<f64>() - 1.0).abs() < 1e-14, "{}", t.name);
        }
        // Extended DOP853 rows (FSAL and the three dense-output stages) too.
        for i in 12..16 {
            let s: f64 = d8::A[i].iter().sum();
            assert!((s - d8::C[i]).abs() < 1e-14, "DOP853 row {i}");
        }
        // Error weights of an embedded pair sum to zero (both solutions are consistent).
        if let ErrorEstimator::Embedded { e } = DP54.error {
            assert!(e.iter().sum::<f64>().abs() < 1e-15);
        }
        assert!(d8::E5.iter().sum::<f64>().abs() < 1e-14);
    }
}
