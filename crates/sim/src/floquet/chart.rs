//! A stability chart: the Floquet analysis of one loop over a list of orbits (eccentricities),
//! the cases in parallel (rayon), results in input order.

use super::{FloquetAnalysis, FloquetOptions, Stability, closed_loop_floquet};
use crate::SimError;
use crate::closed_loop::ClosedLoop;
use crate::sweep::run_parallel;
use orbit::Orbit;
use serde::Serialize;

/// One point of a chart.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ChartPoint {
    /// The orbit's eccentricity.
    pub e: f64,
    /// The largest real part of an exponent, 1/s.
    pub max_real_exponent: f64,
    /// The verdict.
    pub stability: Stability,
}

/// The Floquet analysis of `cl` in each of `orbits`, in parallel; the first failure is
/// returned with the eccentricity of its case.
pub fn stability_chart(
    cl: &ClosedLoop,
    orbits: &[Orbit],
    opts: &FloquetOptions,
) -> Result<Vec<FloquetAnalysis>, SimError> {
    run_parallel(orbits, |_, o| closed_loop_floquet(cl, o, opts))
        .into_iter()
        .collect()
}

/// The chart's points.
pub fn chart_points(orbits: &[Orbit], analyses: &[FloquetAnalysis]) -> Vec<ChartPoint> {
    orbits
        .iter()
        .zip(analyses)
        .map(|(o, a)| ChartPoint {
            e: o.eccentricity(),
            max_real_exponent: a.max_real_exponent,
            stability: a.stability,
        })
        .collect()
}

/// The first eccentricity of a chart (in input order) whose verdict is worse than the first
/// point's (stable → marginal or unstable, marginal → unstable), if any.
pub fn first_worse(points: &[ChartPoint]) -> Option<f64> {
    let first = points.first()?.stability.severity();
    points
        .iter()
        .find(|p| p.stability.severity() > first)
        .map(|p| p.e)
}
