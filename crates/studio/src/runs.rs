//! "In orbit" runs as jobs: `POST /api/run` starts a run of the current design in a chosen
//! orbit and answers its id at once, `GET /api/run/{id}` reports its progress and, once
//! finished, its result, `DELETE /api/run/{id}` cancels it (docs/studio-api.md).
//!
//! A run is a `sim::Study` of the loop with the request's design on a linear model (the
//! paper's time-varying Eq. 6 by default, `physical` for the tuned loops), over `orbits`
//! orbits (default 10) of eccentricity `e` (default 0.2, the paper's elliptical orbit) and
//! inclination `i_deg` (default the scenario's), with the scenario's input, output every
//! [`RUN_DT_S`]: the same run as `dualspin simulate --loop L --e E --i I --orbits N --dt 0.1`
//! (its metrics and pointing are on the run's fine metric grid, not on the output step). The
//! job observes it through [`sim::Study::run_while`]: each output sample advances the progress
//! and feeds the three angles' min–max envelopes ([`lti::timeresp::decimate::MinMax`], two
//! buckets per pixel of the page's plot), and a cancelled job's next sample stops the run
//! (the library's [`sim::SimError::Cancelled`]).
//!
//! Bounds: at most [`MAX_RUNNING`] runs at once (429 beyond), at most [`MAX_ORBITS`] orbits;
//! a finished job is kept [`KEEP_FOR`] and at most [`MAX_KEPT`] are (the oldest go first);
//! an expired id is a 404 like an unknown one.

use crate::error::ApiError;
use axum::http::StatusCode;
use lti::timeresp::decimate::MinMax;
use model::states::{PHI, PSI, THETA};
use serde_json::{Value, json};
use sim::metrics::Pointing;
use sim::{Study, StudyResult};
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// Runs computing at once: one per core of a 2-core machine.
pub const MAX_RUNNING: usize = 2;
/// Finished jobs kept (the oldest are dropped first).
pub const MAX_KEPT: usize = 16;
/// How long a finished job is kept.
pub const KEEP_FOR: Duration = Duration::from_secs(600);
/// Most orbits of one run (10 orbits of the lateral loop at e = 0.2 take about 0.3 s of a
/// core with DOP853 in release; 100 take a few seconds).
pub const MAX_ORBITS: f64 = 100.0;
/// Orbits of a run by default.
pub const DEFAULT_ORBITS: f64 = 10.0;
/// Eccentricity by default: the paper's elliptical orbit.
pub const DEFAULT_E: f64 = 0.2;
/// Output step of a run, s (16 samples per period of the 3.9 rad/s nutation).
pub const RUN_DT_S: f64 = 0.1;
/// Min–max buckets of each angle's envelope: two per pixel of the page's 560 px plot.
pub const PLOT_BUCKETS: usize = 1120;

/// How a job ended.
#[derive(Debug, Clone)]
enum Outcome {
    Done(Value),
    Cancelled { t_s: f64 },
    Failed(ApiError),
}

#[derive(Debug)]
struct Job {
    id: u64,
    started: Instant,
    finished: Option<Instant>,
    samples: u64,
    done: Arc<AtomicU64>,
    cancel: Arc<AtomicBool>,
    outcome: Arc<Mutex<Option<Outcome>>>,
}

impl Job {
    fn outcome(&self) -> Option<Outcome> {
        self.outcome
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .clone()
    }

    fn status(&self) -> Value {
        let done = self.done.load(Ordering::Relaxed);
        let progress = done as f64 / self.samples.max(1) as f64;
        let mut v = json!({
            "id": self.id.to_string(),
            "progress": progress.min(1.0),
            "samples": self.samples,
            "samples_done": done,
            "t_s": done.saturating_sub(1) as f64 * RUN_DT_S,
            "elapsed_s": self.finished.unwrap_or_else(Instant::now).duration_since(self.started).as_secs_f64(),
        });
        let (status, extra) = match self.outcome() {
            None if self.cancel.load(Ordering::Relaxed) => ("cancelling", None),
            None => ("running", None),
            Some(Outcome::Done(r)) => ("done", Some(("result", r))),
            Some(Outcome::Cancelled { t_s }) => ("cancelled", Some(("cancelled_at_s", json!(t_s)))),
            Some(Outcome::Failed(e)) => ("failed", Some(("error", json!(e)))),
        };
        v["status"] = json!(status);
        if let Some((k, x)) = extra {
            v[k] = x;
        }
        v
    }
}

/// The studio's jobs.
#[derive(Debug, Default)]
pub struct Jobs {
    next: AtomicU64,
    jobs: Mutex<Vec<Job>>,
}

/// What a run is asked for, validated (the handler builds it from the body).
#[derive(Debug, Clone)]
pub struct RunRequest {
    /// The loop's name in the request.
    pub name: String,
    /// The built study.
    pub study: Study,
    /// Orbits asked for.
    pub orbits: f64,
}

impl Jobs {
    fn lock(&self) -> std::sync::MutexGuard<'_, Vec<Job>> {
        self.jobs.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Marks finished jobs and drops the expired ones.
    fn purge(jobs: &mut Vec<Job>) {
        let now = Instant::now();
        for j in jobs.iter_mut() {
            if j.finished.is_none() && j.outcome().is_some() {
                j.finished = Some(now);
            }
        }
        jobs.retain(|j| j.finished.is_none_or(|f| now.duration_since(f) < KEEP_FOR));
        let finished = jobs.iter().filter(|j| j.finished.is_some()).count();
        let mut drop = finished.saturating_sub(MAX_KEPT);
        jobs.retain(|j| {
            if drop > 0 && j.finished.is_some() {
                drop -= 1;
                false
            } else {
                true
            }
        });
    }

    /// Starts `run` on a thread of its own; its status (202), or 429 when [`MAX_RUNNING`]
    /// runs are computing.
    pub fn start(&self, run: RunRequest) -> Result<Value, ApiError> {
        let mut jobs = self.lock();
        Self::purge(&mut jobs);
        let running = jobs.iter().filter(|j| j.finished.is_none()).count();
        if running >= MAX_RUNNING {
            return Err(ApiError::status(
                StatusCode::TOO_MANY_REQUESTS,
                format!(
                    "at most {MAX_RUNNING} runs at once: wait for one to finish or cancel one (DELETE /api/run/{{id}})"
                ),
            ));
        }
        let id = self.next.fetch_add(1, Ordering::Relaxed) + 1;
        let job = Job {
            id,
            started: Instant::now(),
            finished: None,
            samples: run.study.samples(),
            done: Arc::new(AtomicU64::new(0)),
            cancel: Arc::new(AtomicBool::new(false)),
            outcome: Arc::new(Mutex::new(None)),
        };
        let (done, cancel, outcome) = (
            Arc::clone(&job.done),
            Arc::clone(&job.cancel),
            Arc::clone(&job.outcome),
        );
        let status = job.status();
        jobs.push(job);
        drop(jobs);
        std::thread::spawn(move || {
            let o = execute(&run, &done, &cancel);
            *outcome.lock().unwrap_or_else(|p| p.into_inner()) = Some(o);
        });
        Ok(status)
    }

    /// The status of job `id` (404 when unknown or expired).
    pub fn status(&self, id: &str) -> Result<Value, ApiError> {
        let mut jobs = self.lock();
        Self::purge(&mut jobs);
        find(&jobs, id).map(Job::status)
    }

    /// Cancels job `id` if it is running (its status, `cancelling`), or forgets it if it has
    /// finished (`deleted`).
    pub fn cancel(&self, id: &str) -> Result<(StatusCode, Value), ApiError> {
        let mut jobs = self.lock();
        Self::purge(&mut jobs);
        let job = find(&jobs, id)?;
        if job.finished.is_none() {
            job.cancel.store(true, Ordering::Relaxed);
            return Ok((StatusCode::ACCEPTED, job.status()));
        }
        let n = job.id;
        jobs.retain(|j| j.id != n);
        Ok((
            StatusCode::OK,
            json!({"id": n.to_string(), "status": "deleted"}),
        ))
    }
}

fn find<'a>(jobs: &'a [Job], id: &str) -> Result<&'a Job, ApiError> {
    let n: Option<u64> = id.parse().ok();
    jobs.iter()
        .find(|j| Some(j.id) == n)
        .ok_or_else(|| {
            ApiError::status_field(
                StatusCode::NOT_FOUND,
                "id",
                format!(
                    "id: no run {id:?} (unknown, or finished more than {} s ago and forgotten); start one with POST /api/run",
                    KEEP_FOR.as_secs()
                ),
            )
        })
}

/// The run, observed: progress, envelopes, cancellation.
fn execute(run: &RunRequest, done: &AtomicU64, cancel: &AtomicBool) -> Outcome {
    let study = &run.study;
    let end = study.config().duration_s;
    let mut env = [PHI, THETA, PSI].map(|_| MinMax::new(0.0, end, PLOT_BUCKETS));
    let r = study.run_while(None, &mut |s| {
        for (m, i) in env.iter_mut().zip([PHI, THETA, PSI]) {
            m.push(s.t_s, s.z[i].to_degrees());
        }
        done.store(s.index + 1, Ordering::Relaxed);
        if cancel.load(Ordering::Relaxed) {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    });
    match r {
        Ok(StudyResult::Linear(report)) => {
            let [phi, theta, psi] = env.map(|m| {
                let (t, y): (Vec<f64>, Vec<f64>) = m.finish().into_iter().unzip();
                json!({"t_s": t, "deg": y})
            });
            Outcome::Done(json!({
                "loop": run.name,
                "model": study.model(),
                "e": study.e(),
                "i_deg": study.i_deg(),
                "orbits": run.orbits,
                "period_s": study.orbit().period_s(),
                "duration_s": end,
                "samples": study.samples(),
                "angles": {"phi": phi, "theta": theta, "psi": psi},
                "pointing": report.pointing,
                "verdict": verdict(&report.pointing, report.diverged),
                "diverged": report.diverged,
                "failure": report.failure,
                "integrator": report.integrator,
            }))
        }
        Ok(StudyResult::Nonlinear { .. }) => Outcome::Failed(ApiError::field(
            "model",
            "model: a linear model for an orbit run",
        )),
        Err(sim::SimError::Cancelled { t_s }) => Outcome::Cancelled { t_s },
        Err(e) => Outcome::Failed(e.into()),
    }
}

/// One sentence: within or outside the pointing budget after the transients, N–S and E–W.
fn verdict(p: &Pointing, diverged: bool) -> String {
    let head = if diverged {
        "diverged: outside the pointing budget"
    } else if p.within_budget_after_transient {
        "within the pointing budget after the transients"
    } else {
        "outside the pointing budget after the transients"
    };
    format!(
        "{head} ({}°): N–S (roll) {:.3e}°, E–W (pitch) {:.3e}° after the transients; {:.3e}° and {:.3e}° over the whole run",
        p.budget_deg,
        p.ns_after_transient_max_abs_deg,
        p.ew_after_transient_max_abs_deg,
        p.ns_max_abs_deg,
        p.ew_max_abs_deg
    )
}
