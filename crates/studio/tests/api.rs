//! The studio's JSON API against the real server on loopback (port 0): the design answer
//! equals the library's numbers, and every error path answers with its status and a JSON
//! error naming the field.

mod common;
use common::{post, request};
use serde_json::{Value, json};
use std::net::SocketAddr;
use std::sync::OnceLock;

fn server() -> SocketAddr {
    static S: OnceLock<studio::Running> = OnceLock::new();
    S.get_or_init(|| {
        studio::start(studio::Config::paper_default(0).expect("the paper scenario"))
            .expect("binds port 0")
    })
    .addr
}

fn eq5() -> Value {
    json!({"loop": "longitudinal", "gain": -29800, "zeros": [-0.498], "poles": [-1.0], "feedback": "negative"})
}

fn pairs(v: &Value) -> Vec<[f64; 2]> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|p| [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()])
        .collect()
}

/// `body` to `path` is refused with `status`, naming `field`.
fn refused(path: &str, body: &[u8], status: u16, field: Option<&str>) -> String {
    let a = request(server(), "POST", path, body);
    assert_eq!(a.status, status, "{}", String::from_utf8_lossy(&a.body));
    let v = a.json();
    let e = &v["error"];
    assert_eq!(e["field"].as_str(), field, "{v}");
    let m = e["message"].as_str().unwrap().to_string();
    assert!(!m.is_empty());
    m
}

fn refused_json(path: &str, body: Value, field: &str) -> String {
    refused(path, body.to_string().as_bytes(), 400, Some(field))
}

#[test]
fn the_issues_example_returns_the_librarys_closed_loop() {
    let a = post(server(), "/api/design", &eq5());
    assert_eq!(a.status, 200);
    assert!(
        a.header("content-type")
            .unwrap()
            .contains("application/json")
    );
    let v = a.json();
    let lp = scenario::Scenario::paper_default()
        .loop_named("longitudinal")
        .unwrap();
    let want = lp.closed_loop_analysis().unwrap();
    let got = pairs(&v["closed_loop_poles"]);
    assert_eq!(got.len(), want.closed_loop_poles.len());
    for (g, w) in got.iter().zip(&want.closed_loop_poles) {
        assert!(
            (g[0] - w.re).abs() < 1e-12 && (g[1] - w.im).abs() < 1e-12,
            "{g:?} {w}"
        );
    }
    // The paper's θ-loop keeps two integrators it can neither see nor drive: marginal.
    assert_eq!(v["stable"], false);
    assert!(
        v["verdict"]
            .as_str()
            .unwrap()
            .starts_with("marginal: pole 0: an integrator")
    );
    assert_eq!(v["root_locus_gain"].as_f64(), Some(-29800.0));
    let t = v["response"]["t"].as_array().unwrap();
    assert_eq!(t.len(), 5001);
    assert_eq!(t.last().unwrap().as_f64(), Some(500.0));
    assert_eq!(v["response"]["y"].as_array().unwrap().len(), 5001);
    assert!(!v["locus"]["branches"].as_array().unwrap().is_empty());
    assert!(v["bode"]["omega_rad_s"].as_array().unwrap().len() >= 400);
}

#[test]
fn a_design_change_changes_the_answer_as_the_library_does() {
    let body = json!({"loop": "lateral", "gain": 1.0e6, "zeros": [[-2.0, 1.0]], "poles": [-25.9, -2.63], "feedback": "positive"});
    let v = post(server(), "/api/design", &body).json();
    let c = design::Compensator::new(
        1.0e6,
        vec![
            lti::Complex64::new(-2.0, 1.0),
            lti::Complex64::new(-2.0, -1.0),
        ],
        vec![
            lti::Complex64::new(-25.9, 0.0),
            lti::Complex64::new(-2.63, 0.0),
        ],
    )
    .unwrap();
    let lp = scenario::Scenario::paper_default()
        .loop_named("lateral")
        .unwrap()
        .with_compensator(c);
    let want = lp.closed_loop_analysis().unwrap().closed_loop_poles;
    for (g, w) in pairs(&v["closed_loop_poles"]).iter().zip(&want) {
        assert!(
            (g[0] - w.re).abs() < 1e-9 * (1.0 + w.norm())
                && (g[1] - w.im).abs() < 1e-9 * (1.0 + w.norm())
        );
    }
    assert_eq!(
        v["compensator"]["zeros"],
        json!([[-2.0, 1.0], [-2.0, -1.0]])
    );
}

#[test]
fn malformed_json_and_non_objects_are_400_naming_the_body() {
    let m = refused("/api/design", b"{\"loop\": ", 400, Some("body"));
    assert!(m.contains("malformed JSON"), "{m}");
    refused("/api/design", b"[1, 2]", 400, Some("body"));
    refused("/api/design", b"", 400, Some("body"));
}

#[test]
fn each_bad_field_is_named() {
    let with = |k: &str, v: Value| {
        let mut b = eq5();
        b[k] = v;
        b
    };
    let m = refused_json("/api/design", with("loop", json!("pitch")), "loop");
    assert!(
        m.contains("longitudinal, lateral, directional") && m.contains("pitch"),
        "{m}"
    );
    let mut no_loop = eq5();
    no_loop.as_object_mut().unwrap().remove("loop");
    refused_json("/api/design", no_loop, "loop");
    refused_json("/api/design", with("gain", json!("big")), "gain");
    refused_json("/api/design", with("gain", json!(1e13)), "gain");
    refused_json("/api/design", with("zeros", json!(-0.5)), "zeros");
    refused_json("/api/design", with("zeros", json!([-0.5, "x"])), "zeros[1]");
    refused_json(
        "/api/design",
        with("poles", json!([[-1.0, -2.0]])),
        "poles[0]",
    );
    refused_json(
        "/api/design",
        with("poles", json!([[-1.0, 2.0, 3.0]])),
        "poles[0]",
    );
    refused_json("/api/design", with("poles", json!(vec![-1.0; 11])), "poles");
    refused_json("/api/design", with("poles", json!([-2e6])), "poles");
    let m = refused_json("/api/design", with("zeros", json!([-1, -2])), "zeros");
    assert!(m.contains("2 zeros but only 1 poles"), "{m}");
    refused_json(
        "/api/design",
        with("feedback", json!("sideways")),
        "feedback",
    );
    refused_json("/api/design", with("gian", json!(1)), "gian");
    refused_json(
        "/api/design",
        with("requirements", json!({"min_zeta": 2})),
        "requirements.min_zeta",
    );
    refused_json(
        "/api/design",
        with("requirements", json!({"zeta": 0.1})),
        "requirements.zeta",
    );
    refused_json(
        "/api/design",
        with(
            "requirements",
            json!({"min_wn_rad_s": 2, "max_wn_rad_s": 1}),
        ),
        "requirements.min_wn_rad_s",
    );
    let m = refused_json(
        "/api/design",
        with("response", json!({"duration_s": 1e6})),
        "response.duration_s",
    );
    assert!(m.contains("20001"), "{m}");
    refused_json(
        "/api/design",
        with("response", json!({"step_s": 0})),
        "response.step_s",
    );
}

#[test]
fn an_oversized_body_is_413_in_json() {
    let big = vec![b' '; studio::MAX_BODY_BYTES + 1];
    let m = refused("/api/design", &big, 413, None);
    assert!(m.contains("65536"), "{m}");
}

#[test]
fn unknown_paths_are_404_in_json_and_the_page_is_served() {
    let a = request(server(), "GET", "/api/nothing", b"");
    assert_eq!(a.status, 404);
    assert!(
        a.json()["error"]["message"]
            .as_str()
            .unwrap()
            .contains("studio-api.md")
    );
    let page = request(server(), "GET", "/", b"");
    assert_eq!(page.status, 200);
    assert!(String::from_utf8_lossy(&page.body).contains("<svg id=\"locus\""));
    assert!(
        page.header("content-security-policy")
            .unwrap()
            .starts_with("default-src 'self'")
    );
    let js = request(server(), "GET", "/app.js", b"");
    assert_eq!(js.status, 200);
    assert_eq!(js.body, studio::page::APP_JS.as_bytes());
    let loops = request(server(), "GET", "/api/loops", b"").json();
    assert_eq!(loops["loops"][1]["gain"].as_f64(), Some(1.5e6));
}

#[test]
fn gain_queries_answer_and_are_validated() {
    let v = post(server(), "/api/design", &eq5()).json();
    let p = pairs(&v["closed_loop_poles"])
        .into_iter()
        .find(|p| p[1] > 1.0)
        .unwrap();
    let mut q = eq5();
    q["at_point"] = json!(p);
    let a = post(server(), "/api/gain", &q).json();
    assert!(
        (a["answers"][0]["compensator_gain"].as_f64().unwrap() + 29800.0).abs() < 1e-4,
        "{a}"
    );
    let mut both = q.clone();
    both["at_zeta"] = json!(0.1);
    refused_json("/api/gain", both, "at_zeta");
    let mut bad = eq5();
    bad["at_point"] = json!([1.0]);
    refused_json("/api/gain", bad, "at_point");
    let mut z = eq5();
    z["at_zeta"] = json!(0.1);
    let a = post(server(), "/api/gain", &z).json();
    assert!(!a["answers"].as_array().unwrap().is_empty());
}

#[test]
fn export_writes_a_scenario_with_the_design() {
    let body = json!({"loop": "lateral", "gain": 9e5, "zeros": [[-3.0, 0.5]], "poles": [-20.0, -2.0, -5.0], "feedback": "negative"});
    let a = post(server(), "/api/scenario/export", &body);
    assert_eq!(a.status, 200);
    let text = String::from_utf8(a.body).unwrap();
    let s = scenario::Scenario::from_toml(&text).unwrap();
    let l = &s.loops.lateral;
    assert_eq!(l.compensator.gain(), 9e5);
    assert_eq!(
        l.compensator.zeros(),
        &[
            lti::Complex64::new(-3.0, 0.5),
            lti::Complex64::new(-3.0, -0.5)
        ]
    );
    assert_eq!(l.feedback, lti::FeedbackSign::Negative);
    assert_eq!(
        s.loops.longitudinal,
        scenario::Scenario::paper_default().loops.longitudinal
    );
    refused_json(
        "/api/scenario/export",
        json!({"loop": "lateral", "requirements": {}}),
        "requirements",
    );
}

#[test]
fn an_invalid_scenario_is_refused_naming_its_field() {
    let bad = scenario::DEFAULT_TOML.replace("poles = [-25.9, -2.63]", "poles = [-25.9, \"abc\"]");
    let m = refused("/api/scenario/load", bad.as_bytes(), 400, Some("scenario"));
    assert!(m.contains("loops.lateral.poles[1]"), "{m}");
    refused("/api/scenario/load", &[0xff, 0xfe], 400, Some("body"));
}

#[test]
fn floquet_at_e_0_gives_the_closed_loop_poles_and_bad_e_is_named() {
    // In the circular equatorial orbit at i = 0 the loop is time-invariant: the largest
    // exponent is the largest real part of the closed-loop poles (the lateral loop's
    // +1.17e-3 1/s on Eq. 6).
    let body = json!({"loop": "lateral", "e": [0.0], "i_deg": 0.0});
    let v = post(server(), "/api/floquet", &body).json();
    let lp = scenario::Scenario::paper_default()
        .loop_named("lateral")
        .unwrap();
    let max_re = lp
        .closed_loop_analysis()
        .unwrap()
        .closed_loop_poles
        .iter()
        .map(|p| p.re)
        .fold(f64::NEG_INFINITY, f64::max);
    let got = v["points"][0]["max_real_exponent"].as_f64().unwrap();
    assert!((got - max_re).abs() < 1e-9, "{got} vs {max_re}");
    assert!((got - 1.17e-3).abs() < 5e-6);
    assert_eq!(v["points"][0]["stability"], "unstable");
    refused_json("/api/floquet", json!({"loop": "lateral", "e": []}), "e");
    refused_json(
        "/api/floquet",
        json!({"loop": "lateral", "e": [0.1, 1.5]}),
        "e[1]",
    );
    refused_json(
        "/api/floquet",
        json!({"loop": "lateral", "e": vec![0.1; 42]}),
        "e",
    );
    refused_json(
        "/api/floquet",
        json!({"loop": "lateral", "e": [0.1], "model": "nonlinear"}),
        "model",
    );
}

/// The tuned loops as the report's Part 3 tunes them, by the library.
fn tuned_lateral() -> design::Loop {
    let sc = scenario::Scenario::paper_default();
    let loops = audit::corrected::consistent_loops(&sc).unwrap();
    let t = audit::corrected::tune_loops(&loops[1..2], &audit::AuditOptions::default()).unwrap();
    let lp = &t[0].paper;
    assert_eq!(lp.name(), "lateral");
    lp.with_compensator(t[0].tuned.evaluation.compensator.clone())
}

fn sorted_poles(lp: &design::Loop) -> Vec<[f64; 2]> {
    lp.closed_loop_analysis()
        .unwrap()
        .closed_loop_poles
        .iter()
        .map(|p| [p.re, p.im])
        .collect()
}

fn close(a: &[[f64; 2]], b: &[[f64; 2]], rel: f64) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|(p, q)| {
            ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt()
                <= rel * (1.0 + (q[0].powi(2) + q[1].powi(2)).sqrt())
        })
}

#[test]
fn the_tuned_and_despin_loops_are_offered_and_evaluated_as_the_library_does() {
    let (s, v) = {
        let a = request(server(), "GET", "/api/loops", b"");
        (a.status, a.json())
    };
    assert_eq!(s, 200);
    let names: Vec<&str> = v["loops"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l["loop"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "longitudinal",
            "lateral",
            "directional",
            "longitudinal_tuned",
            "lateral_tuned",
            "directional_tuned",
            "despin"
        ]
    );
    let tuned = tuned_lateral();
    let lt = &v["loops"][4];
    assert_eq!(lt["kind"], "tuned");
    assert_eq!(lt["model"], "physical");
    assert_eq!(lt["gain"].as_f64(), Some(tuned.compensator().gain()));
    assert!(lt["drag"].as_str().unwrap().contains("consistent"));
    // Its design answer: the library's closed loop of the tuned compensator on Eq. physical.
    let a = post(server(), "/api/design", &json!({"loop": "lateral_tuned"})).json();
    assert_eq!(a["loop"], "lateral_tuned");
    assert!(close(
        &pairs(&a["closed_loop_poles"]),
        &sorted_poles(&tuned),
        1e-12
    ));
    // The despin loop: the DANDE loop with the pitch loop closed, the joint system's poles.
    let sc = scenario::Scenario::paper_default();
    let plant = sc.plant(model::ModelId::Physical).unwrap();
    let d =
        design::system::design_despin(&plant, &sc.system.despin, &sc.system.requirements).unwrap();
    let a = post(server(), "/api/design", &json!({"loop": "despin"})).json();
    assert_eq!(a["compensator"]["gain"].as_f64(), Some(d.dande_gain));
    let mut joint = d.closed_loop().unwrap().poles().unwrap();
    lti::poly::roots::sort_roots(&mut joint);
    let joint: Vec<[f64; 2]> = joint.iter().map(|p| [p.re, p.im]).collect();
    assert!(close(&pairs(&a["closed_loop_poles"]), &joint, 1e-9));
    // It has no scenario loop to export, run or chart.
    for path in ["/api/scenario/export", "/api/run"] {
        refused_json(path, json!({"loop": "despin"}), "loop");
    }
    refused_json(
        "/api/floquet",
        json!({"loop": "despin", "e": [0.1]}),
        "loop",
    );
}

#[test]
fn a_tuned_export_carries_its_model() {
    let tuned = tuned_lateral();
    let a = post(
        server(),
        "/api/scenario/export",
        &json!({"loop": "lateral_tuned"}),
    );
    assert_eq!(a.status, 200);
    let sc = scenario::Scenario::from_toml(std::str::from_utf8(&a.body).unwrap()).unwrap();
    assert_eq!(sc.loops.lateral.model, model::ModelId::Physical);
    let back = sc.loop_named("lateral").unwrap();
    assert!(close(&sorted_poles(&back), &sorted_poles(&tuned), 1e-12));
}

#[test]
fn the_page_resolution_changes_what_is_drawn_not_the_numbers() {
    let plain = post(server(), "/api/design", &eq5()).json();
    let mut body = eq5();
    body["locus"] = json!({"width_px": 640, "step_px": 16});
    body["response"] = json!({"width_px": 560});
    let page = post(server(), "/api/design", &body).json();
    for k in [
        "closed_loop_poles",
        "verdict",
        "poles",
        "margins",
        "stable",
        "bode",
    ] {
        assert_eq!(page[k], plain[k], "{k}");
    }
    let (t, y) = (&page["response"]["t"], &page["response"]["y"]);
    let (t0, y0) = (&plain["response"]["t"], &plain["response"]["y"]);
    assert_eq!(page["response"]["samples"], 5001);
    let n = t.as_array().unwrap().len();
    assert!(n <= 4 * 1120, "{n} points of 5001");
    for (ti, yi) in t.as_array().unwrap().iter().zip(y.as_array().unwrap()) {
        let k = (ti.as_f64().unwrap() / 0.1).round() as usize;
        assert_eq!((&t0[k], &y0[k]), (ti, yi), "an exact sample");
    }
    // The drawn branches are the library's locus at the page's step and turn, each point
    // rounded to the power of ten q <= view.size / 6400 (a tenth of a 640 px pixel): within
    // q/2 of the computed point (plus 1e-15 relative: the rounding's own division).
    let lp = scenario::Scenario::paper_default()
        .loop_named("longitudinal")
        .unwrap()
        .with_compensator(design::Compensator::real(-29800.0, &[-0.498], &[-1.0]).unwrap());
    let exact = lp
        .design_locus(&design::EvaluationOptions {
            locus_step_fraction: 16.0 / 640.0,
            locus_max_turn_deg: studio::api::INTERACTIVE_TURN_DEG,
            ..design::EvaluationOptions::default()
        })
        .unwrap();
    let q = 10f64.powf((exact.view.size / 6400.0).log10().floor());
    let drawn = page["locus"]["branches"].as_array().unwrap();
    assert_eq!(drawn.len(), exact.branches.len());
    let mut points = 0;
    for (d, e) in drawn.iter().zip(&exact.branches) {
        let d = pairs(d);
        assert_eq!(d.len(), e.len());
        for (p, z) in d.iter().zip(e) {
            for (r, x) in [(p[0], z.re), (p[1], z.im)] {
                assert!(
                    (r - x).abs() <= 0.5 * q + 1e-15 * x.abs(),
                    "{r} vs {x}, q = {q}"
                );
            }
            points += 1;
        }
    }
    assert!(points > 100, "{points} points");
    assert_eq!(
        page["locus"]["gains"].as_array().unwrap().len(),
        exact.gains.len()
    );
    // The same request again is answered from the cache, byte for byte.
    let again = post(server(), "/api/design", &body);
    assert_eq!(again.json(), page);
    for (bad, field) in [
        (json!({"width_px": 0}), "locus.width_px"),
        (json!({"step_px": 8}), "locus.width_px"),
        (json!({"width_px": 640, "step_px": 0.5}), "locus.step_px"),
        (json!({"width_px": 640, "px": 1}), "locus.px"),
    ] {
        let mut b = eq5();
        b["locus"] = bad;
        refused_json("/api/design", b, field);
    }
    let mut b = eq5();
    b["response"] = json!({"width_px": 1e5});
    refused_json("/api/design", b, "response.width_px");
}

#[test]
fn one_keep_alive_connection_answers_design_after_design() {
    // As a browser does: several designs on one HTTP/1.1 connection, each answer the same
    // as on a connection of its own (the closed-loop poles compared exactly: the same
    // computation).
    let mut conn = common::KeepAlive::connect(server()).unwrap();
    for zero in [-0.498, -0.3, -0.7] {
        let mut b = eq5();
        b["zeros"] = json!([zero]);
        let kept = conn.post("/api/design", b.to_string().as_bytes()).unwrap();
        assert_eq!(kept.status, 200);
        let fresh = post(server(), "/api/design", &b).json();
        let kept = kept.json();
        assert_eq!(kept["closed_loop_poles"], fresh["closed_loop_poles"]);
        assert_eq!(kept["compensator"]["zeros"][0][0].as_f64(), Some(zero));
    }
}
