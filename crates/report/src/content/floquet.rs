//! Floquet stability of the paper's loops in its elliptical orbits ([`sim::floquet`]): the
//! exact verdict of the periodic closed loop, which the paper judges from simulations.
//!
//! For each of the scenario's three loops, on its own plant model (the paper's Eq. 2 or Eq. 6,
//! time-varying as in [`model::timevarying`]), the largest real part of a characteristic
//! exponent is charted against the eccentricity (0 to [`E_MAX`]), and the eccentricity where
//! the verdict first gets worse than in the circular orbit is located (on the chart's grid,
//! then by bisection to [`BOUNDARY_TOL`]).

use super::fmt::{duration, num};
use crate::ReportError;
use crate::document::{DataFile, Figure, Section, Table};
use crate::figures::{Series, TimeSeriesPlot};
use model::timevarying::{PaperTimeVarying, PhysicalTimeVarying, ReferenceFrame};
use orbit::{AnomalyAtEpoch, Orbit};
use scenario::{ModelId, Scenario};
use sim::closed_loop::{AttitudeModel, ClosedLoop};
use sim::floquet::chart::{chart_points, first_worse};
use sim::floquet::{
    ChartPoint, FloquetAnalysis, FloquetOptions, Stability, closed_loop_floquet, stability_chart,
};

/// Largest eccentricity charted: the paper's evaluation orbit.
pub const E_MAX: f64 = 0.2;
/// Chart step in e (quick report: 0.05).
pub const E_STEP: f64 = 0.01;
/// Width of the bracket the stability boundary is bisected to.
pub const BOUNDARY_TOL: f64 = 1e-4;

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
    }
}

fn orbit(sc: &Scenario, e: f64) -> Result<Orbit, ReportError> {
    let o = &sc.orbit;
    Orbit::from_period(
        o.period_s,
        e,
        o.i_deg.to_radians(),
        o.raan_deg.to_radians(),
        o.argp_deg.to_radians(),
        AnomalyAtEpoch::Mean(o.mean_anomaly_deg.to_radians()),
    )
    .map_err(|source| ReportError::Orbit {
        what: format!("Floquet chart orbit e = {e}"),
        source,
    })
}

/// The scenario's loop `name` closed around its own model, time-varying (the physical model
/// in the LVLH frame).
fn scenario_loop(sc: &Scenario, name: &str) -> Result<ClosedLoop, ReportError> {
    let spec = sc
        .loops
        .get(name)
        .ok_or_else(|| ReportError::BadFigureData {
            figure: "Floquet chart".into(),
            problem: format!("no loop {name}"),
        })?;
    let o = orbit(sc, 0.0)?;
    let el = sc.spacecraft.paper_elements;
    let what = "Floquet time-varying model";
    let model = match spec.model {
        ModelId::PaperEq6 => AttitudeModel::Paper(
            PaperTimeVarying::new(&el, o.mean_motion_rad_s(), o.mu_km3_s2())
                .map_err(ReportError::model(what))?,
        ),
        ModelId::PaperEq2 => AttitudeModel::Paper(
            PaperTimeVarying::new(
                &el.without_gravity_gradient(),
                o.mean_motion_rad_s(),
                o.mu_km3_s2(),
            )
            .map_err(ReportError::model(what))?,
        ),
        ModelId::Physical => AttitudeModel::Physical(
            PhysicalTimeVarying::new(&sc.spacecraft.physical, ReferenceFrame::Lvlh)
                .map_err(ReportError::model(what))?,
        ),
    };
    ClosedLoop::new(
        name,
        model,
        spec.sensed,
        spec.compensator.clone(),
        spec.feedback,
    )
    .map_err(|source| ReportError::Sim {
        what: format!("{name}: closed loop"),
        source,
    })
}

struct LoopChart {
    name: String,
    model: &'static str,
    points: Vec<ChartPoint>,
    at_max: FloquetAnalysis,
    boundary: Option<f64>,
}

fn loop_chart(sc: &Scenario, name: &str, quick: bool) -> Result<LoopChart, ReportError> {
    let cl = scenario_loop(sc, name)?;
    let model = sc.loops.get(name).map_or("?", |l| l.model.name());
    let step = if quick { 0.05 } else { E_STEP };
    let count = (E_MAX / step).round() as usize;
    let orbits = (0..=count)
        .map(|k| orbit(sc, k as f64 * step))
        .collect::<Result<Vec<_>, _>>()?;
    let opts = FloquetOptions::default();
    let sim_err = |what: String| move |source| ReportError::Sim { what, source };
    let analyses =
        stability_chart(&cl, &orbits, &opts).map_err(sim_err(format!("{name}: Floquet chart")))?;
    let points = chart_points(&orbits, &analyses);
    let boundary = match first_worse(&points) {
        Some(e_bad) if !quick => {
            // Bisect between the last grid point as good as e = 0 and the first worse one.
            let good = points[0].stability.severity();
            let (mut lo, mut hi) = (e_bad - step, e_bad);
            while hi - lo > BOUNDARY_TOL {
                let mid = 0.5 * (lo + hi);
                let a = closed_loop_floquet(&cl, &orbit(sc, mid)?, &opts)
                    .map_err(sim_err(format!("{name}: Floquet at e = {mid}")))?;
                if a.stability.severity() > good {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            Some(hi)
        }
        other => other,
    };
    let at_max = analyses
        .last()
        .cloned()
        .ok_or_else(|| ReportError::BadFigureData {
            figure: "Floquet chart".into(),
            problem: "no cases".into(),
        })?;
    Ok(LoopChart {
        name: name.to_string(),
        model,
        points,
        at_max,
        boundary,
    })
}

fn verdict(s: Stability) -> &'static str {
    match s {
        Stability::Stable => "stable",
        Stability::Marginal => "marginal",
        Stability::Unstable => "unstable",
    }
}

/// The Floquet section: the chart of the three loops and a table of verdicts.
pub fn floquet_section(sc: &Scenario, quick: bool) -> Result<Section, ReportError> {
    let charts = ["longitudinal", "lateral", "directional"]
        .iter()
        .map(|n| loop_chart(sc, n, quick))
        .collect::<Result<Vec<_>, _>>()?;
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
                c.model.to_string(),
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
