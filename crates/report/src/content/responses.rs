//! Open-loop time responses (Figs 2–3 and 14–15) and closed-loop doublet responses of the
//! linear models, by exact discretisation (`lti::timeresp`: zero-order hold for the
//! piecewise-constant doublet and step, an exact jump for the impulse; no integration error).
//!
//! Angles are plotted in degrees (`deg = rad · 180/π`). The input is the scenario's reference
//! input on δe (the embedded scenario: a doublet of 1 V, 1 s per half); `none` falls back to
//! that doublet so a response figure always shows something.

use super::catalog::require_paper_figure;
use crate::ReportError;
use crate::document::Figure;
use crate::figures::{Series, TimeSeriesPlot};
use lti::StateSpace;
use lti::timeresp::{TimeGrid, doublet_response, impulse_response, step_response};
use model::states::{DELTA_E, PHI, THETA};
use scenario::{ModelId, ReferenceInput, Scenario};

/// Time span and step of a response.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Span {
    /// Duration, s.
    pub duration_s: f64,
    /// Output step, s.
    pub dt_s: f64,
}

/// The doublet used when the scenario's input is `none`: 1 V, 1 s per half (the embedded
/// scenario's own input).
const FALLBACK: ReferenceInput = ReferenceInput::Doublet {
    amplitude_v: 1.0,
    width_s: 1.0,
};

/// A human description of the input.
pub fn input_text(input: &ReferenceInput) -> String {
    match effective(input) {
        ReferenceInput::Impulse { area_v_s } => format!("impulse of {area_v_s} V·s on δe"),
        ReferenceInput::Step { amplitude_v } => format!("step of {amplitude_v} V on δe"),
        ReferenceInput::Doublet {
            amplitude_v,
            width_s,
        } => format!("doublet ±{amplitude_v} V, {width_s} s per half, on δe"),
        ReferenceInput::Samples { points } => format!("{} samples on δe", points.len()),
        ReferenceInput::None => unreachable!("effective() replaces None"),
    }
}

fn effective(input: &ReferenceInput) -> &ReferenceInput {
    match input {
        ReferenceInput::None => &FALLBACK,
        other => other,
    }
}

/// Output `output` (rad) of `sys` driven by `input` on its first input, in degrees.
pub fn angle_response_deg(
    sys: &StateSpace,
    output: usize,
    input: &ReferenceInput,
    span: Span,
) -> Result<(Vec<f64>, Vec<f64>), ReportError> {
    let grid =
        TimeGrid::until(span.duration_s, span.dt_s).map_err(ReportError::lti("time grid"))?;
    let resp = match effective(input) {
        ReferenceInput::Impulse { area_v_s } => {
            impulse_response(sys, DELTA_E, &grid).map(|mut r| {
                r.y *= *area_v_s;
                r
            })
        }
        ReferenceInput::Step { amplitude_v } => step_response(sys, DELTA_E, &grid).map(|mut r| {
            r.y *= *amplitude_v;
            r
        }),
        ReferenceInput::Doublet {
            amplitude_v,
            width_s,
        } => doublet_response(sys, DELTA_E, *amplitude_v, *width_s, &grid),
        ReferenceInput::Samples { .. } => {
            return Err(ReportError::Unsupported {
                what: "open-loop responses to sampled inputs (use a doublet, step or impulse)",
            });
        }
        ReferenceInput::None => unreachable!("effective() replaces None"),
    }
    .map_err(ReportError::lti("time response"))?;
    let y: Vec<f64> = resp.output(output).iter().map(|v| v.to_degrees()).collect();
    Ok((resp.t_s, y))
}

fn figure(number: u32, plot: &TimeSeriesPlot, note: String) -> Result<Figure, ReportError> {
    let paper = require_paper_figure(number)?;
    Ok(paper.drawn(note, plot.to_svg()?, "csv", plot.to_csv()))
}

/// Largest |y| of a series.
fn peak(y: &[f64]) -> f64 {
    y.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// Figs 2–3 (θ_S) and 14–15 (φ_S): open-loop responses of Eq. 2 (no gravity gradient) and
/// Eq. 6 (with), Eq. 6 shown with the physically consistent model for comparison.
pub fn open_loop_figures(sc: &Scenario, span: Span) -> Result<Vec<Figure>, ReportError> {
    let input = &sc.simulation.input;
    let eq2 = sc.plant(ModelId::PaperEq2)?;
    let eq6 = sc.plant(ModelId::PaperEq6)?;
    let phys = sc.plant(ModelId::Physical)?;
    let mut out = Vec::new();
    for (numbers, index, symbol) in [([2, 3], THETA, "θ_S"), ([14, 15], PHI, "φ_S")] {
        let (t, y2) = angle_response_deg(&eq2, index, input, span)?;
        let (_, y6) = angle_response_deg(&eq6, index, input, span)?;
        let (_, yp) = angle_response_deg(&phys, index, input, span)?;
        let label = format!("{symbol} (deg)");
        let p2 = TimeSeriesPlot {
            title: format!(
                "Fig. {}: {symbol}, open loop, no gravity gradient (Eq. 2)",
                numbers[0]
            ),
            x_label: "t (s)".into(),
            y_label: label.clone(),
            series: vec![Series {
                name: "Eq. 2".into(),
                x: t.clone(),
                y: y2.clone(),
            }],
            window: None,
        };
        let p6 = TimeSeriesPlot {
            title: format!(
                "Fig. {}: {symbol}, open loop, with gravity gradient",
                numbers[1]
            ),
            x_label: "t (s)".into(),
            y_label: label,
            series: vec![
                Series {
                    name: "Eq. 6 (paper)".into(),
                    x: t.clone(),
                    y: y6.clone(),
                },
                Series {
                    name: "consistent model (textbook gravity gradient)".into(),
                    x: t.clone(),
                    y: yp.clone(),
                },
            ],
            window: None,
        };
        let what = format!(
            "Open-loop response of {symbol} to a {} over {} s (exact discretisation, step {} s), circular equatorial orbit.",
            input_text(input),
            span.duration_s,
            span.dt_s
        );
        out.push(figure(
            numbers[0],
            &p2,
            format!("{what} Peak |{symbol}| = {:.4e} deg.", peak(&y2)),
        )?);
        out.push(figure(
            numbers[1],
            &p6,
            format!(
                "{what} Peak |{symbol}|: Eq. 6 {:.4e} deg, consistent model {:.4e} deg (Eq. 2: {:.4e} deg).",
                peak(&y6),
                peak(&yp),
                peak(&y2)
            ),
        )?);
    }
    Ok(out)
}
