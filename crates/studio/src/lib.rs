//! `dualspin studio`: interactive root-locus design in the browser, served locally.
//!
//! The binary serves one page (HTML, JavaScript and CSS embedded with `include_str!`: it works
//! offline and loads nothing from the network) and a JSON API the page uses
//! (`docs/studio-api.md`). The page draws; every number it shows comes from the API, and every
//! handler computes through the library ([`api`]): `design::Loop::evaluate_with_locus` (locus,
//! poles table, verdict, doublet response, margins), `Loop::gain_query`, `scenario::edit`
//! (export), `sim::floquet` (the verdict in the elliptical orbit) and `sim::Study::run_while`
//! (the orbit runs, as cancellable jobs: [`runs`]). The loops offered are the paper's, the
//! tuned ones and the despin loop ([`loops`]).
//!
//! Conventions are the library's: the root locus of `1 + k·C0(s)·G(s) = 0`; negative
//! feedback is `δe = δe_ref − C(s)·y`, where the design sits at `k = K`, positive feedback at
//! `k = −K`; complex numbers are `[re, im]`.
//!
//! Bounds: bodies over [`MAX_BODY_BYTES`] are refused with 413; a design has at most 10 zeros
//! and 10 poles, `|K| ≤ 1e12`, at most 20 001 response samples ([`design::evaluation::LIMITS`]);
//! a Floquet request at most [`api::MAX_FLOQUET_CASES`] orbits; at most
//! [`runs::MAX_RUNNING`] orbit runs at once, each of at most [`runs::MAX_ORBITS`] orbits; at
//! most [`interactive_permits`] drag updates compute at once (the rest wait in arrival
//! order). The server binds 127.0.0.1 unless told otherwise; it keeps one scenario (the one it started with, or the last one
//! loaded), shared by every page connected to it: a local, single-user tool.

pub mod api;
pub mod error;
pub mod loops;
pub mod page;
pub mod request;
pub mod runs;

pub use error::{ApiError, StudioError};

use axum::Router;
use axum::extract::DefaultBodyLimit;
use axum::routing::{get, post};
use scenario::Scenario;
use std::net::{IpAddr, Ipv4Addr, SocketAddr};
use std::sync::{Arc, RwLock};

/// Largest request body, bytes: 64 KiB, far above the largest valid design request (a few
/// hundred bytes) and any scenario file (about 5 KB).
pub const MAX_BODY_BYTES: usize = 64 * 1024;

/// The default port: 8737 ("STUD" on a phone keypad would be 7883; any free port works, `--port
/// 0` picks one).
pub const DEFAULT_PORT: u16 = 8737;

/// The scenario the studio designs on, with the text it was read from (the export rewrites
/// that text) and the answers computed on it.
#[derive(Debug)]
pub struct Source {
    /// The validated scenario.
    pub scenario: Scenario,
    /// Its TOML text.
    pub text: String,
    /// The loops the page offers on it (paper, tuned, despin: [`loops`]).
    pub loops: loops::Catalogue,
    /// Recent design answers and loci on this scenario.
    pub cache: api::Cache,
}

impl Source {
    /// A scenario and its text, its loops built (the tuner runs: about 1.6 s), with an empty
    /// cache.
    pub fn new(scenario: Scenario, text: String) -> Result<Self, StudioError> {
        Ok(Self {
            loops: loops::Catalogue::of(&scenario)?,
            scenario,
            text,
            cache: api::Cache::default(),
        })
    }
}

/// The server's shared state.
#[derive(Debug, Clone)]
pub struct State {
    source: Arc<RwLock<Arc<Source>>>,
    jobs: Arc<runs::Jobs>,
    /// Permits to compute a drag update ([`api::design`], [`api::gain`]): one per core, and one.
    interactive: Arc<tokio::sync::Semaphore>,
}

/// How many drag updates compute at once: the cores available plus one. A request beyond
/// them waits for a permit in arrival order (tokio's semaphore is fair) instead of sharing the
/// cores with every other one: under load each answer then takes its own compute time after a
/// FIFO wait, rather than all of them finishing late together. The one extra keeps every core
/// computing while a finished answer is written and the next waiter woken: with exactly one
/// per core the 2-core load test reached 546–609 req/s (p99 115–126 ms), with one more
/// 655–753 req/s (p99 86–103 ms), with two more 585–689 (p99 92–115 ms) (bench/README.md).
pub fn interactive_permits() -> usize {
    std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get) + 1
}

/// How to start the studio.
#[derive(Debug)]
pub struct Config {
    /// The scenario and its text.
    pub source: Source,
    /// The address to listen on (default 127.0.0.1).
    pub bind: IpAddr,
    /// The port (0: any free port).
    pub port: u16,
}

impl Config {
    /// The paper's embedded scenario on 127.0.0.1:`port`.
    pub fn paper_default(port: u16) -> Result<Self, StudioError> {
        Self::from_text(scenario::DEFAULT_TOML.to_string(), port)
    }

    /// A scenario file's text on 127.0.0.1:`port`.
    pub fn from_text(text: String, port: u16) -> Result<Self, StudioError> {
        Ok(Self {
            source: Source::new(Scenario::from_toml(&text)?, text)?,
            bind: IpAddr::V4(Ipv4Addr::LOCALHOST),
            port,
        })
    }
}

/// The routes.
pub fn router(source: Source) -> Router {
    let state = State {
        source: Arc::new(RwLock::new(Arc::new(source))),
        jobs: Arc::new(runs::Jobs::default()),
        interactive: Arc::new(tokio::sync::Semaphore::new(interactive_permits())),
    };
    Router::new()
        .route("/", get(page::index))
        .route("/app.js", get(page::script))
        .route("/app.css", get(page::style))
        .route("/api/loops", get(api::loops))
        .route("/api/design", post(api::design))
        .route("/api/gain", post(api::gain))
        .route("/api/floquet", post(api::floquet))
        .route("/api/run", post(api::run_start))
        .route(
            "/api/run/{id}",
            get(api::run_status).delete(api::run_cancel),
        )
        .route("/api/scenario/export", post(api::export))
        .route("/api/scenario/load", post(api::load))
        .fallback(api::not_found)
        .layer(DefaultBodyLimit::max(MAX_BODY_BYTES))
        .with_state(state)
}

/// A studio running on its own thread (for tests and benches; [`serve`] is the command's).
#[derive(Debug)]
pub struct Running {
    /// The bound address.
    pub addr: SocketAddr,
    stop: Option<std::sync::mpsc::Sender<()>>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl Running {
    /// `http://ADDR/`.
    pub fn url(&self) -> String {
        format!("http://{}/", self.addr)
    }
}

impl Drop for Running {
    fn drop(&mut self) {
        drop(self.stop.take());
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

fn runtime() -> Result<tokio::runtime::Runtime, StudioError> {
    tokio::runtime::Builder::new_multi_thread()
        .enable_io()
        .build()
        .map_err(|e| StudioError::Serve(e.to_string()))
}

async fn listen(config: &Config) -> Result<tokio::net::TcpListener, StudioError> {
    let addr = SocketAddr::new(config.bind, config.port);
    tokio::net::TcpListener::bind(addr)
        .await
        .map_err(|e| StudioError::Bind {
            what: "--bind/--port",
            addr: addr.to_string(),
            reason: e.to_string(),
        })
}

/// Starts the studio on a thread of its own; it stops when the handle is dropped.
pub fn start(config: Config) -> Result<Running, StudioError> {
    let rt = runtime()?;
    let listener = rt.block_on(listen(&config))?;
    let addr = listener
        .local_addr()
        .map_err(|e| StudioError::Serve(e.to_string()))?;
    let (tx, rx) = std::sync::mpsc::channel::<()>();
    let app = router(config.source);
    let thread = std::thread::spawn(move || {
        rt.block_on(async move {
            let stop = async move {
                // Wait on the channel without blocking the runtime: it closes on drop.
                let _ = tokio::task::spawn_blocking(move || rx.recv()).await;
            };
            let _ = axum::serve(listener, app)
                .with_graceful_shutdown(stop)
                .await;
        });
    });
    Ok(Running {
        addr,
        stop: Some(tx),
        thread: Some(thread),
    })
}

/// Serves until Ctrl-C, calling `ready(url)` once listening (the command prints it).
pub fn serve(config: Config, ready: impl FnOnce(&str)) -> Result<(), StudioError> {
    let rt = runtime()?;
    rt.block_on(async move {
        let listener = listen(&config).await?;
        let addr = listener
            .local_addr()
            .map_err(|e| StudioError::Serve(e.to_string()))?;
        ready(&format!("http://{addr}/"));
        axum::serve(listener, router(config.source))
            .with_graceful_shutdown(async {
                let _ = tokio::signal::ctrl_c().await;
            })
            .await
            .map_err(|e| StudioError::Serve(e.to_string()))
    })
}
