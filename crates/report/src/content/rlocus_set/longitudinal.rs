//! The longitudinal (θ-feedback) figures: Fig. 5, the zero sweep of Figs 6–10 and the zooms of
//! Figs 11–12.

use super::{
    best_marker, breakaway_window, fast_modes, figure, fmt_k, fmt_s, frame, gain_marker,
    modes_text, zoom_figure,
};
use crate::ReportError;
use crate::content::locus_view::{LocusView, locus_figure, xy};
use crate::document::Figure;
use audit::loci::DESIGN_ZERO_FIGURE;
use audit::loci::paper::LongitudinalLoci;
use lti::rlocus::GainSign;

pub(super) fn longitudinal(
    loci: &LongitudinalLoci,
    figures: &mut Vec<Figure>,
) -> Result<(), ReportError> {
    let lon = &loci.lp;
    // The paper's K_θ < 0 in the sign convention of its printed design.
    let half = loci.half;
    let name = lon.name().to_string();

    let l5 = &loci.uncompensated.locus;
    let mut marked = Vec::new();
    let mut note = format!(
        "θ_S/δe of {} with C0 = 1, half k {} 0 of 1 + k·G = 0.",
        lon.model(),
        if half == GainSign::Negative {
            "≤"
        } else {
            "≥"
        }
    );
    if let Some((best, k, z)) = best_marker(&loci.uncompensated)? {
        note += &format!(
            " Without a compensator the best smallest fast-mode damping ratio is only {z:.3e} (at k = {}): the nutation branches stay on the imaginary axis, which is why the paper adds a compensator.",
            fmt_k(k)
        );
        marked.push(best);
    }
    let fig = locus_figure(
        l5,
        &LocusView {
            title: "Fig. 5: θ_S-feedback, uncompensated".into(),
            sign: half,
            marked,
            window: None,
        },
    )?;
    figures.push(figure(5, &fig, l5, note, &name)?);

    let mut design_locus = None;
    for sw in &loci.sweep {
        let (number, zero) = (sw.figure, sw.zero);
        let studied = &sw.locus;
        let locus = &studied.locus;
        let kd = studied.design_k.unwrap_or_default();
        let mut marked = Vec::new();
        let mut note = format!("C0 = (s{:+})/(s+1) on θ_S/δe of {}.", -zero, lon.model());
        if number == DESIGN_ZERO_FIGURE {
            let (fast, z) = fast_modes(studied, kd)?;
            marked.push(gain_marker(
                studied,
                format!("design k = {}", fmt_k(kd)),
                kd,
            )?);
            note += &format!(
                " Design gain k = {} (Eq. 5): fast closed-loop poles {} (smallest ζ {z:.4}).",
                fmt_k(kd),
                modes_text(&fast)
            );
        }
        if let Some((best, k, z)) = best_marker(studied)? {
            note += &format!(
                " The gain that maximises the smallest fast-mode damping ratio: k = {}, ζ = {z:.4}.",
                fmt_k(k)
            );
            marked.push(best);
        }
        let fig = locus_figure(
            locus,
            &LocusView {
                title: format!("Fig. {number}: θ_S-feedback, C0 = (s{:+})/(s+1)", -zero),
                sign: half,
                marked,
                window: None,
            },
        )?;
        figures.push(figure(number, &fig, locus, note, &name)?);
        if number == DESIGN_ZERO_FIGURE {
            design_locus = Some(studied);
        }
    }
    let Some(studied) = design_locus else {
        return Err(ReportError::BadFigureData {
            figure: "Figs 11–12".into(),
            problem: "the zero sweep has no design zero".into(),
        });
    };
    let locus = &studied.locus;
    let kd = studied.design_k.unwrap_or_default();
    let design = gain_marker(studied, format!("design k = {}", fmt_k(kd)), kd)?;
    // Fig. 11: the upper harmonic poles and zeros with the design's harmonic pairs.
    let (fast, _) = fast_modes(studied, kd)?;
    let mut pts: Vec<[f64; 2]> = fast.iter().filter(|p| p.im > 0.5).map(|p| xy(*p)).collect();
    pts.extend(
        locus
            .poles
            .iter()
            .chain(&locus.zeros)
            .filter(|p| p.im > 0.5)
            .map(|p| xy(*p)),
    );
    let fig = zoom_figure(
        locus,
        frame(&pts, 0.05),
        LocusView {
            title: "Fig. 11: harmonic (nutation) branches, upper half".into(),
            sign: half,
            marked: vec![design.clone()],
            window: None,
        },
    )?;
    let note = format!(
        "Zoom of Fig. 10 on the upper nutation branches. The θ_S channel has zeros at {} that nearly cancel the nutation poles {}; at the design gain the two harmonic pairs sit at {}.",
        modes_text(
            &locus
                .zeros
                .iter()
                .copied()
                .filter(|z| z.im > 0.5)
                .collect::<Vec<_>>()
        ),
        modes_text(
            &locus
                .poles
                .iter()
                .copied()
                .filter(|z| z.im > 0.5)
                .collect::<Vec<_>>()
        ),
        modes_text(
            &fast
                .iter()
                .copied()
                .filter(|p| p.im > 0.5)
                .collect::<Vec<_>>()
        )
    );
    figures.push(figure(11, &fig, locus, note, &name)?);
    // Fig. 12: the breakaway point of the drawn half nearest the origin.
    let bp = locus
        .breakaway_points
        .iter()
        .filter(|b| half.contains_gain(b.gain))
        .min_by(|a, b| a.s.norm().total_cmp(&b.s.norm()));
    let (window, note) = match bp {
        Some(b) => (
            breakaway_window(locus, b.s),
            format!(
                "Breakaway point of the drawn half at s = {} with k = {}: the slow real poles coalesce there and leave the real axis; the compensator pole −1 moves to the zero {}.",
                fmt_s(b.s),
                fmt_k(b.gain),
                fmt_s(
                    locus
                        .zeros
                        .iter()
                        .copied()
                        .find(|z| z.im == 0.0)
                        .unwrap_or_default()
                )
            ),
        ),
        None => (
            None,
            "This half of the locus has no breakaway point.".to_string(),
        ),
    };
    let marked = match bp {
        Some(b) => vec![gain_marker(
            studied,
            format!("breakaway k = {}", fmt_k(b.gain)),
            b.gain,
        )?],
        None => Vec::new(),
    };
    let fig = zoom_figure(
        locus,
        window,
        LocusView {
            title: "Fig. 12: coalescence / breakaway point".into(),
            sign: half,
            marked,
            window: None,
        },
    )?;
    figures.push(figure(12, &fig, locus, note, &name)?);
    Ok(())
}
