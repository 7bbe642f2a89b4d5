//! The claims table: every numeric or qualitative claim of Sections 5–7, with the value we
//! measure, how it was measured, and a verdict ([`crate::verdict`] states the rules).
//!
//! Each claim has a fixed id (`C1`…`C27`) given where it is measured, so a claim keeps its id
//! when a scenario makes another claim unmeasurable:
//! * C1–C2 the open-loop models (`open_loop`), C3–C7 the root loci (`loci`), C8–C15 the
//!   published designs (`designs`), all measured with the linear models;
//! * C16–C27 the orbit simulations (`simulation`).

mod designs;
mod loci;
mod open_loop;
mod simulation;

use crate::loci::{FAST_WN_RAD_S, PaperLoci};
use crate::runs::SimulationRuns;
use crate::{AuditError, AuditOptions, Claim};
use lti::Complex64;
use scenario::analysis::ScenarioAnalysis;
use scenario::{ModelId, Scenario};

/// The claims measured with the linear models and root loci (Sections 5 and 7): C1–C15.
pub fn linear_claims(
    sc: &Scenario,
    a: &ScenarioAnalysis,
    loci: &PaperLoci,
) -> Result<Vec<Claim>, AuditError> {
    let mut out = Vec::new();
    open_loop::open_loop_claims(a, &mut out);
    loci::locus_claims(sc, loci, &mut out)?;
    designs::design_claims(a, loci, &mut out)?;
    Ok(out)
}

/// The claims the orbit simulations measure (Sections 6 and 7): C16–C27.
pub fn simulation_claims(runs: &SimulationRuns) -> Result<Vec<Claim>, AuditError> {
    let mut out = Vec::new();
    for lr in &runs.loops {
        simulation::simulation_claims(lr, &mut out)?;
    }
    Ok(out)
}

/// Every claim of the report's claims table, computed from the scenario alone (the analysis,
/// the paper's loci and the simulation runs).
pub fn all_claims(sc: &Scenario, options: &AuditOptions) -> Result<Vec<Claim>, AuditError> {
    let a = sc.analyze()?;
    let loci = PaperLoci::of(sc)?;
    let runs = SimulationRuns::of(sc, options)?;
    let mut out = linear_claims(sc, &a, &loci)?;
    out.extend(simulation_claims(&runs)?);
    Ok(out)
}

/// The rightmost non-zero open-loop mode of `model` visible in `sensed` (the PBH columns of
/// `dualspin analyze`).
pub(crate) fn rightmost_visible(
    a: &ScenarioAnalysis,
    model: ModelId,
    sensed: &str,
) -> Option<Complex64> {
    let m = a.models.get(model.name())?;
    m.modes
        .iter()
        .filter(|md| {
            !md.effectively_zero && md.observable_from.get(sensed).copied().unwrap_or(false)
        })
        .map(|md| Complex64::new(md.info.pole_re, md.info.pole_im))
        .max_by(|x, y| x.re.total_cmp(&y.re))
}

/// The pole with the largest real part (0 for none).
pub(crate) fn rightmost(v: &[Complex64]) -> Complex64 {
    v.iter()
        .copied()
        .max_by(|x, y| x.re.total_cmp(&y.re))
        .unwrap_or_default()
}

/// The slowest-decaying fast oscillatory mode of a closed loop (`|Im s| > FAST_WN_RAD_S`).
pub(crate) fn slowest_fast_oscillation(p: &[Complex64]) -> Option<Complex64> {
    p.iter()
        .copied()
        .filter(|z| z.im > FAST_WN_RAD_S)
        .max_by(|x, y| x.re.total_cmp(&y.re))
}
