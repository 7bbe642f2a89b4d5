//! The Monte Carlo section: a merged campaign's summary (pass rate and its Wilson interval,
//! rejections, worst cases, rank correlations) as tables, histograms of the metrics and scatter
//! plots of each pointing metric against its most strongly rank-correlated parameter. Data in:
//! the merged table and its [`Summary`] (`montecarlo::merge`); nothing is computed here but the
//! layout (and the histograms' bin counts).

use crate::ReportError;
use crate::document::{DataFile, Document, Figure, LinkedItem, Section, Table};
use crate::figures::{Histogram, ScatterPlot};
use montecarlo::merge::CORRELATED_METRICS;
use montecarlo::table::{METRIC_COLUMNS, Table as CaseTable, metric};
use montecarlo::{CampaignSpec, Status, Summary};

/// Bins of each histogram: √n rounded, between 5 and 40.
fn bins(n: usize) -> usize {
    ((n as f64).sqrt().round() as usize).clamp(5, 40)
}

fn label(metric: &str) -> &'static str {
    match metric {
        "ns_deg" => "N-S pointing after the transient, deg",
        "ew_deg" => "E-W pointing after the transient, deg",
        "nutation_damping_time_s" => "nutation damping time (1/e), s",
        "nutation_angle_max_deg" => "largest nutation angle, deg",
        "peak_voltage_v" => "peak voltage |δe|, V",
        _ => "thruster impulse, N s",
    }
}

/// What the campaign flew, read from its fingerprint.
fn flown(table: &CaseTable) -> String {
    let v: serde_json::Value = serde_json::from_str(&table.fingerprint).unwrap_or_default();
    match serde_json::from_value::<CampaignSpec>(v["campaign"].clone()) {
        Ok(sp) => match sp.system {
            Some(t) => format!(
                "Each case flies the complete attitude stability system (despin controller \
                 designed on the nominal vehicle, thrusters with ANC and spin-axis control) on the \
                 nonlinear model in the {} orbit, fault {}, for {} orbits; seed {}.",
                t.orbit, t.fault, sp.orbits, sp.seed
            ),
            None => format!(
                "Each case flies the {} loop ({} design) on the nonlinear model for {} orbits; \
                 seed {}.",
                sp.loop_id, sp.design, sp.orbits, sp.seed
            ),
        },
        Err(_) => String::new(),
    }
}

fn pct(x: f64) -> String {
    format!("{:.2} %", 100.0 * x)
}

/// The report summary's point for the campaign (linked to its section).
pub fn summary_item(table: &CaseTable, s: &Summary) -> LinkedItem {
    let rate = match (s.pass_rate, s.pass_rate_95) {
        (Some(p), Some((lo, hi))) => format!(
            "{}/{} cases run hold the 0.047° pointing budget after the transient, {} (95 % Wilson interval {} to {})",
            s.passed,
            s.run,
            pct(p),
            pct(lo),
            pct(hi)
        ),
        _ => "no case was run".into(),
    };
    let worst = s.worst.first().map_or(String::new(), |w| {
        format!(
            "; worst case k = {} (N-S {:.3e}°, E-W {:.3e}°{})",
            w.k,
            w.ns_deg,
            w.ew_deg,
            if w.diverged { ", diverged" } else { "" }
        )
    });
    LinkedItem {
        lead: "Monte Carlo:".into(),
        text: format!(
            "{} {rate}; {} of {} draws rejected as unphysical{worst}.",
            flown(table),
            s.rejected,
            s.cases
        ),
        target: "montecarlo".into(),
        link_text: "Monte Carlo section".into(),
    }
}

/// The section of the campaign `table` with summary `s`.
pub fn section(table: &CaseTable, s: &Summary) -> Result<Section, ReportError> {
    let mut sec = Section::new(2, "montecarlo", "Dispersion Monte Carlo");
    let rate = match (s.pass_rate, s.pass_rate_95) {
        (Some(p), Some((lo, hi))) => format!(
            "{}/{} run cases within the 0.047° pointing budget after the transient: {} (95 % Wilson interval {} to {}).",
            s.passed,
            s.run,
            pct(p),
            pct(lo),
            pct(hi)
        ),
        _ => "No case was run.".to_string(),
    };
    sec.paragraph(format!(
        "{} {} cases drawn: {} rejected as unphysical (never run), {} run, {} failed, {} diverged. {rate}",
        flown(table),
        s.cases,
        s.rejected,
        s.run,
        s.failed,
        s.diverged
    ));
    sec.table(Table {
        id: "montecarlo-rejections".into(),
        caption: "Rejected draws by the check they failed".into(),
        header: vec!["check".into(), "cases".into()],
        rows: s
            .rejections
            .iter()
            .map(|(r, n)| vec![r.clone(), n.to_string()])
            .collect(),
    });
    sec.table(Table {
        id: "montecarlo-worst".into(),
        caption: "Worst cases (diverged first, then by the larger pointing error)".into(),
        header: ["k", "status", "N-S deg", "E-W deg", "diverged"]
            .map(String::from)
            .to_vec(),
        rows: s
            .worst
            .iter()
            .map(|w| {
                vec![
                    w.k.to_string(),
                    w.status.to_string(),
                    format!("{:.5e}", w.ns_deg),
                    format!("{:.5e}", w.ew_deg),
                    w.diverged.to_string(),
                ]
            })
            .collect(),
    });
    let mut header = vec!["metric".to_string()];
    header.extend(table.parameters.iter().cloned());
    sec.table(Table {
        id: "montecarlo-spearman".into(),
        caption: "Spearman rank correlation of each metric with each dispersed parameter (cases run to the end)".into(),
        header,
        rows: CORRELATED_METRICS
            .iter()
            .map(|m| {
                let mut row = vec![m.to_string()];
                row.extend(
                    s.correlations
                        .iter()
                        .filter(|c| c.metric == *m)
                        .map(|c| c.rho.map_or("-".into(), |r| format!("{r:+.3}"))),
                );
                row
            })
            .collect(),
    });
    let ok: Vec<_> = table
        .rows
        .iter()
        .filter(|r| r.status == Status::Ok)
        .collect();
    // The thruster impulse only where thrusters fired (the attitude system's campaigns).
    let fired = ok.iter().any(|r| r.metrics.thruster_impulse_n_s > 0.0);
    for m in CORRELATED_METRICS
        .into_iter()
        .filter(|m| fired || *m != "thruster_impulse_n_s")
    {
        let col = METRIC_COLUMNS
            .iter()
            .position(|c| *c == m)
            .expect("a metric column");
        let values: Vec<f64> = ok.iter().map(|r| metric(&r.metrics, col)).collect();
        let h = Histogram {
            title: format!(
                "{} ({} cases)",
                label(m),
                values.iter().filter(|v| v.is_finite()).count()
            ),
            x_label: label(m).into(),
            values,
            bins: bins(ok.len()),
        };
        let csv = h.counts().map_or(String::new(), |(c, e)| {
            let mut t = String::from("bin_lo,bin_hi,cases\n");
            for (i, n) in c.iter().enumerate() {
                t.push_str(&format!("{},{},{n}\n", e[i], e[i + 1]));
            }
            t
        });
        sec.figure(Figure {
            id: format!("montecarlo-hist-{m}"),
            label: format!("Histogram of {m}"),
            caption: format!(
                "Distribution of {} over the cases run to the end.",
                label(m)
            ),
            note: String::new(),
            svg: h.to_svg()?,
            data: vec![DataFile {
                name: format!("montecarlo-hist-{m}.csv"),
                contents: csv,
            }],
        });
    }
    for m in ["ns_deg", "ew_deg"] {
        let best = s
            .correlations
            .iter()
            .filter(|c| c.metric == m && c.rho.is_some())
            .max_by(|a, b| a.rho.unwrap().abs().total_cmp(&b.rho.unwrap().abs()));
        let Some(best) = best else { continue };
        let j = table
            .parameters
            .iter()
            .position(|p| *p == best.parameter)
            .expect("a parameter");
        let col = METRIC_COLUMNS
            .iter()
            .position(|c| *c == m)
            .expect("a metric column");
        let points: Vec<[f64; 2]> = ok
            .iter()
            .map(|r| [r.values[j], metric(&r.metrics, col)])
            .collect();
        let csv = std::iter::once(format!("{},{m}\n", best.parameter))
            .chain(points.iter().map(|p| format!("{},{}\n", p[0], p[1])))
            .collect();
        sec.figure(Figure {
            id: format!("montecarlo-scatter-{m}"),
            label: format!("{m} against {}", best.parameter),
            caption: format!(
                "{} against {}, the parameter of largest |Spearman ρ| ({:+.3}).",
                label(m),
                best.parameter,
                best.rho.unwrap_or(f64::NAN)
            ),
            note: String::new(),
            svg: ScatterPlot {
                title: format!("{m} against {}", best.parameter),
                x_label: best.parameter.clone(),
                y_label: label(m).into(),
                points,
            }
            .to_svg()?,
            data: vec![DataFile {
                name: format!("montecarlo-scatter-{m}.csv"),
                contents: csv,
            }],
        });
    }
    Ok(sec)
}

/// A document of the campaign alone (`dualspin montecarlo merge DIR --report OUT`).
pub fn document(table: &CaseTable, s: &Summary) -> Result<Document, ReportError> {
    Ok(Document {
        title: "dualspin dispersion Monte Carlo".into(),
        header: vec![
            ("dualspin".into(), env!("CARGO_PKG_VERSION").into()),
            ("campaign".into(), table.fingerprint.clone()),
            (
                "scenario".into(),
                if table.scenario_file.is_empty() {
                    "embedded default".into()
                } else {
                    table.scenario_file.clone()
                },
            ),
        ],
        sections: vec![section(table, s)?],
    })
}
