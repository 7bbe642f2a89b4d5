//! Campaigns end to end on short runs: shard splits give bit-identical tables, rejections are
//! counted against an independent rule, an interrupted run resumes computing only the missing
//! chunks, and the statistics match scipy (tests/oracles/montecarlo_stats.json).

use montecarlo::execute::{chunks, fingerprint};
use montecarlo::merge::{MERGED_FILE, merge_dir};
use montecarlo::table::{self, Table};
use montecarlo::{Campaign, CampaignSpec, DesignChoice, Shard, Status, Summary, run_shard};
use scenario::{LoopId, Scenario};
use std::path::{Path, PathBuf};

const DISPERSIONS: &str = r#"
[montecarlo]
seed = 3
[montecarlo.dispersions]
jx_kgm2 = { distribution = "normal", sigma = 20.0 }
rotor_rate_rel_platform_rad_s = { distribution = "uniform", lo = -0.3, hi = 0.3 }
initial_nutation_deg = { distribution = "truncated_normal", sigma = 0.5, lo = 0.0, hi = 1.0 }
e = { distribution = "uniform", lo = -0.05, hi = 0.35 }
"#;

fn scenario() -> Scenario {
    Scenario::from_toml(&format!("{}\n{DISPERSIONS}", scenario::DEFAULT_TOML)).expect("valid")
}

fn campaign(cases: u64) -> Campaign {
    let sc = scenario();
    let spec = CampaignSpec {
        loop_id: LoopId::Lateral,
        design: DesignChoice::Paper,
        seed: sc.montecarlo.seed,
        cases,
        orbits: 0.02,
        dt_s: 0.1,
        e: None,
        i_deg: None,
        system: None,
    };
    Campaign::new(&sc, spec).expect("valid campaign")
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dualspin-mc-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run_split(c: &Campaign, dir: &Path, m: u64, chunk: u64) {
    for k in 0..m {
        run_shard(c, dir, Shard::new("t", k, m).unwrap(), chunk, "", &|_| {}).expect("runs");
    }
}

fn bits(t: &Table) -> Vec<u8> {
    table::to_bytes(t).unwrap()
}

#[test]
fn any_split_gives_the_same_table_bit_for_bit() {
    let c = campaign(24);
    let (one, four) = (scratch("split1"), scratch("split4"));
    run_split(&c, &one, 1, 32);
    run_split(&c, &four, 4, 5);
    let (a, b) = (merge_dir(&one).unwrap(), merge_dir(&four).unwrap());
    assert_eq!(a.rows.len(), 24);
    assert_eq!(bits(&a), bits(&b));
    // And against cases computed one at a time, in reverse order.
    for r in a.rows.iter().rev() {
        let again = c.case(r.k);
        assert_eq!(
            table::to_bytes(&Table {
                rows: vec![again],
                ..a.clone()
            })
            .unwrap(),
            table::to_bytes(&Table {
                rows: vec![r.clone()],
                ..a.clone()
            })
            .unwrap()
        );
    }
    assert!(
        a.rows.iter().any(|r| r.status == Status::Ok),
        "some cases run"
    );
    std::fs::remove_dir_all(&one).unwrap();
    std::fs::remove_dir_all(&four).unwrap();
    let _ = MERGED_FILE;
}

#[test]
fn unphysical_orbits_are_rejected_and_counted() {
    let c = campaign(40);
    let dir = scratch("reject");
    run_split(&c, &dir, 1, 40);
    let t = merge_dir(&dir).unwrap();
    // Independent rule: a = (μ T²/4π²)^(1/3); rejected iff e < 0 or a (1 − e) <= R_E, or
    // the drawn J_x breaks positivity (not at 20 kg m² of 548).
    let mu = 398_600.441_8_f64;
    let period = 7225.67f64;
    let a = (mu * period * period / (4.0 * std::f64::consts::PI.powi(2))).cbrt();
    let e_col = t.parameters.iter().position(|p| p == "e").unwrap();
    let mut expect = 0;
    for r in &t.rows {
        let e = r.values[e_col];
        let bad = e < 0.0 || a * (1.0 - e) <= 6378.137;
        assert_eq!(
            r.status == Status::Rejected,
            bad,
            "case {} e = {e}: {}",
            r.k,
            r.reason
        );
        expect += u64::from(bad);
        if bad {
            assert!(r.metrics.ns_deg.is_nan(), "a rejected case is not run");
        }
    }
    let s = Summary::of(&t);
    assert_eq!(s.rejected, expect);
    assert!(
        expect > 3 && expect < 30,
        "{expect}: both kinds occur with this draw"
    );
    assert_eq!(s.run, 40 - expect);
    let kinds: Vec<&str> = s.rejections.iter().map(|r| r.0.as_str()).collect();
    assert!(
        kinds.contains(&"eccentricity") && kinds.contains(&"perigee below the surface"),
        "{kinds:?}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_interrupted_run_computes_only_the_missing_chunks() {
    let c = campaign(20);
    let full = scratch("full");
    run_split(&c, &full, 1, 4);
    let whole = table::read(&full.join(Shard::ALL.file_name())).unwrap();
    // What a run killed after two of its five chunks leaves: their part files. One value is
    // altered, so a recomputation would show.
    let dir = scratch("resume");
    let parts = montecarlo::execute::parts_dir(&dir, Shard::ALL);
    std::fs::create_dir_all(&parts).unwrap();
    let fp = fingerprint(&c);
    assert_eq!(whole.fingerprint, fp);
    for (a, b) in chunks((0, 20), 4).into_iter().take(2) {
        let mut rows = whole.rows[a as usize..b as usize].to_vec();
        if a == 0 {
            rows[1].metrics.peak_voltage_v = 123.0;
        }
        let part = Table {
            rows,
            ..whole.clone()
        };
        table::write(&parts.join(format!("cases-{a:09}-{b:09}.parquet")), &part).unwrap();
    }
    let out = run_shard(&c, &dir, Shard::ALL, 4, "", &|_| {}).unwrap();
    assert_eq!((out.reused, out.computed), (8, 12));
    let resumed = table::read(&dir.join(Shard::ALL.file_name())).unwrap();
    assert_eq!(
        resumed.rows[1].metrics.peak_voltage_v, 123.0,
        "the part was reused"
    );
    let mut fixed = resumed.clone();
    fixed.rows[1].metrics.peak_voltage_v = whole.rows[1].metrics.peak_voltage_v;
    assert_eq!(bits(&fixed), bits(&whole));
    assert!(
        !parts.exists(),
        "the part files are removed once the shard is written"
    );
    // Run again: nothing to do.
    let again = run_shard(&c, &dir, Shard::ALL, 4, "", &|_| {}).unwrap();
    assert_eq!((again.reused, again.computed), (20, 0));
    std::fs::remove_dir_all(&full).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn another_campaign_in_the_directory_is_refused() {
    let dir = scratch("foreign");
    run_split(&campaign(4), &dir, 1, 4);
    let err = run_shard(&campaign(5), &dir, Shard::ALL, 4, "", &|_| {}).unwrap_err();
    assert!(err.to_string().contains("another campaign"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_missing_shard_is_named_at_merge() {
    let dir = scratch("missing");
    let c = campaign(6);
    run_shard(&c, &dir, Shard::new("t", 0, 2).unwrap(), 4, "", &|_| {}).unwrap();
    let err = merge_dir(&dir).unwrap_err().to_string();
    assert!(
        err.contains("3 of 6 cases missing (first: 3, 4, 5)"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn statistics_match_scipy() {
    let v: serde_json::Value =
        serde_json::from_str(include_str!("../../../tests/oracles/montecarlo_stats.json")).unwrap();
    for w in v["wilson"].as_array().unwrap() {
        let (x, n) = (w["successes"].as_u64().unwrap(), w["n"].as_u64().unwrap());
        let (lo, hi) = montecarlo::stats::wilson(x, n, montecarlo::stats::Z95).unwrap();
        assert!(
            (lo - w["lo"].as_f64().unwrap()).abs() < 1e-12,
            "{x}/{n}: {lo}"
        );
        assert!(
            (hi - w["hi"].as_f64().unwrap()).abs() < 1e-12,
            "{x}/{n}: {hi}"
        );
    }
    for s in v["spearman"].as_array().unwrap() {
        let f = |k: &str| -> Vec<f64> {
            s[k].as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        };
        let rho = montecarlo::stats::spearman(&f("x"), &f("y")).unwrap();
        assert!((rho - s["rho"].as_f64().unwrap()).abs() < 1e-12, "{rho}");
    }
}

#[test]
fn sensor_noise_and_bias_are_seeded_per_case_and_reach_the_loop() {
    let spec = || CampaignSpec {
        loop_id: LoopId::Lateral,
        design: DesignChoice::Paper,
        seed: 5,
        cases: 4,
        orbits: 0.02,
        dt_s: 0.1,
        e: None,
        i_deg: None,
        system: None,
    };
    let with = |extra: &str| {
        let sc = Scenario::from_toml(&format!("{}\n{extra}", scenario::DEFAULT_TOML)).unwrap();
        Campaign::new(&sc, spec()).unwrap()
    };
    let quiet = with("");
    let noisy = with("[montecarlo]\nsensor_noise_sigma = 1e-6\n");
    let biased = with(
        "[montecarlo.dispersions]\nsensor_bias = { distribution = \"normal\", sigma = 1e-6 }\n",
    );
    let v = |c: &Campaign, k| c.case(k).metrics.peak_voltage_v;
    for k in 0..2 {
        assert_eq!(
            v(&noisy, k).to_bits(),
            v(&noisy, k).to_bits(),
            "noise seeded by (seed, k)"
        );
        assert_ne!(
            v(&noisy, k),
            v(&quiet, k),
            "the noise reaches the controller"
        );
        assert_ne!(
            v(&biased, k),
            v(&quiet, k),
            "the bias reaches the controller"
        );
    }
    assert_ne!(v(&noisy, 0), v(&noisy, 1), "each case its own noise");
}
