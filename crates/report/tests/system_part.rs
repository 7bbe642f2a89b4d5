//! Part 4 of the `--quick` report, the attitude stability system, through the library: its
//! figures exist and are drawn, the budget table's rows are `sim::system`'s flights of the same
//! cases flown independently, the loci mark the joint design's closed-loop poles (checked
//! against the numpy oracle tests/oracles/system_design.json), and the text states the span
//! flown and the paper orbit's perigee altitude (closed form).

use audit::fmt::num;
use audit::system::QUICK_SPAN_S;
use report::content::build::{ReportOptions, build_report};
use report::{Block, Document, Table};
use scenario::{Fault, OrbitPreset, Scenario};
use serde_json::Value;
use sim::{Span, Study, SystemOverrides};

/// The quick report, built once for all tests.
fn quick() -> &'static Document {
    static DOC: std::sync::OnceLock<Document> = std::sync::OnceLock::new();
    DOC.get_or_init(|| {
        build_report(
            &Scenario::paper_default(),
            &ReportOptions { quick: true },
            &mut |_, _, _| {},
        )
        .expect("the quick report builds")
    })
}

fn table(id: &str) -> &'static Table {
    quick()
        .tables()
        .find(|t| t.id == id)
        .unwrap_or_else(|| panic!("table {id} missing"))
}

fn column(t: &Table, name: &str) -> usize {
    t.header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("{}: no column {name}", t.id))
}

/// Every paragraph of the sections of Part 4.
fn part4_text() -> String {
    quick()
        .sections
        .iter()
        .skip_while(|s| s.id != "part-4")
        .take_while(|s| s.id == "part-4" || s.id.starts_with("part-4-"))
        .flat_map(|s| &s.blocks)
        .filter_map(|b| match b {
            Block::Paragraph(p) => Some(p.as_str()),
            _ => None,
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn every_figure_of_part_4_is_drawn_with_its_data() {
    let doc = quick();
    let ids = [
        "system-diagram",
        "system-locus-pitch",
        "system-locus-dande",
        "system-pointing-paper",
        "system-pointing-e02",
        "system-pointing-molniya",
        "system-nutation",
        "system-voltage",
    ];
    for id in ids {
        let f = doc
            .figures()
            .find(|f| f.id == id)
            .unwrap_or_else(|| panic!("figure {id} missing"));
        assert!(
            f.svg.starts_with("<svg") && f.svg.trim_end().ends_with("</svg>"),
            "{id}"
        );
        assert!(!f.caption.is_empty() && !f.note.is_empty(), "{id}");
        assert!(f.label.starts_with("Figure S"), "{id}: {}", f.label);
        assert!(f.data.iter().all(|d| !d.contents.is_empty()), "{id}");
        assert!(!f.data.is_empty(), "{id}");
    }
    // The block diagram names the three actuators' logic the issue lists.
    let d = doc.figures().find(|f| f.id == "system-diagram").unwrap();
    for text in [
        "Pitch lead",
        "DANDE",
        "Thrusters",
        "ANC",
        "spin axis",
        "Sensors",
    ] {
        assert!(d.svg.contains(text), "the diagram lacks {text}");
    }
    // Every orbit's pointing figure draws the ±0.047° budget (issue 11) as reference lines.
    for o in ["paper", "e02", "molniya"] {
        let f = doc
            .figures()
            .find(|f| f.id == format!("system-pointing-{o}"))
            .unwrap();
        assert!(f.svg.contains("0.047° budget"), "{o}");
    }
}

/// The budget table holds every orbit × fault, and each row is the flight `sim::system` flies
/// for the same case over the same span (built here from `Study::system` with the design the
/// study computes itself), formatted as the table formats it. The propellant is checked against
/// the closed form I/(Isp g0) with g0 = 9.80665 m/s² and the within-budget column against the
/// 0.047° budget, both typed from the issue rather than read from the library.
#[test]
fn the_budget_table_rows_are_the_flights_of_sim_system() {
    let t = table("system-budget");
    assert_eq!(t.rows.len(), 3 * 4, "3 orbits × 4 faults");
    let sc = Scenario::paper_default();
    let c = |n: &str| column(t, n);
    for (k, (orbit, fault)) in OrbitPreset::ALL
        .iter()
        .flat_map(|o| Fault::ALL.iter().map(move |f| (*o, *f)))
        .enumerate()
    {
        let row = &t.rows[k];
        assert_eq!(row[c("orbit")], orbit.name());
        let r = Study::system(
            &sc,
            &SystemOverrides {
                orbit: Some(orbit),
                fault: Some(fault),
                span: Some(Span::Seconds(QUICK_SPAN_S)),
                ..SystemOverrides::default()
            },
        )
        .expect("a valid flight")
        .run_summary();
        let p = &r.pointing;
        let case = format!("{orbit}/{fault}");
        assert_eq!(
            row[c("N–S max (°)")],
            num(p.ns_after_transient_max_abs_deg),
            "{case}"
        );
        assert_eq!(
            row[c("E–W max (°)")],
            num(p.ew_after_transient_max_abs_deg),
            "{case}"
        );
        assert_eq!(
            row[c("nutation max (°)")],
            num(r.nutation.after_transient_max_deg),
            "{case}"
        );
        assert_eq!(
            row[c("peak |e0 + δe| (V)")],
            num(r.max_abs_voltage_v),
            "{case}"
        );
        assert_eq!(
            row[c("pulses (ANC)")],
            format!("{} ({})", r.thrusters.pulses, r.thrusters.anc_pulses),
            "{case}"
        );
        assert_eq!(
            row[c("impulse per day (N·s)")],
            num(r.thrusters.impulse_per_day_n_s),
            "{case}"
        );
        let isp = sc.system.thrusters.isp_s;
        assert_eq!(
            row[c("propellant (g)")],
            num(1e3 * r.thrusters.impulse_n_s / (isp * 9.80665)),
            "{case}"
        );
        let within = !r.diverged
            && p.ns_after_transient_max_abs_deg <= 0.047
            && p.ew_after_transient_max_abs_deg <= 0.047;
        assert_eq!(
            row[c("within budget")],
            if within { "yes" } else { "no" },
            "{case}"
        );
        assert_eq!(row[c("diverged")].starts_with("yes"), r.diverged, "{case}");
    }
    // The stuck motor loses E–W in every orbit (docs/attitude-system.md §4: pitch runs away
    // within 1200 s of the fault at 600 s, so inside the quick report's 800 s it has not yet
    // reached 5°); a fault-free flight is within the budget.
    let none = &t.rows[0];
    assert_eq!(none[c("within budget")], "yes");
}

fn oracle() -> Value {
    serde_json::from_str(include_str!("../../../tests/oracles/system_design.json"))
        .expect("oracle JSON")
}

/// The poles marked on the two loci: on the DANDE locus at K_n they are the joint design's
/// closed-loop poles, which the numpy oracle computed independently (eigenvalues of the joint
/// closed loop). Tolerance 1e-6 1/s: the locus gets its poles as roots of d(s) + k n(s)
/// (Aberth–Ehrlich on a degree-10 polynomial whose coefficients span 1e5), the oracle as
/// eigenvalues; the root error of the well-separated fast modes is ~1e-10 relative to the
/// polynomial's scale, below 1e-6 1/s. The slow modes (|s| < 0.05 1/s: the orbital pair at
/// 8.7e−4 rad/s and the axial mode at −6e−9 1/s) are roots of a polynomial with far larger
/// coefficients and are not compared.
#[test]
fn the_loci_mark_the_joint_designs_closed_loop_poles() {
    let doc = quick();
    let drawn = |id: &str| -> Value {
        let f = doc.figures().find(|f| f.id == id).unwrap();
        serde_json::from_str(&f.data[0].contents).expect("JSON data")
    };
    let o = oracle();
    let marked = |v: &Value| -> Vec<(f64, f64)> {
        v["drawn"]["marked"][0]["poles"]
            .as_array()
            .expect("marked poles")
            .iter()
            .map(|p| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
            .collect()
    };
    let dande = drawn("system-locus-dande");
    let k_n = dande["design_k"].as_f64().unwrap();
    assert!((k_n - o["dande_gain"].as_f64().unwrap()).abs() < 1e-8 * k_n.abs());
    let poles = marked(&dande);
    let fast: Vec<(f64, f64)> = o["joint_poles"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
        .filter(|(re, im)| re.hypot(*im) > 0.05)
        .collect();
    assert_eq!(
        fast.len(),
        7,
        "filter pair, pitch pair, rotor, nutation pair"
    );
    for w in &fast {
        let d = poles
            .iter()
            .map(|p| (p.0 - w.0).hypot(p.1 - w.1))
            .fold(f64::INFINITY, f64::min);
        assert!(
            d < 1e-6,
            "oracle pole {w:?} is {d:e} from the nearest marked pole"
        );
    }
    // The pitch locus is marked at K_θ, the oracle's gain.
    let pitch = drawn("system-locus-pitch");
    let k_t = pitch["design_k"].as_f64().unwrap();
    let want = o["pitch_gain_v_per_rad"].as_f64().unwrap();
    assert!((k_t - want).abs() < 1e-10 * want.abs(), "{k_t} vs {want}");
    // With the pitch loop alone the nutation pair is still undamped to 3.2e-5 1/s
    // (docs/attitude-system.md §2): a marked pole at Re within 1e-4 of 0 near ±3.869 rad/s.
    let nutation = marked(&pitch)
        .into_iter()
        .find(|p| (p.1.abs() - 3.8687).abs() < 1e-3)
        .expect("the nutation pair is marked on the pitch locus");
    assert!(nutation.0 < 0.0 && nutation.0 > -1e-4, "{nutation:?}");
}

/// The text states the span flown and the paper orbit's perigee altitude, 84 km: from the
/// period by Kepler's third law, a = (μ T²/4π²)^(1/3), perigee altitude a(1 − e) − R_E with
/// μ = 398600.4418 km³/s² and R_E = 6378.137 km (WGS-84), e = 0.2.
#[test]
fn the_text_states_the_span_and_the_paper_orbits_perigee_inside_the_atmosphere() {
    let text = part4_text();
    assert!(
        text.contains(&format!("{QUICK_SPAN_S} s of each orbit")),
        "{text}"
    );
    let t: f64 = 7225.67;
    let a = (398_600.441_8 * t * t / (4.0 * std::f64::consts::PI.powi(2))).cbrt();
    let perigee_km = a * 0.8 - 6378.137;
    assert!((perigee_km - 84.4).abs() < 0.1, "{perigee_km}");
    assert!(
        text.contains(&format!(
            "perigee altitude {} km, below the 100 km Kármán line: inside the atmosphere",
            num(perigee_km)
        )),
        "{text}"
    );
    // The comparison: the paper's three loops on one δe are unstable (Part 2; issue 11:
    // +0.76 ± 2.51j on Eq. 6), the system meets its requirements.
    let cmp = table("system-vs-paper");
    let shared = cmp
        .rows
        .iter()
        .find(|r| r[0].contains("three loops on one δe"))
        .expect("the shared-actuator row");
    assert!(shared[2].starts_with("NOT stable"), "{shared:?}");
    let pole = shared[2]
        .split("rightmost pole ")
        .nth(1)
        .and_then(|s| s.split(" 1/s").next())
        .expect("the rightmost pole");
    let (re, im) = pole.split_once('±').expect("a complex pair");
    let re: f64 = re.parse().unwrap();
    let im: f64 = im.trim_end_matches('j').parse().unwrap();
    // The issue prints two decimals (rounding ±0.005); 0.01 and 0.03 are about 1 % of each.
    assert!(
        (re - 0.76).abs() < 0.01 && (im - 2.51).abs() < 0.03,
        "{pole}"
    );
    let system = cmp.rows.last().unwrap();
    assert!(
        system[3].starts_with("meets every requirement"),
        "{system:?}"
    );
    assert!(system[4].contains("within"), "{system:?}");
}
