//! Root locus of `1 + K N(s)/D(s) = 0` over both gain signs, with its features as data.
//!
//! # Convention
//! `N/D = C0(s) G(s)`: the compensator in unit-gain zero–pole form times the plant from the
//! actuator to the sensed output. With the control law `u = -K C0(s) y` the closed-loop
//! characteristic polynomial is `D(s) + K N(s)`, so
//! * a negative-feedback design `u = -K C0 y` sits at its printed gain `K`;
//! * a positive-feedback design `u = +K C0 y` sits at `-K`.
//!
//! The paper's loops (Muliadi–Jenie–Budiyono, Section 5): longitudinal `theta`-feedback at
//! `K = -29800`, lateral `u = +1.5e6 C0 p` at `K = -1.5e6`, directional `u = -3e5 r` at
//! `K = +3e5`. Both signs are first class ([`GainSign`]); the combined result runs each branch
//! from its `K -> -inf` end through its open-loop pole at `K = 0` to its `K -> +inf` end, gains
//! ascending. The classical angle rules hold for the gain `K lead(N)/lead(D)`: when the leading
//! coefficients have opposite signs (the paper's longitudinal loop, since `theta/delta_e`
//! starts with `B21 < 0`) the `K > 0` locus obeys the 0-degree rules and the `K < 0` locus the
//! 180-degree ones; every feature reported here already accounts for that.
//!
//! # Method
//! 1. **Cancellations.** Exact common factors `s^k` are stripped (poles at the origin stay
//!    exact); pole–zero pairs closer than `cancellation_rel_tol` (default `1e-7`) times the
//!    largest pole/zero modulus are removed from the drawn locus and reported in
//!    [`RootLocus::near_cancellations`] (see the `cancel` module docs for why that tolerance).
//! 2. **Features**, analytic from the reduced `N`, `D`: asymptote centroid
//!    `(sum p - sum z)/(n - m)` and angles `(2k+1) 180/(n-m)` (`K > 0`), `2k 180/(n-m)` (`K < 0`);
//!    real-axis segments; breakaway/break-in points, the roots of `N D' - N' D` where
//!    `K = -D/N` is real (complex ones included); j-omega crossings, the real roots of
//!    `Im(D(jw) conj N(jw)) = 0`; departure and arrival angles from the angle condition.
//!    Feature points are polished by Newton steps on `N`, `D` themselves.
//! 3. **View**: the bounding box of the finite poles, zeros, breakaway points, j-omega crossings
//!    (`+-j omega`) and the centroid; its size is `max(width, height, 0.25 max |point|)` (1 if
//!    all points are at the origin).
//! 4. **Adaptive gains**, no fixed grid and no fixed `K_max`: each sign is marched in `|K|` from
//!    the open-loop poles. A step is accepted when every branch moves by at most
//!    `step_fraction * view size` (within one view size of the view centre; beyond, the bound
//!    grows with the square of the distance, capped at half of it) and turns by at most
//!    `max_turn_deg` (except at a breakaway, a genuine corner). The gain increment is adapted
//!    to the measured step, breakaway and crossing gains are stepped onto exactly, and the march
//!    ends once every branch is at its zero (within `zero_fraction` of the local scale) or beyond
//!    `far_factor` view sizes within `asymptote_tol_deg` of an asymptote. A turn that is too
//!    sharp discards the sample before it and re-approaches it with a shorter step, so the
//!    branches leaving a breakaway point are smooth too. Biproper loops (`deg N = deg D`) pass
//!    through infinity at `K = -lead(D)/lead(N)`: the march stops on one side once the escaping
//!    branch is far out, restarts on the other and records a [`RootLocus::breaks`] index.
//! 5. **Tracking**: the roots at each new gain come from Aberth sweeps warm-started at the
//!    secant prediction and are assigned to branches by the Hungarian algorithm on distances,
//!    so branches never swap or jump.
//!
//! Compute takes no axis limits, colours or paths: figures are drawn from this data elsewhere.
//!
//! # Example
//! ```
//! use lti::Polynomial;
//! use lti::rlocus::{RootLocus, RootLocusOptions};
//!
//! // 1/(s (s + 1)(s + 2)): breakaway at -0.4226 (K = 0.3849), j-omega crossing at sqrt(2) (K = 6).
//! let num = Polynomial::new(vec![1.0]);
//! let den = Polynomial::new(vec![0.0, 2.0, 3.0, 1.0]);
//! let rl = RootLocus::compute(&num, &den, &RootLocusOptions::default())?;
//! let crossing = rl.imaginary_axis_crossings[0];
//! assert!((crossing.omega - 2f64.sqrt()).abs() < 1e-12 && (crossing.gain - 6.0).abs() < 1e-9);
//! let b = rl.breakaway_points.iter().find(|b| b.gain > 0.0).expect("K > 0 breakaway");
//! assert!((b.s.re + 0.4226497).abs() < 1e-6 && (b.gain - 0.3849002).abs() < 1e-6);
//! // Closed-loop poles at a gain, and the gain that puts a pole at a point (rlocfind).
//! let poles = rl.closed_loop_poles(6.0)?;
//! assert!(poles.iter().any(|p| (p.re + 3.0).abs() < 1e-9));
//! let k = rl.gain_at(lti::Complex64::new(0.0, 2f64.sqrt()))?;
//! assert!((k.gain - 6.0).abs() < 1e-9 && k.imaginary_residual.abs() < 1e-9);
//! // Branch i at gains[k] is branches[i][k]; serialise for a figure.
//! assert_eq!(rl.branches[0].len(), rl.gains.len());
//! # Ok::<(), lti::LtiError>(())
//! ```

mod assign;
mod best_damping;
mod cancel;
mod data;
pub mod drawn;
mod features;
mod options;
mod polish;
mod query;
mod refine;
mod sweep;

pub use crate::Cancellation;
pub use data::{
    AsymptoteAngles, Asymptotes, AxisCrossing, BranchAngles, BranchEnd, BranchEnds, GainAtPoint,
    LocusPoint, RealAxisSegments, RealSegment, View,
};
pub use options::{GainSign, RootLocusOptions};
pub use refine::{REGION_MAX_INSERT, REGION_STEP_FRACTION, Region};

use crate::{LtiError, Polynomial};
use num_complex::Complex64;
use serde::Serialize;

/// A computed root locus: features and sampled branches.
#[derive(Debug, Clone, Serialize)]
pub struct RootLocus {
    /// The swept sign(s).
    pub gain_sign: GainSign,
    /// Open-loop poles of the drawn locus (after cancellations), `[re, im]`.
    #[serde(serialize_with = "crate::serde_complex::list")]
    pub poles: Vec<Complex64>,
    /// Open-loop zeros of the drawn locus (after cancellations).
    #[serde(serialize_with = "crate::serde_complex::list")]
    pub zeros: Vec<Complex64>,
    /// Removed pole–zero pairs (exact origin factors have distance 0).
    pub near_cancellations: Vec<Cancellation>,
    /// The view that sets the resolution.
    pub view: View,
    /// Asymptotes.
    pub asymptotes: Asymptotes,
    /// Real-axis segments.
    pub real_axis_segments: RealAxisSegments,
    /// Breakaway and break-in points of the swept sign(s).
    pub breakaway_points: Vec<LocusPoint>,
    /// Imaginary-axis crossings of the swept sign(s), `omega >= 0`, ascending; `omega = 0` is a
    /// real branch passing through the origin (a real pole changing half-plane).
    pub imaginary_axis_crossings: Vec<AxisCrossing>,
    /// Departure angles from complex poles.
    pub departure_angles: Vec<BranchAngles>,
    /// Arrival angles at complex zeros.
    pub arrival_angles: Vec<BranchAngles>,
    /// Gains of the samples, ascending; `branches[i][k]` is branch `i` at `gains[k]`.
    pub gains: Vec<f64>,
    /// One polyline per open-loop pole of the drawn locus.
    #[serde(serialize_with = "crate::serde_complex::nested")]
    pub branches: Vec<Vec<Complex64>>,
    /// Where each branch ends for each swept sign (same order as `branches`).
    pub branch_ends: Vec<BranchEnds>,
    /// Indices `k` such that a branch passes through infinity between `gains[k - 1]` and
    /// `gains[k]`: biproper loops (`deg N = deg D`) at the escape gain
    /// `K = -lead(D)/lead(N)`, where `D + K N` loses a degree. A drawing must not join those
    /// two points.
    pub breaks: Vec<usize>,
    /// Whether every swept sign reached its termination test (zeros and asymptotes) within
    /// `max_points`.
    pub complete: bool,
    #[serde(skip)]
    num: Polynomial,
    #[serde(skip)]
    den: Polynomial,
    #[serde(skip)]
    num_reduced: Polynomial,
    #[serde(skip)]
    den_reduced: Polynomial,
}

impl RootLocus {
    /// The root locus of `D(s) + K N(s) = 0` for the gains selected by `options.sign`.
    ///
    /// Errors: zero or non-finite polynomials, `deg N > deg D` ([`LtiError::NotProper`]),
    /// invalid options, or a root-finder failure.
    pub fn compute(
        num: &Polynomial,
        den: &Polynomial,
        options: &RootLocusOptions,
    ) -> Result<RootLocus, LtiError> {
        options::validate(num, den, options)?;
        let red = cancel::reduce(num, den, options.cancellation_rel_tol)?;
        let (n, m) = (red.poles.len(), red.zeros.len());
        let q = n - m;
        // Sums of roots by Vieta, `-c[deg-1]/c[deg]`: exact to rounding even for multiple
        // roots, whose computed copies are only sqrt(eps)-accurate individually.
        let root_sum = |p: &Polynomial| {
            if p.degree() == 0 {
                0.0
            } else {
                -p.coeff(p.degree() - 1) / p.leading_coefficient()
            }
        };
        let centroid = (q > 0).then(|| (root_sum(&red.den) - root_sum(&red.num)) / q as f64);
        let angles = |offset: f64| -> Vec<f64> {
            (0..q)
                .map(|k| (offset + 360.0 * k as f64) / q as f64)
                .collect()
        };
        // The classical rules hold for the gain `K lead(N)/lead(D)`: with leading coefficients
        // of opposite signs the K > 0 locus obeys the 0-degree rules and the K < 0 locus the
        // 180-degree ones.
        let flipped = red.num.leading_coefficient() / red.den.leading_coefficient() < 0.0;
        let (pos_offset, neg_offset) = if flipped { (0.0, 180.0) } else { (180.0, 0.0) };
        let asymptotes = Asymptotes {
            centroid,
            angles_deg: AsymptoteAngles {
                positive: angles(pos_offset),
                negative: angles(neg_offset),
            },
        };
        let wanted = |k: f64| options.sign.includes(k.signum());
        let breakaway_points: Vec<LocusPoint> = features::breakaway(&red.num, &red.den)?
            .into_iter()
            .filter(|(_, k)| wanted(*k))
            .map(|(s, gain)| LocusPoint { s, gain })
            .collect();
        let imaginary_axis_crossings: Vec<AxisCrossing> = features::line_crossings(
            &red.num,
            &red.den,
            Complex64::new(0.0, 0.0),
            Complex64::new(0.0, 1.0),
            0.0,
        )?
        .into_iter()
        .filter(|(_, _, k)| wanted(*k))
        .map(|(omega, _, gain)| AxisCrossing { omega, gain })
        .collect();
        let view =
            data::make_view(
                red.poles
                    .iter()
                    .chain(&red.zeros)
                    .copied()
                    .chain(breakaway_points.iter().map(|b| b.s))
                    .chain(imaginary_axis_crossings.iter().flat_map(|c| {
                        [Complex64::new(0.0, c.omega), Complex64::new(0.0, -c.omega)]
                    }))
                    .chain(centroid.map(|c| Complex64::new(c, 0.0))),
            );
        // Poles/zeros closer than this are one multiple root for the angle formulas: the
        // computed copies of an m-fold root are eps^(1/m) apart (1.5e-8 double, 6e-6 triple,
        // relative), and points 1e-4 of the view apart are one point in any figure.
        let coincide = COINCIDE_FRACTION * view.size;
        let angles_at = |points: &[Complex64], at_zero: bool| -> Vec<BranchAngles> {
            points
                .iter()
                .filter(|z| z.im != 0.0)
                .map(|&at| {
                    let (mut positive_deg, mut negative_deg) = features::departure_or_arrival(
                        &red.poles, &red.zeros, at, at_zero, coincide,
                    );
                    if flipped {
                        std::mem::swap(&mut positive_deg, &mut negative_deg);
                    }
                    BranchAngles {
                        at,
                        positive_deg,
                        negative_deg,
                    }
                })
                .collect()
        };
        let departure_angles = angles_at(&red.poles, false);
        let arrival_angles = angles_at(&red.zeros, true);
        let real_axis_segments = RealAxisSegments {
            positive: features::real_axis_segments(&red.poles, &red.zeros, !flipped),
            negative: features::real_axis_segments(&red.poles, &red.zeros, flipped),
        };

        let mut halves = Vec::new();
        for sigma in [-1.0, 1.0] {
            if !options.sign.includes(sigma) {
                continue;
            }
            let exact: Vec<(f64, bool)> = breakaway_points
                .iter()
                .filter(|b| b.gain * sigma > 0.0)
                .map(|b| (b.gain.abs(), true))
                .chain(
                    imaginary_axis_crossings
                        .iter()
                        .filter(|c| c.gain * sigma > 0.0)
                        .map(|c| (c.gain.abs(), false)),
                )
                .collect();
            let params = sweep::Params {
                num: &red.num,
                den: &red.den,
                sigma,
                poles: &red.poles,
                zeros: &red.zeros,
                view_centre: view.centre(),
                view_size: view.size,
                step_fraction: options.step_fraction,
                max_turn_rad: options.max_turn_deg.to_radians(),
                zero_fraction: options.zero_fraction,
                centroid,
                asymptote_angles_rad: if sigma > 0.0 {
                    &asymptotes.angles_deg.positive
                } else {
                    &asymptotes.angles_deg.negative
                }
                .iter()
                .map(|a| a.to_radians())
                .collect(),
                asymptote_tol_rad: options.asymptote_tol_deg.to_radians(),
                far_factor: options.far_factor,
                exact,
                max_points: options.max_points,
            };
            halves.push((sigma, sweep::march(&params)?));
        }
        let complete = halves.iter().all(|(_, h)| h.complete);
        let mut branch_ends = vec![
            BranchEnds {
                negative: None,
                positive: None,
            };
            n
        ];
        for (sigma, h) in &halves {
            for (slot, end) in branch_ends.iter_mut().zip(&h.ends) {
                let end = match *end {
                    sweep::End::Zero(j) => BranchEnd::Zero { at: red.zeros[j] },
                    sweep::End::Asymptote(idx) => BranchEnd::Asymptote {
                        angle_deg: if *sigma < 0.0 {
                            asymptotes.angles_deg.negative[idx]
                        } else {
                            asymptotes.angles_deg.positive[idx]
                        },
                    },
                    sweep::End::Open => BranchEnd::Open,
                };
                if *sigma < 0.0 {
                    slot.negative = Some(end);
                } else {
                    slot.positive = Some(end);
                }
            }
        }
        let (gains, branches, breaks) = join(n, halves);
        Ok(RootLocus {
            gain_sign: options.sign,
            poles: red.poles,
            zeros: red.zeros,
            near_cancellations: red.cancellations,
            view,
            asymptotes,
            real_axis_segments,
            breakaway_points,
            imaginary_axis_crossings,
            departure_angles,
            arrival_angles,
            gains,
            branches,
            branch_ends,
            breaks,
            complete,
            num: num.clone(),
            den: den.clone(),
            num_reduced: red.num,
            den_reduced: red.den,
        })
    }

    /// The full open-loop numerator `N` as given.
    pub fn num(&self) -> &Polynomial {
        &self.num
    }

    /// The full open-loop denominator `D` as given.
    pub fn den(&self) -> &Polynomial {
        &self.den
    }

    /// The numerator of the drawn locus: `N` without its cancelled factors (see
    /// [`near_cancellations`](Self::near_cancellations)); `branches` are roots of
    /// `locus_den() + K locus_num()`.
    pub fn locus_num(&self) -> &Polynomial {
        &self.num_reduced
    }

    /// The denominator of the drawn locus: `D` without its cancelled factors.
    pub fn locus_den(&self) -> &Polynomial {
        &self.den_reduced
    }
}

/// Open-loop poles (zeros) closer than this fraction of the view count as one multiple pole
/// (zero) in the departure (arrival) angle formulas.
const COINCIDE_FRACTION: f64 = 1e-4;

/// Joins the halves into ascending gains, each branch through its pole at `K = 0`, and maps
/// each half's jump through infinity to a break index of the joined samples.
fn join(n: usize, halves: Vec<(f64, sweep::Sweep)>) -> (Vec<f64>, Vec<Vec<Complex64>>, Vec<usize>) {
    let mut gains = Vec::new();
    let mut branches = vec![Vec::new(); n];
    let mut breaks = Vec::new();
    for (sigma, h) in halves {
        let offset = gains.len();
        let len = h.ts.len();
        let order: Vec<usize> = if sigma < 0.0 {
            (0..len).rev().collect()
        } else {
            // Skip K = 0 when the negative half already supplied it.
            let skip = usize::from(offset > 0);
            (skip..len).collect()
        };
        if let Some(j) = h.jump {
            // The jump lies between the half's samples j - 1 and j.
            breaks.push(if sigma < 0.0 {
                offset + len - j
            } else {
                offset + j - usize::from(offset > 0)
            });
        }
        for k in order {
            gains.push(sigma * h.ts[k]);
            for (i, b) in branches.iter_mut().enumerate() {
                b.push(h.roots[k][i]);
            }
        }
    }
    breaks.sort_unstable();
    (gains, branches, breaks)
}
