//! Step-response characteristics, defined as python-control 0.10.1's `step_info` (itself
//! modelled on MATLAB's `stepinfo`), evaluated on the samples without interpolation.
//!
//! With `y∞` the final value (by default the last sample) and `σ = sign(y∞)`:
//! - **rise time**: `t[i_hi] − t[i_lo]`, where `i_lo`/`i_hi` are the first samples with
//!   `σ(y − 0.1 y∞) ≥ 0` and `σ(y − 0.9 y∞) ≥ 0` (limits configurable, default 10–90 %);
//! - **settling time**: the time of the first sample after the last one with
//!   `|y/y∞ − 1| ≥ band` (band default 0.02), measured from `t = t[0]`'s origin (i.e. the
//!   sample time itself, as python-control reports it); `None` if the last sample is outside;
//! - **settling min/max**: min/max of `y` from `i_hi` on, including `y∞`;
//! - **overshoot** (%): `100 (max σy − |y∞|)/|y∞|` if positive, else 0;
//! - **undershoot** (%): `−100 y_min/y∞` for the sample of minimal `σy`, if it has the
//!   opposite sign of `y∞`, else 0;
//! - **peak**: `max |y|` and its time.

use crate::LtiError;

/// Step-response characteristics; see the module docs for the exact definitions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepInfo {
    /// 10–90 % (or the configured limits) rise time, seconds.
    pub rise_time_s: f64,
    /// Settling time to the band, seconds; `None` if the response has not settled.
    pub settling_time_s: Option<f64>,
    /// Minimum after the rise.
    pub settling_min: f64,
    /// Maximum after the rise.
    pub settling_max: f64,
    /// Overshoot, percent of the final value.
    pub overshoot_pct: f64,
    /// Undershoot, percent of the final value.
    pub undershoot_pct: f64,
    /// Peak absolute value.
    pub peak: f64,
    /// Time of the peak, seconds.
    pub peak_time_s: f64,
    /// Final value used.
    pub final_value: f64,
}

/// Options of [`step_info`]; the defaults are MATLAB's and python-control's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepInfoOptions {
    /// Settling band as a fraction of the final value (default 0.02, the usual 2 % criterion).
    pub settling_band: f64,
    /// Rise-time limits as fractions of the final value (default (0.1, 0.9)).
    pub rise_limits: (f64, f64),
    /// Final value; `None` takes the last sample (python-control's choice for data).
    pub final_value: Option<f64>,
}

impl Default for StepInfoOptions {
    fn default() -> Self {
        Self {
            settling_band: 0.02,
            rise_limits: (0.1, 0.9),
            final_value: None,
        }
    }
}

/// Step-response characteristics of the samples `y` at times `t_s`.
///
/// Errors if the series are empty or of different lengths, the final value is zero or not
/// finite, or the response never reaches a rise limit.
pub fn step_info(t_s: &[f64], y: &[f64], options: &StepInfoOptions) -> Result<StepInfo, LtiError> {
    if t_s.len() != y.len() || y.is_empty() {
        return Err(LtiError::Dimension {
            what: "step_info series",
            expected_rows: t_s.len(),
            expected_cols: 1,
            rows: y.len(),
            cols: 1,
        });
    }
    let yf = options.final_value.unwrap_or(y[y.len() - 1]);
    if !yf.is_finite() || yf == 0.0 {
        return Err(LtiError::InvalidArgument {
            what: "final value",
            expected: "a finite nonzero final value",
            found: yf.to_string(),
        });
    }
    let sgn = yf.signum();
    let first_reaching = |frac: f64| {
        y.iter()
            .position(|v| sgn * (v - frac * yf) >= 0.0)
            .ok_or(LtiError::InvalidArgument {
                what: "response",
                expected: "a response that reaches the rise limits",
                found: format!("never reaches {frac} of the final value {yf}"),
            })
    };
    let i_lo = first_reaching(options.rise_limits.0)?;
    let i_hi = first_reaching(options.rise_limits.1)?;
    let settled = y
        .iter()
        .rposition(|v| (v / yf - 1.0).abs() >= options.settling_band)
        .map_or(0, |i| i + 1);
    let settling_time_s = (settled < t_s.len()).then(|| t_s[settled]);
    let tail = &y[i_hi..];
    let settling_min = tail.iter().copied().fold(yf, f64::min);
    let settling_max = tail.iter().copied().fold(yf, f64::max);
    let y_os = y.iter().map(|v| sgn * v).fold(f64::NEG_INFINITY, f64::max);
    let dy_os = y_os.abs() - yf.abs();
    let overshoot_pct = if dy_os > 0.0 {
        (100.0 * dy_os / yf).abs()
    } else {
        0.0
    };
    let (i_us, _) = y
        .iter()
        .enumerate()
        .fold((0, f64::INFINITY), |(bi, bv), (i, v)| {
            if sgn * v < bv { (i, sgn * v) } else { (bi, bv) }
        });
    let undershoot_pct = if sgn * y[i_us] < 0.0 {
        -100.0 * y[i_us] / yf
    } else {
        0.0
    };
    let (i_pk, peak) = y
        .iter()
        .enumerate()
        .fold((0, f64::NEG_INFINITY), |(bi, bv), (i, v)| {
            if v.abs() > bv { (i, v.abs()) } else { (bi, bv) }
        });
    Ok(StepInfo {
        rise_time_s: t_s[i_hi] - t_s[i_lo],
        settling_time_s,
        settling_min,
        settling_max,
        overshoot_pct,
        undershoot_pct,
        peak,
        peak_time_s: t_s[i_pk],
        final_value: yf,
    })
}
