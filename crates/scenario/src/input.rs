//! The reference input δe_ref(t) of a closed-loop run (volts on the despin motor's armature).
//!
//! * [`ReferenceInput::None`]: δe_ref ≡ 0.
//! * [`ReferenceInput::Impulse`]: `area·δ(t)`, applied as the state jump `z(0+) = z(0) + b·area`
//!   (b the closed loop's δe_ref column), after which the input is zero.
//! * [`ReferenceInput::Step`]: `A` for t ≥ 0.
//! * [`ReferenceInput::Doublet`]: `+A` on `[0, w)`, `−A` on `[w, 2w)`, then 0 (the paper's Section 6
//!   runs; Fig. 28, 33, 38 drive δe_ref with a doublet).
//! * [`ReferenceInput::Samples`]: samples `(t, value)` read from a CSV file
//!   ([`ReferenceInput::from_csv_file`]), linear between samples (first-order hold), held at the
//!   first value before the first sample and at the last value after the last.
//!
//! Piecewise-constant inputs switch exactly at their [`ReferenceInput::breakpoints`]; the
//! integrators restart there instead of stepping across a discontinuity.

use crate::ScenarioError;
use std::path::Path;

lti::choice! {
    /// The kinds of reference input a scenario file or a flag can name (a CSV file of samples is
    /// the other source, [`InputChoice::File`]).
    pub enum InputKind("input") {
        /// δe_ref ≡ 0.
        None = "none",
        /// An impulse of the given area at t = 0.
        Impulse = "impulse",
        /// A step at t = 0.
        Step = "step",
        /// A doublet: +A on [0, w), −A on [w, 2w).
        Doublet = "doublet",
    }
}

/// Where a run's reference input comes from: a kind (with the amplitude and width given
/// elsewhere), or a `t,value` CSV file ([`ReferenceInput::from_csv_file`]). Parsed from text as
/// a kind's name, anything else being a file path.
#[derive(Debug, Clone, PartialEq)]
pub enum InputChoice {
    /// A kind.
    Kind(InputKind),
    /// A CSV file of samples.
    File(std::path::PathBuf),
}

impl std::str::FromStr for InputChoice {
    type Err = std::convert::Infallible;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Ok(match InputKind::parse(s) {
            Some(k) => InputChoice::Kind(k),
            None => InputChoice::File(s.into()),
        })
    }
}

/// δe_ref(t), V. Serialised with its `kind` (`none`, `impulse`, `step`, `doublet`, `samples`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum ReferenceInput {
    /// No reference input.
    None,
    /// An impulse of area `area_v_s`, V·s, at t = 0.
    Impulse {
        /// Area, V·s.
        area_v_s: f64,
    },
    /// A step of `amplitude_v` at t = 0.
    Step {
        /// Amplitude, V.
        amplitude_v: f64,
    },
    /// A doublet: +A on [0, w), −A on [w, 2w).
    Doublet {
        /// Amplitude A, V.
        amplitude_v: f64,
        /// Width w of each half, s.
        width_s: f64,
    },
    /// Samples (t_s, value_v), strictly increasing in time, at least one.
    Samples {
        /// The samples (t_s, value_v).
        points: Vec<(f64, f64)>,
    },
}

/// Largest input CSV file read, bytes (256 MiB: about 8 million `t,value` lines).
pub const MAX_CSV_BYTES: u64 = 256 << 20;

impl ReferenceInput {
    /// Checks the parameters: finite amplitudes, a positive doublet width, sorted finite samples.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        let bad = |what: &'static str, expected: &'static str, found: String| {
            Err(ScenarioError::OutOfRange {
                field: what.to_string(),
                expected: expected.to_string(),
                found,
            })
        };
        match self {
            ReferenceInput::None => Ok(()),
            ReferenceInput::Impulse { area_v_s: a } | ReferenceInput::Step { amplitude_v: a } => {
                if a.is_finite() {
                    Ok(())
                } else {
                    bad("input amplitude", "a finite number", a.to_string())
                }
            }
            ReferenceInput::Doublet {
                amplitude_v,
                width_s,
            } => {
                if !amplitude_v.is_finite() {
                    bad(
                        "input amplitude",
                        "a finite number",
                        amplitude_v.to_string(),
                    )
                } else if !(width_s.is_finite() && *width_s > 0.0) {
                    bad("input width", "a finite width > 0 s", width_s.to_string())
                } else {
                    Ok(())
                }
            }
            ReferenceInput::Samples { points: s } => {
                if s.is_empty() {
                    return bad("input samples", "at least one sample", "none".into());
                }
                if s.iter().any(|(t, v)| !(t.is_finite() && v.is_finite())) {
                    return bad("input samples", "finite times and values", "NaN/inf".into());
                }
                if s.windows(2).any(|w| w[1].0 <= w[0].0) {
                    return bad(
                        "input samples",
                        "strictly increasing times",
                        "unsorted".into(),
                    );
                }
                Ok(())
            }
        }
    }

    /// Reads `t,value` samples from a CSV file (at most [`MAX_CSV_BYTES`]): one sample per line, blank lines and lines
    /// starting with `#` skipped, and a first line that does not parse as numbers taken as a
    /// header.
    pub fn from_csv_file(path: &Path) -> Result<Self, ScenarioError> {
        let io = |reason: String| ScenarioError::InputIo {
            path: path.display().to_string(),
            reason,
        };
        // Bounded before reading: a file larger than this is no input signal but a mistake.
        let len = std::fs::metadata(path)
            .map_err(|e| io(e.to_string()))?
            .len();
        if len > MAX_CSV_BYTES {
            return Err(io(format!(
                "the file has {len} bytes, more than the {MAX_CSV_BYTES} an input signal may have (about 8 million samples)"
            )));
        }
        let text = std::fs::read_to_string(path).map_err(|e| io(e.to_string()))?;
        Self::from_csv_text(&text, &path.display().to_string())
    }

    /// [`Self::from_csv_file`] on the file's text; errors name `path`.
    pub fn from_csv_text(text: &str, path: &str) -> Result<Self, ScenarioError> {
        let p = path.to_string();
        let mut samples = Vec::new();
        for (i, line) in text.lines().enumerate() {
            let line = line.trim();
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            let fields: Vec<&str> = line.split(',').map(str::trim).collect();
            let parsed = if fields.len() == 2 {
                fields[0]
                    .parse::<f64>()
                    .ok()
                    .zip(fields[1].parse::<f64>().ok())
            } else {
                None
            };
            match parsed {
                Some(s) => samples.push(s),
                None if samples.is_empty() && i == 0 => continue,
                None => {
                    return Err(ScenarioError::InputFile {
                        path: p,
                        line: i + 1,
                        reason: format!("expected `t,value` (two numbers), found `{line}`"),
                    });
                }
            }
        }
        let input = ReferenceInput::Samples { points: samples };
        input.validate().map_err(|e| ScenarioError::InputFile {
            path: p,
            line: 0,
            reason: e.to_string(),
        })?;
        Ok(input)
    }

    /// The input of `kind` with amplitude `amplitude` (V, or V·s for an impulse) and half-width
    /// `width_s` (doublets only).
    pub fn of_kind(kind: InputKind, amplitude: f64, width_s: f64) -> Self {
        match kind {
            InputKind::None => ReferenceInput::None,
            InputKind::Impulse => ReferenceInput::Impulse {
                area_v_s: amplitude,
            },
            InputKind::Step => ReferenceInput::Step {
                amplitude_v: amplitude,
            },
            InputKind::Doublet => ReferenceInput::Doublet {
                amplitude_v: amplitude,
                width_s,
            },
        }
    }

    /// The kind, amplitude and width of a kind-described input (`None` for samples); the
    /// amplitude is 1 and the width 1 s where the kind has none.
    pub fn kind_parts(&self) -> Option<(InputKind, f64, f64)> {
        Some(match self {
            ReferenceInput::None => (InputKind::None, 1.0, 1.0),
            ReferenceInput::Impulse { area_v_s } => (InputKind::Impulse, *area_v_s, 1.0),
            ReferenceInput::Step { amplitude_v } => (InputKind::Step, *amplitude_v, 1.0),
            ReferenceInput::Doublet {
                amplitude_v,
                width_s,
            } => (InputKind::Doublet, *amplitude_v, *width_s),
            ReferenceInput::Samples { .. } => return None,
        })
    }

    /// A short description for output headers.
    pub fn describe(&self) -> String {
        match self {
            ReferenceInput::None => "none".into(),
            ReferenceInput::Impulse { area_v_s } => format!("impulse area {area_v_s} V s"),
            ReferenceInput::Step { amplitude_v } => format!("step {amplitude_v} V"),
            ReferenceInput::Doublet {
                amplitude_v,
                width_s,
            } => format!("doublet {amplitude_v} V, {width_s} s per half"),
            ReferenceInput::Samples { points: s } => format!("{} samples from file", s.len()),
        }
    }

    /// The impulse area (V·s) applied as a state jump at t = 0, or 0.
    pub fn impulse_area_v_s(&self) -> f64 {
        match self {
            ReferenceInput::Impulse { area_v_s } => *area_v_s,
            _ => 0.0,
        }
    }

    /// Times in (0, ∞) where the input (or, for samples, its slope) is discontinuous.
    pub fn breakpoints(&self) -> Vec<f64> {
        match self {
            ReferenceInput::Doublet { width_s, .. } => vec![*width_s, 2.0 * width_s],
            ReferenceInput::Samples { points: s } => {
                s.iter().map(|(t, _)| *t).filter(|t| *t > 0.0).collect()
            }
            _ => Vec::new(),
        }
    }

    /// Whether the input is constant between breakpoints (everything but samples).
    pub fn is_piecewise_constant(&self) -> bool {
        !matches!(self, ReferenceInput::Samples { points: _ })
    }

    /// δe_ref at `t_s` (for t ≥ 0; the right limit at a breakpoint). The impulse's Dirac part is
    /// not a value: it is 0 here (see [`ReferenceInput::impulse_area_v_s`]).
    pub fn value_at(&self, t_s: f64) -> f64 {
        match self {
            ReferenceInput::None | ReferenceInput::Impulse { .. } => 0.0,
            ReferenceInput::Step { amplitude_v } => {
                if t_s >= 0.0 {
                    *amplitude_v
                } else {
                    0.0
                }
            }
            ReferenceInput::Doublet {
                amplitude_v,
                width_s,
            } => {
                if t_s < 0.0 || t_s >= 2.0 * width_s {
                    0.0
                } else if t_s < *width_s {
                    *amplitude_v
                } else {
                    -amplitude_v
                }
            }
            ReferenceInput::Samples { points: s } => interpolate(s, t_s),
        }
    }

    /// δe_ref just before `t_s` (the left limit), for inputs evaluated inside a segment that
    /// ends at a breakpoint.
    pub fn value_before(&self, t_s: f64) -> f64 {
        match self {
            ReferenceInput::Samples { points: s } => interpolate(s, t_s),
            _ => self.value_at(t_s - 1e-9 * t_s.abs().max(1.0)),
        }
    }
}

/// Linear interpolation, held constant outside the samples (non-empty, sorted).
fn interpolate(s: &[(f64, f64)], t: f64) -> f64 {
    let (t0, v0) = s[0];
    if t <= t0 {
        return v0;
    }
    let (tn, vn) = s[s.len() - 1];
    if t >= tn {
        return vn;
    }
    let k = s.partition_point(|(ti, _)| *ti <= t);
    let (ta, va) = s[k - 1];
    let (tb, vb) = s[k];
    va + (vb - va) * (t - ta) / (tb - ta)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn doublet_switches_at_its_breakpoints() {
        let d = ReferenceInput::Doublet {
            amplitude_v: 2.0,
            width_s: 1.5,
        };
        assert_eq!(d.value_at(0.0), 2.0);
        assert_eq!(d.value_at(1.4999), 2.0);
        assert_eq!(d.value_at(1.5), -2.0);
        assert_eq!(d.value_before(1.5), 2.0);
        assert_eq!(d.value_at(3.0), 0.0);
        assert_eq!(d.breakpoints(), vec![1.5, 3.0]);
    }

    #[test]
    fn samples_interpolate_and_hold() {
        let s = ReferenceInput::Samples {
            points: vec![(1.0, 2.0), (3.0, 6.0)],
        };
        assert_eq!(s.value_at(0.0), 2.0);
        assert_eq!(s.value_at(2.0), 4.0);
        assert_eq!(s.value_at(10.0), 6.0);
    }

    #[test]
    fn bad_inputs_are_refused() {
        assert!(
            ReferenceInput::Doublet {
                amplitude_v: 1.0,
                width_s: 0.0
            }
            .validate()
            .is_err()
        );
        assert!(
            ReferenceInput::Samples {
                points: vec![(1.0, 0.0), (1.0, 1.0)],
            }
            .validate()
            .is_err()
        );
        let missing = ReferenceInput::from_csv_file(Path::new("/nonexistent/input.csv"));
        assert!(matches!(missing, Err(ScenarioError::InputIo { .. })));
    }
}
