//! Part 4's figures: the root loci of the joint despin design with the chosen gains'
//! closed-loop poles, and the flights of [`audit::system`] (pointing against the budget per
//! orbit, the nutation transient with DANDE and with ANC, the armature voltage).
//!
//! Loci: `1 + k·C0(s)·G(s) = 0` ([`audit::loci`]); both loops are negative feedback, so the
//! design sits at `k = K` and the half drawn is the one holding `K`.

use super::fmt::num;
use super::locus_view::{LocusView, locus_figure, marker};
use super::simulation::POINTING_BUDGET_DEG;
use crate::ReportError;
use crate::document::{DataFile, Figure};
use crate::figures::{Series, TimeSeriesPlot, Window, YScale};
use audit::loci::{StudiedLocus, half_of};
use audit::system::{SystemAudit, SystemFlight};
use scenario::{Fault, OrbitPreset};

/// The figure `label` with id `id` drawn from `svg`, its data a JSON or CSV file.
fn figure(
    id: &str,
    label: String,
    caption: String,
    note: String,
    svg: String,
    data: DataFile,
) -> Figure {
    Figure {
        id: id.into(),
        label,
        caption,
        note,
        svg,
        data: vec![data],
    }
}

/// The locus figure of one loop of the design, its design poles marked.
fn locus(
    id: &str,
    label: String,
    studied: &StudiedLocus,
    title: &str,
    symbol: &str,
    caption: String,
    window: Option<Window>,
) -> Result<Figure, ReportError> {
    let k = studied.design_k.ok_or_else(|| ReportError::BadFigureData {
        figure: title.into(),
        problem: "the locus carries no design gain".into(),
    })?;
    let point = studied.point(k)?;
    let view = LocusView {
        title: title.into(),
        sign: half_of(k),
        marked: vec![marker(format!("design {symbol} = {}", num(k)), point)],
        window,
    };
    let fig = locus_figure(&studied.locus, &view)?;
    let fast = point.fast_modes();
    let note = format!(
        "The half k {} 0 of the locus, the closed-loop poles at the design gain {symbol} = {} marked; its fast poles (|s| > {} rad/s): {} (smallest ζ {}).",
        if k < 0.0 { "<" } else { ">" },
        num(k),
        audit::loci::FAST_WN_RAD_S,
        super::fmt::poles(&fast.poles),
        super::fmt::zeta(Some(fast.smallest_zeta))
    );
    let data = serde_json::json!({
        "convention": "1 + k C0(s) G(s) = 0, G = y/δe; negative feedback sits at k = K",
        "design_k": k,
        "drawn": fig,
        "locus": studied.locus,
    });
    Ok(figure(
        id,
        label,
        caption,
        note,
        fig.to_svg()?,
        DataFile {
            name: format!("{id}.json"),
            contents: serde_json::to_string(&data).map_err(ReportError::serialize(id))?,
        },
    ))
}

/// The two loci: the pitch loop on the open plant, the DANDE loop with the pitch loop closed.
pub fn locus_figures(a: &SystemAudit, first: usize) -> Result<Vec<Figure>, ReportError> {
    let d = &a.design;
    // The pitch loop's own region (lead zero and pole, the pitch/rotor poles; the nutation pair
    // is a near pole–zero cancellation in θ/δe, off the view), and the nutation pair's.
    let pitch = Window::new(-1.1, 0.1, -0.5, 0.5);
    let nutation = Window::new(-2.5, 0.5, 2.0, 5.0);
    Ok(vec![
        locus(
            "system-locus-pitch",
            format!("Figure S{first}"),
            &a.pitch_locus,
            "Pitch loop on the open consistent plant (θ/δe)",
            "K_θ",
            format!(
                "Step 1 of the joint design: the root locus of the pitch lead (s + {})/(s + {}) on θ/δe of the consistent 7-state model, zoomed on the pitch modes.",
                num(d.pitch_zero_rad_s),
                num(d.pitch_pole_rad_s)
            ),
            pitch,
        )?,
        locus(
            "system-locus-dande",
            format!("Figure S{}", first + 1),
            &a.dande_locus,
            "DANDE loop with the pitch loop closed (r/δe)",
            "K_n",
            format!(
                "Step 2: the root locus of the DANDE band-pass s/(s² + 2·{}·{} s + {}²) on r/δe of the plant with the pitch loop closed, zoomed on the nutation pair.",
                num(d.spec.dande_filter_damping),
                num(d.nutation_rad_s),
                num(d.nutation_rad_s)
            ),
            nutation,
        )?,
    ])
}

fn samples<'a>(
    f: &'a SystemFlight,
    y: impl Fn(&sim::system::SystemSample) -> f64 + 'a,
) -> (Vec<f64>, Vec<f64>) {
    f.result.samples.iter().map(|s| (s.t_s, y(s))).unzip()
}

fn series(name: String, f: &SystemFlight, y: impl Fn(&sim::system::SystemSample) -> f64) -> Series {
    let (x, y) = samples(f, y);
    Series { name, x, y }
}

/// The window holding every sample of `series` and every mark of `y_marks`, 5 % of the y
/// extent spare above and below (the default window fits the data alone and would leave a
/// budget line outside).
fn window_with_marks(series: &[Series], y_marks: &[(f64, String)]) -> Option<Window> {
    let xs = series.iter().flat_map(|s| s.x.iter().copied());
    let (x0, x1) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    let ys = series
        .iter()
        .flat_map(|s| s.y.iter().copied())
        .chain(y_marks.iter().map(|m| m.0));
    let (y0, y1) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
        (a.min(y), b.max(y))
    });
    let pad = 0.05 * (y1 - y0);
    Window::new(x0, x1, y0 - pad, y1 + pad)
}

fn plot(
    title: String,
    y_label: &str,
    series: Vec<Series>,
    y_marks: Vec<(f64, String)>,
) -> TimeSeriesPlot {
    TimeSeriesPlot {
        title,
        x_label: "t (s)".into(),
        y_label: y_label.into(),
        window: window_with_marks(&series, &y_marks),
        series,
        y_scale: YScale::Linear,
        y_marks,
    }
}

/// The largest difference between the samples of `a` and `b` at the same times, over their
/// common length (the transients of two orbits start alike).
fn largest_difference(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// The largest difference of `y` between the transient flights of the orbits.
fn spread(a: &SystemAudit, y: impl Fn(&sim::system::SystemSample) -> f64) -> f64 {
    let v: Vec<Vec<f64>> = a
        .transients
        .iter()
        .map(|f| f.result.samples.iter().map(&y).collect())
        .collect();
    v.iter()
        .flat_map(|p| v.iter().map(move |q| largest_difference(p, q)))
        .fold(0.0, f64::max)
}

fn time_figure(
    id: &str,
    label: String,
    caption: String,
    note: String,
    p: &TimeSeriesPlot,
) -> Result<Figure, ReportError> {
    Ok(figure(
        id,
        label,
        caption,
        note,
        p.to_svg()?,
        DataFile {
            name: format!("{id}.csv"),
            contents: p.to_csv(),
        },
    ))
}

/// The pointing of each orbit's nominal flight (no fault): roll (N–S) and pitch (E–W) against
/// the budget.
pub fn pointing_figures(a: &SystemAudit, first: usize) -> Result<Vec<Figure>, ReportError> {
    let mut out = Vec::new();
    for (n, orbit) in OrbitPreset::ALL.iter().enumerate() {
        let Some(f) = a.flight(*orbit, Fault::None) else {
            continue;
        };
        let r = &f.result;
        let budget = POINTING_BUDGET_DEG;
        let p = plot(
            format!("Attitude system, {orbit} orbit: N–S and E–W pointing"),
            "angle (deg)",
            vec![
                series("φ (roll, N–S)".into(), f, |s| s.roll_deg),
                series("θ (pitch, E–W)".into(), f, |s| s.pitch_deg),
            ],
            vec![
                (budget, format!("+{budget}° budget")),
                (-budget, format!("−{budget}° budget")),
            ],
        );
        let id = format!("system-pointing-{orbit}");
        out.push(time_figure(
            &id,
            format!("Figure S{}", first + n),
            format!(
                "The attitude stability system in the {orbit} orbit (period {} s, perigee altitude {} km) on the nonlinear model, no fault: roll (N–S) and pitch (E–W) of the platform against the {budget}° budget.",
                num(r.period_s),
                num(r.perigee_altitude_km)
            ),
            format!(
                "{} s ({} orbits) at the RK4 step, drawn every {} s; maxima measured at every step: after the {} s transient N–S {}°, E–W {}°; nutation after it at most {}°; peak armature voltage {} V; thruster pulses: {}, precession manoeuvres: {}.",
                num(r.duration_s),
                num(r.orbits),
                num(sample_step(f)),
                num(r.pointing.transient_s),
                num(r.pointing.ns_after_transient_max_abs_deg),
                num(r.pointing.ew_after_transient_max_abs_deg),
                num(r.nutation.after_transient_max_deg),
                num(r.max_abs_voltage_v),
                r.thrusters.pulses,
                r.thrusters.manoeuvres
            ),
            &p,
        )?);
    }
    Ok(out)
}

/// The spacing of a flight's samples, s (0 for fewer than two).
fn sample_step(f: &SystemFlight) -> f64 {
    match f.result.samples.as_slice() {
        [a, b, ..] => b.t_s - a.t_s,
        _ => 0.0,
    }
}

/// The nutation transient: DANDE in each orbit, and ANC alone with DANDE failed at t = 0.
pub fn nutation_figure(a: &SystemAudit, label: String) -> Result<Figure, ReportError> {
    let mut s: Vec<Series> = a
        .transients
        .iter()
        .map(|f| series(format!("DANDE, {} orbit", f.orbit), f, |x| x.nutation_deg))
        .collect();
    let anc = &a.anc;
    let horizon = a
        .transients
        .iter()
        .filter_map(|f| f.result.samples.last().map(|x| x.t_s))
        .fold(0.0, f64::max);
    let mut anc_series = series("ANC (DANDE failed at 0 s), paper orbit".into(), anc, |x| {
        x.nutation_deg
    });
    let keep = anc_series.x.iter().take_while(|t| **t <= horizon).count();
    anc_series.x.truncate(keep);
    anc_series.y.truncate(keep);
    s.push(anc_series);
    let threshold = a.anc_scenario.system.anc.threshold_deg;
    let p = plot(
        "Nutation angle: DANDE, and ANC when DANDE has failed".into(),
        "nutation angle (deg)",
        s,
        vec![(threshold, format!("ANC threshold {threshold}°"))],
    );
    let r = &anc.result;
    let settling: Vec<String> = a
        .transients
        .iter()
        .map(|f| {
            format!(
                "{} {}",
                f.orbit,
                f.result
                    .nutation
                    .settling_2pct_s
                    .map_or("-".into(), |t| format!("{} s", num(t)))
            )
        })
        .collect();
    time_figure(
        "system-nutation",
        label,
        "The nutation angle |h_n|/|H| from the evaluation's initial nutation: damped by DANDE through the despin motor in each orbit, and by ANC's thruster pulses alone when DANDE has failed (paper orbit, no initial pointing error, so no precession manoeuvre does ANC's work).".into(),
        format!(
            "Sampled every {} s; the three orbits' DANDE curves differ by at most {}° and overlap. DANDE's 2 % time (from the nonlinear flight): {}. ANC pulses: {} ({} N·s) in {} s; nutation after {} s at most {}° (threshold {}°).",
            num(sample_step(anc)),
            num(spread(a, |x| x.nutation_deg)),
            settling.join(", "),
            r.thrusters.anc_pulses,
            num(r.thrusters.impulse_n_s),
            num(r.duration_s),
            num(r.pointing.transient_s),
            num(r.nutation.after_transient_max_deg),
            threshold
        ),
        &p,
    )
}

/// The armature voltage e0 + δe in the transient of each orbit, against the drive's limit.
pub fn voltage_figure(a: &SystemAudit, label: String, limit_v: f64) -> Result<Figure, ReportError> {
    let s: Vec<Series> = a
        .transients
        .iter()
        .map(|f| {
            let e0 = f.e0_v;
            series(format!("{} orbit", f.orbit), f, move |x| e0 + x.delta_e_v)
        })
        .collect();
    let p = plot(
        "Armature voltage e0 + δe while DANDE damps the nutation".into(),
        "armature voltage (V)",
        s,
        vec![
            (limit_v, format!("+{limit_v} V limit")),
            (-limit_v, format!("−{limit_v} V limit")),
        ],
    );
    let peaks: Vec<String> = a
        .transients
        .iter()
        .map(|f| {
            format!(
                "{} {} V (e0 = {} V, at the limit {} s)",
                f.orbit,
                num(f.result.max_abs_voltage_v),
                num(f.e0_v),
                num(f.result.saturated_s)
            )
        })
        .collect();
    time_figure(
        "system-voltage",
        label,
        "The despin motor's armature voltage e0 + δe (pitch lead plus DANDE, DANDE's share clipped symmetrically about e0) in the first seconds of each orbit's flight, against the drive's limit.".into(),
        format!(
            "Sampled every {} s; the three orbits' curves differ by at most {} V and overlap. Peak |e0 + δe|: {}.",
            num(a.transients.first().map_or(0.0, sample_step)),
            num(spread(a, |x| x.delta_e_v)),
            peaks.join("; ")
        ),
        &p,
    )
}
