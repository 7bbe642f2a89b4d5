//! The orbit simulations of Section 6 and the Appendix (Figs 29–32, 34–37, 39–42) with the
//! closed-loop simulator (`sim::closed_loop`), and the claims they measure.
//!
//! # Runs (per loop, on the loop's own paper-fidelity model in LVLH axes)
//! * **short** (500 s; quick: 100 s; output every 0.05 s) with the scenario's reference input on
//!   δe_ref: eccentricity e ∈ {0, 0.1, 0.2} at i = 30° (Figs 29, 34, 39) and inclination
//!   i ∈ {0°, 15°, 30°} at e = 0.2 (Figs 31, 36, 41);
//! * **long** (10 orbits = 72 256.7 s; quick: 1 orbit; output every 2 s, quick 5 s) with no
//!   reference input, so only the orbital drift δn(t) and the time-varying gravity gradient
//!   drive the attitude: e ∈ {0, 0.1, 0.2} at i = 30° (Figs 30, 35, 40) and i ∈ {0°, 30°} at
//!   e = 0.2 (Figs 32, 37, 42), plus the open loop (C = 0) at e = 0.2, i = 30° for the
//!   open-loop amplitudes the paper compares with.
//!
//! The integrator is the simulator's automatic choice ([`Integrator::Auto`]): exact
//! discretisation when the coefficients are constant (e = 0), an adaptive integrator
//! otherwise; the report header lists the methods and tolerances actually used (from each run's
//! [`RunInfo`]). Runs are independent and run in parallel (rayon).

use super::build::ReportOptions;
use super::catalog::require_paper_figure;
use super::claims::{Claim, Verdict, compare};
use super::fmt::num;
use crate::ReportError;
use crate::document::Figure;
use crate::figures::{Series, TimeSeriesPlot, Window};
use design::Compensator;
use dualspin::states::{PHI, PSI, THETA};
use dualspin::timevarying::{PaperTimeVarying, PhysicalTimeVarying, ReferenceFrame};
use orbit::{AnomalyAtEpoch, Orbit};
use rayon::prelude::*;
use scenario::{InputSpec, LoopSpec, ModelId, Scenario};
use sim::closed_loop::{
    AttitudeModel, ClosedLoop, InitialState, Integrator, RunConfig, RunInfo, simulate,
};
use sim::input::ReferenceInput;
use sim::metrics::{AngleMetrics, AngleTracker, MetricsConfig, Pointing};

/// The paper's pointing budget, N–S and E–W, deg (its reference 5).
pub const POINTING_BUDGET_DEG: f64 = 0.047;

/// What the simulations produced.
#[derive(Debug, Clone, Default)]
pub struct SimulationResults {
    /// Figs 29–32, 34–37, 39–42.
    pub figures: Vec<Figure>,
    /// The claims of Sections 6 and 7 they measure.
    pub claims: Vec<Claim>,
    /// The integrators used, for the header.
    pub integrators: Vec<String>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct RunSpec {
    e: f64,
    i_deg: f64,
    long: bool,
    open_loop: bool,
}

#[derive(Debug, Clone)]
struct RunResult {
    spec: RunSpec,
    t_s: Vec<f64>,
    /// φ, θ, ψ in degrees.
    angles_deg: [Vec<f64>; 3],
    metrics: [AngleMetrics; 3],
    info: RunInfo,
}

impl RunResult {
    fn series(&self, angle: usize, name: String) -> Series {
        Series {
            name,
            x: self.t_s.clone(),
            y: self.angles_deg[angle].clone(),
        }
    }

    fn value_at(&self, angle: usize, t_s: f64) -> f64 {
        let k = self
            .t_s
            .partition_point(|t| *t < t_s)
            .min(self.t_s.len().saturating_sub(1));
        self.angles_deg[angle].get(k).copied().unwrap_or(f64::NAN)
    }

    /// The long-period range of an angle: the metrics' range after the transient when there is
    /// one, else (no decaying transient, e.g. the open loop) the whole run's range.
    fn long_range(&self, angle: usize) -> (f64, f64) {
        let m = &self.metrics[angle];
        if m.transient_end_s.is_some() {
            (m.long_period_min_deg, m.long_period_max_deg)
        } else {
            self.angles_deg[angle]
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                    (a.min(*v), b.max(*v))
                })
        }
    }

    /// Largest |difference| of an angle between two runs on the same grid.
    fn max_diff(&self, other: &RunResult, angle: usize) -> f64 {
        self.angles_deg[angle]
            .iter()
            .zip(&other.angles_deg[angle])
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    }
}

fn reference_input(sc: &Scenario) -> ReferenceInput {
    match sc.simulation.input {
        InputSpec::None => ReferenceInput::None,
        InputSpec::Impulse { area_v_s } => ReferenceInput::Impulse { area_v_s },
        InputSpec::Step { amplitude_v } => ReferenceInput::Step { amplitude_v },
        InputSpec::Doublet {
            amplitude_v,
            width_s,
        } => ReferenceInput::Doublet {
            amplitude_v,
            width_s,
        },
    }
}

struct Settings {
    short_s: f64,
    short_dt_s: f64,
    long_s: f64,
    long_dt_s: f64,
}

fn settings(sc: &Scenario, o: &ReportOptions) -> Settings {
    if o.quick {
        Settings {
            short_s: 100.0,
            short_dt_s: 0.05,
            long_s: sc.orbit.period_s,
            long_dt_s: 5.0,
        }
    } else {
        Settings {
            short_s: 500.0,
            short_dt_s: 0.05,
            long_s: 10.0 * sc.orbit.period_s,
            long_dt_s: 2.0,
        }
    }
}

fn run(
    sc: &Scenario,
    name: &str,
    spec: &LoopSpec,
    rs: RunSpec,
    st: &Settings,
) -> Result<RunResult, ReportError> {
    let what = format!("{name} run e = {}, i = {}°", rs.e, rs.i_deg);
    let o = &sc.orbit;
    let orbit = Orbit::from_period(
        o.period_s,
        rs.e,
        rs.i_deg.to_radians(),
        o.raan_deg.to_radians(),
        o.argp_deg.to_radians(),
        AnomalyAtEpoch::Mean(o.mean_anomaly_deg.to_radians()),
    )
    .map_err(|source| ReportError::Orbit {
        what: what.clone(),
        source,
    })?;
    let n0 = orbit.mean_motion_rad_s();
    let mu = orbit.mu_km3_s2();
    let elements = sc.spacecraft.paper_elements;
    let model_err = ReportError::model(what.clone());
    let model = match spec.model {
        ModelId::PaperEq2 => AttitudeModel::Paper(
            PaperTimeVarying::new(&elements.without_gravity_gradient(), n0, mu)
                .map_err(model_err)?,
        ),
        ModelId::PaperEq6 => {
            AttitudeModel::Paper(PaperTimeVarying::new(&elements, n0, mu).map_err(model_err)?)
        }
        ModelId::Physical => AttitudeModel::Physical(
            PhysicalTimeVarying::new(&sc.spacecraft.physical, ReferenceFrame::Equatorial)
                .map_err(model_err)?,
        ),
    };
    let compensator = if rs.open_loop {
        Compensator::gain_only(0.0).map_err(ReportError::design("open loop"))?
    } else {
        spec.compensator.clone()
    };
    let sim_err = |source| ReportError::Sim {
        what: what.clone(),
        source,
    };
    let cl =
        ClosedLoop::new(name, model, spec.sensed, compensator, spec.feedback).map_err(sim_err)?;
    let (duration_s, dt_s) = if rs.long {
        (st.long_s, st.long_dt_s)
    } else {
        (st.short_s, st.short_dt_s)
    };
    let cfg = RunConfig {
        duration_s,
        dt_s,
        input: if rs.long {
            ReferenceInput::None
        } else {
            reference_input(sc)
        },
        integrator: Integrator::Auto,
        initial: InitialState::Zero,
    };
    let mc = MetricsConfig::new(duration_s);
    let mut trackers = [
        AngleTracker::new(mc),
        AngleTracker::new(mc),
        AngleTracker::new(mc),
    ];
    let mut t_s = Vec::new();
    let mut angles_deg: [Vec<f64>; 3] = Default::default();
    let info = simulate(&cl, &orbit, &cfg, |s| {
        t_s.push(s.t_s);
        for (j, idx) in [PHI, THETA, PSI].into_iter().enumerate() {
            let v = s.z[idx].to_degrees();
            angles_deg[j].push(v);
            trackers[j].push(s.t_s, v);
        }
    })
    .map_err(sim_err)?;
    Ok(RunResult {
        spec: rs,
        t_s,
        angles_deg,
        metrics: trackers.map(|t| t.finish()),
        info,
    })
}

struct LoopFigures {
    name: &'static str,
    numbers: [u32; 4],
    angle: usize,
    symbol: &'static str,
}

const LOOPS: [LoopFigures; 3] = [
    LoopFigures {
        name: "longitudinal",
        numbers: [29, 30, 31, 32],
        angle: 1,
        symbol: "θ_S",
    },
    LoopFigures {
        name: "lateral",
        numbers: [34, 35, 36, 37],
        angle: 0,
        symbol: "φ_S",
    },
    LoopFigures {
        name: "directional",
        numbers: [39, 40, 41, 42],
        angle: 2,
        symbol: "ψ_S",
    },
];

fn run_specs() -> Vec<RunSpec> {
    let mut v = Vec::new();
    for long in [false, true] {
        for e in [0.0, 0.1, 0.2] {
            v.push(RunSpec {
                e,
                i_deg: 30.0,
                long,
                open_loop: false,
            });
        }
        v.push(RunSpec {
            e: 0.2,
            i_deg: 0.0,
            long,
            open_loop: false,
        });
        if !long {
            v.push(RunSpec {
                e: 0.2,
                i_deg: 15.0,
                long,
                open_loop: false,
            });
        }
    }
    v.push(RunSpec {
        e: 0.2,
        i_deg: 30.0,
        long: true,
        open_loop: true,
    });
    v
}

fn figure(number: u32, plot: &TimeSeriesPlot, note: String) -> Result<Figure, ReportError> {
    let paper = require_paper_figure(number)?;
    Ok(paper.drawn(note, plot.to_svg()?, "csv", plot.to_csv()))
}

/// The y window of a long-run figure: the long-period ranges of its runs with 25 % margins,
/// so the orbit-driven oscillation is visible under the start-up transient (which the window
/// cuts; its peak is in the note). `None` when a run diverged or the ranges are degenerate.
fn long_window(runs: &[&RunResult], angle: usize, t_end_s: f64) -> Option<Window> {
    if runs.iter().any(|r| r.metrics[angle].diverged) {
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

fn metrics_text(m: &AngleMetrics) -> String {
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

/// Every simulation figure and claim.
pub fn simulation_figures(
    sc: &Scenario,
    options: &ReportOptions,
) -> Result<SimulationResults, ReportError> {
    let st = settings(sc, options);
    let specs = run_specs();
    let jobs: Vec<(usize, RunSpec)> = (0..LOOPS.len())
        .flat_map(|l| specs.iter().map(move |s| (l, *s)))
        .collect();
    let results: Vec<Result<(usize, RunResult), ReportError>> = jobs
        .par_iter()
        .map(|(l, rs)| {
            let name = LOOPS[*l].name;
            let spec = sc
                .loops
                .get(name)
                .ok_or_else(|| ReportError::BadFigureData {
                    figure: name.into(),
                    problem: "the scenario has no such loop".into(),
                })?;
            run(sc, name, spec, *rs, &st).map(|r| (*l, r))
        })
        .collect();
    let mut by_loop: [Vec<RunResult>; 3] = Default::default();
    for r in results {
        let (l, r) = r?;
        by_loop[l].push(r);
    }
    let mut out = SimulationResults::default();
    let mut methods = std::collections::BTreeSet::new();
    for (lf, runs) in LOOPS.iter().zip(&by_loop) {
        for r in runs {
            let i = &r.info.integrator;
            methods.insert(format!(
                "{}{}{}",
                i.method,
                i.rtol.map_or(String::new(), |t| format!(
                    " rtol {t:e} atol {:e}",
                    i.atol.unwrap_or(0.0)
                )),
                i.step_s.map_or(String::new(), |h| format!(" step {h} s"))
            ));
        }
        loop_figures(sc, lf, runs, &st, &mut out)?;
    }
    out.integrators.push(format!(
        "orbit simulations (sim::closed_loop, automatic choice): {} — short runs {} s at {} s output, long runs {} s at {} s output",
        methods.into_iter().collect::<Vec<_>>().join(", "),
        st.short_s,
        st.short_dt_s,
        st.long_s,
        st.long_dt_s
    ));
    Ok(out)
}

fn find(
    runs: &[RunResult],
    e: f64,
    i_deg: f64,
    long: bool,
    open_loop: bool,
) -> Result<&RunResult, ReportError> {
    runs.iter()
        .find(|r| {
            r.spec
                == RunSpec {
                    e,
                    i_deg,
                    long,
                    open_loop,
                }
        })
        .ok_or_else(|| ReportError::BadFigureData {
            figure: format!("run e = {e}, i = {i_deg}"),
            problem: "missing".into(),
        })
}

fn loop_figures(
    sc: &Scenario,
    lf: &LoopFigures,
    runs: &[RunResult],
    st: &Settings,
    out: &mut SimulationResults,
) -> Result<(), ReportError> {
    let a = lf.angle;
    let y_label = format!("{} (deg)", lf.symbol);
    let model = sc.loops.get(lf.name).map_or("?", |l| l.model.name());
    let input = super::responses::input_text(sc.simulation.input);
    // Fig a: eccentricity at i = 30°, short.
    let short_e: Vec<&RunResult> = [0.0, 0.1, 0.2]
        .iter()
        .map(|e| find(runs, *e, 30.0, false, false))
        .collect::<Result<_, _>>()?;
    let plot = TimeSeriesPlot {
        title: format!(
            "Fig. {}: {}, eccentricity at i = 30°, {} s",
            lf.numbers[0], lf.symbol, st.short_s
        ),
        x_label: "t (s)".into(),
        y_label: y_label.clone(),
        series: short_e
            .iter()
            .map(|r| r.series(a, format!("e = {}", r.spec.e)))
            .collect(),
        window: None,
    };
    let m = &short_e[2].metrics[a];
    out.figures.push(figure(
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
        .map(|e| find(runs, *e, 30.0, true, false))
        .collect::<Result<_, _>>()?;
    let plot = TimeSeriesPlot {
        title: format!(
            "Fig. {}: {}, orbital drift δn, i = 30°, {:.0} s",
            lf.numbers[1], lf.symbol, st.long_s
        ),
        x_label: "t (s)".into(),
        y_label: y_label.clone(),
        series: long_e
            .iter()
            .map(|r| r.series(a, format!("e = {}", r.spec.e)))
            .collect(),
        window: long_window(&long_e, a, st.long_s),
    };
    let ml = &long_e[2].metrics[a];
    out.figures.push(figure(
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
        .map(|i| find(runs, 0.2, *i, false, false))
        .collect::<Result<_, _>>()?;
    let di_short = short_i[2].max_diff(short_i[0], a);
    let plot = TimeSeriesPlot {
        title: format!(
            "Fig. {}: {}, inclination at e = 0.2, {} s",
            lf.numbers[2], lf.symbol, st.short_s
        ),
        x_label: "t (s)".into(),
        y_label: y_label.clone(),
        series: short_i
            .iter()
            .map(|r| r.series(a, format!("i = {}°", r.spec.i_deg)))
            .collect(),
        window: None,
    };
    out.figures.push(figure(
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
        .map(|i| find(runs, 0.2, *i, true, false))
        .collect::<Result<_, _>>()?;
    let di_long = long_i[1].max_diff(long_i[0], a);
    let plot = TimeSeriesPlot {
        title: format!(
            "Fig. {}: {}, inclination at e = 0.2, {:.0} s",
            lf.numbers[3], lf.symbol, st.long_s
        ),
        x_label: "t (s)".into(),
        y_label: y_label.clone(),
        series: long_i
            .iter()
            .map(|r| r.series(a, format!("i = {}°", r.spec.i_deg)))
            .collect(),
        window: long_window(&long_i, a, st.long_s),
    };
    out.figures.push(figure(
        lf.numbers[3],
        &plot,
        format!(
            "Drift input only, e = 0.2. Largest difference between i = 30° and i = 0°: {} deg. i = 30°: {}.",
            num(di_long),
            metrics_text(&long_i[1].metrics[a])
        ),
    )?);
    let open = find(runs, 0.2, 30.0, true, true)?;
    claims(
        lf, short_e[0], short_e[2], long_e[2], open, di_short, di_long, out,
    );
    Ok(())
}

fn range_text(r: &RunResult, angle: usize) -> String {
    let m = &r.metrics[angle];
    if m.diverged {
        format!("diverged (|angle| reached {} deg)", num(m.max_abs_deg))
    } else {
        let (lo, hi) = r.long_range(angle);
        format!("[{}, {}] deg", num(lo), num(hi))
    }
}

fn range_verdict(paper: (f64, f64), r: &RunResult, angle: usize, why_div: &str) -> Verdict {
    if r.metrics[angle].diverged {
        return Verdict::Contradicted(why_div.to_string());
    }
    let (lo, hi) = r.long_range(angle);
    match compare(paper.1 - paper.0, hi - lo, "deg peak to peak") {
        // A range mirrored about zero (the paper's larger excursion on the other side) points
        // to an opposite sign convention of the angle or of δn.
        Verdict::Differs(w) if (paper.0 + paper.1) * (lo + hi) < 0.0 => {
            Verdict::Differs(format!("{w}; our range is mirrored about zero"))
        }
        Verdict::Reproduced if (paper.0 + paper.1) * (lo + hi) < 0.0 => Verdict::Differs(
            "same peak to peak within 10 %, but mirrored about zero (opposite sign convention)"
                .into(),
        ),
        v => v,
    }
}

#[allow(clippy::too_many_arguments)]
fn claims(
    lf: &LoopFigures,
    short_e0: &RunResult,
    short_e2: &RunResult,
    long_e2: &RunResult,
    open: &RunResult,
    di_short: f64,
    di_long: f64,
    out: &mut SimulationResults,
) {
    let a = lf.angle;
    let m = &short_e2.metrics[a];
    let om = &open.metrics[a];
    let how_short = "closed-loop simulation, e = 0.2, i = 30°, the scenario's reference input; envelope 2 % damping time of the angle (sim::metrics)";
    let how_long = "10-orbit closed-loop simulation, e = 0.2, i = 30°, no reference input; range after the transient (sim::metrics)";
    let lp_why = "the loop leaves a slow real pole in the right half-plane (Part 2), so the orbit-driven response grows without bound";
    let pointing = Pointing::from_metrics(&long_e2.metrics[0], &long_e2.metrics[1]);
    match lf.name {
        "longitudinal" => {
            out.claims.push(Claim {
                section: "6.1.1".into(),
                claim: "θ_S oscillation damps with a damping time of about 60 s".into(),
                paper_value: "±60 s".into(),
                measured: m
                    .damping_time_2pct_s
                    .map_or("not damped in the run".into(), |t| format!("{t:.1} s")),
                how: how_short.into(),
                verdict: m.damping_time_2pct_s.map_or(
                    Verdict::Contradicted(
                        "the envelope does not fall to 2 % within the run".into(),
                    ),
                    |t| compare(60.0, t, "s"),
                ),
            });
            out.claims.push(Claim {
                section: "6.1.1".into(),
                claim: "The deviation −1.5° becomes a damped oscillation of 0.01° within 30 s"
                    .into(),
                paper_value: "0.01/1.5 = 0.0067 of the peak at 30 s".into(),
                measured: format!(
                    "|θ(30 s)| / |peak| = {} (peak {} deg for the {} input)",
                    num(short_e2.value_at(a, 30.0).abs() / m.peak_deg.abs().max(f64::MIN_POSITIVE)),
                    num(m.peak_deg),
                    "scenario's"
                ),
                how: how_short.into(),
                verdict: compare(
                    0.01 / 1.5,
                    short_e2.value_at(a, 30.0).abs() / m.peak_deg.abs().max(f64::MIN_POSITIVE),
                    "",
                ),
            });
            out.claims.push(Claim {
                section: "6.1.1".into(),
                claim: "Over 10 orbits the long-period θ_S oscillation stays between −2e-6 and +6e-6 deg".into(),
                paper_value: "[−2e-6, 6e-6] deg".into(),
                measured: range_text(long_e2, a),
                how: how_long.into(),
                verdict: range_verdict((-2e-6, 6e-6), long_e2, a, lp_why),
            });
            out.claims.push(Claim {
                section: "6.1.2; 7".into(),
                claim: "Inclination has a 1e-12 deg effect on θ_S in 500 s and none over 10 orbits".into(),
                paper_value: "1e-12 deg; 0".into(),
                measured: format!("largest θ difference i = 30° vs 0°: {} deg (short), {} deg (long)", num(di_short), num(di_long)),
                how: "the same runs at i = 0° and 30°, e = 0.2".into(),
                verdict: if di_short == 0.0 && di_long == 0.0 {
                    Verdict::Differs("exactly zero: in the LVLH paper-fidelity model inclination does not enter, so the paper's 1e-12 deg is numerical noise".into())
                } else {
                    Verdict::Reproduced
                },
            });
            out.claims.push(Claim {
                section: "7".into(),
                claim: "In the elliptic orbit θ_S-feedback reduces the θ_S oscillation from −20°…+90° to 0°".into(),
                paper_value: "[−20, 90] deg open loop".into(),
                measured: format!("open loop {}; closed loop {}", range_text(open, a), range_text(long_e2, a)),
                how: "10-orbit runs with C = 0 and with the design, e = 0.2, i = 30°, no reference input".into(),
                verdict: if om.diverged {
                    Verdict::Differs("the open loop is unbounded in our run, not −20°…+90°".into())
                } else {
                    let (lo, hi) = open.long_range(a);
                    compare(110.0, hi - lo, "deg open-loop peak to peak")
                },
            });
        }
        "lateral" => {
            out.claims.push(Claim {
                section: "6.2.1".into(),
                claim: "φ_S damps with a damping time of 25 s".into(),
                paper_value: "25 s".into(),
                measured: m
                    .damping_time_2pct_s
                    .map_or("not damped in the run".into(), |t| format!("{t:.1} s")),
                how: how_short.into(),
                verdict: m.damping_time_2pct_s.map_or(
                    Verdict::Contradicted(
                        "the envelope does not fall to 2 % within the run".into(),
                    ),
                    |t| compare(25.0, t, "s"),
                ),
            });
            out.claims.push(Claim {
                section: "6.2.1; 7".into(),
                claim: "The long-period φ_S oscillation is reduced from −4e-3…+6e-3 deg (open loop) to −1.5e-3…+1.5e-3 deg".into(),
                paper_value: "open [−4e-3, 6e-3], closed [−1.5e-3, 1.5e-3] deg".into(),
                measured: format!("open loop {}; closed loop {}", range_text(open, a), range_text(long_e2, a)),
                how: how_long.into(),
                verdict: range_verdict((-1.5e-3, 1.5e-3), long_e2, a, lp_why),
            });
            out.claims.push(Claim {
                section: "6.2.2; 7".into(),
                claim: "Inclination 0°→30° amplifies φ_S by 1.5e-8 deg in 500 s and the long-period mode by ±2e-8 deg".into(),
                paper_value: "1.5e-8 deg; 2e-8 deg".into(),
                measured: format!("largest φ difference i = 30° vs 0°: {} deg (short), {} deg (long)", num(di_short), num(di_long)),
                how: "the same runs at i = 0° and 30°, e = 0.2".into(),
                verdict: if di_short == 0.0 && di_long == 0.0 {
                    Verdict::Contradicted("inclination has no effect at all in the LVLH paper-fidelity model (physics.md §4.9); an effect needs the equatorially referenced consistent model".into())
                } else {
                    compare(1.5e-8, di_short, "deg")
                },
            });
        }
        _ => {
            let dev = short_e2.value_at(a, 500.0) - short_e0.value_at(a, 500.0);
            out.claims.push(Claim {
                section: "6.3.1".into(),
                claim: "Eccentricity deviates ψ_S by +4e-7 deg at 500 s".into(),
                paper_value: "+4e-7 deg".into(),
                measured: if short_e2.t_s.last().copied().unwrap_or(0.0) >= 500.0 {
                    format!("ψ(e = 0.2) − ψ(e = 0) at 500 s: {} deg", num(dev))
                } else {
                    "run shorter than 500 s (quick report)".into()
                },
                how: "short runs at e = 0 and 0.2, i = 30°".into(),
                verdict: if short_e2.t_s.last().copied().unwrap_or(0.0) >= 500.0 {
                    compare(4e-7, dev, "deg")
                } else {
                    Verdict::NotMeasured("needs the full (500 s) run".into())
                },
            });
            out.claims.push(Claim {
                section: "6.3.1; 7".into(),
                claim: "The long-period ψ_S oscillation stays within −5.5e-3…+1.6e-3 deg (Section 7: −6e-3…+2e-3 deg)".into(),
                paper_value: "[−5.5e-3, 1.6e-3] deg".into(),
                measured: range_text(long_e2, a),
                how: how_long.into(),
                verdict: range_verdict((-5.5e-3, 1.6e-3), long_e2, a, lp_why),
            });
            out.claims.push(Claim {
                section: "6.3.2; 7".into(),
                claim: "Inclination 0°→30° amplifies ψ_S by 1.5e-10 deg in 500 s; long-period mode −0.75e-5…+0.5e-5 deg".into(),
                paper_value: "1.5e-10 deg".into(),
                measured: format!("largest ψ difference i = 30° vs 0°: {} deg (short), {} deg (long)", num(di_short), num(di_long)),
                how: "the same runs at i = 0° and 30°, e = 0.2".into(),
                verdict: if di_short == 0.0 && di_long == 0.0 {
                    Verdict::Contradicted("inclination has no effect at all in the LVLH paper-fidelity model (physics.md §4.9)".into())
                } else {
                    compare(1.5e-10, di_short, "deg")
                },
            });
            out.claims.push(Claim {
                section: "6.3.1; 7".into(),
                claim: "The ψ_S deviation stays under the Palapa B2R pointing budget, N–S 0.047° and E–W 0.047°".into(),
                paper_value: "0.047°".into(),
                measured: format!(
                    "yaw is rotation about the boresight, not a pointing error; with the directional loop, N–S (roll) max |φ| = {} deg, E–W (pitch) max |θ| = {} deg over 10 orbits",
                    num(pointing.ns_max_abs_deg),
                    num(pointing.ew_max_abs_deg)
                ),
                how: "roll → N–S and pitch → E–W pointing errors of the 10-orbit run of this loop (sim::metrics::Pointing)".into(),
                verdict: Verdict::Contradicted(format!(
                    "ψ is the wrong quantity for the budget; the budget is {} by roll and pitch in this run",
                    if pointing.within_budget { "met" } else { "exceeded" }
                )),
            });
        }
    }
}
