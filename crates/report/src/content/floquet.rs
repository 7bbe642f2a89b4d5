//! Floquet stability of the paper's loops and of Part 3's re-tuned loops in the elliptical
//! orbits laid out: the charts and verdicts computed by [`audit::floquet`], linked to and from
//! the Section 6 simulation claims (Part 1) and the Part 3 flights.

use super::fmt::{duration, num};
use crate::ReportError;
use crate::document::{Block, DataFile, Figure, LinkedItem, Section, Table};
use crate::figures::{Series, TimeSeriesPlot, YScale};
use audit::Claim;
use audit::flights::{EVALUATION_E, EVALUATION_I_DEG};
use audit::floquet::{E_MAX, LoopChart, TunedChart, section6_of};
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

/// The verdict cells of one chart: e = 0, e = [`E_MAX`], the unstable exponents there, and
/// where the verdict first gets worse.
fn verdict_cells(c: &LoopChart) -> Vec<String> {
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
    let mut boundary = match c.boundary {
        Some(e) => format!("e ≈ {} ({} → worse)", num(e), verdict(first.stability)),
        None if first.stability == Stability::Unstable => "unstable already at e = 0".into(),
        None if c.at_max_e == E_MAX => format!("{} up to e = {E_MAX}", verdict(first.stability)),
        None => format!("{} up to e = {}", verdict(first.stability), num(c.at_max_e)),
    };
    if !c.failed.is_empty() {
        let es: Vec<String> = c.failed.iter().map(|e| num(*e)).collect();
        boundary += &format!(
            "; no verdict at e = {} (the periodic QR iteration did not converge)",
            es.join(", ")
        );
    }
    let at = if c.at_max_e == E_MAX {
        String::new()
    } else {
        format!(" at e = {}", num(c.at_max_e))
    };
    vec![
        format!(
            "{} ({})",
            verdict(first.stability),
            num(first.max_real_exponent)
        ),
        format!(
            "{} ({}){at}",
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
}

fn verdict_header() -> Vec<String> {
    vec![
        "e = 0".into(),
        format!("e = {E_MAX}"),
        format!("unstable exponents at e = {E_MAX}"),
        "loses stability".into(),
    ]
}

/// The simulation claims of the paper's Section 6 that judge loop `name`, as `C16 (6.1.1):
/// reproduced; …`.
fn section6_claims(name: &str, claims: &[Claim]) -> String {
    let Some(prefix) = section6_of(name) else {
        return "-".into();
    };
    let list: Vec<String> = claims
        .iter()
        .filter(|c| c.section.starts_with(prefix))
        .map(|c| format!("{} ({}): {}", c.id, c.section, c.verdict_name()))
        .collect();
    if list.is_empty() {
        "-".into()
    } else {
        list.join("; ")
    }
}

fn curves(charts: &[&LoopChart]) -> Vec<(String, Vec<ChartPoint>)> {
    charts
        .iter()
        .map(|c| (format!("{} ({})", c.name, c.model), c.points.clone()))
        .collect()
}

/// The Floquet section: the paper loops' chart and verdicts beside their Section 6 simulation
/// claims (`claims`: the report's claims, linked both ways), then the same for Part 3's
/// re-tuned loops with their verdict in the flights' orbit.
pub fn floquet_section(
    sc: &Scenario,
    charts: &[LoopChart],
    tuned: &[TunedChart],
    claims: &[Claim],
) -> Result<Section, ReportError> {
    let mut s = Section::new(2, "floquet", "Floquet stability in the elliptical orbit");
    s.paragraph(format!(
        "In an orbit of eccentricity e the closed loop is periodic with the orbital period T = {} s. Its exact stability verdict is that of the Floquet multipliers λ (the eigenvalues of the one-period transition matrix) or the characteristic exponents μ = ln(λ)/T: stable iff every Re μ < 0. Computed by sim::floquet (the monodromy as a product of short-interval Magnus transition matrices, periodic orthogonal iteration with deflation; every exponent to 1e-6 relative or 1e-10 1/s, validated against an independent scipy computation), each loop on its own plant model, at i = {} deg, for e = 0 to {E_MAX}. |Re μ| ≤ 1e-10 1/s counts as marginal.",
        num(sc.orbit.period_s),
        num(sc.orbit.i_deg)
    ));
    let paper: Vec<&LoopChart> = charts.iter().collect();
    let plot = chart_plot(
        "Largest real Floquet exponent against eccentricity",
        &curves(&paper),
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
    let mut header = vec!["loop".into(), "model".into()];
    header.extend(verdict_header());
    header.push("Section 6 claims (Part 1)".into());
    s.table(Table {
        id: "floquet-verdicts".into(),
        caption: format!(
            "Floquet verdicts of the paper's loops (largest Re μ, 1/s) at e = 0 and e = {E_MAX}, the unstable exponents at e = {E_MAX} with their doubling times and the circular-orbit poles they continue, where each loop's verdict first gets worse, and the paper's simulation claims for the loop (its Section 6 runs at e = 0.2, i = 30°) with their verdicts."
        ),
        header,
        rows: charts
            .iter()
            .map(|c| {
                let mut row = vec![c.name.clone(), c.model.name().to_string()];
                row.extend(verdict_cells(c));
                row.push(section6_claims(&c.name, claims));
                row
            })
            .collect(),
    });
    s.blocks.push(Block::Linked(
        charts
            .iter()
            .map(|c| LinkedItem {
                lead: c.name.clone(),
                text: format!(
                    "the paper judges it by the simulations of its Section {}; exactly, at e = {E_MAX} it is {} (largest Re μ = {} 1/s).",
                    section6_of(&c.name).unwrap_or("6"),
                    verdict(c.at_max.stability),
                    num(c.at_max.max_real_exponent)
                ),
                target: "part-1-claims".into(),
                link_text: "the simulation claims".into(),
            })
            .collect(),
    ));
    if !tuned.is_empty() {
        let tuned_charts: Vec<&LoopChart> = tuned.iter().map(|t| &t.chart).collect();
        let plot = chart_plot(
            "Largest real Floquet exponent against eccentricity: re-tuned loops",
            &curves(&tuned_charts),
        );
        s.paragraph(format!(
            "The corrected designs of Part 3 (the re-tuned compensators on the consistent model) charted the same way (LVLH frame, e step 0.05, the boundary on that grid), and each analysed once in the orbit its flights fly (e = {EVALUATION_E}, i = {EVALUATION_I_DEG}°, equatorially referenced axes). The consistent model keeps a marginal cluster (its integrator and the orbital roll–yaw mode: 0, ±i n0, all multipliers 1 at e = 0) whose exponents are only good to a few 1e-10 1/s: a largest Re μ within that of zero is at the accuracy floor, not a divergence."
        ));
        s.figure(Figure {
            id: "floquet-chart-tuned".into(),
            label: "Figure F2".into(),
            caption: "Stability chart of the re-tuned loops on the consistent (physical) model: the largest real part of a characteristic exponent against the orbit's eccentricity.".into(),
            note: "Beside Figure F1: the paper's compensators on the paper's models.".into(),
            svg: plot.to_svg()?,
            data: vec![DataFile {
                name: "floquet-chart-tuned.csv".into(),
                contents: plot.to_csv(),
            }],
        });
        let mut header = vec!["loop".into(), "model".into()];
        header.extend(verdict_header());
        header.push(format!(
            "flights' orbit (e = {EVALUATION_E}, i = {EVALUATION_I_DEG}°, equatorial)"
        ));
        s.table(Table {
            id: "floquet-tuned-verdicts".into(),
            caption: format!(
                "Floquet verdicts of the re-tuned loops (largest Re μ, 1/s) at e = 0 and e = {E_MAX}, where each loop's verdict first gets worse, and the verdict in the orbit of the Part 3 flights."
            ),
            header,
            rows: tuned
                .iter()
                .map(|t| {
                    let mut row = vec![t.chart.name.clone(), t.chart.model.name().to_string()];
                    row.extend(verdict_cells(&t.chart));
                    row.push(format!(
                        "{} ({})",
                        verdict(t.flight_orbit.stability),
                        num(t.flight_orbit.max_real_exponent)
                    ));
                    row
                })
                .collect(),
        });
        s.blocks.push(Block::Linked(vec![LinkedItem {
            lead: String::new(),
            text: "The same re-tuned loops simulated in that orbit, on the linear time-varying and the nonlinear model:".into(),
            target: "part-3".into(),
            link_text: "Part 3 flights".into(),
        }]));
    }
    Ok(s)
}

/// The link from Part 1's simulations and claims to this section.
pub fn link_from_simulations() -> Block {
    Block::Linked(vec![LinkedItem {
        lead: String::new(),
        text: format!(
            "The exact stability verdict of these loops in the elliptical orbit (Floquet multipliers, e = 0 to {E_MAX}), beside these simulation claims:"
        ),
        target: "floquet".into(),
        link_text: "Floquet stability".into(),
    }])
}
