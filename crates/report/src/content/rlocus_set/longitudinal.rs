//! The longitudinal (θ-feedback) figures: Fig. 5, the zero sweep of Figs 6–10 and the zooms of
//! Figs 11–12.

use super::{
    SweepPoint, ZERO_SWEEP, best_marker, breakaway_window, fast_modes, figure, fmt_k, fmt_s, frame,
    half_of, modes_text, zoom_figure,
};
use crate::ReportError;
use crate::content::locus_view::{LocusView, locus_figure, locus_of, paper_gain_to_k, xy};
use crate::document::Figure;
use design::Compensator;
use lti::rlocus::GainSign;
use scenario::Scenario;

pub(super) fn longitudinal(
    sc: &Scenario,
    figures: &mut Vec<Figure>,
    sweep: &mut Vec<SweepPoint>,
) -> Result<(), ReportError> {
    let lon = sc.loop_named("longitudinal")?;
    let kd = lon.root_locus_gain();
    // The paper's K_θ < 0 in the sign convention of its printed design.
    let half = half_of(paper_gain_to_k(-1.0, lon.feedback()));
    let name = lon.name().to_string();

    let plain = lon
        .with_compensator(Compensator::gain_only(1.0).map_err(ReportError::design("unit gain"))?);
    let l5 = locus_of(&plain, GainSign::Both)?;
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
    if let Some((label, k, z)) = best_marker(&l5, half)? {
        note += &format!(
            " Without a compensator the best smallest fast-mode damping ratio is only {z:.3e} (at k = {}): the nutation branches stay on the imaginary axis, which is why the paper adds a compensator.",
            fmt_k(k)
        );
        marked.push((label, k));
    }
    let fig = locus_figure(
        &l5,
        &LocusView {
            title: "Fig. 5: θ_S-feedback, uncompensated".into(),
            sign: half,
            marked,
            window: None,
        },
    )?;
    figures.push(figure(5, &fig, &l5, note, &name)?);

    let mut design_locus = None;
    for (number, zero) in ZERO_SWEEP {
        let comp =
            Compensator::real(kd, &[zero], &[-1.0]).map_err(ReportError::design("zero sweep"))?;
        let l = lon.with_compensator(comp);
        let locus = locus_of(&l, GainSign::Both)?;
        let mut marked = Vec::new();
        let mut note = format!("C0 = (s{:+})/(s+1) on θ_S/δe of {}.", -zero, lon.model());
        if number == 10 {
            let (fast, z) = fast_modes(&locus, kd)?;
            marked.push((format!("design k = {}", fmt_k(kd)), kd));
            note += &format!(
                " Design gain k = {} (Eq. 5): fast closed-loop poles {} (smallest ζ {z:.4}).",
                fmt_k(kd),
                modes_text(&fast)
            );
        }
        if let Some((label, k, z)) = best_marker(&locus, half)? {
            note += &format!(
                " The gain that maximises the smallest fast-mode damping ratio: k = {}, ζ = {z:.4}.",
                fmt_k(k)
            );
            marked.push((label, k));
            sweep.push(SweepPoint {
                figure: number,
                zero,
                best_k: k,
                best_zeta: z,
            });
        }
        let fig = locus_figure(
            &locus,
            &LocusView {
                title: format!("Fig. {number}: θ_S-feedback, C0 = (s{:+})/(s+1)", -zero),
                sign: half,
                marked,
                window: None,
            },
        )?;
        figures.push(figure(number, &fig, &locus, note, &name)?);
        if number == 10 {
            design_locus = Some((l, locus));
        }
    }
    let (l10, locus) = design_locus.expect("the zero sweep ends with Fig. 10, the design's zero");
    let design = (format!("design k = {}", fmt_k(kd)), kd);
    // Fig. 11: the upper harmonic poles and zeros with the design's harmonic pairs.
    let (fast, _) = fast_modes(&locus, kd)?;
    let mut pts: Vec<[f64; 2]> = fast.iter().filter(|p| p.im > 0.5).map(|p| xy(*p)).collect();
    pts.extend(
        locus
            .poles
            .iter()
            .chain(&locus.zeros)
            .filter(|p| p.im > 0.5)
            .map(|p| xy(*p)),
    );
    let (fig, zl) = zoom_figure(
        &l10,
        &locus,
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
    figures.push(figure(11, &fig, &zl, note, &name)?);
    // Fig. 12: the breakaway point of the drawn half nearest the origin.
    let bp = locus
        .breakaway_points
        .iter()
        .filter(|b| half.contains_gain(b.gain))
        .min_by(|a, b| a.s.norm().total_cmp(&b.s.norm()));
    let (window, note) = match bp {
        Some(b) => (
            breakaway_window(&locus, b.s),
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
    let marked = bp
        .map(|b| vec![(format!("breakaway k = {}", fmt_k(b.gain)), b.gain)])
        .unwrap_or_default();
    let (fig, zl) = zoom_figure(
        &l10,
        &locus,
        window,
        LocusView {
            title: "Fig. 12: coalescence / breakaway point".into(),
            sign: half,
            marked,
            window: None,
        },
    )?;
    figures.push(figure(12, &fig, &zl, note, &name)?);
    Ok(())
}
