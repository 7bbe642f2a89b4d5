//! `dualspin montecarlo` end to end: shards (by flag and by Slurm's environment) merge to the
//! single-process table byte for byte, a finished shard is not recomputed, bad dispersions and
//! flags exit 2 naming the field, and the Slurm script names the array and the merge.

mod common;
use common::{dualspin, json, refused};
use std::path::PathBuf;
use std::process::Command;

const DISPERSIONS: &str = r#"
[montecarlo]
seed = 11
[montecarlo.dispersions]
jx_kgm2 = { distribution = "normal", sigma = 20.0 }
e = { distribution = "uniform", lo = -0.02, hi = 0.3 }
"#;

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dualspin-mccli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn scenario_file(dir: &std::path::Path, extra: &str) -> String {
    let p = dir.join("mc.toml");
    std::fs::write(&p, format!("{}\n{extra}", scenario::DEFAULT_TOML)).unwrap();
    p.display().to_string()
}

fn run(args: &[&str], env: &[(&str, &str)]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_dualspin"))
        .args(args)
        .env_remove("SLURM_ARRAY_TASK_ID")
        .env_remove("SLURM_ARRAY_TASK_COUNT")
        .env_remove("JOB_COMPLETION_INDEX")
        .envs(env.iter().copied())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn shards_merge_to_the_single_process_table() {
    let dir = scratch("shards");
    let sc = scenario_file(&dir, DISPERSIONS);
    let base = [
        "montecarlo",
        "run",
        "--scenario",
        &sc,
        "--cases",
        "12",
        "--orbits",
        "0.02",
        "--design",
        "paper",
    ];
    let one = dir.join("one").display().to_string();
    let many = dir.join("many").display().to_string();
    let mut a = base.to_vec();
    a.extend(["--out", &one]);
    run(&a, &[]);
    // Three shards: one by flag, two from Slurm's variables.
    let mut b = base.to_vec();
    b.extend(["--out", &many, "--shard", "0/3", "--chunk-cases", "2"]);
    run(&b, &[]);
    let mut c = base.to_vec();
    c.extend(["--out", &many, "--chunk-cases", "3"]);
    for task in ["1", "2"] {
        run(
            &c,
            &[
                ("SLURM_ARRAY_TASK_ID", task),
                ("SLURM_ARRAY_TASK_COUNT", "3"),
            ],
        );
    }
    let s1 = json(&["montecarlo", "merge", &one, "--json"]);
    let s3 = json(&["montecarlo", "merge", &many, "--json"]);
    assert_eq!(s1["summary"], s3["summary"]);
    let merged = |d: &str| std::fs::read(PathBuf::from(d).join("merged.parquet")).unwrap();
    assert_eq!(merged(&one), merged(&many), "merged tables differ");
    // Rejections counted: e < 0 or perigee below the surface (e > 0.2104).
    let s = &s1["summary"];
    assert_eq!(s["cases"], 12);
    assert_eq!(
        s["rejected"].as_u64().unwrap() + s["run"].as_u64().unwrap(),
        12
    );
    // The worst case's re-run command reproduces its metrics.
    let w = &s1["worst"][0];
    let rerun = w["rerun"].as_str().unwrap();
    let args: Vec<&str> = rerun.split(' ').skip(1).chain(["--json"]).collect();
    let case = json(&args);
    assert_eq!(case["metrics"]["ns_deg"], w["case"]["ns_deg"], "{rerun}");
    // A finished shard is read, not recomputed.
    let again = run(&a, &[]);
    assert!(again.contains("0 cases computed, 12 reused"), "{again}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_dispersions_and_flags_exit_2_naming_the_field() {
    let dir = scratch("bad");
    let out = dir.join("o").display().to_string();
    let bad = scenario_file(
        &dir,
        "[montecarlo.dispersions]\njx_kgm2 = { distribution = \"normal\", sigma = 0 }\n",
    );
    refused(
        &[
            "montecarlo",
            "run",
            "--scenario",
            &bad,
            "--cases",
            "4",
            "--out",
            &out,
        ],
        "montecarlo.dispersions.jx_kgm2.sigma: expected a standard deviation > 0, found 0",
    );
    let bad = scenario_file(
        &dir,
        "[montecarlo.dispersions]\nspin = { distribution = \"normal\", sigma = 1 }\n",
    );
    refused(
        &[
            "montecarlo",
            "run",
            "--scenario",
            &bad,
            "--cases",
            "4",
            "--out",
            &out,
        ],
        "montecarlo.dispersions.spin: unknown field",
    );
    refused(
        &["montecarlo", "run", "--cases", "0", "--out", &out],
        "--cases: expected a number of cases in [1, 1000000]",
    );
    refused(
        &["montecarlo", "run", "--cases", "2000000", "--out", &out],
        "--cases",
    );
    refused(
        &[
            "montecarlo",
            "run",
            "--cases",
            "4",
            "--shard",
            "4/4",
            "--out",
            &out,
        ],
        "--shard: expected K/M",
    );
    refused(
        &[
            "montecarlo",
            "run",
            "--cases",
            "4",
            "--orbits",
            "-1",
            "--out",
            &out,
        ],
        "--orbits",
    );
    refused(
        &[
            "montecarlo",
            "run",
            "--cases",
            "4",
            "--dt",
            "0",
            "--out",
            &out,
        ],
        "--dt",
    );
    refused(&["montecarlo", "merge", &out], "no such directory");
    std::fs::create_dir_all(&out).unwrap();
    refused(&["montecarlo", "merge", &out], "no shard-*.parquet files");
    refused(
        &[
            "montecarlo",
            "slurm",
            "--cases",
            "4",
            "--tasks",
            "0",
            "--out",
            &out,
        ],
        "--tasks",
    );
    assert!(
        !PathBuf::from(&out)
            .join("shard-00000-of-00001.parquet")
            .exists()
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_slurm_script_runs_the_array_then_the_merge() {
    let o = dualspin(&[
        "montecarlo",
        "slurm",
        "--cases",
        "100",
        "--tasks",
        "4",
        "--out",
        "/tmp/x y",
        "--time",
        "00:10:00",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s = String::from_utf8(o.stdout).unwrap();
    assert!(s.starts_with("#!/bin/bash\n"));
    for line in [
        "#SBATCH --array=0-3",
        "#SBATCH --time=00:10:00",
        "--dependency=afterok:\"$SLURM_ARRAY_JOB_ID\"",
        "montecarlo merge '/tmp/x y'",
        "montecarlo run --cases 100 --loop lateral --design tuned --seed 0 --orbits 1 --dt 0.1 --out '/tmp/x y'",
    ] {
        assert!(s.contains(line), "missing {line:?} in\n{s}");
    }
}

const SYSTEM_DISPERSIONS: &str = r#"
[montecarlo]
seed = 4
[montecarlo.dispersions]
jx_kgm2 = { distribution = "normal", sigma = 10.0 }
thruster_misalignment_deg = { distribution = "normal", sigma = 1.0 }
thruster_impulse_error = { distribution = "uniform", lo = -0.05, hi = 0.05 }
"#;

/// The default scenario with a 100 s transient (short flights still measure the pointing) and
/// `extra` appended.
fn system_scenario_file(dir: &std::path::Path, extra: &str) -> String {
    let p = dir.join("mc-system.toml");
    let base = scenario::DEFAULT_TOML.replacen("transient_s = 600.0", "transient_s = 100.0", 1);
    assert_ne!(base, scenario::DEFAULT_TOML);
    std::fs::write(&p, format!("{base}\n{extra}")).unwrap();
    p.display().to_string()
}

/// A campaign of the attitude system: the shards merge to the single-process table, a case
/// re-run alone prints the row's values, the thrusters' impulse is measured, the Slurm script
/// and the merge's re-run commands carry --system, and `report --montecarlo DIR` lays out the
/// campaign in the report.
#[test]
fn a_system_campaign_runs_merges_reruns_and_reports() {
    let dir = scratch("system");
    let sc = system_scenario_file(&dir, SYSTEM_DISPERSIONS);
    let (one, two) = (dir.join("one"), dir.join("two"));
    let campaign = [
        "--scenario",
        &sc,
        "--system",
        "--orbit",
        "paper",
        "--orbits",
        "0.025",
    ];
    fn with<'a>(campaign: &[&'a str], extra: &[&'a str]) -> Vec<&'a str> {
        [campaign, extra].concat()
    }
    let mut args = vec!["montecarlo", "run"];
    args.extend(with(
        &campaign,
        &["--cases", "6", "--out", one.to_str().unwrap()],
    ));
    run(&args, &[]);
    for shard in ["0/2", "1/2"] {
        let mut args = vec!["montecarlo", "run"];
        args.extend(with(
            &campaign,
            &[
                "--cases",
                "6",
                "--shard",
                shard,
                "--out",
                two.to_str().unwrap(),
            ],
        ));
        run(&args, &[]);
    }
    let a = json(&["montecarlo", "merge", one.to_str().unwrap(), "--json"]);
    json(&["montecarlo", "merge", two.to_str().unwrap(), "--json"]);
    assert_eq!(
        std::fs::read(one.join("merged.parquet")).unwrap(),
        std::fs::read(two.join("merged.parquet")).unwrap()
    );
    assert_eq!(a["campaign"]["campaign"]["system"]["orbit"], "paper");
    assert_eq!(a["summary"]["run"], 6);
    let rerun = a["worst"][0]["rerun"].as_str().unwrap();
    assert!(
        rerun.contains("--system --orbit paper --fault none"),
        "{rerun}"
    );
    // The worst case alone, value for value.
    let k = a["worst"][0]["case"]["k"].as_u64().unwrap().to_string();
    let mut args = vec!["montecarlo", "case", &k];
    args.extend(with(&campaign, &["--seed", "4", "--json"]));
    let case = json(&args);
    assert_eq!(case["metrics"]["ns_deg"], a["worst"][0]["case"]["ns_deg"]);
    assert!(case["metrics"]["thruster_impulse_n_s"].as_f64().unwrap() > 0.0);
    assert!(case["parameters"]["thruster_misalignment_deg"].is_f64());
    // The Slurm script runs the system's shards.
    let mut args = vec!["montecarlo", "slurm"];
    args.extend(with(
        &campaign,
        &["--cases", "6", "--tasks", "2", "--out", "/tmp/x"],
    ));
    let script = run(&args, &[]);
    assert!(
        script.contains("--system --orbit paper --fault none --seed 4 --orbits 0.025"),
        "{script}"
    );
    // The report's Monte Carlo section, with the thruster impulse histogram.
    let rep = dir.join("report");
    run(
        &[
            "report",
            "--quick",
            "--out",
            rep.to_str().unwrap(),
            "--montecarlo",
            one.to_str().unwrap(),
        ],
        &[],
    );
    let html = std::fs::read_to_string(rep.join("index.html")).unwrap();
    assert!(html.contains("Dispersion Monte Carlo"));
    assert!(html.contains("complete attitude stability system"));
    let passed = a["summary"]["passed"].as_u64().unwrap();
    assert!(html.contains(&format!("{passed}/6 run cases within")));
    // The summary of findings points to the section.
    assert!(html.contains(&format!(
        "{passed}/6 cases run hold the 0.047° pointing budget"
    )));
    assert!(html.contains("Monte Carlo section"));
    assert!(
        rep.join("data/montecarlo-hist-thruster_impulse_n_s.csv")
            .exists()
    );
    assert!(rep.join("data/montecarlo-scatter-ns_deg.csv").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn system_campaign_refusals_exit_2_naming_the_field() {
    let dir = scratch("sysbad");
    let out = dir.join("o").display().to_string();
    let thrusters = system_scenario_file(&dir, SYSTEM_DISPERSIONS);
    refused(
        &[
            "montecarlo",
            "run",
            "--scenario",
            &thrusters,
            "--cases",
            "2",
            "--out",
            &out,
        ],
        "montecarlo.dispersions.thruster_misalignment_deg: expected no thruster dispersion in a loop campaign",
    );
    refused(
        &[
            "montecarlo",
            "run",
            "--scenario",
            &thrusters,
            "--system",
            "--orbits",
            "0.01",
            "--cases",
            "2",
            "--out",
            &out,
        ],
        "--orbits: expected a span longer than [system.evaluation] transient_s",
    );
    refused(
        &[
            "montecarlo",
            "run",
            "--system",
            "--e",
            "0.6",
            "--cases",
            "2",
            "--out",
            &out,
        ],
        "--e: expected an eccentricity whose perigee is above the surface",
    );
    refused(
        &[
            "montecarlo",
            "run",
            "--orbit",
            "molniya",
            "--cases",
            "2",
            "--out",
            &out,
        ],
        "--system",
    );
    let sensor = scenario_file(
        &dir,
        "[montecarlo.dispersions]\nsensor_bias = { distribution = \"normal\", sigma = 1e-6 }\n",
    );
    refused(
        &[
            "montecarlo",
            "run",
            "--scenario",
            &sensor,
            "--system",
            "--cases",
            "2",
            "--out",
            &out,
        ],
        "montecarlo.dispersions.sensor_bias: expected no loop-sensor dispersion",
    );
    let bad = scenario_file(
        &dir,
        "[montecarlo.dispersions]\nthruster_impulse_error = { distribution = \"uniform\", lo = 0.1, hi = 0.0 }\n",
    );
    refused(
        &[
            "montecarlo",
            "run",
            "--scenario",
            &bad,
            "--system",
            "--cases",
            "2",
            "--out",
            &out,
        ],
        "montecarlo.dispersions.thruster_impulse_error.hi: expected an upper bound > lo",
    );
    refused(
        &[
            "report",
            "--quick",
            "--out",
            &out,
            "--montecarlo",
            &dir.join("none").display().to_string(),
        ],
        "--montecarlo",
    );
    assert!(!PathBuf::from(&out).exists());
    std::fs::remove_dir_all(&dir).unwrap();
}
