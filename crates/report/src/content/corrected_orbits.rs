//! Part 3's orbit check laid out: the re-tuned loops flown in the paper's evaluation orbit
//! (computed by [`audit::flights`]: e = 0.2, i = 30°, spin axis parallel to the pole, on the
//! consistent linear time-varying and the nonlinear model, from the closed loop's
//! equilibrium, no reference input).
//!
//! The pointing errors are roll (N–S) and pitch (E–W) against the paper's 0.047° budget; yaw is
//! rotation about the boresight and not a pointing error (docs/physics.md §4.11).

use super::fmt::{duration, num};
use super::simulation::POINTING_BUDGET_DEG;
use super::summary::budget_text;
use crate::ReportError;
use crate::document::{DataFile, Figure, Section, Table};
use crate::figures::{Series, TimeSeriesPlot, YScale};
use audit::flights::{EVALUATION_E as E, EVALUATION_I_DEG as I_DEG, Flight, Flights};
use sim::closed_loop::RunInfo;
use sim::metrics::{AngleMetrics, Pointing};

/// The linear simulator's method and tolerances, as the header lists them.
fn linear_method(info: &RunInfo) -> String {
    let i = &info.integrator;
    format!(
        "{}{}",
        i.method,
        i.rtol.map_or(String::new(), |r| format!(
            " rtol {r:e} atol {:e}",
            i.atol.unwrap_or(0.0)
        ))
    )
}

fn after(m: &AngleMetrics) -> f64 {
    m.long_period_min_deg.abs().max(m.long_period_max_deg.abs())
}

/// Appends the flights of the tuned loops to the corrected-design section; returns the
/// integrators used, for the header.
pub fn orbit_blocks(fl: &Flights, s: &mut Section) -> Result<Vec<String>, ReportError> {
    let (duration_s, dt_s) = (fl.duration_s, fl.dt_s);
    let flights: &[Flight] = &fl.flights;
    s.paragraph(format!(
        "The re-tuned loops flown for {} s in the paper's evaluation orbit (e = {E}, i = {I_DEG}°, spin axis parallel to the pole) with no reference input, on the consistent linear time-varying model and on the nonlinear model, both starting from the closed loop's equilibrium. Pointing errors: roll → N–S, pitch → E–W, budget {POINTING_BUDGET_DEG}°.",
        num(duration_s)
    ));
    let mut rows = Vec::new();
    for f in flights {
        for (model, m, trends) in [
            ("linear time-varying", &f.linear, f.linear_trends()),
            ("nonlinear", &f.nonlinear, f.trends()),
        ] {
            let p = Pointing::from_metrics(&m[0], &m[1]);
            rows.push(vec![
                f.name.clone(),
                model.into(),
                num(m[0].max_abs_deg),
                num(after(&m[0])),
                num(m[1].max_abs_deg),
                num(after(&m[1])),
                num(m[2].max_abs_deg),
                if m.iter().any(|x| x.diverged) {
                    "yes"
                } else {
                    "no"
                }
                .into(),
                format!(
                    "roll: {}; pitch: {}",
                    budget_text(p.ns_after_transient_max_abs_deg, &trends[0], p.budget_deg),
                    budget_text(p.ew_after_transient_max_abs_deg, &trends[1], p.budget_deg)
                ),
            ]);
        }
    }
    s.table(Table {
        id: "corrected-orbit".into(),
        caption: format!("Re-tuned loops in the e = {E}, i = {I_DEG}° orbit: attitude excursions (deg) and the pointing budget"),
        header: [
            "loop",
            "model",
            "max |φ| (N–S)",
            "|φ| after transient",
            "max |θ| (E–W)",
            "|θ| after transient",
            "max |ψ| (not pointing)",
            "diverged",
            "budget 0.047° after the transient (envelope trend)",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    });
    let within: Vec<&str> = flights
        .iter()
        .filter(|f| f.nonlinear_within_budget())
        .map(|f| f.name.as_str())
        .collect();
    // Within the budget over the run, but with an envelope that grows steadily: not "within".
    let growing: Vec<String> = flights
        .iter()
        .filter(|f| f.nonlinear_within_budget())
        .flat_map(|f| {
            let t = f.trends();
            [("roll", t[0]), ("pitch", t[1])]
                .into_iter()
                .filter(|(_, tr)| tr.growing)
                .map(|(angle, tr)| {
                    format!(
                        "the {} loop's {angle} grows steadily and reaches the budget after about {} if the trend holds",
                        f.name,
                        tr.leaves_budget_at_s.map_or("-".into(), duration)
                    )
                })
                .collect::<Vec<_>>()
        })
        .collect();
    s.paragraph(format!(
        "On the nonlinear model {} of the {} re-tuned loops keep roll and pitch within the budget over the run after the transient{}{}. Each loop senses one state through the single actuator δe: the modes it cannot see or reach (the pitch angle driven by the orbital drift δn for the p- and r-loops, the undamped orbital roll–yaw mode for the θ-loop) are left to the orbit. A design that holds the whole attitude needs the three measurements combined into one δe — and the paper's three loops combined are unstable (Part 2) — so the corrected design here is per loop, like the paper's, and this table says where that is not enough.",
        within.len(),
        flights.len(),
        if within.is_empty() {
            String::new()
        } else {
            format!(" ({})", within.join(", "))
        },
        if growing.is_empty() {
            String::new()
        } else {
            format!(", but {}", growing.join("; "))
        }
    ));
    for (n, f) in flights.iter().enumerate() {
        let mut series = Vec::new();
        for (j, sym) in ["φ_S", "θ_S"].iter().enumerate() {
            series.push(Series {
                name: format!("{sym} linear"),
                x: f.t_s.clone(),
                y: f.linear_deg[j].clone(),
            });
            let len = f.nonlinear_deg[j].len().min(f.t_s.len());
            series.push(Series {
                name: format!("{sym} nonlinear"),
                x: f.t_s[..len].to_vec(),
                y: f.nonlinear_deg[j][..len].to_vec(),
            });
        }
        let plot = TimeSeriesPlot {
            title: format!(
                "Tuned {} loop, e = {E}, i = {I_DEG}°: roll and pitch",
                f.name
            ),
            x_label: "t (s)".into(),
            y_label: "angle (deg)".into(),
            series,
            window: None,
            y_scale: YScale::Linear,
            y_marks: Vec::new(),
        };
        let id = format!("corrected-orbit-{}", f.name);
        s.figure(Figure {
            id: id.clone(),
            label: format!("Figure C{}", n + 2),
            caption: format!(
                "The re-tuned {} loop in the paper's evaluation orbit: roll (N–S) and pitch (E–W) on the linear time-varying and the nonlinear model.",
                f.name
            ),
            note: format!(
                "Largest nutation angle of the nonlinear run {} deg. Linear vs nonlinear largest |φ| {} / {} deg, largest |θ| {} / {} deg.",
                num(f.nonlinear_nutation_max_deg),
                num(f.linear[0].max_abs_deg),
                num(f.nonlinear[0].max_abs_deg),
                num(f.linear[1].max_abs_deg),
                num(f.nonlinear[1].max_abs_deg)
            ),
            svg: plot.to_svg()?,
            data: vec![DataFile { name: format!("{id}.csv"), contents: plot.to_csv() }],
        });
    }
    let mut methods: Vec<String> = flights
        .iter()
        .map(|f| linear_method(&f.linear_info))
        .collect();
    methods.sort();
    methods.dedup();
    Ok(vec![format!(
        "corrected-design orbit runs: linear time-varying {}, nonlinear DOP853 rtol 1e-12 atol 1e-14 (sim::nonlinear default); {} s at {} s output",
        methods.join(", "),
        num(duration_s),
        dt_s
    )])
}
