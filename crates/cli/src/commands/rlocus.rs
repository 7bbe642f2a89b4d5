//! `dualspin rlocus`: the root locus of one loop (features as JSON or a table, the locus as
//! SVG, optionally zoomed), or the paper's whole root-locus figure set with `--all`.
//!
//! Convention (lti::rlocus, design): the locus of `1 + k·C0(s)·G(s) = 0`, `C0` the loop's
//! compensator in unit-gain zero–pole form and `G = y/δe`; a negative-feedback design sits at
//! `k = K`, a positive-feedback one at `k = −K`.
//!
//! `--zeros/--poles/--gain/--feedback` replace the loop's compensator and sign (a design without
//! editing a file); `--at-zeta`, `--at-point` and `--at-settling` answer exact gain queries
//! (`design::gain_query`) with every closed-loop pole at each gain.

use crate::output::{complex, complex_list, num};
use crate::output::{out, outln};
use anyhow::{Context, Result, bail};
use audit::loci::{GainPoint, locus_of};
use design::{Compensator, GainAnswer, GainQuery};
use lti::Complex64;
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
    /// The design given on the command line.
    pub design: DesignFlags<'a>,
    /// The gain queries.
    pub queries: QueryFlags<'a>,
}

/// `--zeros`, `--poles`, `--gain`, `--feedback`: each replaces the loop's own when given.
#[derive(Debug, Clone, Copy, Default)]
pub struct DesignFlags<'a> {
    /// `--zeros`.
    pub zeros: Option<&'a str>,
    /// `--poles`.
    pub poles: Option<&'a str>,
    /// `--gain`.
    pub gain: Option<f64>,
    /// `--feedback`.
    pub feedback: Option<lti::FeedbackSign>,
}

/// `--at-zeta`, `--at-point`, `--at-settling`.
#[derive(Debug, Clone, Copy, Default)]
pub struct QueryFlags<'a> {
    /// `--at-zeta`.
    pub at_zeta: Option<f64>,
    /// `--at-point RE,IM`.
    pub at_point: Option<&'a str>,
    /// `--at-settling`.
    pub at_settling: Option<f64>,
}

/// Parses a list of zeros or poles for `flag`: comma-separated real numbers or complex values
/// `RE±IMj` (each complex value stands for its conjugate pair); empty for none.
pub fn parse_roots(flag: &str, s: &str) -> Result<Vec<Complex64>> {
    let mut out = Vec::new();
    for item in s.split(',').map(str::trim).filter(|x| !x.is_empty()) {
        let z = parse_complex(item).with_context(|| {
            format!("{flag}: expected comma-separated numbers, real (-0.5) or complex pairs (-1+2j), found `{item}`")
        })?;
        if !(z.re.is_finite() && z.im.is_finite()) {
            bail!("{flag}: expected finite values, found `{item}`");
        }
        out.push(z);
        if z.im != 0.0 {
            out.push(z.conj());
        }
    }
    Ok(out)
}

fn parse_complex(item: &str) -> Result<Complex64> {
    let Some(body) = item.strip_suffix(['j', 'i']) else {
        return Ok(Complex64::new(item.parse()?, 0.0));
    };
    let bytes = body.as_bytes();
    let split = (1..bytes.len())
        .rev()
        .find(|&i| matches!(bytes[i], b'+' | b'-') && !matches!(bytes[i - 1], b'e' | b'E'));
    match split {
        Some(i) => {
            let im = match &body[i..] {
                "+" => 1.0,
                "-" => -1.0,
                t => t.parse()?,
            };
            Ok(Complex64::new(body[..i].parse()?, im))
        }
        None => Ok(Complex64::new(0.0, body.parse()?)),
    }
}

/// Parses `--at-point RE,IM`.
fn parse_point(s: &str) -> Result<Complex64> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .with_context(|| format!("--at-point: expected two numbers RE,IM, found `{s}`"))?;
    if v.len() != 2 || !v.iter().all(|x| x.is_finite()) {
        bail!("--at-point: expected two finite numbers RE,IM, found `{s}`");
    }
    Ok(Complex64::new(v[0], v[1]))
}

/// The loop with the command line's design applied (each flag named in its error).
pub fn designed_loop(lp: design::Loop, d: &DesignFlags<'_>) -> Result<design::Loop> {
    if d.zeros.is_none() && d.poles.is_none() && d.gain.is_none() && d.feedback.is_none() {
        return Ok(lp);
    }
    let c = lp.compensator();
    let zeros = match d.zeros {
        Some(s) => parse_roots("--zeros", s)?,
        None => c.zeros().to_vec(),
    };
    let poles = match d.poles {
        Some(s) => parse_roots("--poles", s)?,
        None => c.poles().to_vec(),
    };
    let gain = d.gain.unwrap_or(c.gain());
    let feedback = d.feedback.unwrap_or(lp.feedback());
    let c = Compensator::new(gain, zeros, poles).map_err(design_flag_error)?;
    lp.with_design(c, feedback).map_err(design_flag_error)
}

fn design_flag_error(e: design::DesignError) -> anyhow::Error {
    use design::DesignError as E;
    match e {
        E::InvalidArgument {
            what,
            expected,
            found,
        } => anyhow::anyhow!("--{what}: expected {expected}, found {found}"),
        E::ImproperCompensator { zeros, poles } => anyhow::anyhow!(
            "--zeros/--poles: {zeros} zeros but {poles} poles; give at least as many poles as zeros so the compensator is proper"
        ),
        other => other.into(),
    }
}

/// One query and its answers.
#[derive(Debug, serde::Serialize)]
struct QueryResult {
    query: &'static str,
    value: serde_json::Value,
    answers: Vec<GainAnswer>,
}

fn queries(lp: &design::Loop, locus: &RootLocus, q: &QueryFlags<'_>) -> Result<Vec<QueryResult>> {
    let mut out = Vec::new();
    if let Some(z) = q.at_zeta {
        if !(0.0..=1.0).contains(&z) {
            bail!("--at-zeta: expected a damping ratio from 0 to 1, found {z}");
        }
        out.push(QueryResult {
            query: "at_zeta",
            value: serde_json::json!(z),
            answers: lp.gain_query(locus, GainQuery::AtZeta(z))?,
        });
    }
    if let Some(p) = q.at_point {
        let s = parse_point(p)?;
        let answers = lp
            .gain_query(locus, GainQuery::AtPoint(s))
            .map_err(|e| anyhow::anyhow!("--at-point: {e}"))?;
        out.push(QueryResult {
            query: "at_point",
            value: serde_json::json!([s.re, s.im]),
            answers,
        });
    }
    if let Some(ts) = q.at_settling {
        if !(ts.is_finite() && ts > 0.0) {
            bail!("--at-settling: expected a settling time > 0 s, found {ts}");
        }
        out.push(QueryResult {
            query: "at_settling",
            value: serde_json::json!(ts),
            answers: lp.gain_query(locus, GainQuery::AtSettling(ts))?,
        });
    }
    Ok(out)
}

fn query_table(results: &[QueryResult]) -> String {
    let mut out = String::new();
    for r in results {
        let what = match r.query {
            "at_zeta" => format!("ζ = {}", r.value),
            "at_point" => format!("the point {}", r.value),
            _ => format!("settling time {} s (Re s = −4/Ts)", r.value),
        };
        if r.answers.is_empty() {
            out += &format!("{what}: the swept locus does not cross it\n");
        }
        for a in &r.answers {
            out += &format!(
                "{what}: s = {}, k = {}, compensator gain K = {}{}\n  closed-loop poles: {}\n",
                complex(a.s.re, a.s.im),
                num(a.gain),
                num(a.compensator_gain),
                if r.query == "at_point" {
                    format!(" (Im k = {}: 0 on the locus)", num(a.imaginary_residual))
                } else {
                    String::new()
                },
                complex_list(&a.closed_loop_poles)
            );
        }
    }
    out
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
    let lp = designed_loop(lp, &req.design)?;
    let locus = locus_of(&lp, sign)?;
    let answers = queries(&lp, &locus, &req.queries)?;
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
        let mut v = json(&lp, &locus, kd)?;
        if !answers.is_empty() {
            v["queries"] = serde_json::to_value(&answers)?;
        }
        crate::output::print_json(&v)?;
    } else {
        out!("{}{}", table(&lp, &locus, kd)?, query_table(&answers));
    }
    Ok(())
}

/// The JSON document: the engine's data plus the design gain and its closed-loop poles.
fn json(lp: &design::Loop, locus: &RootLocus, kd: f64) -> Result<serde_json::Value> {
    let mut v = serde_json::to_value(locus)?;
    let poles: Vec<[f64; 2]> = locus
        .closed_loop_poles(kd)?
        .iter()
        .map(|z| [z.re, z.im])
        .collect();
    v["design"] = serde_json::json!({
        "gain": kd,
        "closed_loop_poles": poles,
        "compensator": lp.compensator(),
        "feedback": lp.feedback(),
    });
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
