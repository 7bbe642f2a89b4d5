//! Assembling the whole report: Part 1 (reproduction and claims), Part 2 (audit), Part 3
//! (corrected design), the Floquet charts, Part 4 (the attitude stability system), with a
//! progress callback per step.
//!
//! The studies behind the parts are independent of each other, so they are computed in
//! parallel (rayon, [`STEPS`] after the first) and laid out afterwards in the report's order:
//! the document is the same as one built step by step, whatever the number of threads.

use super::catalog::{FigureKind, PAPER_FIGURES};
use super::claims::claims_table;
use super::responses::{Span, open_loop_figures};
use super::simulation::SimulationResults;
use super::{audit, corrected, diagrams, header, rlocus_set, summary};
use crate::ReportError;
use crate::document::{Block, Document, Figure, Section};
use ::audit::claims::{linear_claims, simulation_claims};
use ::audit::corrected::CorrectedDesign;
use ::audit::floquet::{LoopChart, TunedChart};
use ::audit::loci::PaperLoci;
use ::audit::published::PublishedAudit;
use ::audit::runs::SimulationRuns;
use ::audit::summary::Summary;
use ::audit::system::SystemAudit;
use ::audit::{AuditOptions, Claim};
use scenario::Scenario;
use scenario::analysis::ScenarioAnalysis;
use std::sync::mpsc::{Sender, channel};

/// What kind of report to build.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ReportOptions {
    /// A short smoke version: every figure, with short runs.
    pub quick: bool,
}

impl ReportOptions {
    /// The audit's options: a quick report audits quickly.
    pub fn audit(&self) -> AuditOptions {
        AuditOptions { quick: self.quick }
    }

    /// The open-loop response span: one orbit at 0.25 s (6 samples per nutation period), or
    /// 600 s for a quick report.
    pub fn response_span(&self, sc: &Scenario) -> Span {
        Span {
            duration_s: if self.quick { 600.0 } else { sc.orbit.period_s },
            dt_s: 0.25,
        }
    }
}

/// The steps of [`build_report`], for a progress bar. Step 0 runs first; the others are
/// independent of each other and run in parallel ([`build_report_with`]), so they finish in
/// any order.
pub const STEPS: [&str; 9] = [
    "analysing the models and loops",
    "open-loop responses",
    "root loci",
    "block diagrams",
    "orbit simulations",
    "claims and audit",
    "corrected design",
    "attitude stability system",
    "Floquet stability charts",
];

/// A merged Monte Carlo campaign for the report's Monte Carlo section (`dualspin report
/// --montecarlo DIR`): its table and the summary computed from it (`montecarlo::merge`).
#[derive(Debug, Clone, Copy)]
pub struct MergedCampaign<'a> {
    /// The merged case table.
    pub table: &'a montecarlo::table::Table,
    /// Its summary.
    pub summary: &'a montecarlo::Summary,
}

/// Builds the report of `sc`; `progress(done, total, next step)` is called once before the
/// work starts (`done == 0`), once each time a step of [`STEPS`] finishes (`done` the number
/// finished, `next` a step still running) and once at the end (`done == total`, `next`
/// "done"). The calls are made on the calling thread.
pub fn build_report(
    sc: &Scenario,
    options: &ReportOptions,
    progress: &mut dyn FnMut(usize, usize, &str),
) -> Result<Document, ReportError> {
    build_report_with(sc, options, None, progress)
}

/// What the steps of [`STEPS`] after the first compute: every study of the report, each
/// computed once.
struct Computed {
    open_loop: Result<Vec<Figure>, ReportError>,
    loci: Result<(PaperLoci, rlocus_set::LocusSet), ReportError>,
    diagrams: Result<Vec<Figure>, ReportError>,
    runs: Result<(SimulationRuns, SimulationResults), ReportError>,
    published: Result<(PublishedAudit, Section), ReportError>,
    corrected: Result<Corrected, ReportError>,
    system: Result<SystemAudit, ReportError>,
    charts: Result<Vec<LoopChart>, ReportError>,
}

/// Part 3's design, its section and integrators, and the re-tuned loops' Floquet charts.
struct Corrected {
    design: CorrectedDesign,
    section: Section,
    integrators: Vec<String>,
    tuned_charts: Vec<TunedChart>,
}

/// Runs the steps 1… of [`STEPS`] in parallel (rayon: the steps are independent, and each
/// also runs its own cases in parallel, so the pool's threads share all of the work); `done(k)`
/// is sent when step `k` finishes. The results are the same as computed one after the other:
/// no step reads another's result, and each is deterministic.
fn compute(
    sc: &Scenario,
    options: &ReportOptions,
    analysis: &ScenarioAnalysis,
    done: &Sender<usize>,
) -> Computed {
    let audit_options = options.audit();
    let runs = || {
        let runs = SimulationRuns::of(sc, &audit_options)?;
        let sims = super::simulation::simulation_figures(sc, &runs)?;
        Ok((runs, sims))
    };
    let system = || Ok(SystemAudit::of(sc, options.quick)?);
    let corrected = || corrected_part(sc, &audit_options, analysis);
    let charts = || Ok(::audit::floquet::paper_loop_charts(sc, options.quick)?);
    let open_loop = || open_loop_figures(sc, options.response_span(sc));
    let loci = || {
        let loci = PaperLoci::of(sc)?;
        let set = rlocus_set::locus_figures(&loci)?;
        Ok((loci, set))
    };
    let diagrams = || block_diagrams(sc);
    let published = || {
        let published = PublishedAudit::of(sc, analysis)?;
        let section = audit::audit_section(analysis, &published)?;
        Ok((published, section))
    };
    // The longest steps first: rayon's join runs its first closure on this thread and offers
    // the second to the other threads.
    let ((runs, system), ((corrected, charts), ((open_loop, loci), (diagrams, published)))) =
        rayon::join(
            || rayon::join(|| step(done, 4, runs), || step(done, 7, system)),
            || {
                rayon::join(
                    || rayon::join(|| step(done, 6, corrected), || step(done, 8, charts)),
                    || {
                        rayon::join(
                            || rayon::join(|| step(done, 1, open_loop), || step(done, 2, loci)),
                            || rayon::join(|| step(done, 3, diagrams), || step(done, 5, published)),
                        )
                    },
                )
            },
        );
    Computed {
        open_loop,
        loci,
        diagrams,
        runs,
        published,
        corrected,
        system,
        charts,
    }
}

/// Runs step `k` of [`STEPS`], then sends `k` (a closed receiver only means nobody is
/// watching the progress).
fn step<T>(
    done: &Sender<usize>,
    k: usize,
    f: impl FnOnce() -> Result<T, ReportError>,
) -> Result<T, ReportError> {
    let r = f();
    let _ = done.send(k);
    r
}

/// Part 3: the corrected design, its section, and the re-tuned loops' Floquet charts.
fn corrected_part(
    sc: &Scenario,
    audit_options: &AuditOptions,
    analysis: &ScenarioAnalysis,
) -> Result<Corrected, ReportError> {
    let design = CorrectedDesign::of(sc, audit_options)?;
    let (section, integrators) = corrected::corrected_section(sc, analysis, &design)?;
    let tuned_charts = ::audit::floquet::tuned_loop_charts(sc, &design.tuned)?;
    Ok(Corrected {
        design,
        section,
        integrators,
        tuned_charts,
    })
}

/// The block diagrams of the three loops (Figs 4, 13, 28; 16, 22, 33; 23, 27, 38).
fn block_diagrams(sc: &Scenario) -> Result<Vec<Figure>, ReportError> {
    let mut figures = Vec::new();
    for (name, numbers) in [
        ("longitudinal", [4, 13, 28]),
        ("lateral", [16, 22, 33]),
        ("directional", [23, 27, 38]),
    ] {
        figures.extend(diagrams::diagrams_of(&sc.loop_named(name)?, numbers)?);
    }
    Ok(figures)
}

/// [`build_report`] with the Monte Carlo section of a merged `campaign` after Part 3 and the
/// Floquet charts (the section of `dualspin montecarlo merge --report`, the same layout).
///
/// The steps after the first run in parallel on rayon's pool (a join tree, the longest first)
/// while this thread reports their progress; an error is the one of the first failing step in
/// [`STEPS`] order (the error a sequential build would stop at).
pub fn build_report_with(
    sc: &Scenario,
    options: &ReportOptions,
    campaign: Option<MergedCampaign<'_>>,
    progress: &mut dyn FnMut(usize, usize, &str),
) -> Result<Document, ReportError> {
    let total = STEPS.len();
    progress(0, total, STEPS[0]);
    let analysis = sc.analyze()?;
    let mut finished = [false; STEPS.len()];
    finished[0] = true;
    let mut count = 1;
    let next = |finished: &[bool]| {
        finished
            .iter()
            .position(|f| !f)
            .and_then(|k| STEPS.get(k).copied())
            .unwrap_or("done")
    };
    progress(count, total, next(&finished));
    let (tx, rx) = channel();
    let computed = std::thread::scope(|s| {
        let analysis = &analysis;
        // The sender moves into the worker and is dropped when it returns, which ends this
        // loop.
        let worker = s.spawn(move || compute(sc, options, analysis, &tx));
        for k in rx {
            if let Some(f) = finished.get_mut(k).filter(|f| !**f) {
                *f = true;
                count += 1;
                if count < total {
                    progress(count, total, next(&finished));
                }
            }
        }
        worker.join()
    })
    .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
    let Computed {
        open_loop,
        loci,
        diagrams,
        runs,
        published,
        corrected,
        system,
        charts,
    } = computed;
    // In the order a sequential build would meet them.
    let mut figures: Vec<Figure> = open_loop?;
    let (loci, set) = loci?;
    figures.extend(set.figures);
    figures.extend(diagrams?);
    let (runs, sims) = runs?;
    figures.extend(sims.figures);
    let mut claims: Vec<Claim> = linear_claims(sc, &analysis, &loci)?;
    claims.extend(simulation_claims(&runs)?);
    let (published, audit) = published?;
    let Corrected {
        design: corrected_design,
        section: corrected,
        integrators: corrected_integrators,
        tuned_charts,
    } = corrected?;
    let system = system?;
    let charts = charts?;
    progress(total, total, "done");

    let summary = Summary::of(&claims, &published, &corrected_design)?;
    let mut summary_section = summary::summary_section(&summary);
    if let Some(Block::Linked(items)) = summary_section.blocks.last_mut() {
        items.push(summary::system_item(&::audit::summary::SystemSummary::of(
            &system,
        )));
    }
    if let (Some(c), Some(Block::Linked(items))) = (campaign, summary_section.blocks.last_mut()) {
        items.push(super::montecarlo::summary_item(c.table, c.summary));
    }
    let mut sections = vec![summary_section, intro(sc)];
    sections.extend(part1(figures, &claims));
    sections.push(audit);
    sections.push(corrected);
    sections.push(super::floquet::floquet_section(
        sc,
        &charts,
        &tuned_charts,
        &claims,
    )?);
    sections.extend(super::system::system_sections(
        sc, &system, &published, &summary,
    )?);
    if let Some(c) = campaign {
        sections.push(super::montecarlo::section(c.table, c.summary)?);
    }
    let span = options.response_span(sc);
    let mut integrators = vec![format!(
        "linear responses: exact zero-order-hold discretisation (lti::timeresp), step {} s over {} s",
        span.dt_s, span.duration_s
    )];
    integrators.extend(sims.integrators);
    integrators.extend(corrected_integrators);
    integrators.push(format!(
        "attitude stability system (Part 4): nonlinear model, RK4 at {} s, {} of each orbit",
        sc.system.evaluation.step_s,
        super::system::span_text(system.span)
    ));
    Ok(Document {
        title: "dualspin report: Muliadi, Jenie & Budiyono's prolate dual-spin attitude design, reproduced, audited and corrected".into(),
        header: header::header(sc, options.quick, &integrators),
        sections,
    })
}

fn intro(sc: &Scenario) -> Section {
    let mut s = Section::new(2, "about", "About this report");
    s.paragraph(format!(
        "Generated by `dualspin report` from scenario \"{}\". Part 1 regenerates every computed figure of the paper (J. Muliadi, S. D. Jenie, A. Budiyono, \"Design of attitude stability system for prolate dual-spin satellite in its inclined elliptical orbit\") with its number and caption, and checks every claim of Sections 5–7. Part 2 audits the model and the designs. Part 3 evaluates the physically consistent model. Part 4 builds and flies the attitude stability system the paper set out to design: one despin-motor controller (pitch pointing and DANDE) and thrusters (ANC, spin-axis control), in three orbits. Each figure links the data it was drawn from (data/).",
        sc.name
    ));
    s.blocks.push(Block::List(vec![
        "dualspin report [--scenario FILE] [--out DIR] [--quick]: this report".into(),
        "dualspin rlocus --loop longitudinal|lateral|directional [--gain-sign pos|neg|both] [--json] [--svg FILE --zoom RE_MIN,RE_MAX,IM_MIN,IM_MAX]: one locus and its features".into(),
        "dualspin rlocus --all --out DIR: the paper's root-locus figure set alone".into(),
        "dualspin analyze [--json]: the open-loop modes and closed-loop verdicts behind Part 2".into(),
        "dualspin simulate --loop NAME --e E --i-deg I: one orbit run of Part 1's simulations".into(),
        "dualspin design --system [--json]: Part 4's despin controller, its modes, margins and requirements".into(),
        "dualspin simulate --system --orbit paper|e02|molniya --fault none|dande_fails|motor_stuck|motor_saturated [--json]: one flight of Part 4, 30 orbits by default".into(),
        "dualspin report --montecarlo DIR: this report with the Monte Carlo section of the merged campaign in DIR (dualspin montecarlo run/merge; a loop or the attitude system with --system)".into(),
    ]));
    s
}

/// Part 1: the figures by paper section, then the claims table.
fn part1(mut figures: Vec<Figure>, claims: &[Claim]) -> Vec<Section> {
    figures.sort_by_key(|f| figure_number(&f.id).unwrap_or(u32::MAX));
    let groups: [(&str, &str, std::ops::RangeInclusive<u32>); 4] = [
        (
            "part-1-longitudinal",
            "5.1 Longitudinal motion (θ_S-feedback)",
            2..=13,
        ),
        ("part-1-lateral", "5.2 Lateral motion (p-feedback)", 14..=22),
        (
            "part-1-directional",
            "5.3 Directional motion (r-feedback)",
            23..=27,
        ),
        (
            "part-1-simulation",
            "6 and 8 Closed-loop simulations in the inclined elliptic orbit",
            28..=42,
        ),
    ];
    let mut head = Section::new(2, "part-1", "Part 1 — Reproduction");
    let kinds = |k: FigureKind| PAPER_FIGURES.iter().filter(|f| f.kind == k).count();
    head.paragraph(format!(
        "The paper shows {} computed figures ({} root loci, {} responses, {} orbit simulations) and {} diagrams; all are regenerated below from the scenario's models.",
        kinds(FigureKind::RootLocus) + kinds(FigureKind::Response) + kinds(FigureKind::Simulation),
        kinds(FigureKind::RootLocus),
        kinds(FigureKind::Response),
        kinds(FigureKind::Simulation),
        kinds(FigureKind::Diagram)
    ));
    let mut out = vec![head];
    // Each figure moves into the one group whose range holds its number (the ranges are
    // disjoint), in number order.
    let mut figures: Vec<Option<Figure>> = figures.into_iter().map(Some).collect();
    for (id, title, range) in groups {
        let mut s = Section::new(3, id, title);
        if id == "part-1-simulation" {
            s.blocks.push(super::floquet::link_from_simulations());
        }
        for slot in figures.iter_mut() {
            let in_group = slot
                .as_ref()
                .and_then(|f| figure_number(&f.id))
                .is_some_and(|n| range.contains(&n));
            if let Some(f) = slot.take_if(|_| in_group) {
                s.blocks.push(Block::Figure(Box::new(f)));
            }
        }
        out.push(s);
    }
    let mut c = Section::new(3, "part-1-claims", "Claims of Sections 5–7");
    c.paragraph("Verdicts: reproduced (confirmed, or within 10 % for a number read off a plot), differs (by how much), contradicted (why), not measured (what would measure it).");
    c.table(claims_table(claims));
    c.blocks.push(super::floquet::link_from_simulations());
    out.push(c);
    out
}

/// The paper figure number of an id `figNN`.
pub fn figure_number(id: &str) -> Option<u32> {
    id.strip_prefix("fig")?.parse().ok()
}
