//! The lateral (p-feedback) figures: Figs 17–21.

use super::{fast_modes, figure, fmt_k, fmt_s, frame, gain_marker, modes_text, zoom_figure};
use crate::ReportError;
use crate::content::locus_view::{LocusView, locus_figure, xy};
use crate::document::Figure;
use audit::loci::paper::LateralLoci;
use audit::loci::{StudiedLocus, half_of};
use lti::rlocus::GainSign;

pub(super) fn lateral(loci: &LateralLoci, figures: &mut Vec<Figure>) -> Result<(), ReportError> {
    let lat = &loci.lp;
    let studied = &loci.compensated;
    let kd = studied.design_k.unwrap_or_default();
    let name = lat.name().to_string();
    let pos_paper = loci.positive_half;
    let neg_paper = loci.negative_half;
    let l0 = &loci.uncompensated.locus;
    for (number, half, which) in [(17, pos_paper, "K_p > 0"), (18, neg_paper, "K_p < 0")] {
        let mut note = format!(
            "p/δe of {} with C0 = 1, the half of 1 + k·G = 0 where the paper's {which} sits (k {} 0).",
            lat.model(),
            if half == GainSign::Negative {
                "≤"
            } else {
                "≥"
            }
        );
        note += &divergence_note(&loci.uncompensated, half)?;
        let fig = locus_figure(
            l0,
            &LocusView {
                title: format!("Fig. {number}: p-feedback, uncompensated, {which}"),
                sign: half,
                marked: Vec::new(),
                window: None,
            },
        )?;
        figures.push(figure(number, &fig, l0, note, &name)?);
    }
    let locus = &studied.locus;
    let half = half_of(kd);
    let design = gain_marker(studied, format!("design k = {}", fmt_k(kd)), kd)?;
    let (fast, z) = fast_modes(studied, kd)?;
    let worst = studied.point(kd)?.rightmost();
    let note = format!(
        "Eq. 7/8 compensator (s+4.1)/((s+25.9)(s+2.63)) on p/δe of {}; design k = {} (the paper's 1.5e6 as positive feedback). Fast poles {} (smallest ζ {z:.4}); but the rightmost closed-loop pole is {}: the design leaves a slow real divergence.",
        lat.model(),
        fmt_k(kd),
        modes_text(&fast),
        fmt_s(worst)
    );
    let fig = locus_figure(
        locus,
        &LocusView {
            title: "Fig. 19: p-feedback, compensated, K_p > 0".into(),
            sign: half,
            marked: vec![design.clone()],
            window: None,
        },
    )?;
    figures.push(figure(19, &fig, locus, note, &name)?);
    // Fig. 20: critical gains of the drawn half (breakaways and jω crossings).
    let mut critical: Vec<(String, f64)> = locus
        .imaginary_axis_crossings
        .iter()
        .filter(|c| half.contains_gain(c.gain))
        .map(|c| {
            (
                format!("jω crossing ω = {:.3e}, k = {}", c.omega, fmt_k(c.gain)),
                c.gain,
            )
        })
        .chain(
            locus
                .breakaway_points
                .iter()
                .filter(|b| half.contains_gain(b.gain))
                .map(|b| {
                    (
                        format!("breakaway s = {}, k = {}", fmt_s(b.s), fmt_k(b.gain)),
                        b.gain,
                    )
                }),
        )
        .collect();
    critical.sort_by(|a, b| a.1.abs().total_cmp(&b.1.abs()));
    let list: Vec<String> = critical.iter().map(|c| c.0.clone()).collect();
    let mut marked = vec![design.clone()];
    for (label, k) in critical.iter().take(4) {
        marked.push(gain_marker(studied, label.clone(), *k)?);
    }
    let fig = locus_figure(
        locus,
        &LocusView {
            title: "Fig. 20: p-feedback, compensated, critical gains".into(),
            sign: half,
            marked,
            window: None,
        },
    )?;
    let note = format!(
        "Critical gains of the drawn half, by magnitude: {}. The four smallest are marked.",
        list.join("; ")
    );
    figures.push(figure(20, &fig, locus, note, &name)?);
    // Fig. 21: the jω crossing that bounds the gain, zoomed.
    let crossing = locus
        .imaginary_axis_crossings
        .iter()
        .filter(|c| half.contains_gain(c.gain) && c.gain.abs() > kd.abs())
        .min_by(|a, b| a.gain.abs().total_cmp(&b.gain.abs()));
    let (window, marked, note) = match crossing {
        Some(c) => {
            let mut pts = vec![[0.0, c.omega], [0.0, -c.omega], [0.0, 0.0]];
            pts.extend(
                locus
                    .breakaway_points
                    .iter()
                    .filter(|b| half.contains_gain(b.gain) && b.s.norm() < 4.0 * c.omega.max(1e-3))
                    .map(|b| xy(b.s)),
            );
            (
                frame(&pts, 2.0 * c.omega.max(1e-3)),
                vec![
                    design.clone(),
                    gain_marker(studied, format!("crossing k = {}", fmt_k(c.gain)), c.gain)?,
                ],
                format!(
                    "Upper gain margin: a pair crosses the jω axis at ω = {:.4e} rad/s with k = {}, {:.3} times the design gain ({:.2} dB). It is a margin of a loop that is already unstable: the slow real pole {} stays in the right half-plane at the design gain.",
                    c.omega,
                    fmt_k(c.gain),
                    c.gain / kd,
                    20.0 * (c.gain / kd).log10(),
                    fmt_s(worst)
                ),
            )
        }
        None => (
            None,
            vec![design.clone()],
            "No jω crossing beyond the design gain.".into(),
        ),
    };
    let fig = zoom_figure(
        locus,
        window,
        LocusView {
            title: "Fig. 21: p-feedback, compensated, gain margin".into(),
            sign: half,
            marked,
            window: None,
        },
    )?;
    figures.push(figure(21, &fig, locus, note, &name)?);
    Ok(())
}

/// Where the uncompensated p-loop's real divergence pole and nutation pair go in `half`.
fn divergence_note(studied: &StudiedLocus, half: GainSign) -> Result<String, ReportError> {
    let crossing = studied
        .locus
        .imaginary_axis_crossings
        .iter()
        .find(|c| half.contains_gain(c.gain) && c.omega == 0.0);
    Ok(match crossing {
        Some(c) => {
            let k = 2.0 * c.gain;
            let (fast, z) = fast_modes(studied, k)?;
            format!(
                " The real divergence pole crosses the origin at k = {}; at twice that gain the fast poles are {} (smallest ζ {z:.3e}).",
                fmt_k(c.gain),
                modes_text(&fast)
            )
        }
        None => {
            " In this half the real divergence pole never crosses into the left half-plane.".into()
        }
    })
}
