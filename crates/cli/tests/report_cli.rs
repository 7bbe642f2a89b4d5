//! `dualspin report` and `dualspin rlocus` end to end on the built binary.

use std::process::{Command, Output};

fn dualspin(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dualspin"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn temp_dir(tag: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("dualspin-report-cli-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The paper loops' features, computed independently (exact rationals and 60-digit roots,
/// tests/oracles/rlocus_paper.py).
const ORACLE: &str = include_str!("../../../tests/oracles/rlocus_paper.json");

#[test]
fn quick_report_writes_the_documents_and_every_figure() {
    let dir = temp_dir("quick");
    let out = dir.join("report");
    let o = dualspin(&["report", "--quick", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    // Figs 2–42 of the paper except Fig. 1 (a coordinate sketch): 41 figures.
    for n in 2..=42 {
        let id = format!("fig{n:02}");
        assert!(
            html.contains(&format!("<figure id=\"{id}\">")),
            "{id} in index.html"
        );
        assert!(
            md.contains(&format!("**Fig. {n}**")),
            "Fig. {n} in report.md"
        );
        assert!(
            out.join("figures").join(format!("{id}.svg")).is_file(),
            "{id}.svg"
        );
    }
    assert!(out.join("data/claims.csv").is_file());
    assert!(
        html.contains("data-status=\"pending\""),
        "the render check is in the page"
    );
    // Written atomically: nothing else is left next to the output.
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["report"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_bad_scenario_fails_cleanly_and_writes_nothing() {
    let dir = temp_dir("bad");
    let scenario = dir.join("bad.toml");
    std::fs::write(&scenario, "[loops.lateral]\ngain = \"abc\"\n").unwrap();
    let out = dir.join("report");
    let o = dualspin(&[
        "report",
        "--quick",
        "--scenario",
        scenario.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("error:"));
    assert!(!out.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn rlocus_json_has_the_issue_keys_and_the_oracle_features() {
    let oracle: serde_json::Value = serde_json::from_str(ORACLE).unwrap();
    for name in ["longitudinal", "lateral", "directional"] {
        let o = dualspin(&["rlocus", "--loop", name, "--json"]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert!(v["asymptotes"]["angles_deg"].is_object(), "{name}");
        assert!(v["asymptotes"].get("centroid").is_some(), "{name}");
        let gains = v["gains"].as_array().unwrap();
        let branches = v["branches"].as_array().unwrap();
        assert!(!branches.is_empty() && gains.len() > 10);
        for b in branches {
            assert_eq!(b.as_array().unwrap().len(), gains.len());
            assert_eq!(b[0].as_array().unwrap().len(), 2, "[re, im]");
        }
        // Every oracle jω crossing is found, with its gain to 1e-5 relative: the oracle is
        // exact; the engine's crossing at ω ≈ 1.77e-3 rad/s lies on a near pole–zero pair
        // (7.4e-9 from the axis), where the gain (8.7e13) is conditioned ~1e5 times worse than
        // the others (measured: 4.3e-6 relative), the rest agree to 1e-9.
        let ours = v["imaginary_axis_crossings"].as_array().unwrap();
        for c in oracle[name]["imaginary_axis_crossings"].as_array().unwrap() {
            let (w, k) = (c["omega"].as_f64().unwrap(), c["gain"].as_f64().unwrap());
            assert!(
                ours.iter().any(|x| {
                    (x["omega"].as_f64().unwrap() - w).abs() <= 1e-6 * w.max(1e-3)
                        && (x["gain"].as_f64().unwrap() / k - 1.0).abs() < 1e-5
                }),
                "{name}: crossing ω = {w}, k = {k} not in {ours:?}"
            );
        }
        for b in oracle[name]["breakaway_points"].as_array().unwrap() {
            let k = b["gain"].as_f64().unwrap();
            assert!(
                v["breakaway_points"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .any(|x| (x["gain"].as_f64().unwrap() / k - 1.0).abs() < 1e-6
                        && x["s"].as_array().unwrap().len() == 2),
                "{name}: breakaway k = {k}"
            );
        }
        assert_eq!(
            v["design"]["gain"].as_f64().unwrap(),
            oracle[name]["design_gain"].as_f64().unwrap()
        );
    }
}

#[test]
fn rlocus_gain_sign_svg_and_zoom() {
    let dir = temp_dir("svg");
    let svg = dir.join("lat.svg");
    let o = dualspin(&[
        "rlocus",
        "--loop",
        "lateral",
        "--gain-sign",
        "neg",
        "--json",
        "--svg",
        svg.to_str().unwrap(),
        "--zoom",
        "-0.15,0.15,-0.12,0.12",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(
        v["gains"]
            .as_array()
            .unwrap()
            .iter()
            .all(|k| k.as_f64().unwrap() <= 0.0)
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && text.contains("Re s (1/s)") && text.contains("design k"));
    for bad in [
        ["--zoom", "1,0,0,1"],
        ["--zoom", "a,b"],
        ["--gain-sign", "up"],
    ] {
        let o = dualspin(&[
            "rlocus",
            "--loop",
            "lateral",
            bad[0],
            bad[1],
            "--svg",
            svg.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(2), "{bad:?}");
    }
    let o = dualspin(&["rlocus", "--loop", "lateral", "--zoom", "-1,1,-1,1"]);
    assert_eq!(o.status.code(), Some(2), "--zoom needs --svg");
    let o = dualspin(&["rlocus", "--loop", "sideways"]);
    assert_eq!(o.status.code(), Some(2));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn rlocus_all_draws_the_papers_figure_set() {
    let dir = temp_dir("all");
    let out = dir.join("loci");
    let o = dualspin(&["rlocus", "--all", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for n in [5, 6, 7, 8, 9, 10, 11, 12, 17, 18, 19, 20, 21, 24, 25, 26] {
        assert!(
            out.join(format!("figures/fig{n:02}.svg")).is_file(),
            "Fig. {n}"
        );
        assert!(
            out.join(format!("data/fig{n:02}.json")).is_file(),
            "Fig. {n}"
        );
    }
    assert!(out.join("index.html").is_file());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn figures_only_writes_every_figure_alone_with_its_caption() {
    let dir = temp_dir("figures-only");
    let figs = dir.join("figs");
    let o = dualspin(&[
        "report",
        "--quick",
        "--figures-only",
        figs.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let svgs: Vec<String> = std::fs::read_dir(&figs)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".svg"))
        .collect();
    assert!(svgs.len() >= 41, "{svgs:?}");
    let fig35 = std::fs::read_to_string(figs.join("fig35.svg")).unwrap();
    assert!(fig35.starts_with("<svg"), "a standalone SVG");
    assert!(fig35.contains("<title>Fig. 35: "), "caption in <title>");
    assert!(fig35.contains("<desc>"), "note in <desc>");
    assert!(!figs.join("index.html").exists(), "figures only");
    // A directory of the user's is left alone, with exit code 2 naming the flag.
    let mine = dir.join("mine");
    std::fs::create_dir_all(&mine).unwrap();
    std::fs::write(mine.join("thesis.tex"), "mine").unwrap();
    let o = dualspin(&[
        "report",
        "--quick",
        "--figures-only",
        mine.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--figures-only"));
    assert_eq!(
        std::fs::read_to_string(mine.join("thesis.tex")).unwrap(),
        "mine"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn pdf_without_a_browser_is_a_clear_error_before_any_work() {
    let dir = temp_dir("no-browser");
    let out = dir.join("report");
    let o = Command::new(env!("CARGO_BIN_EXE_dualspin"))
        .args(["report", "--quick", "--pdf", "--out", out.to_str().unwrap()])
        .env("PATH", dir.join("no-such-dir"))
        .env_remove("CHROMIUM")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("--pdf") && err.contains("chromium"), "{err}");
    assert!(!out.exists(), "nothing written");
    std::fs::remove_dir_all(&dir).unwrap();
}
