//! Floquet stability of the paper's loops in its elliptical orbits laid out: the charts and
//! verdicts computed by [`audit::floquet`].

use super::fmt::{duration, num};
use crate::ReportError;
use crate::document::{DataFile, Figure, Section, Table};
use crate::figures::{Series, TimeSeriesPlot, YScale};
use audit::floquet::{E_MAX, LoopChart};
use scenario::Scenario;
use sim::floquet::{ChartPoint, Stability};

/// The stability chart: largest real exponent (1/s) against e, one curve per loop.
pub fn chart_plot(title: &str, curves: &[(String, Vec<ChartPoint>)]) -> TimeSeriesPlot {
    TimeSeriesPlot {
        title: title.to_string(),
        x_label: "e".into(),
        y_label: "max Re μ (1/s)".into(),
        series: curves
            .iter()
            .map(|(name, pts)| Series {
                name: name.clone(),
                x: pts.iter().map(|p| p.e).collect(),
                y: pts.iter().map(|p| p.max_real_exponent).collect(),
            })
            .collect(),
        window: None,
        y_scale: YScale::Linear,
        y_marks: Vec::new(),
    }
}

fn verdict(s: Stability) -> &'static str {
    s.name()
}

/// The Floquet section: the chart of the three loops and a table of verdicts.
pub fn floquet_section(sc: &Scenario, charts: &[LoopChart]) -> Result<Section, ReportError> {
    let mut s = Section::new(2, "floquet", "Floquet stability in the elliptical orbit");
    s.paragraph(format!(
        "In an orbit of eccentricity e the closed loop is periodic with the orbital period T = {} s. Its exact stability verdict is that of the Floquet multipliers λ (the eigenvalues of the one-period transition matrix) or the characteristic exponents μ = ln(λ)/T: stable iff every Re μ < 0. Computed by sim::floquet (the monodromy as a product of short-interval Magnus transition matrices, periodic orthogonal iteration with deflation; every exponent to 1e-6 relative or 1e-10 1/s, validated against an independent scipy computation), each loop on its own plant model, at i = {} deg, for e = 0 to {E_MAX}. |Re μ| ≤ 1e-10 1/s counts as marginal.",
        num(sc.orbit.period_s),
        num(sc.orbit.i_deg)
    ));
    let curves: Vec<(String, Vec<ChartPoint>)> = charts
        .iter()
        .map(|c| (format!("{} ({})", c.name, c.model), c.points.clone()))
        .collect();
    let plot = chart_plot(
        "Largest real Floquet exponent against eccentricity",
        &curves,
    );
    s.figure(Figure {
        id: "floquet-chart".into(),
        label: "Figure F1".into(),
        caption: "Stability chart of the paper's three loops: the largest real part of a characteristic exponent of the periodic closed loop against the orbit's eccentricity.".into(),
        note: "Above zero the loop diverges; at e = 0 the exponents are the circular-orbit closed-loop poles.".into(),
        svg: plot.to_svg()?,
        data: vec![DataFile {
            name: "floquet-chart.csv".into(),
            contents: plot.to_csv(),
        }],
    });
    let rows = charts
        .iter()
        .map(|c| {
            let first = &c.points[0];
            let unstable: Vec<String> = c
                .at_max
                .unstable()
                .map(|m| {
                    format!(
                        "μ = {} 1/s (doubling {}; circular pole {})",
                        num(m.exponent.re),
                        duration(m.doubling_time_s.unwrap_or(f64::INFINITY)),
                        num(m.circular_pole.re)
                    )
                })
                .collect();
            let boundary = match c.boundary {
                Some(e) => format!("e ≈ {} ({} → worse)", num(e), verdict(first.stability)),
                None if first.stability == Stability::Unstable => {
                    "unstable already at e = 0".into()
                }
                None => format!("keeps its verdict up to e = {E_MAX}"),
            };
            vec![
                c.name.clone(),
                c.model.name().to_string(),
                format!(
                    "{} ({})",
                    verdict(first.stability),
                    num(first.max_real_exponent)
                ),
                format!(
                    "{} ({})",
                    verdict(c.at_max.stability),
                    num(c.at_max.max_real_exponent)
                ),
                if unstable.is_empty() {
                    "-".into()
                } else {
                    unstable.join("; ")
                },
                boundary,
            ]
        })
        .collect();
    s.table(Table {
        id: "floquet-verdicts".into(),
        caption: format!(
            "Floquet verdicts (largest Re μ, 1/s) at e = 0 and e = {E_MAX}, the unstable exponents at e = {E_MAX} with their doubling times and the circular-orbit poles they continue, and where each loop's verdict first gets worse."
        ),
        header: vec![
            "loop".into(),
            "model".into(),
            "e = 0".into(),
            format!("e = {E_MAX}"),
            format!("unstable exponents at e = {E_MAX}"),
            "loses stability".into(),
        ],
        rows,
    });
    Ok(s)
}
