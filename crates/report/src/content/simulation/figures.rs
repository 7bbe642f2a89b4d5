//! The simulation figures of each loop (Figs 29–32, 34–37, 39–42) from its runs.

use crate::ReportError;
use crate::content::catalog::require_paper_figure;
use crate::content::fmt::num;
use crate::document::Figure;
use crate::figures::{Series, TimeSeriesPlot, Window, YScale};
use audit::runs::{LoopRuns, RunResult, RunSpec, Settings};
use scenario::Scenario;
use sim::metrics::{AngleMetrics, MetricsConfig};

/// The paper's figure numbers and angle symbol of one loop's simulations.
pub(super) struct LoopFigures {
    pub(super) name: &'static str,
    pub(super) numbers: [u32; 4],
    pub(super) symbol: &'static str,
}

pub(super) const LOOPS: [LoopFigures; 3] = [
    LoopFigures {
        name: "longitudinal",
        numbers: [29, 30, 31, 32],
        symbol: "θ_S",
    },
    LoopFigures {
        name: "lateral",
        numbers: [34, 35, 36, 37],
        symbol: "φ_S",
    },
    LoopFigures {
        name: "directional",
        numbers: [39, 40, 41, 42],
        symbol: "ψ_S",
    },
];

/// The curve of `angle` (deg) of a run against time.
fn series(r: &RunResult, angle: usize, name: String) -> Series {
    Series {
        name,
        x: r.recorded.t_s.clone(),
        y: r.recorded.angles_deg[angle].clone(),
    }
}

pub(super) fn figure(
    number: u32,
    plot: &TimeSeriesPlot,
    note: String,
) -> Result<Figure, ReportError> {
    let paper = require_paper_figure(number)?;
    Ok(paper.drawn(note, plot.to_svg()?, "csv", plot.to_csv()))
}

/// The plot of `angle` (deg) of `runs` against time, one curve per run named by `label`.
fn angle_plot(
    title: String,
    y_label: &str,
    runs: &[&RunResult],
    angle: usize,
    label: impl Fn(&RunSpec) -> String,
    window: Option<Window>,
) -> TimeSeriesPlot {
    // A run that diverges spans tens of decades: a symmetric-log axis shows it and the runs
    // that stay small, with the divergence limit marked.
    let diverged = runs.iter().any(|r| r.recorded.metrics[angle].diverged);
    let (y_scale, y_marks) = if diverged {
        // The axis is linear up to the decade of the runs' start (their first 5 % of
        // samples: the transient before any divergence), logarithmic beyond.
        let start_level = runs
            .iter()
            .flat_map(|r| {
                let y = &r.recorded.angles_deg[angle];
                y[..(y.len() / 20).max(1).min(y.len())]
                    .iter()
                    .map(|v| v.abs())
            })
            .filter(|v| v.is_finite())
            .fold(0.0, f64::max);
        let linear_below = if start_level > 0.0 {
            10f64.powf(start_level.log10().floor())
        } else {
            1e-3
        };
        let limit = MetricsConfig::new(0.0).divergence_limit_deg;
        (
            YScale::SymLog { linear_below },
            vec![
                (
                    limit,
                    format!("divergence limit ±{limit}° (symmetric-log axis)"),
                ),
                (-limit, String::new()),
            ],
        )
    } else {
        (YScale::Linear, Vec::new())
    };
    TimeSeriesPlot {
        title,
        x_label: "t (s)".into(),
        y_label: y_label.to_string(),
        series: runs
            .iter()
            .map(|r| series(r, angle, label(&r.spec)))
            .collect(),
        window,
        y_scale,
        y_marks,
    }
}

/// The y window of a long-run figure: the long-period ranges of its runs with 25 % margins,
/// so the orbit-driven oscillation is visible under the start-up transient (which the window
/// cuts; its peak is in the note). `None` when a run diverged or the ranges are degenerate.
pub(super) fn long_window(runs: &[&RunResult], angle: usize, t_end_s: f64) -> Option<Window> {
    if runs.iter().any(|r| r.recorded.metrics[angle].diverged) {
        return None;
    }
    let (lo, hi) = runs
        .iter()
        .map(|r| r.long_range(angle))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), (l, h)| {
            (a.min(l), b.max(h))
        });
    let pad = 0.25 * (hi - lo);
    Window::new(0.0, t_end_s, lo - pad, hi + pad)
}

pub(super) fn metrics_text(m: &AngleMetrics) -> String {
    format!(
        "peak {} deg at {:.1} s, 2 % damping time {}, long-period range [{}, {}] deg{}",
        num(m.peak_deg),
        m.peak_time_s,
        m.damping_time_2pct_s
            .map_or("-".into(), |t| format!("{t:.1} s")),
        num(m.long_period_min_deg),
        num(m.long_period_max_deg),
        if m.diverged { ", DIVERGED" } else { "" }
    )
}

pub(super) fn loop_figures(
    sc: &Scenario,
    lf: &LoopFigures,
    lr: &LoopRuns,
    st: &Settings,
    out: &mut Vec<Figure>,
) -> Result<(), ReportError> {
    let a = lr.lp.angle;
    let find = |e: f64, i_deg: f64, long: bool| lr.find(e, i_deg, long, false);
    let y_label = format!("{} (deg)", lf.symbol);
    let model = sc.loops.get(lf.name).map_or("?", |l| l.model.name());
    // The runs apply the scenario's input as it is (the scenario.s input): `none` means none.
    let input = match &sc.simulation.input {
        scenario::ReferenceInput::None => "no reference input (δn only)".to_string(),
        other => crate::content::responses::input_text(other),
    };
    // Fig a: eccentricity at i = 30°, short.
    let short_e: Vec<&RunResult> = [0.0, 0.1, 0.2]
        .iter()
        .map(|e| find(*e, 30.0, false))
        .collect::<Result<_, _>>()?;
    let plot = angle_plot(
        format!(
            "Fig. {}: {}, eccentricity at i = 30°, {} s",
            lf.numbers[0], lf.symbol, st.short_s
        ),
        &y_label,
        &short_e,
        a,
        |s| format!("e = {}", s.e),
        None,
    );
    let m = &short_e[2].recorded.metrics[a];
    out.push(figure(
        lf.numbers[0],
        &plot,
        format!(
            "{} loop on {model}, {input}, i = 30°. e = 0.2: {}.",
            lf.name,
            metrics_text(m)
        ),
    )?);
    // Fig b: eccentricity at i = 30°, long, drift only.
    let long_e: Vec<&RunResult> = [0.0, 0.1, 0.2]
        .iter()
        .map(|e| find(*e, 30.0, true))
        .collect::<Result<_, _>>()?;
    let plot = angle_plot(
        format!(
            "Fig. {}: {}, orbital drift δn, i = 30°, {:.0} s",
            lf.numbers[1], lf.symbol, st.long_s
        ),
        &y_label,
        &long_e,
        a,
        |s| format!("e = {}", s.e),
        long_window(&long_e, a, st.long_s),
    );
    let ml = &long_e[2].recorded.metrics[a];
    out.push(figure(
        lf.numbers[1],
        &plot,
        format!(
            "No reference input: only δn(t) and the time-varying gravity gradient drive the loop; the vertical axis frames the long-period oscillation (the start-up transient is cut when the runs stay bounded). e = 0.2: {}.",
            metrics_text(ml)
        ),
    )?);
    // Fig c: inclination at e = 0.2, short.
    let short_i: Vec<&RunResult> = [0.0, 15.0, 30.0]
        .iter()
        .map(|i| find(0.2, *i, false))
        .collect::<Result<_, _>>()?;
    let (di_short, di_long) = lr.inclination_effect_deg()?;
    let plot = angle_plot(
        format!(
            "Fig. {}: {}, inclination at e = 0.2, {} s",
            lf.numbers[2], lf.symbol, st.short_s
        ),
        &y_label,
        &short_i,
        a,
        |s| format!("i = {}°", s.i_deg),
        None,
    );
    out.push(figure(
        lf.numbers[2],
        &plot,
        format!(
            "{input}, e = 0.2. Largest difference between i = 30° and i = 0°: {} deg (the paper-fidelity model is referred to the LVLH stability axes, in which inclination does not enter).",
            num(di_short)
        ),
    )?);
    // Fig d: inclination at e = 0.2, long.
    let long_i: Vec<&RunResult> = [0.0, 30.0]
        .iter()
        .map(|i| find(0.2, *i, true))
        .collect::<Result<_, _>>()?;
    let plot = angle_plot(
        format!(
            "Fig. {}: {}, inclination at e = 0.2, {:.0} s",
            lf.numbers[3], lf.symbol, st.long_s
        ),
        &y_label,
        &long_i,
        a,
        |s| format!("i = {}°", s.i_deg),
        long_window(&long_i, a, st.long_s),
    );
    out.push(figure(
        lf.numbers[3],
        &plot,
        format!(
            "Drift input only, e = 0.2. Largest difference between i = 30° and i = 0°: {} deg. i = 30°: {}.",
            num(di_long),
            metrics_text(&long_i[1].recorded.metrics[a])
        ),
    )?);
    Ok(())
}
