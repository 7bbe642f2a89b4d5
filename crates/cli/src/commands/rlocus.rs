//! `dualspin rlocus`: the root locus of one loop (features as JSON or a table, the locus as
//! SVG, optionally zoomed), or the paper's whole root-locus figure set with `--all`.
//!
//! Convention (lti::rlocus, design): the locus of `1 + k·C0(s)·G(s) = 0`, `C0` the loop's
//! compensator in unit-gain zero–pole form and `G = y/δe`; a negative-feedback design sits at
//! `k = K`, a positive-feedback one at `k = −K`.

use crate::output::{complex, complex_list, num};
use crate::output::{out, outln};
use anyhow::{Context, Result, bail};
use audit::loci::{GainPoint, locus_of};
use lti::rlocus::{GainSign, RootLocus};
use report::content::locus_view::{LocusView, locus_figure, marker};
use report::figures::Window;
use scenario::{LoopId, Scenario};
use std::path::Path;

/// What `dualspin rlocus` was asked to do.
pub struct Request<'a> {
    /// The loop.
    pub loop_id: Option<LoopId>,
    /// Which gains.
    pub gain_sign: GainSign,
    /// Print JSON.
    pub json: bool,
    /// Write the locus as SVG here.
    pub svg: Option<&'a Path>,
    /// `RE_MIN,RE_MAX,IM_MIN,IM_MAX`.
    pub zoom: Option<&'a str>,
    /// Draw the paper's whole figure set.
    pub all: bool,
    /// Directory for `--all`.
    pub out: Option<&'a Path>,
}

/// Parses `--zoom RE_MIN,RE_MAX,IM_MIN,IM_MAX`.
pub fn parse_zoom(s: &str) -> Result<Window> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .with_context(|| {
            format!("--zoom: expected four numbers RE_MIN,RE_MAX,IM_MIN,IM_MAX, found `{s}`")
        })?;
    if v.len() != 4 {
        bail!(
            "--zoom: expected four numbers RE_MIN,RE_MAX,IM_MIN,IM_MAX, found {}",
            v.len()
        );
    }
    let w = Window::new(v[0], v[1], v[2], v[3]).with_context(|| {
        format!("--zoom: need finite bounds with RE_MIN < RE_MAX and IM_MIN < IM_MAX, found `{s}`")
    })?;
    // A figure's ticks and clipping need a window that f64 resolves: bounds within 1e6 rad/s
    // (the loci here span 1e-13..26 rad/s) and each side at least 1e-9 of its largest bound
    // (and 1e-12 rad/s), so that a tick step is many ulps wide.
    for (axis, lo, hi) in [("RE", w.x_min, w.x_max), ("IM", w.y_min, w.y_max)] {
        if lo.abs().max(hi.abs()) > ZOOM_LIMIT {
            bail!("--zoom: {axis} bounds must lie within ±{ZOOM_LIMIT:e} rad/s, found `{s}`");
        }
        if hi - lo < (1e-9 * lo.abs().max(hi.abs())).max(1e-12) {
            bail!(
                "--zoom: the {axis} side {lo:e}..{hi:e} is too narrow to draw: give at least 1e-9 of its largest bound (and 1e-12 rad/s)"
            );
        }
    }
    Ok(w)
}

/// Largest |bound| of a `--zoom` window, rad/s.
const ZOOM_LIMIT: f64 = 1e6;

/// Runs the command.
pub fn run(scenario: &Scenario, req: &Request<'_>) -> Result<()> {
    if req.all {
        let dir = req.out.unwrap_or(Path::new("rlocus"));
        return all(scenario, dir);
    }
    let Some(id) = req.loop_id else {
        bail!(
            "--loop: give a loop (longitudinal, lateral, directional), or --all for the paper's figure set"
        );
    };
    let sign = req.gain_sign;
    let window = req.zoom.map(parse_zoom).transpose()?;
    let lp = scenario
        .loop_named(id.name())
        .map_err(|e| anyhow::anyhow!("--loop: {e}"))?;
    let locus = locus_of(&lp, sign)?;
    let kd = lp.root_locus_gain();
    if let Some(path) = req.svg {
        let mut marked = Vec::new();
        if sign.contains_gain(kd) {
            marked.push(marker(
                format!("design k = {}", num(kd)),
                &GainPoint::at(&locus, kd)?,
            ));
        }
        let fig = locus_figure(
            &locus,
            &LocusView {
                title: format!(
                    "Root locus, {} loop ({}-feedback on {})",
                    lp.name(),
                    lp.sensed().name(),
                    lp.model()
                ),
                sign,
                marked,
                window,
            },
        )?;
        sim::output::write_file(path, &fig.to_svg()?)
            .with_context(|| format!("--svg {}", path.display()))?;
    }
    if req.json {
        crate::output::print_json(&json(&locus, kd)?)?;
    } else {
        out!("{}", table(&lp, &locus, kd)?);
    }
    Ok(())
}

/// The JSON document: the engine's data plus the design gain and its closed-loop poles.
fn json(locus: &RootLocus, kd: f64) -> Result<serde_json::Value> {
    let mut v = serde_json::to_value(locus)?;
    let poles: Vec<[f64; 2]> = locus
        .closed_loop_poles(kd)?
        .iter()
        .map(|z| [z.re, z.im])
        .collect();
    v["design"] = serde_json::json!({ "gain": kd, "closed_loop_poles": poles });
    v["convention"] = serde_json::json!(
        "1 + k C0(s) G(s) = 0 with C0 the unit-gain compensator and G = y/δe; negative feedback sits at k = K, positive at k = -K"
    );
    Ok(v)
}

fn table(lp: &design::Loop, l: &RootLocus, kd: f64) -> Result<String> {
    let mut out = format!(
        "root locus of the {} loop: {}-feedback on {}, 1 + k·C0·G = 0, design at k = {}\n",
        lp.name(),
        lp.sensed().name(),
        lp.model(),
        num(kd)
    );
    out += &format!(
        "open-loop poles: {}\nopen-loop zeros: {}\n",
        complex_list(&l.poles),
        complex_list(&l.zeros)
    );
    for c in &l.near_cancellations {
        out += &format!(
            "near cancellation: pole {} / zero {} ({} apart), left out of the drawn locus\n",
            complex(c.pole.re, c.pole.im),
            complex(c.zero.re, c.zero.im),
            num(c.distance)
        );
    }
    if let Some(c) = l.asymptotes.centroid {
        out += &format!(
            "asymptotes: centroid {}, angles k>0 [{}] deg, k<0 [{}] deg\n",
            num(c),
            angles(&l.asymptotes.angles_deg.positive),
            angles(&l.asymptotes.angles_deg.negative)
        );
    }
    for b in &l.breakaway_points {
        out += &format!(
            "breakaway/break-in: s = {}, k = {}\n",
            complex(b.s.re, b.s.im),
            num(b.gain)
        );
    }
    for c in &l.imaginary_axis_crossings {
        out += &format!(
            "jω crossing: ω = {} rad/s, k = {}\n",
            num(c.omega),
            num(c.gain)
        );
    }
    out += &format!(
        "closed-loop poles at the design gain: {}\n{} gains sampled, {}\n",
        complex_list(&l.closed_loop_poles(kd)?),
        l.gains.len(),
        if l.complete {
            "complete"
        } else {
            "INCOMPLETE (point budget reached)"
        }
    );
    Ok(out)
}

/// The paper's root-locus figure set as `DIR/figNN.svg` plus `DIR/figNN.json` and an index.
fn all(scenario: &Scenario, dir: &Path) -> Result<()> {
    let set = report::content::rlocus_set::root_locus_figures(scenario)?;
    let mut sec = report::Section::new(2, "root-loci", "The paper's root-locus figures");
    for f in &set.figures {
        sec.figure(f.clone());
    }
    let doc = report::Document {
        title: format!(
            "dualspin root-locus figure set, scenario \"{}\"",
            scenario.name
        ),
        header: vec![(
            "dualspin".into(),
            format!("version {}", env!("CARGO_PKG_VERSION")),
        )],
        sections: vec![sec],
    };
    let w = report::document::writer::write(&doc, dir)
        .with_context(|| format!("--out: writing {}", dir.display()))?;
    for f in &set.figures {
        outln!("{}: {} — {}", f.label, f.caption, f.note);
    }
    outln!("wrote {} figures to {}", set.figures.len(), w.dir.display());
    Ok(())
}

/// Angles in degrees as a comma-separated list.
fn angles(v: &[f64]) -> String {
    v.iter().map(|a| num(*a)).collect::<Vec<_>>().join(", ")
}
