//! Running a shard into a result directory, resumably.
//!
//! The campaign's cases are cut into chunks at multiples of `chunk_cases` (global boundaries,
//! clipped to the shard's range). Each chunk's cases run in parallel (rayon; chunks too), and a
//! finished chunk is written at once as `DIR/.parts-K-of-M/cases-<start>-<end>.parquet`
//! (atomically; one directory per shard, so concurrent shards never touch each other's files).
//! When every chunk is done the shard's table `DIR/shard-K-of-M.parquet` is written
//! (atomically), then the shard's part files are removed. A killed run therefore loses at most
//! the chunks in flight: run again with the same arguments, and it reads the finished parts
//! (their fingerprint must match) and computes only the missing chunks. A shard whose table
//! exists is not run again.
//!
//! Files dualspin did not write are never removed; a directory holding another campaign's files
//! (another fingerprint) is refused, naming what differs.

use crate::MonteCarloError;
use crate::campaign::{Campaign, CaseRecord};
use crate::shard::Shard;
use crate::table::{self, Table};
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// Default chunk size: 32 cases (about 3 s of one-orbit cases per core between checkpoints).
pub const DEFAULT_CHUNK_CASES: u64 = 32;

/// What a shard's run did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct ShardOutcome {
    /// The shard.
    pub shard: Shard,
    /// Its cases [start, end).
    pub range: (u64, u64),
    /// Cases computed now.
    pub computed: u64,
    /// Cases read back from an earlier, interrupted run (or an existing shard table).
    pub reused: u64,
}

/// Worker threads a shard runs on (rayon's pool: `RAYON_NUM_THREADS`, else the CPUs).
pub fn threads() -> usize {
    rayon::current_num_threads()
}

/// The fingerprint of `campaign` (see [`crate::table`]).
pub fn fingerprint(campaign: &Campaign) -> String {
    let scenario = serde_json::to_string(campaign.scenario()).expect("a scenario serialises");
    serde_json::json!({
        "dualspin": env!("CARGO_PKG_VERSION"),
        "campaign": campaign.spec(),
        "parameters": campaign.parameters().iter().map(|p| p.name()).collect::<Vec<_>>(),
        "compensator": campaign.controller(),
        "scenario_digest": format!("{:016x}", fnv1a(scenario.as_bytes())),
    })
    .to_string()
}

/// FNV-1a, 64 bits: a digest that tells scenarios apart (not a security hash).
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The chunks [start, end) of `range`: boundaries at multiples of `chunk`.
pub fn chunks((start, end): (u64, u64), chunk: u64) -> Vec<(u64, u64)> {
    let mut out = Vec::new();
    let mut a = start;
    while a < end {
        let b = ((a / chunk + 1) * chunk).min(end);
        out.push((a, b));
        a = b;
    }
    out
}

/// The directory of shard `shard`'s part files (one per shard: shards never touch each other's).
pub fn parts_dir(dir: &Path, shard: Shard) -> PathBuf {
    dir.join(format!(".parts-{:05}-of-{:05}", shard.index, shard.count))
}

fn part_path(parts: &Path, (a, b): (u64, u64)) -> PathBuf {
    parts.join(format!("cases-{a:09}-{b:09}.parquet"))
}

/// Reads a table and checks it belongs to this campaign and holds exactly cases [a, b).
fn read_matching(
    path: &Path,
    fingerprint: &str,
    (a, b): (u64, u64),
) -> Result<Table, MonteCarloError> {
    let t = table::read(path)?;
    if t.fingerprint != fingerprint {
        return Err(MonteCarloError::Campaign {
            dir: path.display().to_string(),
            reason: format!(
                "written by another campaign ({}), not this one ({fingerprint}); give another --out directory",
                t.fingerprint
            ),
        });
    }
    let ks: Vec<u64> = t.rows.iter().map(|r| r.k).collect();
    if ks != (a..b).collect::<Vec<_>>() {
        return Err(MonteCarloError::file(
            path,
            format!(
                "holds {} rows, not cases {a}..{b}; remove it to recompute",
                ks.len()
            ),
        ));
    }
    Ok(t)
}

/// Runs shard `shard` of `campaign` into `dir` (module docs), calling `progress(n)` after each
/// case computed with the count computed so far. `scenario_file` is recorded in the tables.
pub fn run_shard(
    campaign: &Campaign,
    dir: &Path,
    shard: Shard,
    chunk_cases: u64,
    scenario_file: &str,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<ShardOutcome, MonteCarloError> {
    if chunk_cases == 0 {
        return Err(MonteCarloError::Invalid {
            field: "--chunk-cases",
            expected: "a chunk size >= 1".into(),
            found: "0".into(),
        });
    }
    let fp = fingerprint(campaign);
    let range = shard.range(campaign.spec().cases);
    let shard_path = dir.join(shard.file_name());
    if shard_path.exists() {
        read_matching(&shard_path, &fp, range)?;
        return Ok(ShardOutcome {
            shard,
            range,
            computed: 0,
            reused: range.1 - range.0,
        });
    }
    let parts = parts_dir(dir, shard);
    std::fs::create_dir_all(&parts).map_err(|e| MonteCarloError::file(&parts, e))?;
    let parameters: Vec<String> = campaign
        .parameters()
        .iter()
        .map(|p| p.name().to_string())
        .collect();
    let make = |rows: Vec<CaseRecord>| Table {
        fingerprint: fp.clone(),
        scenario_file: scenario_file.to_string(),
        parameters: parameters.clone(),
        rows,
    };
    let all = chunks(range, chunk_cases);
    let mut todo = Vec::new();
    let mut reused = 0;
    for c in &all {
        let p = part_path(&parts, *c);
        if p.exists() {
            read_matching(&p, &fp, *c)?;
            reused += c.1 - c.0;
        } else {
            todo.push(*c);
        }
    }
    let done = std::sync::atomic::AtomicU64::new(0);
    todo.par_iter().try_for_each(|&(a, b)| {
        let rows: Vec<CaseRecord> = (a..b)
            .into_par_iter()
            .map(|k| {
                let r = campaign.case(k);
                progress(done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1);
                r
            })
            .collect();
        table::write(&part_path(&parts, (a, b)), &make(rows))
    })?;
    let mut rows = Vec::with_capacity((range.1 - range.0) as usize);
    for c in &all {
        rows.extend(read_matching(&part_path(&parts, *c), &fp, *c)?.rows);
    }
    table::write(&shard_path, &make(rows))?;
    for c in &all {
        let _ = std::fs::remove_file(part_path(&parts, *c));
    }
    // Removed only if empty: a file dualspin did not write stays, and so does the directory.
    let _ = std::fs::remove_dir(&parts);
    Ok(ShardOutcome {
        shard,
        range,
        computed: done.into_inner(),
        reused,
    })
}
