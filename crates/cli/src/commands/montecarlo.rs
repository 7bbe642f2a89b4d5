//! `dualspin montecarlo run | merge | case | slurm`: parse, call the `montecarlo` crate, print.
//!
//! `run` prints what it will do before it starts (cases, shard, campaign) and, when stderr is
//! a terminal, a progress bar there; `merge` prints the summary table (or `--json`) and writes
//! DIR/merged.parquet; `case` re-runs one case; `slurm` prints a job-array script whose tasks
//! run the shards and whose task 0 submits the merge as a job depending on the whole array.

use crate::args::{CampaignArgs, MonteCarloAction, MonteCarloCaseArgs, MonteCarloMergeArgs};
use crate::args::{MonteCarloRunArgs, MonteCarloSlurmArgs};
use crate::commands::load;
use crate::output::{out, outln, print_json};
use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use montecarlo::merge::{MERGED_FILE, merge_dir};
use montecarlo::{Campaign, CampaignSpec, Shard, Status, Summary, SystemTarget, run_shard};
use scenario::{Fault, OrbitPreset};
use std::io::{IsTerminal, Write};
use std::path::Path;

/// Runs one `montecarlo` subcommand.
pub fn run(action: &MonteCarloAction) -> Result<()> {
    match action {
        MonteCarloAction::Run(a) => run_cases(a),
        MonteCarloAction::Merge(a) => merge(a),
        MonteCarloAction::Case(a) => case(a),
        MonteCarloAction::Slurm(a) => slurm(a),
    }
}

fn campaign(a: &CampaignArgs, cases: u64) -> Result<Campaign> {
    let sc = load(a.scenario.as_deref())?;
    let spec = CampaignSpec {
        loop_id: a.loop_id,
        design: a.design,
        seed: a.seed.unwrap_or(sc.montecarlo.seed),
        cases,
        orbits: a.orbits,
        dt_s: a.dt,
        e: a.e,
        i_deg: a.i_deg,
        system: a.system.then(|| SystemTarget {
            orbit: a.orbit.unwrap_or(OrbitPreset::Paper),
            fault: a.fault.unwrap_or(Fault::None),
        }),
    };
    Ok(Campaign::new(&sc, spec)?)
}

fn scenario_file(a: &CampaignArgs) -> String {
    a.scenario
        .as_deref()
        .map(|p| {
            std::fs::canonicalize(p)
                .unwrap_or_else(|_| p.to_path_buf())
                .display()
                .to_string()
        })
        .unwrap_or_default()
}

fn run_cases(a: &MonteCarloRunArgs) -> Result<()> {
    let shard = match &a.shard {
        Some(s) => Shard::parse(s)?,
        None => Shard::from_env(|k| std::env::var(k).ok())?,
    };
    let c = campaign(&a.campaign, a.cases)?;
    let (start, end) = shard.range(a.cases);
    let sp = c.spec();
    // A closed standard error cannot be reported anywhere: the failure is ignored (eprintln!
    // would panic).
    let _ = writeln!(
        std::io::stderr(),
        "montecarlo: cases {start}..{end} of {} (shard {}/{}), {}, seed {}, {} orbit(s), {} \
         dispersed parameter(s), {} thread(s) -> {}",
        sp.cases,
        shard.index,
        shard.count,
        match sp.system {
            Some(t) => format!(
                "attitude system ({} orbit, fault {}, RK4 step {} s)",
                t.orbit,
                t.fault,
                c.scenario().system.evaluation.step_s
            ),
            None => format!(
                "{} loop ({}, output step {} s)",
                sp.loop_id, sp.design, sp.dt_s
            ),
        },
        sp.seed,
        sp.orbits,
        c.parameters().len(),
        montecarlo::execute::threads(),
        a.out.display()
    );
    let bar = std::io::stderr().is_terminal().then(|| {
        let b = ProgressBar::new(end - start);
        b.set_style(
            ProgressStyle::with_template(
                "{elapsed_precise} [{bar:40}] {pos}/{len} cases eta {eta}",
            )
            .expect("the template is valid"),
        );
        b
    });
    let started = std::time::Instant::now();
    let outcome = run_shard(
        &c,
        &a.out,
        shard,
        a.chunk_cases,
        &scenario_file(&a.campaign),
        &|n| {
            if let Some(b) = &bar {
                b.set_position(n);
            }
        },
    )?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    outln!(
        "shard {}/{}: {} cases computed, {} reused, in {:.1} s -> {}",
        shard.index,
        shard.count,
        outcome.computed,
        outcome.reused,
        started.elapsed().as_secs_f64(),
        a.out.join(shard.file_name()).display()
    );
    Ok(())
}

/// `s` quoted for a POSIX shell when it needs it.
fn sh(s: &str) -> String {
    if !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "/._-+=:,".contains(c))
    {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', "'\\''"))
    }
}

/// The command-line flags that define `spec` (with `--scenario` when a file was given).
fn spec_flags(sp: &CampaignSpec, scenario_file: &str) -> String {
    let mut f = match sp.system {
        Some(t) => format!(
            "--system --orbit {} --fault {} --seed {} --orbits {}",
            t.orbit, t.fault, sp.seed, sp.orbits
        ),
        None => format!(
            "--loop {} --design {} --seed {} --orbits {} --dt {}",
            sp.loop_id, sp.design, sp.seed, sp.orbits, sp.dt_s
        ),
    };
    if let Some(e) = sp.e {
        f.push_str(&format!(" --e {e}"));
    }
    if let Some(i) = sp.i_deg {
        f.push_str(&format!(" --i-deg {i}"));
    }
    if !scenario_file.is_empty() {
        f.push_str(&format!(" --scenario {}", sh(scenario_file)));
    }
    f
}

/// The campaign flags of a fingerprint's campaign, for a command line.
fn campaign_flags(fingerprint: &str, scenario_file: &str) -> String {
    let v: serde_json::Value = serde_json::from_str(fingerprint).unwrap_or_default();
    match serde_json::from_value::<CampaignSpec>(v["campaign"].clone()) {
        Ok(sp) => spec_flags(&sp, scenario_file),
        Err(_) => "(the fingerprint names no campaign dualspin reads)".into(),
    }
}

fn pct(x: f64) -> String {
    format!("{:.2} %", 100.0 * x)
}

fn merge(a: &MonteCarloMergeArgs) -> Result<()> {
    let table = merge_dir(&a.dir)?;
    let path = a.dir.join(MERGED_FILE);
    montecarlo::table::write(&path, &table)?;
    let s = Summary::of(&table);
    if let Some(dir) = &a.report {
        let doc = report::content::montecarlo::document(&table, &s)?;
        report::document::writer::write(&doc, dir)?;
        let _ = writeln!(
            std::io::stderr(),
            "wrote the campaign's report to {}",
            dir.join("index.html").display()
        );
    }
    let flags = campaign_flags(&table.fingerprint, &table.scenario_file);
    let rerun = |k: u64| format!("dualspin montecarlo case {k} {flags}");
    if a.json {
        let worst: Vec<_> = s
            .worst
            .iter()
            .map(|w| serde_json::json!({"case": w, "rerun": rerun(w.k)}))
            .collect();
        return print_json(&serde_json::json!({
            "merged": path.display().to_string(),
            "campaign": serde_json::from_str::<serde_json::Value>(&table.fingerprint).unwrap_or_default(),
            "summary": s,
            "worst": worst,
        }));
    }
    outln!("campaign: {flags}");
    let reasons: Vec<String> = s
        .rejections
        .iter()
        .map(|(r, n)| format!("{r} {n}"))
        .collect();
    outln!(
        "cases {}: rejected {}{}, run {}, failed {}, diverged {}",
        s.cases,
        s.rejected,
        if reasons.is_empty() {
            String::new()
        } else {
            format!(" ({})", reasons.join(", "))
        },
        s.run,
        s.failed,
        s.diverged
    );
    match (s.pass_rate, s.pass_rate_95) {
        (Some(p), Some((lo, hi))) => outln!(
            "pointing budget {} deg (N-S and E-W after the transient): {}/{} pass = {} \
             (95 % Wilson interval {} to {})",
            sim::metrics::POINTING_BUDGET_DEG,
            s.passed,
            s.run,
            pct(p),
            pct(lo),
            pct(hi)
        ),
        _ => outln!("pointing budget: no case was run"),
    }
    outln!("worst cases:");
    outln!(
        "  {:>8}  {:>8}  {:>12}  {:>12}  {:>8}  re-run",
        "k",
        "status",
        "N-S deg",
        "E-W deg",
        "diverged"
    );
    for w in &s.worst {
        outln!(
            "  {:>8}  {:>8}  {:>12.5e}  {:>12.5e}  {:>8}  {}",
            w.k,
            w.status,
            w.ns_deg,
            w.ew_deg,
            w.diverged,
            rerun(w.k)
        );
    }
    if !table.parameters.is_empty() {
        outln!("rank correlation (Spearman) of each metric with each dispersed parameter:");
        out!("  {:<26}", "metric");
        for p in &table.parameters {
            out!(" {:>12}", shorten(p));
        }
        outln!();
        for m in montecarlo::merge::CORRELATED_METRICS {
            out!("  {m:<26}");
            for c in s.correlations.iter().filter(|c| c.metric == m) {
                out!(
                    " {:>12}",
                    c.rho.map_or("-".to_string(), |r| format!("{r:+.3}"))
                );
            }
            outln!();
        }
    }
    outln!("wrote {}", path.display());
    Ok(())
}

/// A column heading of at most 12 characters.
fn shorten(p: &str) -> String {
    p.chars().take(12).collect()
}

fn case(a: &MonteCarloCaseArgs) -> Result<()> {
    let cases =
        a.k.checked_add(1)
            .filter(|n| *n <= montecarlo::MAX_CASES)
            .with_context(|| {
                format!(
                    "k: expected a case number below {}, found {}",
                    montecarlo::MAX_CASES,
                    a.k
                )
            })?;
    let c = campaign(&a.campaign, cases)?;
    let r = c.case(a.k);
    if a.json {
        let values: serde_json::Map<String, serde_json::Value> = c
            .parameters()
            .iter()
            .zip(&r.values)
            .map(|(p, v)| (p.name().to_string(), serde_json::json!(v)))
            .collect();
        return print_json(&serde_json::json!({
            "k": r.k, "status": r.status, "reason": r.reason,
            "parameters": values, "metrics": r.metrics,
        }));
    }
    outln!(
        "case {}: {}{}",
        r.k,
        r.status,
        if r.reason.is_empty() {
            String::new()
        } else {
            format!(" ({})", r.reason)
        }
    );
    for (p, v) in c.parameters().iter().zip(&r.values) {
        outln!("  {:<32} {v}", p.name());
    }
    if r.status != Status::Rejected {
        let m = &r.metrics;
        outln!("  N-S pointing after transient    {} deg", m.ns_deg);
        outln!("  E-W pointing after transient    {} deg", m.ew_deg);
        outln!("  within budget                   {}", m.within_budget);
        outln!(
            "  nutation damping time (1/e)     {} s",
            m.nutation_damping_time_s
        );
        outln!(
            "  largest nutation angle          {} deg",
            m.nutation_angle_max_deg
        );
        outln!("  peak voltage                    {} V", m.peak_voltage_v);
        outln!(
            "  thruster impulse                {} N s",
            m.thruster_impulse_n_s
        );
        outln!("  diverged                        {}", m.diverged);
    }
    Ok(())
}

fn absolute(p: &Path) -> Result<std::path::PathBuf> {
    Ok(if p.is_absolute() {
        p.to_path_buf()
    } else {
        std::env::current_dir()
            .context("the current directory")?
            .join(p)
    })
}

fn slurm(a: &MonteCarloSlurmArgs) -> Result<()> {
    // Validate everything a task would, before any job is submitted.
    let c = campaign(&a.campaign, a.cases)?;
    Shard::new("--tasks", 0, a.tasks).map_err(|_| {
        anyhow::anyhow!(
            "--tasks: expected 1 to {} array tasks, found {}",
            montecarlo::shard::MAX_SHARDS,
            a.tasks
        )
    })?;
    if a.cpus_per_task == 0 {
        anyhow::bail!("--cpus-per-task: expected at least 1, found 0");
    }
    let exe = match &a.binary {
        Some(b) => absolute(b)?,
        None => std::env::current_exe().context("the dualspin binary's path")?,
    };
    let dir = absolute(&a.out)?;
    let sp = c.spec();
    let flags = spec_flags(sp, &scenario_file(&a.campaign));
    let (exe, d) = (
        sh(&exe.display().to_string()),
        sh(&dir.display().to_string()),
    );
    let mut s = String::new();
    s.push_str("#!/bin/bash\n");
    s.push_str(&format!(
        "# dualspin Monte Carlo: {} cases in {} array tasks; task 0 submits the merge, which runs\n\
         # once every task has succeeded. Submit with: sbatch THIS_FILE\n",
        sp.cases, a.tasks
    ));
    s.push_str("#SBATCH --job-name=dualspin-mc\n");
    s.push_str(&format!("#SBATCH --array=0-{}\n", a.tasks - 1));
    s.push_str(&format!("#SBATCH --cpus-per-task={}\n", a.cpus_per_task));
    s.push_str(&format!(
        "#SBATCH --output={}/slurm-%A_%a.out\n",
        dir.display()
    ));
    if let Some(p) = &a.partition {
        s.push_str(&format!("#SBATCH --partition={p}\n"));
    }
    if let Some(t) = &a.time {
        s.push_str(&format!("#SBATCH --time={t}\n"));
    }
    s.push_str("set -euo pipefail\n");
    s.push_str(&format!("mkdir -p {d}\n"));
    s.push_str("export RAYON_NUM_THREADS=\"${SLURM_CPUS_PER_TASK:-1}\"\n");
    s.push_str("if [ \"$SLURM_ARRAY_TASK_ID\" = 0 ]; then\n");
    s.push_str(&format!(
        "    sbatch --job-name=dualspin-mc-merge --dependency=afterok:\"$SLURM_ARRAY_JOB_ID\" \\\n\
         \x20       --kill-on-invalid-dep=yes --output={}/merge-%j.out \\\n\
         \x20       --wrap=\"{exe} montecarlo merge {d} > {d}/summary.txt\"\n",
        dir.display()
    ));
    s.push_str("fi\n");
    s.push_str("# The shard comes from SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT.\n");
    s.push_str(&format!(
        "{exe} montecarlo run --cases {} {flags} --out {d}\n",
        sp.cases
    ));
    out!("{s}");
    Ok(())
}
