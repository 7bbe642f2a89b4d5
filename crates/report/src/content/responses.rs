//! Open-loop time responses (Figs 2–3 and 14–15) laid out; computed by
//! [`audit::responses`] (exact discretisation, angles in degrees, the scenario's input or the
//! fallback doublet).

use super::catalog::require_paper_figure;
use crate::ReportError;
use crate::document::Figure;
use crate::figures::{Series, TimeSeriesPlot, YScale};
use audit::responses::{effective_input, open_loop_responses};
use scenario::{ReferenceInput, Scenario};

pub use audit::responses::Span;

/// A human description of the input.
pub fn input_text(input: &ReferenceInput) -> String {
    match effective_input(input) {
        ReferenceInput::Impulse { area_v_s } => format!("impulse of {area_v_s} V·s on δe"),
        ReferenceInput::Step { amplitude_v } => format!("step of {amplitude_v} V on δe"),
        ReferenceInput::Doublet {
            amplitude_v,
            width_s,
        } => format!("doublet ±{amplitude_v} V, {width_s} s per half, on δe"),
        ReferenceInput::Samples { points } => format!("{} samples on δe", points.len()),
        ReferenceInput::None => unreachable!("effective_input replaces None"),
    }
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
    let mut out = Vec::new();
    for (r, (numbers, symbol)) in open_loop_responses(sc, span)?
        .into_iter()
        .zip([([2, 3], "θ_S"), ([14, 15], "φ_S")])
    {
        let (t, y2, y6, yp) = (r.t_s, r.eq2_deg, r.eq6_deg, r.physical_deg);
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
            y_scale: YScale::Linear,
            y_marks: Vec::new(),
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
            y_scale: YScale::Linear,
            y_marks: Vec::new(),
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
