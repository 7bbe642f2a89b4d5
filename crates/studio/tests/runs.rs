//! The orbit-run jobs (`POST /api/run`, `GET`/`DELETE /api/run/{id}`) against the real server:
//! a finished run's pointing equals the library's run of the same study, a cancelled run stops
//! early and says so, and every error path answers with its status and the field.

mod common;
use common::{post, request};
use serde_json::{Value, json};
use std::net::SocketAddr;
use std::time::{Duration, Instant};

fn server() -> studio::Running {
    studio::start(studio::Config::paper_default(0).expect("the paper scenario"))
        .expect("binds port 0")
}

fn get(addr: SocketAddr, path: &str) -> (u16, Value) {
    let a = request(addr, "GET", path, b"");
    (a.status, a.json())
}

/// Polls run `id` until it is no longer running (at most 120 s: the debug build is slower).
fn wait(addr: SocketAddr, id: &str) -> Value {
    let t0 = Instant::now();
    loop {
        let (s, v) = get(addr, &format!("/api/run/{id}"));
        assert_eq!(s, 200, "{v}");
        if v["status"] != "running" && v["status"] != "cancelling" {
            return v;
        }
        assert!(
            t0.elapsed() < Duration::from_secs(120),
            "run {id} did not end"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn start(addr: SocketAddr, body: Value) -> String {
    let a = post(addr, "/api/run", &body);
    let v = a.json();
    assert_eq!(a.status, 202, "{v}");
    assert!(matches!(v["status"].as_str(), Some("running")), "{v}");
    v["id"].as_str().unwrap().to_string()
}

#[test]
fn a_finished_run_is_the_librarys_study() {
    let s = server();
    let body = json!({"loop": "lateral", "e": 0.2, "i_deg": 30.0, "orbits": 1.0});
    let id = start(s.addr, body);
    let v = wait(s.addr, &id);
    assert_eq!(v["status"], "done", "{v}");
    assert_eq!(v["progress"], 1.0);
    let r = &v["result"];
    // The same study through the library: the paper's lateral loop, Eq. 6 at e = 0.2.
    let sc = scenario::Scenario::paper_default();
    let o = sim::Overrides {
        e: Some(0.2),
        i_deg: Some(30.0),
        span: Some(sim::Span::Orbits(1.0)),
        dt_s: Some(0.1),
        model: Some(model::ModelId::PaperEq6),
        ..sim::Overrides::default()
    };
    let study = sim::Study::new(&sc, scenario::LoopId::Lateral, &o).unwrap();
    let lib = study.run(None, &|_| {}).unwrap();
    let p = &lib.linear().pointing;
    assert_eq!(
        r["pointing"]["ns_max_abs_deg"].as_f64(),
        Some(p.ns_max_abs_deg)
    );
    assert_eq!(
        r["pointing"]["ew_max_abs_deg"].as_f64(),
        Some(p.ew_max_abs_deg)
    );
    assert_eq!(
        r["pointing"]["within_budget_after_transient"].as_bool(),
        Some(p.within_budget_after_transient)
    );
    assert_eq!(r["samples"].as_u64(), Some(study.samples()));
    assert_eq!(v["samples_done"].as_u64(), Some(study.samples()));
    assert!(r["verdict"].as_str().unwrap().contains("pointing budget"));
    // The drawn envelope reaches the run's largest |φ| (the metrics' fine grid may see a
    // slightly larger peak between output samples: never a smaller one).
    let phi: Vec<f64> = r["angles"]["phi"]["deg"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert!(phi.len() <= 4 * studio::runs::PLOT_BUCKETS);
    let drawn = phi.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(drawn <= p.ns_max_abs_deg * (1.0 + 1e-12) && drawn >= 0.99 * p.ns_max_abs_deg);
    // A finished run is forgotten on DELETE.
    let a = request(s.addr, "DELETE", &format!("/api/run/{id}"), b"");
    assert_eq!(
        (a.status, a.json()["status"].clone()),
        (200, json!("deleted"))
    );
    assert_eq!(get(s.addr, &format!("/api/run/{id}")).0, 404);
}

#[test]
fn a_cancelled_run_stops_early_and_says_so() {
    let s = server();
    let id = start(s.addr, json!({"loop": "lateral", "orbits": 100}));
    // Let it make some progress first, then cancel.
    let t0 = Instant::now();
    loop {
        let (_, v) = get(s.addr, &format!("/api/run/{id}"));
        if v["samples_done"].as_u64().unwrap() > 0 {
            break;
        }
        assert!(t0.elapsed() < Duration::from_secs(60));
        std::thread::sleep(Duration::from_millis(5));
    }
    let a = request(s.addr, "DELETE", &format!("/api/run/{id}"), b"");
    assert_eq!(a.status, 202, "{}", String::from_utf8_lossy(&a.body));
    let v = wait(s.addr, &id);
    assert_eq!(v["status"], "cancelled", "{v}");
    let at = v["cancelled_at_s"].as_f64().unwrap();
    let total = v["samples"].as_u64().unwrap();
    assert!(v["samples_done"].as_u64().unwrap() < total, "{v}");
    assert!(at < 0.999 * total as f64 * 0.1, "stopped at {at} s");
    assert!(v.get("result").is_none());
}

#[test]
fn run_errors_name_the_field_and_runs_are_bounded() {
    let s = server();
    let bad = |body: Value, status: u16, field: &str| {
        let a = post(s.addr, "/api/run", &body);
        let v = a.json();
        assert_eq!(a.status, status, "{v}");
        assert_eq!(v["error"]["field"], field, "{v}");
    };
    bad(json!({"loop": "lateral", "e": 1.5}), 400, "e");
    bad(json!({"loop": "lateral", "orbits": 0}), 400, "orbits");
    bad(json!({"loop": "lateral", "orbits": 101}), 400, "orbits");
    bad(json!({"loop": "lateral", "i_deg": 200}), 400, "i_deg");
    bad(
        json!({"loop": "lateral", "model": "nonlinear"}),
        400,
        "model",
    );
    bad(json!({"loop": "lateral", "orbit": 3}), 400, "orbit");
    bad(json!({"loop": "pitch"}), 400, "loop");
    for id in ["12345", "abc"] {
        let (st, v) = get(s.addr, &format!("/api/run/{id}"));
        assert_eq!((st, v["error"]["field"].clone()), (404, json!("id")), "{v}");
        let a = request(s.addr, "DELETE", &format!("/api/run/{id}"), b"");
        assert_eq!(a.status, 404);
    }
    // At most MAX_RUNNING at once: the next is a 429 until one is cancelled.
    let ids: Vec<String> = (0..studio::runs::MAX_RUNNING)
        .map(|_| start(s.addr, json!({"loop": "lateral", "orbits": 100})))
        .collect();
    let a = post(s.addr, "/api/run", &json!({"loop": "lateral", "orbits": 1}));
    assert_eq!(a.status, 429, "{}", String::from_utf8_lossy(&a.body));
    assert!(
        a.json()["error"]["message"]
            .as_str()
            .unwrap()
            .contains("at most")
    );
    for id in &ids {
        assert_eq!(
            request(s.addr, "DELETE", &format!("/api/run/{id}"), b"").status,
            202
        );
    }
    for id in &ids {
        assert_eq!(wait(s.addr, id)["status"], "cancelled");
    }
    let id = start(s.addr, json!({"loop": "lateral", "orbits": 0.01}));
    assert_eq!(wait(s.addr, &id)["status"], "done");
}
