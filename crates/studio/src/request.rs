//! The API's request bodies, read from JSON and validated at the edge: every error names the
//! field (`zeros[1]`, `requirements.min_zeta`), what was expected and what was found.
//!
//! A design (`POST /api/design`, `/api/gain`, `/api/floquet`, `/api/scenario/export`):
//! ```json
//! {"loop": "longitudinal", "gain": -29800, "zeros": [-0.498], "poles": [-1.0],
//!  "feedback": "negative"}
//! ```
//! `loop` is required (a name of the [`Catalogue`]: `lateral`, `lateral_tuned`, `despin`, …);
//! `gain` (the compensator gain K), `zeros`, `poles` (1/s; a real number,
//! or `[re, im]` with `im > 0` for the conjugate pair re ± j·im, each pair given once) and
//! `feedback` (`negative`: δe = δe_ref − C(s)·y, or `positive`) default to the scenario loop's
//! own (the starting design of that loop). Unknown fields are refused (a typo must not be
//! ignored silently).

use crate::error::ApiError;
use crate::loops::{Catalogue, Kind};
use design::evaluation::{LIMITS, Requirements};
use design::{Compensator, Loop};
use lti::{Complex64, FeedbackSign};
use scenario::LoopId;
use serde_json::{Map, Value};

/// A validated design on one of the studio's loops.
#[derive(Debug, Clone)]
pub struct DesignRequest {
    /// The loop's name.
    pub name: String,
    /// The scenario loop it stands for (`None`: the despin loop).
    pub scenario_loop: Option<LoopId>,
    /// Its kind.
    pub kind: Kind,
    /// The model of its plant.
    pub model: model::ModelId,
    /// The loop with the request's compensator and sign.
    pub design: Loop,
}

impl DesignRequest {
    /// The scenario loop, or a 400 naming `loop` for the despin loop, which `what` (an export,
    /// an orbit run) cannot use.
    pub fn scenario_loop(&self, what: &str) -> Result<LoopId, ApiError> {
        self.scenario_loop.ok_or_else(|| {
            ApiError::field(
                "loop",
                format!(
                    "loop: {what} needs one of the scenario's loops (the paper's or the tuned ones); the despin loop's design is the scenario's [system.despin] specification (`dualspin system` flies it)"
                ),
            )
        })
    }
}

/// The JSON object of a body, or a 400.
pub fn object(body: &[u8]) -> Result<Map<String, Value>, ApiError> {
    let v: Value = serde_json::from_slice(body).map_err(|e| {
        ApiError::field(
            "body",
            format!("expected a JSON object, found malformed JSON: {e}"),
        )
    })?;
    match v {
        Value::Object(m) => Ok(m),
        other => Err(ApiError::field(
            "body",
            format!("expected a JSON object, found {}", kind(&other)),
        )),
    }
}

/// Refuses any key of `m` outside `allowed`.
pub fn only(m: &Map<String, Value>, prefix: &str, allowed: &[&str]) -> Result<(), ApiError> {
    match m.keys().find(|k| !allowed.contains(&k.as_str())) {
        Some(k) => Err(ApiError::field(
            format!("{prefix}{k}"),
            format!(
                "unknown field `{prefix}{k}`; the fields are: {}",
                allowed.join(", ")
            ),
        )),
        None => Ok(()),
    }
}

fn kind(v: &Value) -> String {
    match v {
        Value::Null => "null".into(),
        Value::Bool(b) => b.to_string(),
        Value::Number(n) => n.to_string(),
        Value::String(s) => format!("\"{s}\""),
        Value::Array(_) => "an array".into(),
        Value::Object(_) => "an object".into(),
    }
}

/// An optional finite number.
pub fn opt_number(m: &Map<String, Value>, key: &str, field: &str) -> Result<Option<f64>, ApiError> {
    match m.get(key) {
        None | Some(Value::Null) => Ok(None),
        Some(Value::Number(n)) => match n.as_f64() {
            Some(x) if x.is_finite() => Ok(Some(x)),
            _ => Err(ApiError::field(
                field,
                format!("{field}: expected a finite number, found {n}"),
            )),
        },
        Some(v) => Err(ApiError::field(
            field,
            format!("{field}: expected a number, found {}", kind(v)),
        )),
    }
}

/// An optional number checked by `ok`.
pub fn opt_checked(
    m: &Map<String, Value>,
    key: &str,
    field: &str,
    ok: impl Fn(f64) -> bool,
    expected: &str,
) -> Result<Option<f64>, ApiError> {
    match opt_number(m, key, field)? {
        Some(x) if !ok(x) => Err(ApiError::field(
            field,
            format!("{field}: expected {expected}, found {x}"),
        )),
        x => Ok(x),
    }
}

/// An optional string choice parsed by `parse`, listing `names` when it fails.
fn opt_choice<T>(
    m: &Map<String, Value>,
    key: &str,
    names: &[&str],
    parse: impl Fn(&str) -> Option<T>,
) -> Result<Option<T>, ApiError> {
    match m.get(key) {
        None | Some(Value::Null) => Ok(None),
        Some(Value::String(s)) => parse(s).map(Some).ok_or_else(|| {
            ApiError::field(
                key,
                format!("{key}: expected one of {}, found \"{s}\"", names.join(", ")),
            )
        }),
        Some(v) => Err(ApiError::field(
            key,
            format!(
                "{key}: expected one of {}, found {}",
                names.join(", "),
                kind(v)
            ),
        )),
    }
}

/// The loop named by `loop` (required), one of `loops`.
pub fn loop_choice<'a>(
    m: &Map<String, Value>,
    loops: &'a Catalogue,
) -> Result<&'a crate::loops::Choice, ApiError> {
    let names = loops.names();
    opt_choice(m, "loop", &names, |s| loops.get(s))?.ok_or_else(|| {
        ApiError::field(
            "loop",
            format!("loop: required, one of {}", names.join(", ")),
        )
    })
}

fn roots(m: &Map<String, Value>, key: &'static str) -> Result<Option<Vec<Complex64>>, ApiError> {
    let items = match m.get(key) {
        None | Some(Value::Null) => return Ok(None),
        Some(Value::Array(items)) => items,
        Some(v) => {
            return Err(ApiError::field(
                key,
                format!(
                    "{key}: expected an array of numbers and [re, im] pairs, found {}",
                    kind(v)
                ),
            ));
        }
    };
    if items.len() > LIMITS.max_roots {
        return Err(ApiError::field(
            key,
            format!(
                "{key}: expected at most {} entries, found {}",
                LIMITS.max_roots,
                items.len()
            ),
        ));
    }
    let mut out = Vec::new();
    for (i, item) in items.iter().enumerate() {
        let field = format!("{key}[{i}]");
        let finite = |v: &Value| v.as_f64().filter(|x| x.is_finite());
        match item {
            Value::Number(_) => match finite(item) {
                Some(x) => out.push(Complex64::new(x, 0.0)),
                None => {
                    return Err(ApiError::field(
                        &field,
                        format!("{field}: expected a finite number, found {}", kind(item)),
                    ));
                }
            },
            Value::Array(pair) => match pair.as_slice() {
                [re, im] => match (finite(re), finite(im)) {
                    (Some(re), Some(im)) if im > 0.0 => {
                        out.push(Complex64::new(re, im));
                        out.push(Complex64::new(re, -im));
                    }
                    _ => {
                        return Err(ApiError::field(
                            &field,
                            format!(
                                "{field}: expected [re, im] with finite re and im > 0 (the pair re ± j·im), found {item}"
                            ),
                        ));
                    }
                },
                _ => {
                    return Err(ApiError::field(
                        &field,
                        format!(
                            "{field}: expected [re, im], found an array of {} entries",
                            pair.len()
                        ),
                    ));
                }
            },
            other => {
                return Err(ApiError::field(
                    &field,
                    format!(
                        "{field}: expected a number or [re, im], found {}",
                        kind(other)
                    ),
                ));
            }
        }
    }
    Ok(Some(out))
}

/// The design fields every design request shares.
pub const DESIGN_FIELDS: [&str; 5] = ["loop", "gain", "zeros", "poles", "feedback"];

/// A design request's body: a JSON object with the design's fields and `extra` ones only, and
/// its design on `scenario`'s loops ([`design()`]).
pub fn design_body(
    body: &[u8],
    loops: &Catalogue,
    extra: &[&str],
) -> Result<(Map<String, Value>, DesignRequest), ApiError> {
    let m = object(body)?;
    let allowed: Vec<&str> = DESIGN_FIELDS.iter().chain(extra).copied().collect();
    only(&m, "", &allowed)?;
    let d = design(&m, loops)?;
    Ok((m, d))
}

/// The design of a request (module docs) on one of `loops`.
pub fn design(m: &Map<String, Value>, loops: &Catalogue) -> Result<DesignRequest, ApiError> {
    let choice = loop_choice(m, loops)?;
    let lp = &choice.lp;
    let c = lp.compensator();
    let gain = opt_checked(
        m,
        "gain",
        "gain",
        |x| x.abs() <= LIMITS.max_abs_gain,
        "a compensator gain with |gain| <= 1e12",
    )?
    .unwrap_or(c.gain());
    let zeros = roots(m, "zeros")?.unwrap_or_else(|| c.zeros().to_vec());
    let poles = roots(m, "poles")?.unwrap_or_else(|| c.poles().to_vec());
    let feedback = opt_choice(m, "feedback", &FeedbackSign::NAMES, FeedbackSign::parse)?
        .unwrap_or(lp.feedback());
    let comp = Compensator::new(gain, zeros, poles)?;
    let design = lp.with_design(comp, feedback)?;
    Ok(DesignRequest {
        name: choice.name.clone(),
        scenario_loop: choice.scenario_loop,
        kind: choice.kind,
        model: choice.model,
        design,
    })
}

/// The optional `requirements` object.
pub fn requirements(m: &Map<String, Value>) -> Result<Requirements, ApiError> {
    let r = match m.get("requirements") {
        None | Some(Value::Null) => return Ok(Requirements::default()),
        Some(Value::Object(r)) => r,
        Some(v) => {
            return Err(ApiError::field(
                "requirements",
                format!("requirements: expected an object, found {}", kind(v)),
            ));
        }
    };
    only(
        r,
        "requirements.",
        &[
            "min_zeta",
            "max_settling_time_s",
            "min_wn_rad_s",
            "max_wn_rad_s",
        ],
    )?;
    let positive = |x: f64| x > 0.0;
    let req = Requirements {
        min_zeta: opt_checked(
            r,
            "min_zeta",
            "requirements.min_zeta",
            |z| (-1.0..=1.0).contains(&z),
            "a damping ratio in [-1, 1]",
        )?,
        max_settling_time_s: opt_checked(
            r,
            "max_settling_time_s",
            "requirements.max_settling_time_s",
            positive,
            "a time > 0 s",
        )?,
        min_wn_rad_s: opt_checked(
            r,
            "min_wn_rad_s",
            "requirements.min_wn_rad_s",
            |x| x >= 0.0,
            "a frequency >= 0 rad/s",
        )?,
        max_wn_rad_s: opt_checked(
            r,
            "max_wn_rad_s",
            "requirements.max_wn_rad_s",
            positive,
            "a frequency > 0 rad/s",
        )?,
    };
    if let (Some(lo), Some(hi)) = (req.min_wn_rad_s, req.max_wn_rad_s)
        && lo > hi
    {
        return Err(ApiError::field(
            "requirements.min_wn_rad_s",
            format!("requirements.min_wn_rad_s: expected at most max_wn_rad_s = {hi}, found {lo}"),
        ));
    }
    Ok(req)
}
