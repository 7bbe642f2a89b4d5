//! The studio's performance, measured (never asserted in a timed test):
//! 1. **drag update, server time**: `api::design_answer` (validate the body, evaluate the
//!    design: locus, poles table, 500 s doublet response, Bode and margins; serialise the
//!    answer) for 400 positions of the lateral loop's zero, as a drag sends them with the
//!    page's plot sizes (locus 640 px at 16 px steps, response 560 px); the 50th, 95th and
//!    99th percentiles (target: p95 < 20 ms) and the mean CPU time per call; then a gain drag
//!    (`api::design_answer_cached`: the locus reused) and the library's parts;
//! 2. **load test on loopback**: the real server on port 0, 50 concurrent clients sending
//!    10 000 `POST /api/design` requests in all (each client one keep-alive connection, as a
//!    browser keeps one; `STUDIO_BENCH_CONNECTION=close`: a connection per request), bounded at
//!    120 s; errors counted, latency percentiles (target: no error, p99 < 100 ms), the
//!    process's CPU time per request split into the clients' threads and the server.
//!
//! `cargo bench -p dualspin-studio --bench studio` (release profile). Numbers seen are
//! recorded in `bench/README.md`.

#[path = "../tests/common/mod.rs"]
mod common;

use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// CPU time of the calling thread, ns (Linux `/proc/thread-self/schedstat`, first field):
/// unlike wall time it does not grow with other processes' load.
fn thread_cpu_ns() -> Option<u64> {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()?
        .split_whitespace()
        .next()?
        .parse()
        .ok()
}

/// CPU time of the whole process (user + system), s (`/proc/self/stat` fields 14 and 15, at
/// the usual 100 ticks per second).
fn process_cpu_s() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let rest = stat.rsplit_once(')')?.1;
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks: u64 = f.get(11)?.parse::<u64>().ok()? + f.get(12)?.parse::<u64>().ok()?;
    Some(ticks as f64 / 100.0)
}

fn cpu_per_call(name: &str, cpu0: Option<u64>, calls: usize) {
    if let (Some(a), Some(b)) = (cpu0, thread_cpu_ns()) {
        println!(
            "{name}: mean CPU time {:.2} ms per call (this thread, load-independent)",
            (b - a) as f64 / 1e6 / calls as f64
        );
    }
}

fn percentile(sorted_ms: &[f64], p: f64) -> f64 {
    let k = ((p / 100.0) * (sorted_ms.len() - 1) as f64).round() as usize;
    sorted_ms[k]
}

/// The page's request during a drag of the lateral loop's zero: its plot sizes (locus 640 px
/// wide, 16 px steps; response 560 px wide) as `assets/app.js` sends them.
fn body_with_gain(zero: f64, gain: f64) -> String {
    format!(
        r#"{{"loop": "lateral", "gain": {gain:e}, "zeros": [{zero}], "poles": [-25.9, -2.63], "feedback": "positive", "requirements": {{"min_zeta": 0.1}}, "locus": {{"width_px": 640, "step_px": 16}}, "response": {{"width_px": 560}}}}"#
    )
}

fn body(zero: f64) -> String {
    body_with_gain(zero, 1.5e6)
}

fn summary(name: &str, mut ms: Vec<f64>) {
    ms.sort_by(f64::total_cmp);
    println!(
        "{name}: n = {}, p50 {:.2} ms, p95 {:.2} ms, p99 {:.2} ms, max {:.2} ms",
        ms.len(),
        percentile(&ms, 50.0),
        percentile(&ms, 95.0),
        percentile(&ms, 99.0),
        ms[ms.len() - 1]
    );
}

fn source() -> studio::Source {
    studio::Source::new(
        scenario::Scenario::paper_default(),
        scenario::DEFAULT_TOML.to_string(),
    )
    .expect("the paper scenario")
}

fn drag_update() {
    let sc = scenario::Scenario::paper_default();
    let src = source();
    let mut ms = Vec::new();
    let mut bytes = 0;
    let cpu0 = thread_cpu_ns();
    for k in 0..400 {
        let zero = -4.1 - 4.0 * f64::from(k) / 400.0;
        let b = body(zero);
        let t0 = Instant::now();
        let answer = studio::api::design_answer(&src, b.as_bytes()).expect("a valid design");
        ms.push(t0.elapsed().as_secs_f64() * 1e3);
        bytes = answer.len();
    }
    cpu_per_call("drag update", cpu0, 400);
    summary(
        &format!("drag update (server time, answer {} kB)", bytes / 1000),
        ms,
    );
    // A closed-loop pole dragged along its branch: only the gain changes, so the locus is
    // reused from the server's cache.
    let cached = source();
    let mut ms = Vec::new();
    let cpu0 = thread_cpu_ns();
    for k in 0..400 {
        let gain = 1.0e6 + 1.0e6 * f64::from(k) / 400.0;
        let b = body_with_gain(-4.1, gain);
        let t0 = Instant::now();
        let answer =
            studio::api::design_answer_cached(&cached, b.as_bytes()).expect("a valid design");
        ms.push(t0.elapsed().as_secs_f64() * 1e3);
        std::hint::black_box(answer);
    }
    cpu_per_call("gain drag", cpu0, 400);
    summary("gain drag (server time, locus cached)", ms);
    // The same designs through the library alone (no JSON), at the engine's default step.
    let lp = sc.loop_named("lateral").expect("the paper's lateral loop");
    let mut ms = Vec::new();
    for k in 0..400 {
        let zero = -4.1 - 4.0 * f64::from(k) / 400.0;
        let c = design::Compensator::real(1.5e6, &[zero], &[-25.9, -2.63]).expect("real roots");
        let t0 = Instant::now();
        let ev = lp
            .with_compensator(c)
            .evaluate(&design::EvaluationOptions::default())
            .expect("evaluates");
        ms.push(t0.elapsed().as_secs_f64() * 1e3);
        std::hint::black_box(ev);
    }
    summary(
        "  Loop::evaluate alone, at the engine's locus step 0.01",
        ms,
    );
    let lp = lp.with_compensator(
        design::Compensator::real(1.5e6, &[-5.0], &[-25.9, -2.63]).expect("real roots"),
    );
    let time = |name: &str, f: &dyn Fn()| {
        let ms: Vec<f64> = (0..100)
            .map(|_| {
                let t0 = Instant::now();
                f();
                t0.elapsed().as_secs_f64() * 1e3
            })
            .collect();
        summary(name, ms);
    };
    time("    root locus", &|| {
        std::hint::black_box(lp.root_locus(lti::rlocus::GainSign::Both).expect("locus"));
    });
    time("    closed-loop analysis (poles, PBH tests)", &|| {
        std::hint::black_box(lp.closed_loop_analysis().expect("analysis"));
    });
    time("    500 s doublet response", &|| {
        let cl = lp.closed_loop().expect("closed loop");
        let grid = lti::timeresp::TimeGrid::until(500.0, 0.1).expect("grid");
        std::hint::black_box(
            lti::timeresp::doublet_response(&cl, 0, 1.0, 1.0, &grid).expect("response"),
        );
    });
}

/// One client's requests: `(latencies in ms, its thread's CPU time in ns)`. It keeps one
/// connection open as a browser does (HTTP/1.1 keep-alive, reconnecting after an error), or,
/// with `close`, opens one per request.
fn client(
    addr: std::net::SocketAddr,
    close: bool,
    next: &AtomicUsize,
    errors: &AtomicUsize,
    t0: Instant,
    limit: Duration,
    requests: usize,
) -> (Vec<f64>, u64) {
    let cpu0 = thread_cpu_ns();
    let mut conn = None;
    let mut ms = Vec::new();
    loop {
        let k = next.fetch_add(1, Ordering::Relaxed);
        if k >= requests || t0.elapsed() > limit {
            break;
        }
        // Every body differs (no two requests ask for the same design).
        let b = body(-2.0 - 6.0 * k as f64 / requests as f64);
        let t = Instant::now();
        let ok = if close {
            let a = common::request(addr, "POST", "/api/design", b.as_bytes());
            a.status == 200 && !a.body.is_empty()
        } else {
            if conn.is_none() {
                conn = common::KeepAlive::connect(addr).ok();
            }
            let a = conn.as_mut().map(|c| c.post("/api/design", b.as_bytes()));
            match a {
                Some(Ok(a)) => a.status == 200 && !a.body.is_empty(),
                _ => {
                    conn = None;
                    false
                }
            }
        };
        ms.push(t.elapsed().as_secs_f64() * 1e3);
        if !ok {
            errors.fetch_add(1, Ordering::Relaxed);
        }
    }
    let cpu = thread_cpu_ns().zip(cpu0).map_or(0, |(b, a)| b - a);
    (ms, cpu)
}

fn load_test() {
    const CLIENTS: usize = 50;
    const REQUESTS: usize = 10_000;
    const LIMIT: Duration = Duration::from_secs(120);
    let close = std::env::var("STUDIO_BENCH_CONNECTION").is_ok_and(|v| v == "close");
    let server = studio::start(studio::Config::paper_default(0).expect("the paper scenario"))
        .expect("binds port 0");
    let addr = server.addr;
    let next = AtomicUsize::new(0);
    let errors = AtomicUsize::new(0);
    let t0 = Instant::now();
    let cpu0 = process_cpu_s();
    let results: Vec<(Vec<f64>, u64)> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..CLIENTS)
            .map(|_| s.spawn(|| client(addr, close, &next, &errors, t0, LIMIT, REQUESTS)))
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("a client thread"))
            .collect()
    });
    let wall = t0.elapsed().as_secs_f64();
    let cpu = process_cpu_s().zip(cpu0).map(|(b, a)| b - a);
    let client_cpu_s = results.iter().map(|r| r.1).sum::<u64>() as f64 / 1e9;
    let all: Vec<f64> = results.into_iter().flat_map(|r| r.0).collect();
    let n = all.len() as f64;
    println!(
        "load test: {CLIENTS} clients ({}), {} requests in {wall:.1} s ({:.0} req/s), {} errors; {} compute at once",
        if close {
            "a connection per request"
        } else {
            "one keep-alive connection each"
        },
        all.len(),
        n / wall,
        errors.load(Ordering::Relaxed),
        studio::interactive_permits()
    );
    if let Some(c) = cpu {
        println!(
            "load test: process CPU {c:.1} s, {:.2} ms per request: the clients' threads {:.2} ms, the server {:.2} ms",
            1e3 * c / n,
            1e3 * client_cpu_s / n,
            1e3 * (c - client_cpu_s) / n
        );
    }
    summary("load test latency (client side)", all);
}

fn main() {
    // `cargo test --benches` runs this with `--bench` absent: keep that quick.
    if !std::env::args().any(|a| a == "--bench") {
        println!("studio bench: run with `cargo bench -p dualspin-studio --bench studio`");
        return;
    }
    if std::env::var_os("STUDIO_BENCH_LOAD_ONLY").is_none() {
        drag_update();
    }
    if std::env::var_os("STUDIO_BENCH_DRAG_ONLY").is_none() {
        load_test();
    }
}
