//! The handlers. Each reads and validates its body ([`crate::request`]), calls the library
//! (`design::Loop::evaluate`, `Loop::gain_query`, `scenario::edit`, `sim::floquet`) on a
//! blocking thread (the drag updates on at most one per core and one more, in arrival order:
//! [`crate::interactive_permits`]), and returns JSON. The API is documented in `docs/studio-api.md`.

use crate::State;
use crate::error::ApiError;
use crate::loops::Kind;
use crate::request;
use crate::runs;
use axum::body::Bytes;
use axum::extract::rejection::BytesRejection;
use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};
use axum::{Json, extract};
use design::GainQuery;
use design::evaluation::{EvaluationOptions, LIMITS};
use lti::Complex64;
use scenario::{LoopId, Scenario};
use serde::Serialize;
use serde_json::{Map, Value, json};
use sim::floquet::FloquetOptions;
use sim::floquet::chart::{chart_points, stability_chart};
use sim::{Overrides, Study};
use std::sync::Arc;

/// The drawn locus' largest step, as a fraction of its view, when the request sets no
/// `locus` resolution: 0.02, twice the engine's default (13 px on the page's 640 px plot);
/// the closed-loop poles and features do not depend on it.
pub const LOCUS_STEP_FRACTION: f64 = 0.02;

/// The locus' largest turn at an interactive resolution (`locus` set, which also rounds the
/// branch points to a tenth of a pixel: `design::EvaluationOptions::locus_plot_px`): 10°,
/// twice the engine's 5°. The chord then stays within 1 − cos 5° = 0.38 % of the local radius of
/// curvature from the true arc (under half a pixel for any arc of radius under 130 px).
pub const INTERACTIVE_TURN_DEG: f64 = 10.0;

/// Min–max buckets per pixel of a response plot (`response.width_px`): two, as the report's
/// figures use ([`lti::timeresp::decimate`]).
pub const BUCKETS_PER_PX: usize = 2;

/// Largest plot width a request may give, px (a 4K screen's width).
pub const MAX_PLOT_PX: f64 = 4096.0;

/// Most eccentricities of one Floquet request (each case is about 0.1 s of work).
pub const MAX_FLOQUET_CASES: usize = 41;

type Result<T> = std::result::Result<T, ApiError>;

/// The body, or the extractor's refusal as a JSON error (413 when over the size limit).
fn body(b: std::result::Result<Bytes, BytesRejection>) -> Result<Bytes> {
    b.map_err(|r| {
        let status = r.status();
        let message = if status == StatusCode::PAYLOAD_TOO_LARGE {
            format!(
                "the request body is larger than the limit of {} bytes",
                crate::MAX_BODY_BYTES
            )
        } else {
            r.body_text()
        };
        ApiError::status(status, message)
    })
}

/// Runs `f` on a blocking thread (the computations take milliseconds to seconds).
async fn blocking<T: Send + 'static>(f: impl FnOnce() -> Result<T> + Send + 'static) -> Result<T> {
    tokio::task::spawn_blocking(f)
        .await
        .map_err(|e| ApiError::status(StatusCode::INTERNAL_SERVER_ERROR, e.to_string()))?
}

/// [`blocking`] for a drag update: first waits (asynchronously, in arrival order) for one of
/// the [`crate::interactive_permits`], so at most that many compute at once on the blocking
/// pool while the runtime's workers keep accepting and answering connections.
async fn interactive<T: Send + 'static>(
    state: &State,
    f: impl FnOnce() -> Result<T> + Send + 'static,
) -> Result<T> {
    let _permit = state
        .interactive
        .acquire()
        .await
        .map_err(|e| ApiError::status(StatusCode::INTERNAL_SERVER_ERROR, e.to_string()))?;
    blocking(f).await
}

fn scenario_of(state: &State) -> Arc<crate::Source> {
    state
        .source
        .read()
        .map(|s| Arc::clone(&s))
        .unwrap_or_else(|p| Arc::clone(&p.into_inner()))
}

/// `GET /api/loops`: the scenario's loops (their designs, models, sensed states) and the
/// limits of a request.
pub async fn loops(extract::State(state): extract::State<State>) -> Response {
    let src = scenario_of(&state);
    Json(loops_json(&src)).into_response()
}

fn loops_json(src: &crate::Source) -> Value {
    let loops: Vec<Value> = src
        .loops
        .choices
        .iter()
        .map(|c| {
            let comp = c.lp.compensator();
            json!({
                "loop": c.name,
                "kind": c.kind,
                "model": c.model,
                "sensed": c.lp.sensed(),
                "gain": comp.gain(),
                "zeros": roots_json(comp.zeros()),
                "poles": roots_json(comp.poles()),
                "feedback": c.lp.feedback(),
                "drag": c.drag,
                "orbit_run": c.scenario_loop.is_some(),
            })
        })
        .collect();
    json!({ "scenario": src.scenario.name, "loops": loops, "limits": LIMITS })
}

/// Roots in the request form: reals as numbers, pairs once as `[re, im]`.
fn roots_json(set: &[Complex64]) -> Vec<Value> {
    set.iter()
        .filter(|r| r.im >= 0.0)
        .map(|r| {
            if r.im == 0.0 {
                json!(r.re)
            } else {
                json!([r.re, r.im])
            }
        })
        .collect()
}

#[derive(Serialize)]
struct DesignResponse<'a> {
    #[serde(rename = "loop")]
    loop_name: &'a str,
    #[serde(flatten)]
    evaluation: design::Evaluation,
}

/// `POST /api/design`: the design evaluated.
pub async fn design(
    extract::State(state): extract::State<State>,
    b: std::result::Result<Bytes, BytesRejection>,
) -> Result<Response> {
    let b = body(b)?;
    let src = scenario_of(&state);
    interactive(&state, move || {
        let json = design_answer_cached(&src, &b)?;
        Ok((
            [(header::CONTENT_TYPE, "application/json")],
            Bytes::from_owner(json),
        )
            .into_response())
    })
    .await
}

/// A small store of the last results, most recent first (a drag revisits few designs; undo
/// and redo revisit them exactly).
#[derive(Debug)]
pub struct Recent<T: ?Sized> {
    capacity: usize,
    items: std::sync::Mutex<std::collections::VecDeque<(String, Arc<T>)>>,
}

impl<T: ?Sized> Recent<T> {
    /// A store of at most `capacity` items.
    pub fn new(capacity: usize) -> Self {
        Self {
            capacity,
            items: std::sync::Mutex::new(std::collections::VecDeque::with_capacity(capacity)),
        }
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, std::collections::VecDeque<(String, Arc<T>)>> {
        self.items.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// The item stored under `key`, moved to the front.
    pub fn get(&self, key: &str) -> Option<Arc<T>> {
        let mut items = self.lock();
        let i = items.iter().position(|(k, _)| k == key)?;
        let item = items.remove(i)?;
        let v = Arc::clone(&item.1);
        items.push_front(item);
        Some(v)
    }

    /// Stores `value` under `key` (dropping the oldest beyond the capacity); returns it.
    pub fn put(&self, key: String, value: Arc<T>) -> Arc<T> {
        let mut items = self.lock();
        items.retain(|(k, _)| *k != key);
        items.push_front((key, Arc::clone(&value)));
        items.truncate(self.capacity);
        value
    }
}

/// The design answers and loci of the current scenario (a new scenario starts empty).
#[derive(Debug)]
pub struct Cache {
    /// Serialised `/api/design` answers by design and options: 32 of about 100 kB.
    pub answers: Recent<[u8]>,
    /// Loci by loop, zeros, poles and resolution: 16.
    pub loci: Recent<lti::rlocus::RootLocus>,
}

impl Default for Cache {
    fn default() -> Self {
        Self {
            answers: Recent::new(32),
            loci: Recent::new(16),
        }
    }
}

/// The work of `POST /api/design` without the HTTP and with no cache: the body read and
/// validated, the design evaluated, the answer serialised (`benches/studio.rs`).
pub fn design_answer(src: &crate::Source, body: &[u8]) -> Result<Vec<u8>> {
    let (m, d) = request::design_body(body, &src.loops, &["requirements", "response", "locus"])?;
    let options = design_options(&m)?;
    let locus = d.design.design_locus(&options)?;
    serialise(&d, d.design.evaluate_with_locus(&options, locus)?)
}

fn design_options(m: &Map<String, Value>) -> Result<EvaluationOptions> {
    let mut options = EvaluationOptions {
        requirements: request::requirements(m)?,
        locus_step_fraction: LOCUS_STEP_FRACTION,
        ..EvaluationOptions::default()
    };
    response_options(m, &mut options)?;
    locus_options(m, &mut options)?;
    Ok(options)
}

fn serialise(d: &request::DesignRequest, evaluation: design::Evaluation) -> Result<Vec<u8>> {
    // The answer is about 140 kB at the page's resolution: start with room for it.
    let mut out = Vec::with_capacity(192 * 1024);
    serde_json::to_writer(
        &mut out,
        &DesignResponse {
            loop_name: &d.name,
            evaluation,
        },
    )
    .map_err(|e| ApiError::status(StatusCode::INTERNAL_SERVER_ERROR, e.to_string()))?;
    Ok(out)
}

/// [`design_answer`] through `cache`: an answer already computed for the same design and
/// options is returned as it was; otherwise a locus already computed for the same zeros, poles
/// and resolution is reused (a gain drag moves neither) and the answer is kept.
pub fn design_answer_cached(src: &crate::Source, body: &[u8]) -> Result<Arc<[u8]>> {
    let cache = &src.cache;
    let (m, d) = request::design_body(body, &src.loops, &["requirements", "response", "locus"])?;
    let options = design_options(&m)?;
    let c = d.design.compensator();
    let key = format!("{}|{c:?}|{:?}|{options:?}", d.name, d.design.feedback());
    if let Some(a) = cache.answers.get(&key) {
        return Ok(a);
    }
    let locus_key = format!(
        "{}|{:?}|{:?}|{:?}|{}|{}",
        d.name,
        c.zeros(),
        c.poles(),
        options.gain_sign,
        options.locus_step_fraction,
        options.locus_max_turn_deg
    );
    let locus = match cache.loci.get(&locus_key) {
        Some(l) => l,
        None => cache
            .loci
            .put(locus_key, Arc::new(d.design.design_locus(&options)?)),
    };
    let evaluation = d.design.evaluate_with_locus(&options, (*locus).clone())?;
    let out = serialise(&d, evaluation)?;
    Ok(cache.answers.put(key, Arc::from(out)))
}

/// The optional `locus` object: `{"width_px": W, "step_px": S}`, the plot's width and the
/// largest drawn step in pixels (step fraction S/W, turns of at most [`INTERACTIVE_TURN_DEG`]).
fn locus_options(m: &Map<String, Value>, o: &mut EvaluationOptions) -> Result<()> {
    let r = match m.get("locus") {
        None | Some(Value::Null) => return Ok(()),
        Some(Value::Object(r)) => r,
        Some(_) => {
            return Err(ApiError::field(
                "locus",
                "locus: expected an object {\"width_px\": …, \"step_px\": …}",
            ));
        }
    };
    request::only(r, "locus.", &["width_px", "step_px"])?;
    let px = |x: f64| (1.0..=MAX_PLOT_PX).contains(&x);
    let w = request::opt_checked(
        r,
        "width_px",
        "locus.width_px",
        px,
        "a width of 1 to 4096 px",
    )?
    .ok_or_else(|| ApiError::field("locus.width_px", "locus.width_px: required"))?;
    let step = request::opt_checked(
        r,
        "step_px",
        "locus.step_px",
        |s| (1.0..=64.0).contains(&s),
        "a step of 1 to 64 px",
    )?
    .unwrap_or(16.0);
    o.locus_step_fraction = step / w;
    o.locus_max_turn_deg = INTERACTIVE_TURN_DEG;
    o.locus_plot_px = Some(w);
    Ok(())
}

fn response_options(m: &Map<String, Value>, o: &mut EvaluationOptions) -> Result<()> {
    let r = match m.get("response") {
        None | Some(Value::Null) => return Ok(()),
        Some(Value::Object(r)) => r,
        Some(_) => {
            return Err(ApiError::field(
                "response",
                "response: expected an object {\"duration_s\": …, \"step_s\": …}",
            ));
        }
    };
    request::only(r, "response.", &["duration_s", "step_s", "width_px"])?;
    if let Some(w) = request::opt_checked(
        r,
        "width_px",
        "response.width_px",
        |x| (1.0..=MAX_PLOT_PX).contains(&x),
        "a plot width of 1 to 4096 px",
    )? {
        o.response_buckets = Some(BUCKETS_PER_PX * w.round() as usize);
    }
    let positive = |x: f64| x > 0.0;
    if let Some(d) = request::opt_checked(
        r,
        "duration_s",
        "response.duration_s",
        positive,
        "a duration > 0 s",
    )? {
        o.response_duration_s = d;
    }
    if let Some(h) = request::opt_checked(r, "step_s", "response.step_s", positive, "a step > 0 s")?
    {
        o.response_step_s = h;
    }
    let n = (o.response_duration_s / o.response_step_s).round() + 1.0;
    if n > LIMITS.max_response_samples as f64 {
        return Err(ApiError::field(
            "response.duration_s",
            format!(
                "response.duration_s: expected at most {} samples (duration_s / step_s + 1), found {n}; shorten the response or lengthen the step",
                LIMITS.max_response_samples
            ),
        ));
    }
    Ok(())
}

/// `POST /api/gain`: exactly one of `at_zeta`, `at_point` ([re, im]) or `at_settling_s`, on
/// the design's locus; every answer with its closed-loop poles.
pub async fn gain(
    extract::State(state): extract::State<State>,
    b: std::result::Result<Bytes, BytesRejection>,
) -> Result<Response> {
    let b = body(b)?;
    let src = scenario_of(&state);
    interactive(&state, move || {
        let (m, d) =
            request::design_body(&b, &src.loops, &["at_zeta", "at_point", "at_settling_s"])?;
        let query = gain_query(&m)?;
        let locus = d.design.root_locus(lti::rlocus::GainSign::Both)?;
        let answers = d.design.gain_query(&locus, query)?;
        Ok(Json(json!({ "loop": d.name, "answers": answers })).into_response())
    })
    .await
}

fn gain_query(m: &Map<String, Value>) -> Result<GainQuery> {
    let zeta = request::opt_checked(
        m,
        "at_zeta",
        "at_zeta",
        |z| (0.0..=1.0).contains(&z),
        "a damping ratio in [0, 1]",
    )?;
    let ts = request::opt_checked(
        m,
        "at_settling_s",
        "at_settling_s",
        |t| t > 0.0,
        "a settling time > 0 s",
    )?;
    let point = match m.get("at_point") {
        None | Some(Value::Null) => None,
        Some(Value::Array(p)) if p.len() == 2 => match (p[0].as_f64(), p[1].as_f64()) {
            (Some(re), Some(im)) if re.is_finite() && im.is_finite() => {
                Some(Complex64::new(re, im))
            }
            _ => {
                return Err(ApiError::field(
                    "at_point",
                    "at_point: expected [re, im], two finite numbers",
                ));
            }
        },
        Some(_) => {
            return Err(ApiError::field(
                "at_point",
                "at_point: expected [re, im], two finite numbers",
            ));
        }
    };
    match (zeta, point, ts) {
        (Some(z), None, None) => Ok(GainQuery::AtZeta(z)),
        (None, Some(s), None) => Ok(GainQuery::AtPoint(s)),
        (None, None, Some(t)) => Ok(GainQuery::AtSettling(t)),
        _ => Err(ApiError::field(
            "at_zeta",
            "give exactly one of at_zeta, at_point, at_settling_s",
        )),
    }
}

/// `POST /api/floquet`: the design's Floquet verdict in each orbit of eccentricity `e` (a list,
/// at most [`MAX_FLOQUET_CASES`]) at inclination `i_deg` (default the scenario's), on the
/// time-varying paper model (`model`, default `paper_eq6`).
pub async fn floquet(
    extract::State(state): extract::State<State>,
    b: std::result::Result<Bytes, BytesRejection>,
) -> Result<Response> {
    let b = body(b)?;
    let src = scenario_of(&state);
    blocking(move || {
        let (m, d) = request::design_body(&b, &src.loops, &["e", "i_deg", "model"])?;
        let id = d.scenario_loop("a Floquet verdict")?;
        let e = e_list(&m)?;
        let i_deg = request::opt_number(&m, "i_deg", "i_deg")?;
        let model = linear_model(&m)?.unwrap_or(default_model(&d));
        let sc = designed(&src.scenario, id, &d);
        let o = Overrides {
            i_deg,
            model: Some(model),
            input: Some(scenario::InputChoice::Kind(scenario::InputKind::None)),
            ..Overrides::default()
        };
        let study = Study::new(&sc, id, &o)?;
        let orbits = e
            .iter()
            .map(|&e| sc.orbit_at(e, study.i_deg()))
            .collect::<std::result::Result<Vec<_>, _>>()
            .map_err(|err| ApiError::field("e", format!("e: {err}")))?;
        let analyses = stability_chart(study.closed_loop(), &orbits, &FloquetOptions::default())?;
        Ok(Json(json!({
            "loop": d.name,
            "model": model,
            "i_deg": study.i_deg(),
            "points": chart_points(&orbits, &analyses),
        }))
        .into_response())
    })
    .await
}

fn e_list(m: &Map<String, Value>) -> Result<Vec<f64>> {
    let Some(Value::Array(items)) = m.get("e") else {
        return Err(ApiError::field(
            "e",
            "e: required, an array of eccentricities 0 <= e < 1",
        ));
    };
    if items.is_empty() || items.len() > MAX_FLOQUET_CASES {
        return Err(ApiError::field(
            "e",
            format!(
                "e: expected 1 to {MAX_FLOQUET_CASES} eccentricities, found {}",
                items.len()
            ),
        ));
    }
    items
        .iter()
        .enumerate()
        .map(|(i, v)| match v.as_f64() {
            Some(e) if (0.0..1.0).contains(&e) => Ok(e),
            _ => Err(ApiError::field(
                format!("e[{i}]"),
                format!("e[{i}]: expected an eccentricity 0 <= e < 1, found {v}"),
            )),
        })
        .collect()
}

/// `POST /api/run`: a design plus optionally `e` (default 0.2), `i_deg` (default the
/// scenario's), `orbits` (default 10, at most 100) and `model` (a linear model; default
/// `paper_eq6`): starts the orbit run ([`crate::runs`]) and answers its status, 202.
pub async fn run_start(
    extract::State(state): extract::State<State>,
    b: std::result::Result<Bytes, BytesRejection>,
) -> Result<Response> {
    let b = body(b)?;
    let src = scenario_of(&state);
    let jobs = Arc::clone(&state.jobs);
    blocking(move || {
        let (m, d) = request::design_body(&b, &src.loops, &["e", "i_deg", "orbits", "model"])?;
        let id = d.scenario_loop("an orbit run")?;
        let e = request::opt_checked(
            &m,
            "e",
            "e",
            |e| (0.0..1.0).contains(&e),
            "an eccentricity 0 <= e < 1",
        )?
        .unwrap_or(runs::DEFAULT_E);
        let orbits = request::opt_checked(
            &m,
            "orbits",
            "orbits",
            |n| n > 0.0 && n <= runs::MAX_ORBITS,
            "a number of orbits in (0, 100]",
        )?
        .unwrap_or(runs::DEFAULT_ORBITS);
        let i_deg = request::opt_number(&m, "i_deg", "i_deg")?;
        let model = linear_model(&m)?.unwrap_or(default_model(&d));
        let sc = designed(&src.scenario, id, &d);
        let o = Overrides {
            e: Some(e),
            i_deg,
            span: Some(sim::Span::Orbits(orbits)),
            dt_s: Some(runs::RUN_DT_S),
            model: Some(model),
            ..Overrides::default()
        };
        let study = Study::new(&sc, id, &o)?;
        let status = jobs.start(runs::RunRequest {
            name: d.name.clone(),
            study,
            orbits,
        })?;
        Ok((StatusCode::ACCEPTED, Json(status)).into_response())
    })
    .await
}

/// `GET /api/run/{id}`: the run's status, progress and, once done, its result.
pub async fn run_status(
    extract::State(state): extract::State<State>,
    extract::Path(id): extract::Path<String>,
) -> Result<Response> {
    Ok(Json(state.jobs.status(&id)?).into_response())
}

/// `DELETE /api/run/{id}`: cancels a running run (202, `cancelling`) or forgets a finished
/// one (200, `deleted`).
pub async fn run_cancel(
    extract::State(state): extract::State<State>,
    extract::Path(id): extract::Path<String>,
) -> Result<Response> {
    let (status, v) = state.jobs.cancel(&id)?;
    Ok((status, Json(v)).into_response())
}

/// The optional `model` field: a linear model's name.
fn linear_model(m: &Map<String, Value>) -> Result<Option<model::ModelId>> {
    match m.get("model") {
        None | Some(Value::Null) => Ok(None),
        Some(Value::String(s)) => model::ModelId::parse(s)
            .filter(|id| id.is_linear())
            .map(Some)
            .ok_or_else(|| {
                ApiError::field(
                    "model",
                    format!(
                        "model: expected one of {}, found \"{s}\"",
                        model::ModelId::LINEAR.map(model::ModelId::name).join(", ")
                    ),
                )
            }),
        Some(_) => Err(ApiError::field("model", "model: expected a model name")),
    }
}

/// The model a loop's runs use by default: the paper's simulation model (Eq. 6 with its
/// time-varying terms) for the paper's loops, the consistent model for the tuned ones.
fn default_model(d: &request::DesignRequest) -> model::ModelId {
    match d.kind {
        Kind::Paper => model::ModelId::PaperEq6,
        Kind::Tuned | Kind::Despin => model::ModelId::Physical,
    }
}

/// The scenario with loop `id` set to the request's compensator and sign (and, for a tuned
/// loop, its plant model: the consistent one).
fn designed(sc: &Scenario, id: LoopId, d: &request::DesignRequest) -> Scenario {
    let lp = &d.design;
    let mut s = sc.with_loop_design(id, lp.compensator().clone(), lp.feedback());
    s.loops.of_mut(id).model = d.model;
    s
}

/// `POST /api/scenario/export`: the scenario file with the design, as TOML.
pub async fn export(
    extract::State(state): extract::State<State>,
    b: std::result::Result<Bytes, BytesRejection>,
) -> Result<Response> {
    let b = body(b)?;
    let src = scenario_of(&state);
    blocking(move || {
        let (_, d) = request::design_body(&b, &src.loops, &[])?;
        let id = d.scenario_loop("an export")?;
        let text = scenario::edit::with_loop_design(
            &src.text,
            id,
            Some(d.model),
            d.design.compensator(),
            d.design.feedback(),
        )?;
        Ok((
            [
                (header::CONTENT_TYPE, "application/toml; charset=utf-8"),
                (
                    header::CONTENT_DISPOSITION,
                    "attachment; filename=\"design.toml\"",
                ),
            ],
            text,
        )
            .into_response())
    })
    .await
}

/// `POST /api/scenario/load`: a scenario file's text (the body, TOML) replaces the studio's
/// scenario; returns its loops as `GET /api/loops` does. An invalid file is a 400 naming the
/// scenario field.
pub async fn load(
    extract::State(state): extract::State<State>,
    b: std::result::Result<Bytes, BytesRejection>,
) -> Result<Response> {
    let b = body(b)?;
    let text = String::from_utf8(b.to_vec())
        .map_err(|_| ApiError::field("body", "body: expected a TOML scenario in UTF-8"))?;
    let sc = blocking(move || {
        let sc =
            Scenario::from_toml(&text).map_err(|e| ApiError::field("scenario", e.to_string()))?;
        crate::Source::new(sc, text).map_err(|e| ApiError::field("scenario", e.to_string()))
    })
    .await?;
    let v = loops_json(&sc);
    match state.source.write() {
        Ok(mut g) => *g = Arc::new(sc),
        Err(p) => *p.into_inner() = Arc::new(sc),
    }
    Ok(Json(v).into_response())
}

/// Any other path: a JSON 404.
pub async fn not_found() -> ApiError {
    ApiError::status(
        StatusCode::NOT_FOUND,
        "no such resource; see docs/studio-api.md (GET /, GET /api/loops, POST /api/design, /api/gain, /api/floquet, /api/run, GET and DELETE /api/run/{id}, POST /api/scenario/export, /api/scenario/load)",
    )
}
