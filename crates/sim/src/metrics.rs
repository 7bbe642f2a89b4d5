//! Streaming metrics of an attitude angle (degrees), with bounded memory.
//!
//! [`AngleTracker::push`] takes one sample at a time (uniform spacing) and keeps only the
//! signal's turning points ("zigzag" extrema with a hysteresis of [`HYSTERESIS_REL`] of the
//! largest magnitude so far, so rounding noise on a flat signal creates none), each refined to
//! sub-sample accuracy by the parabola through the sample and its two neighbours. At the end,
//! [`AngleTracker::finish`] computes:
//!
//! * **peak** — the signed value of largest magnitude, and its time;
//! * **transient end** — the first turning point after which the remaining oscillation is the
//!   long-period one: the first swing |e_j − e_(j−1)| that is at most [`TRANSIENT_SWING_RATIO`]
//!   of the largest later swing (the fast closed-loop modes have decayed to under 1 % of the
//!   orbit-driven oscillation); `None` if the swings only decay (no long-period oscillation);
//! * **long-period min and max** — over the turning points from the transient end on and the
//!   final value (both equal the final value when there is no transient end);
//! * **envelope damping times** — with the baseline b the long-period mid-level (or the final
//!   value), the envelope through |e_j − b| interpolated geometrically between consecutive turning
//!   points, the time from the peak until it falls for good below 2 % of |peak − b| and below
//!   |peak − b|/e. For y = e^(−σt) sin ωt these are exactly ln 50/σ and 1/σ: the turning points
//!   lie on the envelope scaled by the constant ω/√(ω²+σ²). `None` if the run ends first;
//! * **final value**, **largest magnitude**;
//! * **divergence** — a non-finite sample, |y| beyond the small-angle limit
//!   ([`MetricsConfig::divergence_limit_deg`]), or the peak in the last 10 % of the run exceeding
//!   ten times the largest magnitude of the first half (growth).
//!
//! Memory: the turning points only, capped at [`MAX_TURNING_POINTS`] (the first half of the cap is
//! kept, then the most recent; a 10-orbit run with a sustained 3.9 rad/s nutation has ~9e4).

use serde::Serialize;
use std::collections::VecDeque;

/// Hysteresis of the turning-point detector, relative to the largest magnitude so far: far
/// above rounding (1e-16) and far below any physical oscillation of interest (the paper's
/// long-period amplitudes are 1e-6 of its peaks).
pub const HYSTERESIS_REL: f64 = 1e-12;

/// The transient has ended when a swing is at most this fraction of the largest later swing.
pub const TRANSIENT_SWING_RATIO: f64 = 0.01;

/// Largest number of turning points kept (16 bytes each: 16 MB).
pub const MAX_TURNING_POINTS: usize = 1_000_000;

/// Settings of the metrics.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MetricsConfig {
    /// Run length, s (for the growth test).
    pub duration_s: f64,
    /// |angle| beyond which the run counts as diverged, deg (default 90: the small-angle
    /// linear models mean nothing there).
    pub divergence_limit_deg: f64,
}

impl MetricsConfig {
    /// The default limit for a run of `duration_s`.
    pub fn new(duration_s: f64) -> Self {
        Self {
            duration_s,
            divergence_limit_deg: 90.0,
        }
    }
}

/// Metrics of one angle over a run (all angles in degrees, times in seconds).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AngleMetrics {
    /// Signed value of largest magnitude.
    pub peak_deg: f64,
    /// Time of the peak.
    pub peak_time_s: f64,
    /// Envelope decay from the peak to 2 % of it.
    pub damping_time_2pct_s: Option<f64>,
    /// Envelope decay from the peak to 1/e of it.
    pub damping_time_1e_s: Option<f64>,
    /// Start of the long-period oscillation (end of the transient).
    pub transient_end_s: Option<f64>,
    /// Minimum after the transient.
    pub long_period_min_deg: f64,
    /// Maximum after the transient.
    pub long_period_max_deg: f64,
    /// Last value.
    pub final_deg: f64,
    /// Largest |value|.
    pub max_abs_deg: f64,
    /// Divergence (module docs).
    pub diverged: bool,
    /// Number of turning points detected.
    pub turning_points: u64,
}

/// The streaming accumulator of one angle (module docs).
#[derive(Debug, Clone)]
pub struct AngleTracker {
    config: MetricsConfig,
    head: Vec<(f64, f64)>,
    tail: VecDeque<(f64, f64)>,
    n_turning: u64,
    trend: i8,
    cand: (f64, f64),
    /// Neighbours of the candidate (NaN: not known).
    cand_prev: f64,
    cand_next: f64,
    cand_is_last: bool,
    prev_t: f64,
    prev_y: f64,
    dt: f64,
    half_s: f64,
    first: Option<(f64, f64)>,
    max_abs: f64,
    max_abs_first_half: f64,
    nonfinite: bool,
    samples: u64,
}

impl AngleTracker {
    /// An empty tracker.
    pub fn new(config: MetricsConfig) -> Self {
        Self {
            config,
            head: Vec::new(),
            tail: VecDeque::new(),
            n_turning: 0,
            trend: 2,
            cand: (0.0, 0.0),
            cand_prev: f64::NAN,
            cand_next: f64::NAN,
            cand_is_last: false,
            prev_t: 0.0,
            prev_y: 0.0,
            dt: 0.0,
            half_s: 0.5 * config.duration_s,
            first: None,
            max_abs: 0.0,
            max_abs_first_half: 0.0,
            nonfinite: false,
            samples: 0,
        }
    }

    /// Samples seen.
    pub fn samples(&self) -> u64 {
        self.samples
    }

    fn record(&mut self, p: (f64, f64)) {
        self.n_turning += 1;
        if self.head.len() < MAX_TURNING_POINTS / 2 {
            self.head.push(p);
        } else {
            if self.tail.len() == MAX_TURNING_POINTS / 2 {
                self.tail.pop_front();
            }
            self.tail.push_back(p);
        }
    }

    /// The candidate turning point, refined by the parabola through its neighbours.
    fn refined_candidate(&self) -> (f64, f64) {
        let (t0, y0) = self.cand;
        let (ym, yp) = (self.cand_prev, self.cand_next);
        if !ym.is_nan() && !yp.is_nan() {
            let den = ym - 2.0 * y0 + yp;
            if den != 0.0 {
                let d = (0.5 * (ym - yp) / den).clamp(-0.5, 0.5);
                return (t0 + d * self.dt, y0 - 0.25 * (ym - yp) * d);
            }
        }
        (t0, y0)
    }

    /// Adds the sample `y_deg` at `t_s` (uniformly spaced, increasing). The common case (a
    /// sample that extends the current trend) costs a few comparisons.
    #[inline]
    pub fn push(&mut self, t_s: f64, y_deg: f64) {
        self.samples += 1;
        let a = y_deg.abs();
        // NaN and ±∞ fail this test.
        if a.partial_cmp(&f64::MAX) != Some(std::cmp::Ordering::Less) {
            self.nonfinite = true;
            return;
        }
        if a > self.max_abs {
            self.max_abs = a;
        }
        if t_s <= self.half_s {
            self.max_abs_first_half = self.max_abs;
        }
        if self.cand_is_last {
            self.cand_next = y_deg;
            self.cand_is_last = false;
        }
        match self.trend {
            1 => {
                if y_deg >= self.cand.1 {
                    self.set_candidate(t_s, y_deg, self.prev_y);
                } else if y_deg < self.cand.1 - self.hysteresis(a) {
                    self.reverse(t_s, y_deg);
                }
            }
            -1 => {
                if y_deg <= self.cand.1 {
                    self.set_candidate(t_s, y_deg, self.prev_y);
                } else if y_deg > self.cand.1 + self.hysteresis(a) {
                    self.reverse(t_s, y_deg);
                }
            }
            0 => {
                let h = self.hysteresis(a);
                let d: i8 = if y_deg > self.cand.1 + h {
                    1
                } else if y_deg < self.cand.1 - h {
                    -1
                } else {
                    0
                };
                if d != 0 {
                    // The first sample was a turning point (a boundary one: no refinement).
                    self.record(self.cand);
                    self.trend = d;
                    self.set_candidate(t_s, y_deg, self.prev_y);
                }
            }
            _ => {
                // The first sample.
                self.first = Some((t_s, y_deg));
                self.cand = (t_s, y_deg);
                self.cand_is_last = true;
                self.trend = 0;
                self.prev_y = y_deg;
                self.prev_t = t_s;
                return;
            }
        }
        if self.dt == 0.0 {
            self.dt = t_s - self.prev_t;
        }
        self.prev_y = y_deg;
        self.prev_t = t_s;
    }

    /// [`Self::push`] of the samples `ys[i]` at `t = (k0 + i)·dt_s`, with the same result. A
    /// block that extends the current trend (rising: every sample at least the previous one
    /// and the candidate; falling: at most), lies within the first or the second half of the
    /// run and is finite is taken in one vectorised pass: each of its samples would only have
    /// replaced the candidate. Any other block goes sample by sample.
    pub fn push_block(&mut self, k0: u64, dt_s: f64, ys: &[f64]) {
        /// Lanes of the block pass (three accumulators of four lanes fit the 16 SSE2
        /// registers beside the loads; eight spilled).
        const LANES: usize = 4;
        let n = ys.len();
        let t_first = k0 as f64 * dt_s;
        let t_last = (k0 + n as u64 - 1) as f64 * dt_s;
        let trend_ok = self.trend == 1 || self.trend == -1;
        let halves_ok = t_last <= self.half_s || t_first > self.half_s;
        if n >= 2 && trend_ok && halves_ok && self.dt != 0.0 {
            let rising = self.trend == 1;
            // One pass in independent lanes (so it vectorises without reordering any sum):
            // the largest |y|, the smallest step in the trend's direction (the first against
            // the candidate), and y · 0 (0 for finite y, NaN otherwise).
            let sign = if rising { 1.0 } else { -1.0 };
            let mut amax = [0.0f64; LANES];
            let mut dmin = [f64::INFINITY; LANES];
            let mut screen = [0.0f64; LANES];
            dmin[0] = sign * (ys[0] - self.cand.1);
            let mut ys_l = ys[1..].chunks_exact(LANES);
            let mut prev_l = ys[..n - 1].chunks_exact(LANES);
            for (yl, pl) in (&mut ys_l).zip(&mut prev_l) {
                for t in 0..LANES {
                    let (y, a) = (yl[t], yl[t].abs());
                    amax[t] = if a > amax[t] { a } else { amax[t] };
                    let d = sign * (y - pl[t]);
                    dmin[t] = if d < dmin[t] { d } else { dmin[t] };
                    screen[t] += y * 0.0;
                }
            }
            // The remainder, and ys[0] (its step against itself is 0).
            let rest = ys_l.remainder().iter().zip(prev_l.remainder());
            for (&y, &p) in rest.chain([(&ys[0], &ys[0])]) {
                let a = y.abs();
                amax[0] = if a > amax[0] { a } else { amax[0] };
                let d = sign * (y - p);
                dmin[0] = if d < dmin[0] { d } else { dmin[0] };
                screen[0] += y * 0.0;
            }
            let amax = amax.iter().fold(0.0f64, |m, a| if *a > m { *a } else { m });
            let finite = screen.iter().all(|s| *s == 0.0) && amax < f64::MAX;
            let monotone = dmin.iter().all(|d| *d >= 0.0);
            if finite && monotone {
                self.samples += n as u64;
                if amax > self.max_abs {
                    self.max_abs = amax;
                }
                if t_last <= self.half_s {
                    self.max_abs_first_half = self.max_abs;
                }
                self.cand = (t_last, ys[n - 1]);
                self.cand_prev = ys[n - 2];
                self.cand_next = f64::NAN;
                self.cand_is_last = true;
                self.prev_y = ys[n - 1];
                self.prev_t = t_last;
                return;
            }
        }
        for (i, y) in ys.iter().enumerate() {
            self.push((k0 + i as u64) as f64 * dt_s, *y);
        }
    }

    #[inline]
    fn hysteresis(&self, a: f64) -> f64 {
        (HYSTERESIS_REL * self.max_abs).max(4.0 * f64::EPSILON * a)
    }

    #[inline(never)]
    fn reverse(&mut self, t_s: f64, y_deg: f64) {
        let p = self.refined_candidate();
        self.record(p);
        self.trend = -self.trend;
        self.set_candidate(t_s, y_deg, self.prev_y);
    }

    fn set_candidate(&mut self, t_s: f64, y: f64, y_prev: f64) {
        self.cand = (t_s, y);
        self.cand_prev = y_prev;
        self.cand_next = f64::NAN;
        self.cand_is_last = true;
    }

    /// The metrics of everything pushed so far.
    pub fn finish(&self) -> AngleMetrics {
        let started = self.first.is_some();
        let (t_last, y_last) = if started {
            (self.prev_t, self.prev_y)
        } else {
            (0.0, 0.0)
        };
        let mut pts: Vec<(f64, f64)> = self.head.iter().chain(self.tail.iter()).copied().collect();
        // The running candidate is a turning point unless it is the last sample.
        if started && !self.cand_is_last && (self.trend == 1 || self.trend == -1) {
            pts.push(self.refined_candidate());
        }
        // Peak: largest |y| among turning points, the first and the last sample.
        let mut peak = self.first.unwrap_or((0.0, 0.0));
        let mut peak_idx: Option<usize> = None;
        for (i, p) in pts.iter().enumerate() {
            if p.1.abs() > peak.1.abs() {
                peak = *p;
                peak_idx = Some(i);
            }
        }
        if y_last.abs() > peak.1.abs() {
            peak = (t_last, y_last);
            peak_idx = None;
        }
        if peak_idx.is_none() && !pts.is_empty() && pts[0] == peak {
            peak_idx = Some(0);
        }
        // Detrended envelope: the distance of each interior turning point from the midpoint of
        // its neighbours (removes an offset and a locally linear drift). pts[0] is the boundary
        // first sample, so interior points start at 2.
        let env: Vec<(usize, f64, f64)> = (2..pts.len().saturating_sub(1))
            .map(|j| {
                let mid = 0.5 * (pts[j - 1].1 + pts[j + 1].1);
                (j, pts[j].0, (pts[j].1 - mid).abs())
            })
            .collect();
        let envelope_cross = |fraction: f64| -> Option<f64> {
            let p = peak_idx?;
            let after: Vec<(f64, f64)> = env
                .iter()
                .filter(|(j, _, _)| *j > p)
                .map(|(_, t, d)| (*t, *d))
                .collect();
            let at_peak = match env.iter().find(|(j, _, _)| *j == p) {
                Some((_, _, d)) => *d,
                None => {
                    // Extrapolate the envelope back to the peak from the next two points.
                    let (&(t1, d1), &(t2, d2)) = (after.first()?, after.get(1)?);
                    if d1.is_nan() || d2.is_nan() || d1 <= 0.0 || d2 <= 0.0 || t2 == t1 {
                        return None;
                    }
                    d1 * (d1 / d2).powf((t1 - peak.0) / (t2 - t1))
                }
            };
            if at_peak.is_nan() || at_peak <= 0.0 {
                return None;
            }
            let thr = fraction * at_peak;
            let list: Vec<(f64, f64)> = std::iter::once((peak.0, at_peak)).chain(after).collect();
            let i = list.iter().rposition(|(_, d)| *d >= thr)?;
            let (&(ta, da), &(tb, db)) = (list.get(i)?, list.get(i + 1)?);
            Some(if db > 0.0 && da > db {
                ta + (tb - ta) * (da / thr).ln() / (da / db).ln()
            } else {
                tb
            })
        };
        let damping = |fraction: f64| envelope_cross(fraction).map(|t| t - peak.0);
        // Transient end: by swings (an orbit-driven oscillation follows), else when the envelope
        // has decayed to 0.1 % (then 2 %) of its peak value.
        let start = peak_idx.unwrap_or(pts.len());
        let mut transient_end: Option<f64> = None;
        let mut from_idx = pts.len();
        if pts.len() >= 2 && start + 1 < pts.len() {
            let swings: Vec<f64> = pts.windows(2).map(|w| (w[1].1 - w[0].1).abs()).collect();
            let mut later = vec![0.0f64; swings.len() + 1];
            for j in (0..swings.len()).rev() {
                later[j] = later[j + 1].max(swings[j]);
            }
            for j in (start + 1)..pts.len() {
                if later[j] > 0.0 && swings[j - 1] <= TRANSIENT_SWING_RATIO * later[j] {
                    transient_end = Some(pts[j].0);
                    from_idx = j;
                    break;
                }
            }
        }
        if transient_end.is_none()
            && let Some(t) = envelope_cross(1e-3).or_else(|| envelope_cross(0.02))
        {
            transient_end = Some(t);
            from_idx = pts.partition_point(|p| p.0 < t);
        }
        let (lp_min, lp_max) = pts[from_idx.min(pts.len())..]
            .iter()
            .map(|p| p.1)
            .chain(std::iter::once(y_last))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            });
        let growth =
            peak.0 >= 0.9 * self.config.duration_s && peak.1.abs() > 10.0 * self.max_abs_first_half;
        AngleMetrics {
            peak_deg: peak.1,
            peak_time_s: peak.0,
            damping_time_2pct_s: damping(0.02),
            damping_time_1e_s: damping((-1.0f64).exp()),
            transient_end_s: transient_end,
            long_period_min_deg: lp_min,
            long_period_max_deg: lp_max,
            final_deg: y_last,
            max_abs_deg: self.max_abs.max(peak.1.abs()),
            diverged: self.nonfinite || self.max_abs > self.config.divergence_limit_deg || growth,
            turning_points: self.n_turning,
        }
    }
}

/// The pointing budget of Palapa B2R, N–S and E–W, deg (the paper's Ref. 5 and 7).
pub const POINTING_BUDGET_DEG: f64 = 0.047;

/// Pointing errors against the budget. Roll φ maps to the N–S error and pitch θ to the E–W
/// error; yaw ψ is a rotation about the antenna boresight and is **not** a pointing error
/// (docs/physics.md §4.11).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Pointing {
    /// The budget, deg.
    pub budget_deg: f64,
    /// Largest |φ| over the run (N–S), deg.
    pub ns_max_abs_deg: f64,
    /// Largest |φ| after φ's transient (N–S), deg.
    pub ns_after_transient_max_abs_deg: f64,
    /// Largest |θ| over the run (E–W), deg.
    pub ew_max_abs_deg: f64,
    /// Largest |θ| after θ's transient (E–W), deg.
    pub ew_after_transient_max_abs_deg: f64,
    /// Whether both errors stay within the budget over the whole run.
    pub within_budget: bool,
    /// Whether both errors stay within the budget after the transients.
    pub within_budget_after_transient: bool,
}

impl Pointing {
    /// From the roll and pitch metrics.
    pub fn from_metrics(roll: &AngleMetrics, pitch: &AngleMetrics) -> Self {
        let after = |m: &AngleMetrics| m.long_period_min_deg.abs().max(m.long_period_max_deg.abs());
        let (ns, ew) = (roll.max_abs_deg, pitch.max_abs_deg);
        let (ns_a, ew_a) = (after(roll), after(pitch));
        Self {
            budget_deg: POINTING_BUDGET_DEG,
            ns_max_abs_deg: ns,
            ns_after_transient_max_abs_deg: ns_a,
            ew_max_abs_deg: ew,
            ew_after_transient_max_abs_deg: ew_a,
            within_budget: ns <= POINTING_BUDGET_DEG && ew <= POINTING_BUDGET_DEG,
            within_budget_after_transient: ns_a <= POINTING_BUDGET_DEG
                && ew_a <= POINTING_BUDGET_DEG,
        }
    }
}
