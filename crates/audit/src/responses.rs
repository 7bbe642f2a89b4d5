//! Open-loop time responses of the linear models (Figs 2–3 and 14–15), by exact
//! discretisation (`lti::timeresp`: zero-order hold for the piecewise-constant doublet and
//! step, an exact jump for the impulse; no integration error).
//!
//! Angles are in degrees (`deg = rad · 180/π`). The input is the scenario's reference input on
//! δe (the embedded scenario: a doublet of 1 V, 1 s per half); `none` falls back to that doublet
//! ([`FALLBACK_INPUT`]) so a response figure always shows something.

use crate::AuditError;
use lti::StateSpace;
use lti::timeresp::{TimeGrid, doublet_response, impulse_response, step_response};
use model::states::{DELTA_E, PHI, THETA};
use scenario::{ModelId, ReferenceInput, Scenario};

/// The doublet used when the scenario's input is `none`: 1 V, 1 s per half (the embedded
/// scenario's own input).
pub const FALLBACK_INPUT: ReferenceInput = ReferenceInput::Doublet {
    amplitude_v: 1.0,
    width_s: 1.0,
};

/// The input a response uses: the scenario's, or [`FALLBACK_INPUT`] for `none`.
pub fn effective_input(input: &ReferenceInput) -> &ReferenceInput {
    match input {
        ReferenceInput::None => &FALLBACK_INPUT,
        other => other,
    }
}

/// Time span and step of a response.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Span {
    /// Duration, s.
    pub duration_s: f64,
    /// Output step, s.
    pub dt_s: f64,
}

/// Output `output` (rad) of `sys` driven by `input` on δe, in degrees: (t_s, y_deg).
pub fn angle_response_deg(
    sys: &StateSpace,
    output: usize,
    input: &ReferenceInput,
    span: Span,
) -> Result<(Vec<f64>, Vec<f64>), AuditError> {
    let grid = TimeGrid::until(span.duration_s, span.dt_s).map_err(AuditError::lti("time grid"))?;
    let resp = match effective_input(input) {
        ReferenceInput::Impulse { area_v_s } => {
            impulse_response(sys, DELTA_E, &grid).map(|mut r| {
                r.y *= *area_v_s;
                r
            })
        }
        ReferenceInput::Step { amplitude_v } => step_response(sys, DELTA_E, &grid).map(|mut r| {
            r.y *= *amplitude_v;
            r
        }),
        ReferenceInput::Doublet {
            amplitude_v,
            width_s,
        } => doublet_response(sys, DELTA_E, *amplitude_v, *width_s, &grid),
        ReferenceInput::Samples { .. } => {
            return Err(AuditError::Unsupported {
                what: "open-loop responses to sampled inputs (use a doublet, step or impulse)",
            });
        }
        ReferenceInput::None => unreachable!("effective_input replaces None"),
    }
    .map_err(AuditError::lti("time response"))?;
    let y: Vec<f64> = resp.output(output).iter().map(|v| v.to_degrees()).collect();
    Ok((resp.t_s, y))
}

/// The open-loop response of one angle on the three linear models.
#[derive(Debug, Clone, PartialEq)]
pub struct OpenLoopResponse {
    /// The state index (θ or φ).
    pub angle: usize,
    /// Output times, s.
    pub t_s: Vec<f64>,
    /// The paper's Eq. 2 (no gravity gradient), deg.
    pub eq2_deg: Vec<f64>,
    /// The paper's Eq. 6 (with gravity gradient), deg.
    pub eq6_deg: Vec<f64>,
    /// The consistent 7-state model, deg.
    pub physical_deg: Vec<f64>,
}

/// θ_S (Figs 2–3) and φ_S (Figs 14–15) open loop on Eq. 2, Eq. 6 and the consistent model.
pub fn open_loop_responses(sc: &Scenario, span: Span) -> Result<[OpenLoopResponse; 2], AuditError> {
    let input = &sc.simulation.input;
    let eq2 = sc.plant(ModelId::PaperEq2)?;
    let eq6 = sc.plant(ModelId::PaperEq6)?;
    let phys = sc.plant(ModelId::Physical)?;
    let one = |angle: usize| -> Result<OpenLoopResponse, AuditError> {
        let (t_s, eq2_deg) = angle_response_deg(&eq2, angle, input, span)?;
        let (_, eq6_deg) = angle_response_deg(&eq6, angle, input, span)?;
        let (_, physical_deg) = angle_response_deg(&phys, angle, input, span)?;
        Ok(OpenLoopResponse {
            angle,
            t_s,
            eq2_deg,
            eq6_deg,
            physical_deg,
        })
    };
    Ok([one(THETA)?, one(PHI)?])
}
