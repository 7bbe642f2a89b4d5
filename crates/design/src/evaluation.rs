//! One design evaluated the way an interactive design tool shows it: the root locus, the
//! closed-loop poles with their modal data, the verdict naming every unstable or marginal
//! pole, the requirements each pole meets, the doublet response of the sensed state and the
//! loop's Bode data and stability margins.
//!
//! Conventions: the loop is `1 + k·C0(s)·G(s) = 0` ([crate docs](crate)); the loop transfer
//! function of the margins is `L = k·C0·G` at the design's `k` ([`lti::margins`]). The
//! response is the closed loop's output `y` (the sensed state, rad or rad/s) to a doublet on
//! `δe_ref` from rest: `+A` on `[0, w)`, `−A` on `[w, 2w)` (exact switching, exact
//! discretisation, [`lti::timeresp`]). A pole's 2 % settling time is `4/(ζ ωn) = −4/Re λ`.
//!
//! Everything a caller can size is bounded ([`Limits`]), so one evaluation is at most a few
//! milliseconds of work on the paper's loops.
//!
//! # Interactive resolution
//! What is drawn may be coarser than what is computed, never what is read as a number:
//! * the response is computed at every step of its grid (exact discretisation) and, with
//!   [`EvaluationOptions::response_buckets`], only a min–max selection of those exact samples
//!   is returned ([`lti::timeresp::decimate`]: first, lowest, highest and last sample of each
//!   of the buckets, two per pixel of the plot), so the drawn envelope is exact to half a pixel;
//! * the locus' drawn branches are marched at [`EvaluationOptions::locus_step_fraction`] and
//!   [`EvaluationOptions::locus_max_turn_deg`] (a plot's pixel size) and, with
//!   [`EvaluationOptions::locus_plot_px`], their points are rounded to a power of ten within a
//!   tenth of a pixel ([`lti::rlocus::drawn`]); its features (asymptotes, breakaway points, jω
//!   crossings) are solved for, not sampled, and never rounded;
//! * the closed-loop poles, the verdict, the poles table, the margins and every gain query are
//!   computed from the design itself and do not depend on either.

use crate::analysis::FlaggedPole;
use crate::{Compensator, DesignError, Loop};
use lti::margins::{Bode, LoopGain, Margins};
use lti::rlocus::{GainSign, RootLocus, RootLocusOptions};
use lti::timeresp::decimate::MinMax;
use lti::timeresp::{TimeGrid, doublet_stream};
use lti::{Complex64, FeedbackSign, ModeInfo};
use serde::Serialize;

/// Bounds on what one evaluation may be asked to do.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Limits {
    /// Most compensator zeros (and, separately, poles): 10 is far beyond any classical design
    /// and keeps the characteristic polynomial's degree (plant + compensator) under 20.
    pub max_roots: usize,
    /// Largest `|K|`: 1e12, three decades above the paper's largest gain (1.5e6) times its
    /// largest plant scale; beyond it the characteristic polynomial loses its small roots.
    pub max_abs_gain: f64,
    /// Largest modulus of a compensator zero or pole, 1/s: 1e6, far above the plant's 25.9.
    pub max_abs_root: f64,
    /// Most response samples (duration / step + 1): 20 001, 100 KB of JSON per series.
    pub max_response_samples: usize,
    /// Most root-locus points per gain sign: 4000, ten times what the paper's loops need.
    pub max_locus_points: usize,
}

/// The limits of every evaluation.
pub const LIMITS: Limits = Limits {
    max_roots: 10,
    max_abs_gain: 1e12,
    max_abs_root: 1e6,
    max_response_samples: 20_001,
    max_locus_points: 4000,
};

/// Design requirements, each optional (sisotool's design requirements).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Requirements {
    /// Smallest damping ratio of every pole.
    pub min_zeta: Option<f64>,
    /// Largest 2 % settling time `−4/Re λ`, s.
    pub max_settling_time_s: Option<f64>,
    /// Smallest natural frequency, rad/s.
    pub min_wn_rad_s: Option<f64>,
    /// Largest natural frequency, rad/s.
    pub max_wn_rad_s: Option<f64>,
}

/// What to compute.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EvaluationOptions {
    /// The gain signs of the locus.
    pub gain_sign: GainSign,
    /// Response length, s. Default 500 s: the paper's runs.
    pub response_duration_s: f64,
    /// Response step, s. Default 0.1 s: 16 samples per period of the 3.9 rad/s nutation.
    pub response_step_s: f64,
    /// Doublet amplitude, V. Default 1 V (the paper's).
    pub doublet_amplitude_v: f64,
    /// Doublet half-width, s. Default 1 s (the paper's).
    pub doublet_width_s: f64,
    /// Bode grid points ([`lti::margins::DEFAULT_POINTS`]).
    pub bode_points: usize,
    /// The locus' largest step as a fraction of its view
    /// ([`RootLocusOptions::step_fraction`], default the engine's 0.01). Only the sampling of
    /// the drawn branches depends on it: features, closed-loop poles and gain queries are exact.
    pub locus_step_fraction: f64,
    /// The locus' largest turn between consecutive segments, degrees
    /// ([`RootLocusOptions::max_turn_deg`], default the engine's 5°). A turn of `a` degrees
    /// leaves the chord within `1 − cos(a/2)` of the local radius of curvature from the arc.
    pub locus_max_turn_deg: f64,
    /// Min–max buckets of the returned response (module docs), `None`: every sample.
    pub response_buckets: Option<usize>,
    /// The width, px, of the plot the locus is drawn in: its branch points are rounded to a
    /// power of ten at most a tenth of a pixel of the view ([`lti::rlocus::drawn`]); `None`:
    /// as computed.
    pub locus_plot_px: Option<f64>,
    /// The requirements each pole is checked against.
    pub requirements: Requirements,
}

impl Default for EvaluationOptions {
    fn default() -> Self {
        Self {
            gain_sign: GainSign::Both,
            response_duration_s: 500.0,
            response_step_s: 0.1,
            doublet_amplitude_v: 1.0,
            doublet_width_s: 1.0,
            bode_points: lti::margins::DEFAULT_POINTS,
            locus_step_fraction: RootLocusOptions::default().step_fraction,
            locus_max_turn_deg: RootLocusOptions::default().max_turn_deg,
            response_buckets: None,
            locus_plot_px: None,
            requirements: Requirements::default(),
        }
    }
}

/// Which requirements a pole meets (`None`: that requirement is not set).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RequirementsMet {
    /// `ζ ≥ min_zeta`.
    pub zeta: Option<bool>,
    /// `−4/Re λ ≤ max_settling_time_s` (an unstable or marginal pole never meets it).
    pub settling: Option<bool>,
    /// `min_wn ≤ ωn ≤ max_wn`.
    pub wn: Option<bool>,
}

impl RequirementsMet {
    /// Whether every set requirement is met.
    pub fn all(&self) -> bool {
        [self.zeta, self.settling, self.wn]
            .iter()
            .all(|m| m.unwrap_or(true))
    }
}

/// One closed-loop pole as the poles table shows it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PoleRow {
    /// The pole, `[re, im]`.
    #[serde(serialize_with = "lti::serde_complex::one")]
    pub pole: Complex64,
    /// ζ, ωn, time constant, doubling time, period.
    pub mode: ModeInfo,
    /// `−4/Re λ` for a stable pole, s.
    pub settling_time_s: Option<f64>,
    /// The requirements it meets.
    pub meets: RequirementsMet,
}

/// A sampled single-output time response: every sample of the grid, or an exact min–max
/// selection of them (module docs).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SampledResponse {
    /// Times, s (grid times `k·step`).
    pub t: Vec<f64>,
    /// The sensed state, rad or rad/s.
    pub y: Vec<f64>,
    /// Samples computed (`t.len()` when none was dropped).
    pub samples: usize,
}

/// One design, evaluated (module docs).
#[derive(Debug, Clone, Serialize)]
pub struct Evaluation {
    /// The compensator.
    pub compensator: Compensator,
    /// The feedback sign.
    pub feedback: FeedbackSign,
    /// The root-locus parameter `k` of the design.
    pub root_locus_gain: f64,
    /// Every closed-loop pole (eigenvalues of the closed loop's state matrix), sorted.
    #[serde(serialize_with = "lti::serde_complex::list")]
    pub closed_loop_poles: Vec<Complex64>,
    /// Whether every pole is strictly stable.
    pub stable: bool,
    /// One sentence: "stable …" or every unstable or marginal pole with its cause.
    pub verdict: String,
    /// Every unstable or marginal pole, with its cause.
    pub flagged: Vec<FlaggedPole>,
    /// The poles table.
    pub poles: Vec<PoleRow>,
    /// Whether every pole meets every requirement set.
    pub meets_requirements: bool,
    /// The root locus.
    pub locus: RootLocus,
    /// The doublet response of the sensed state.
    pub response: SampledResponse,
    /// The loop transfer function's Bode data.
    pub bode: Bode,
    /// Its gain and phase margins.
    pub margins: Margins,
}

impl Loop {
    /// The same plant and sensed state with another compensator and feedback sign, checked
    /// against [`LIMITS`].
    pub fn with_design(
        &self,
        compensator: Compensator,
        feedback: FeedbackSign,
    ) -> Result<Self, DesignError> {
        check_limits(&compensator)?;
        let mut lp = self.with_compensator(compensator);
        if lp.feedback() != feedback {
            lp = lp.with_flipped_sign();
        }
        Ok(lp)
    }

    /// Evaluates this loop (module docs).
    pub fn evaluate(&self, options: &EvaluationOptions) -> Result<Evaluation, DesignError> {
        let locus = self.design_locus(options)?;
        self.evaluate_with_locus(options, locus)
    }

    /// The root locus [`Loop::evaluate`] draws. It depends on the compensator's zeros and poles
    /// and on the locus options, not on the gain or the feedback sign (both signs are swept), so
    /// a caller may keep it while only the gain changes.
    pub fn design_locus(&self, options: &EvaluationOptions) -> Result<RootLocus, DesignError> {
        check_limits(self.compensator())?;
        let (n, d) = self.root_locus_open_loop()?;
        Ok(RootLocus::compute(
            &n,
            &d,
            &RootLocusOptions {
                sign: options.gain_sign,
                max_points: LIMITS.max_locus_points,
                step_fraction: options.locus_step_fraction,
                max_turn_deg: options.locus_max_turn_deg,
                ..RootLocusOptions::default()
            },
        )?)
    }

    /// [`Loop::evaluate`] with the locus given: [`Loop::design_locus`] of this loop's zeros and
    /// poles at the same options (a locus of another compensator would be drawn wrongly; the
    /// numbers shown do not depend on it).
    pub fn evaluate_with_locus(
        &self,
        options: &EvaluationOptions,
        mut locus: RootLocus,
    ) -> Result<Evaluation, DesignError> {
        check_limits(self.compensator())?;
        if let Some(q) = options
            .locus_plot_px
            .and_then(|w| lti::rlocus::drawn::pixel_quantum(locus.view.size, w))
        {
            locus.round_branches(q);
        }
        let grid = TimeGrid::until(options.response_duration_s, options.response_step_s)?;
        if grid.n_samples() > LIMITS.max_response_samples {
            return Err(DesignError::InvalidArgument {
                what: "response_duration_s",
                expected: "at most 20001 samples (duration / step + 1)",
                found: grid.n_samples().to_string(),
            });
        }
        let (n, d) = self.root_locus_open_loop()?;
        let k = self.root_locus_gain();
        let analysis = self.closed_loop_analysis()?;
        let poles: Vec<PoleRow> = analysis
            .closed_loop_poles
            .iter()
            .zip(&analysis.modes)
            .map(|(&pole, &mode)| PoleRow {
                pole,
                mode,
                settling_time_s: (pole.re < 0.0).then(|| -4.0 / pole.re),
                meets: meets(&options.requirements, pole, &mode),
            })
            .collect();
        let cl = self.closed_loop()?;
        let response = self.doublet(&cl, options, &grid)?;
        let lg = LoopGain::new(&n, &d, k)?;
        let bode = lg.bode(options.bode_points)?;
        let margins = lg.margins(options.bode_points)?;
        Ok(Evaluation {
            compensator: self.compensator().clone(),
            feedback: self.feedback(),
            root_locus_gain: k,
            verdict: verdict(&analysis.flagged),
            stable: analysis.stable,
            meets_requirements: poles.iter().all(|p| p.meets.all()),
            closed_loop_poles: analysis.closed_loop_poles,
            flagged: analysis.flagged,
            poles,
            locus,
            response,
            bode,
            margins,
        })
    }
}

impl Loop {
    /// The sensed state's doublet response on `grid`, streamed and selected by min–max buckets
    /// when asked. It runs on the closed loop's channel from `δe_ref` to the sensed state alone
    /// (the same `A`, one column of `B`, one row of `C`): the other outputs are never formed,
    /// so a step costs `n² + 2n` products instead of `n² + n·(p + m)`.
    fn doublet(
        &self,
        cl: &lti::StateSpace,
        options: &EvaluationOptions,
        grid: &TimeGrid,
    ) -> Result<SampledResponse, DesignError> {
        let channel = cl.subsystem(&[0], &[self.sensed().index()])?;
        let samples = grid.n_samples();
        let t_end = (samples - 1) as f64 * grid.step_s();
        let mut all = (Vec::new(), Vec::new());
        let mut buckets = options
            .response_buckets
            .filter(|&b| 4 * b < samples)
            .map(|b| MinMax::new(0.0, t_end, b));
        if buckets.is_none() {
            all.0.reserve(samples);
            all.1.reserve(samples);
        }
        doublet_stream(
            &channel,
            0,
            options.doublet_amplitude_v,
            options.doublet_width_s,
            grid,
            |t, _, y| match &mut buckets {
                Some(m) => m.push(t, y[0]),
                None => {
                    all.0.push(t);
                    all.1.push(y[0]);
                }
            },
        )?;
        let (t, y) = match buckets {
            Some(m) => m.finish().into_iter().unzip(),
            None => all,
        };
        Ok(SampledResponse { t, y, samples })
    }
}

fn check_limits(c: &Compensator) -> Result<(), DesignError> {
    if c.gain().abs() > LIMITS.max_abs_gain {
        return Err(DesignError::InvalidArgument {
            what: "gain",
            expected: "|gain| <= 1e12",
            found: c.gain().to_string(),
        });
    }
    for (what, set) in [("zeros", c.zeros()), ("poles", c.poles())] {
        if set.len() > LIMITS.max_roots {
            return Err(DesignError::InvalidArgument {
                what,
                expected: "at most 10 values",
                found: set.len().to_string(),
            });
        }
        if let Some(r) = set.iter().find(|r| r.norm() > LIMITS.max_abs_root) {
            return Err(DesignError::InvalidArgument {
                what,
                expected: "values of modulus <= 1e6 1/s",
                found: r.to_string(),
            });
        }
    }
    Ok(())
}

fn meets(req: &Requirements, pole: Complex64, mode: &ModeInfo) -> RequirementsMet {
    RequirementsMet {
        zeta: req
            .min_zeta
            .map(|z| mode.zeta.is_some_and(|zeta| zeta >= z)),
        settling: req
            .max_settling_time_s
            .map(|ts| pole.re < 0.0 && -4.0 / pole.re <= ts),
        wn: match (req.min_wn_rad_s, req.max_wn_rad_s) {
            (None, None) => None,
            (lo, hi) => Some(
                lo.is_none_or(|lo| mode.wn_rad_s >= lo) && hi.is_none_or(|hi| mode.wn_rad_s <= hi),
            ),
        },
    }
}

/// "stable: every pole in the open left half-plane", or every flagged pole and its cause.
fn verdict(flagged: &[FlaggedPole]) -> String {
    if flagged.is_empty() {
        return "stable: every closed-loop pole in the open left half-plane".into();
    }
    let parts: Vec<String> = flagged
        .iter()
        .map(|f| format!("pole {}: {}", complex(f.pole), f.cause))
        .collect();
    let n_unstable = flagged
        .iter()
        .filter(|f| matches!(f.issue, crate::analysis::PoleIssue::Unstable { .. }))
        .count();
    let head = if n_unstable > 0 {
        "unstable"
    } else {
        "marginal"
    };
    format!("{head}: {}", parts.join("; "))
}

/// `re`, or `re+imj`, each to 6 decimals (exponent form outside 1e-3..1e5).
fn complex(z: Complex64) -> String {
    let g = |x: f64| {
        let a = x.abs();
        if a == 0.0 || (1e-3..1e5).contains(&a) {
            format!("{}", (x * 1e6).round() / 1e6)
        } else {
            format!("{x:.5e}")
        }
    };
    if z.im == 0.0 {
        g(z.re)
    } else {
        let sign = if z.im < 0.0 { "-" } else { "+" };
        format!("{}{sign}{}j", g(z.re), g(z.im.abs()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::SensedState;
    use nalgebra::DMatrix;

    /// The double integrator `y'' = δe` with `C = 2 (s + 1)/(s + 10)`, negative feedback:
    /// closed loop `s³ + 10 s² + 2 s + 2` (by hand), stable by Routh (10·2 > 2).
    fn double_integrator() -> Loop {
        let plant = lti::StateSpace::new(
            DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]),
            DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 1.0, 0.0]),
            DMatrix::identity(2, 2),
            DMatrix::zeros(2, 2),
        )
        .unwrap();
        let c = Compensator::real(2.0, &[-1.0], &[-10.0]).unwrap();
        Loop::new("t", "di", plant, SensedState::P, c, FeedbackSign::Negative).unwrap()
    }

    #[test]
    fn evaluation_matches_the_hand_characteristic_polynomial() {
        let lp = double_integrator();
        let ev = lp
            .evaluate(&EvaluationOptions {
                requirements: Requirements {
                    min_zeta: Some(0.5),
                    ..Requirements::default()
                },
                ..EvaluationOptions::default()
            })
            .unwrap();
        let want = lti::Polynomial::new(vec![2.0, 2.0, 10.0, 1.0])
            .roots()
            .unwrap();
        assert_eq!(ev.closed_loop_poles.len(), 3);
        for (g, w) in ev.closed_loop_poles.iter().zip(&want) {
            assert!((g - w).norm() < 1e-9, "{g} vs {w}");
        }
        assert!(ev.stable && ev.verdict.starts_with("stable"));
        // The complex pair of s³ + 10 s² + 2 s + 2 has ζ ≈ 0.034: below 0.5.
        assert!(!ev.meets_requirements);
        assert_eq!(ev.response.t.len(), 5001);
        // The doublet's net impulse is zero and the loop is stable: y returns to 0.
        assert!(ev.response.y.last().unwrap().abs() < 1e-6);
        assert!(ev.response.y.iter().any(|y| y.abs() > 1e-3));
        // The same poles as the locus at the design gain.
        let at_k = ev.locus.closed_loop_poles(ev.root_locus_gain).unwrap();
        for (g, w) in ev.closed_loop_poles.iter().zip(&at_k) {
            assert!((g - w).norm() < 1e-9);
        }
    }

    #[test]
    fn the_selected_response_is_exact_samples_with_the_same_extremes() {
        let lp = double_integrator();
        let full = lp.evaluate(&EvaluationOptions::default()).unwrap();
        let few = lp
            .evaluate(&EvaluationOptions {
                response_buckets: Some(100),
                locus_step_fraction: 0.025,
                locus_max_turn_deg: 10.0,
                ..EvaluationOptions::default()
            })
            .unwrap();
        assert_eq!((full.response.samples, few.response.samples), (5001, 5001));
        assert_eq!(full.response.t.len(), 5001);
        assert!(few.response.t.len() <= 400 && few.response.t.len() > 100);
        // Every returned point is the full response's sample at that grid time, bit for bit.
        for (t, y) in few.response.t.iter().zip(&few.response.y) {
            let k = (t / 0.1).round() as usize;
            assert_eq!((full.response.t[k], full.response.y[k]), (*t, *y));
        }
        let ext = |v: &[f64]| {
            v.iter()
                .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)))
        };
        assert_eq!(ext(&few.response.y), ext(&full.response.y));
        assert_eq!(few.response.t.last(), full.response.t.last());
        // The numbers shown do not depend on the drawn resolution.
        assert_eq!(few.closed_loop_poles, full.closed_loop_poles);
        assert_eq!(few.verdict, full.verdict);
        assert_eq!(few.poles, full.poles);
        assert_eq!(few.margins, full.margins);
    }

    #[test]
    fn the_response_is_the_full_closed_loops_sensed_output() {
        // The evaluation runs the doublet on the one channel δe_ref → sensed state; the full
        // closed loop (every input and output) must give the same sensed output. The two
        // discretisations exponentiate augmented matrices of different sizes, so they agree
        // to rounding: 1e-12 of the peak (the exponentials are accurate to ~1e-15 and the
        // 5000-step recurrence of this stable loop does not amplify that beyond ~1e-13).
        let lp = double_integrator();
        let ev = lp.evaluate(&EvaluationOptions::default()).unwrap();
        let cl = lp.closed_loop().unwrap();
        assert!(
            cl.n_inputs() > 1 && cl.n_outputs() > 1,
            "a multi-channel loop"
        );
        let grid = TimeGrid::until(500.0, 0.1).unwrap();
        let full = lti::timeresp::doublet_response(&cl, 0, 1.0, 1.0, &grid).unwrap();
        let out = lp.sensed().index();
        let peak = full.y.column(out).amax();
        assert!(peak > 1e-3);
        assert_eq!(ev.response.t, full.t_s);
        for (k, y) in ev.response.y.iter().enumerate() {
            assert!((y - full.y[(k, out)]).abs() <= 1e-12 * peak, "sample {k}");
        }
    }

    #[test]
    fn flipped_sign_is_unstable_and_the_verdict_names_the_pole() {
        let lp = double_integrator();
        let c = lp.compensator().clone();
        let ev = lp
            .with_design(c, FeedbackSign::Positive)
            .unwrap()
            .evaluate(&EvaluationOptions::default())
            .unwrap();
        assert!(!ev.stable);
        let p = ev.flagged.first().unwrap().pole;
        assert!(p.re > 0.0);
        assert!(ev.verdict.starts_with("unstable: pole "), "{}", ev.verdict);
    }

    #[test]
    fn limits_are_enforced() {
        let lp = double_integrator();
        let big = Compensator::real(1e13, &[], &[]).unwrap();
        assert!(matches!(
            lp.with_design(big, FeedbackSign::Negative),
            Err(DesignError::InvalidArgument { what: "gain", .. })
        ));
        let many = Compensator::real(1.0, &[], &[-1.0; 11]).unwrap();
        assert!(matches!(
            lp.with_design(many, FeedbackSign::Negative),
            Err(DesignError::InvalidArgument { what: "poles", .. })
        ));
        let long = EvaluationOptions {
            response_duration_s: 1e6,
            ..EvaluationOptions::default()
        };
        assert!(lp.evaluate(&long).is_err());
    }

    #[test]
    fn gain_query_at_point_inverts_the_design_gain() {
        let lp = double_integrator();
        let locus = lp.root_locus(GainSign::Both).unwrap();
        let p = lp.closed_loop_analysis().unwrap().closed_loop_poles[0];
        let a = lp
            .gain_query(&locus, crate::gain_query::GainQuery::AtPoint(p))
            .unwrap();
        assert!((a[0].gain - 2.0).abs() < 1e-8 && a[0].imaginary_residual.abs() < 1e-8);
        assert!((a[0].compensator_gain - 2.0).abs() < 1e-8);
    }
}
