//! Merging a campaign's shard tables into one table and its summary.
//!
//! [`merge_dir`] reads every `shard-*.parquet` of a directory, checks they are one campaign (one
//! fingerprint) and hold every case 0..N exactly once (else it names the missing cases and the
//! shard to re-run), and returns the rows in increasing k. [`Summary::of`] computes:
//! * counts: cases, rejected (never run), failed, run (= cases − rejected), diverged;
//! * the pass rate of the pointing budget over the run cases (a failed or diverged case fails)
//!   with its 95 % Wilson interval ([`crate::stats::wilson`]);
//! * the worst cases: diverged ones first, then by the larger of the N–S and E–W pointing;
//! * the Spearman rank correlation of each metric with each dispersed parameter over the cases
//!   run to the end ([`crate::stats::spearman`]).

use crate::MonteCarloError;
use crate::campaign::{CaseRecord, Status};
use crate::stats::{Z95, spearman, wilson};
use crate::table::{self, METRIC_COLUMNS, Table, metric};
use serde::Serialize;
use std::path::Path;

/// The merged table's file name in the result directory.
pub const MERGED_FILE: &str = "merged.parquet";

/// Worst cases listed.
pub const WORST_CASES: usize = 5;

/// The metrics correlated with the parameters (the numeric ones that vary).
pub const CORRELATED_METRICS: [&str; 6] = [
    "ns_deg",
    "ew_deg",
    "nutation_damping_time_s",
    "nutation_angle_max_deg",
    "peak_voltage_v",
    "thruster_impulse_n_s",
];

/// Reads and checks the shard tables of `dir` (module docs).
pub fn merge_dir(dir: &Path) -> Result<Table, MonteCarloError> {
    if !dir.is_dir() {
        return Err(MonteCarloError::Campaign {
            dir: dir.display().to_string(),
            reason: "no such directory; give the --out DIR of `dualspin montecarlo run`".into(),
        });
    }
    let entries = std::fs::read_dir(dir).map_err(|e| MonteCarloError::file(dir, e))?;
    let mut files: Vec<_> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("shard-") && n.ends_with(".parquet"))
        })
        .collect();
    files.sort();
    let campaign_err = |reason: String| MonteCarloError::Campaign {
        dir: dir.display().to_string(),
        reason,
    };
    if files.is_empty() {
        return Err(campaign_err(
            "no shard-*.parquet files: run `dualspin montecarlo run --out DIR` first".into(),
        ));
    }
    let mut merged: Option<Table> = None;
    for f in &files {
        let t = table::read(f)?;
        match &mut merged {
            None => merged = Some(t),
            Some(m) => {
                if m.fingerprint != t.fingerprint {
                    return Err(campaign_err(format!(
                        "{} belongs to another campaign than {} ({} vs {})",
                        f.display(),
                        files[0].display(),
                        t.fingerprint,
                        m.fingerprint
                    )));
                }
                m.rows.extend(t.rows);
            }
        }
    }
    let mut m = merged.expect("at least one file");
    m.rows.sort_by_key(|r| r.k);
    let cases: u64 = serde_json::from_str::<serde_json::Value>(&m.fingerprint)
        .ok()
        .and_then(|v| v["campaign"]["cases"].as_u64())
        .ok_or_else(|| campaign_err("the fingerprint names no case count".into()))?;
    if let Some(w) = m.rows.windows(2).find(|w| w[0].k == w[1].k) {
        return Err(campaign_err(format!(
            "case {} is in two shard files: the directory mixes two splits; keep one split's files",
            w[0].k
        )));
    }
    if m.rows.len() as u64 != cases {
        let have: std::collections::HashSet<u64> = m.rows.iter().map(|r| r.k).collect();
        let missing: Vec<u64> = (0..cases).filter(|k| !have.contains(k)).collect();
        return Err(campaign_err(format!(
            "{} of {cases} cases missing (first: {}); run the shards that hold them (the same \
             `montecarlo run` with their --shard K/M) and merge again",
            missing.len(),
            missing
                .iter()
                .take(5)
                .map(u64::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    Ok(m)
}

/// One worst case.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WorstCase {
    /// Its number.
    pub k: u64,
    /// Its status.
    pub status: Status,
    /// N–S pointing after the transient, deg.
    pub ns_deg: f64,
    /// E–W pointing after the transient, deg.
    pub ew_deg: f64,
    /// Diverged.
    pub diverged: bool,
}

/// The rank correlation of one metric with one parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Correlation {
    /// The metric column.
    pub metric: &'static str,
    /// The parameter column.
    pub parameter: String,
    /// Spearman's ρ (`None`: fewer than 3 finite pairs, or a constant series).
    pub rho: Option<f64>,
}

/// The summary of a merged campaign (module docs).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Cases drawn.
    pub cases: u64,
    /// Rejected as unphysical (never run).
    pub rejected: u64,
    /// Run (cases − rejected).
    pub run: u64,
    /// Runs that stopped early.
    pub failed: u64,
    /// Run cases that diverged (failed ones included).
    pub diverged: u64,
    /// Run cases within the pointing budget after the transients.
    pub passed: u64,
    /// passed / run.
    pub pass_rate: Option<f64>,
    /// Its 95 % Wilson interval.
    pub pass_rate_95: Option<(f64, f64)>,
    /// The worst cases, worst first.
    pub worst: Vec<WorstCase>,
    /// Rank correlations, by metric then parameter.
    pub correlations: Vec<Correlation>,
    /// The reasons for rejection (the check, the text before the reason's first `:`), each
    /// with its count, most frequent first.
    pub rejections: Vec<(String, u64)>,
}

fn worst_key(r: &CaseRecord) -> (bool, f64) {
    let m = &r.metrics;
    let p = m.ns_deg.max(m.ew_deg);
    (m.diverged, if p.is_nan() { f64::INFINITY } else { p })
}

impl Summary {
    /// The summary of `table` (module docs).
    pub fn of(table: &Table) -> Self {
        let rows = &table.rows;
        let count = |f: &dyn Fn(&CaseRecord) -> bool| rows.iter().filter(|r| f(r)).count() as u64;
        let rejected = count(&|r| r.status == Status::Rejected);
        let run = rows.len() as u64 - rejected;
        let passed = count(&|r| r.status != Status::Rejected && r.metrics.within_budget);
        let mut ran: Vec<&CaseRecord> = rows
            .iter()
            .filter(|r| r.status != Status::Rejected)
            .collect();
        ran.sort_by(|a, b| {
            let (ka, kb) = (worst_key(a), worst_key(b));
            kb.0.cmp(&ka.0)
                .then(kb.1.total_cmp(&ka.1))
                .then(a.k.cmp(&b.k))
        });
        let worst = ran
            .iter()
            .take(WORST_CASES)
            .map(|r| WorstCase {
                k: r.k,
                status: r.status,
                ns_deg: r.metrics.ns_deg,
                ew_deg: r.metrics.ew_deg,
                diverged: r.metrics.diverged,
            })
            .collect();
        let ok: Vec<&CaseRecord> = rows.iter().filter(|r| r.status == Status::Ok).collect();
        let mut correlations = Vec::new();
        for name in CORRELATED_METRICS {
            let m = METRIC_COLUMNS
                .iter()
                .position(|c| *c == name)
                .expect("a metric column");
            let y: Vec<f64> = ok.iter().map(|r| metric(&r.metrics, m)).collect();
            for (j, p) in table.parameters.iter().enumerate() {
                let x: Vec<f64> = ok.iter().map(|r| r.values[j]).collect();
                correlations.push(Correlation {
                    metric: name,
                    parameter: p.clone(),
                    rho: spearman(&x, &y),
                });
            }
        }
        let mut reasons: Vec<(String, u64)> = Vec::new();
        for r in rows.iter().filter(|r| r.status == Status::Rejected) {
            let head = r
                .reason
                .split_once(':')
                .map_or(r.reason.as_str(), |h| h.0)
                .to_string();
            match reasons.iter_mut().find(|(h, _)| *h == head) {
                Some((_, n)) => *n += 1,
                None => reasons.push((head, 1)),
            }
        }
        reasons.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
        Summary {
            cases: rows.len() as u64,
            rejected,
            run,
            failed: count(&|r| r.status == Status::Failed),
            diverged: count(&|r| r.status != Status::Rejected && r.metrics.diverged),
            passed,
            pass_rate: (run > 0).then(|| passed as f64 / run as f64),
            pass_rate_95: wilson(passed, run, Z95),
            worst,
            correlations,
            rejections: reasons,
        }
    }
}
