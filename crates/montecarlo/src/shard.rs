//! Shards: which cases a task of a job array runs.
//!
//! Shard K of M (0 ≤ K < M) runs the contiguous cases [⌊K·N/M⌋, ⌊(K+1)·N/M⌋) of an N-case
//! campaign: every case in exactly one shard, sizes differing by at most one. Since a case
//! depends only on (seed, k), the union of any split is the same table.
//!
//! Defaults from the environment, first found: Slurm's job arrays (`SLURM_ARRAY_TASK_ID`,
//! `SLURM_ARRAY_TASK_COUNT`; the array must be 0-based and contiguous, `--array=0-(M−1)`),
//! Kubernetes indexed jobs (`JOB_COMPLETION_INDEX`, with the count in
//! `DUALSPIN_SHARD_COUNT`, since Kubernetes does not export `completions`), else 0/1.

use crate::MonteCarloError;

/// Most shards: 10⁵ (Slurm's default MaxArraySize is 1001).
pub const MAX_SHARDS: u64 = 100_000;

/// Shard K of M (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct Shard {
    /// K, 0-based.
    pub index: u64,
    /// M.
    pub count: u64,
}

fn invalid(field: &'static str, found: impl ToString) -> MonteCarloError {
    MonteCarloError::Invalid {
        field,
        expected: format!("K/M with 0 <= K < M <= {MAX_SHARDS} (shard K of M, 0-based)"),
        found: found.to_string(),
    }
}

impl Shard {
    /// The whole campaign.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Shard `index` of `count`, checked; `field` names the source in errors.
    pub fn new(field: &'static str, index: u64, count: u64) -> Result<Self, MonteCarloError> {
        if count == 0 || count > MAX_SHARDS || index >= count {
            return Err(invalid(field, format!("{index}/{count}")));
        }
        Ok(Shard { index, count })
    }

    /// Parses `K/M` (the `--shard` flag).
    pub fn parse(text: &str) -> Result<Self, MonteCarloError> {
        let (k, m) = text
            .split_once('/')
            .ok_or_else(|| invalid("--shard", text))?;
        let k = k.trim().parse().map_err(|_| invalid("--shard", text))?;
        let m = m.trim().parse().map_err(|_| invalid("--shard", text))?;
        Self::new("--shard", k, m)
    }

    /// The shard the environment names (module docs), read through `var`.
    pub fn from_env(var: impl Fn(&str) -> Option<String>) -> Result<Self, MonteCarloError> {
        let num = |field: &'static str, name: &str| -> Result<Option<u64>, MonteCarloError> {
            match var(name) {
                None => Ok(None),
                Some(v) => v
                    .trim()
                    .parse()
                    .map(Some)
                    .map_err(|_| MonteCarloError::Invalid {
                        field,
                        expected: "a non-negative integer".into(),
                        found: v,
                    }),
            }
        };
        if let Some(k) = num("SLURM_ARRAY_TASK_ID", "SLURM_ARRAY_TASK_ID")? {
            let m = num("SLURM_ARRAY_TASK_COUNT", "SLURM_ARRAY_TASK_COUNT")?.ok_or_else(|| {
                MonteCarloError::Invalid {
                    field: "SLURM_ARRAY_TASK_COUNT",
                    expected: "set with SLURM_ARRAY_TASK_ID (or give --shard K/M)".into(),
                    found: "unset".into(),
                }
            })?;
            return Self::new("SLURM_ARRAY_TASK_ID", k, m);
        }
        if let Some(k) = num("JOB_COMPLETION_INDEX", "JOB_COMPLETION_INDEX")? {
            let m = num("DUALSPIN_SHARD_COUNT", "DUALSPIN_SHARD_COUNT")?.ok_or_else(|| {
                MonteCarloError::Invalid {
                    field: "DUALSPIN_SHARD_COUNT",
                    expected:
                        "the job's completions, set with JOB_COMPLETION_INDEX (or give --shard K/M)"
                            .into(),
                    found: "unset".into(),
                }
            })?;
            return Self::new("JOB_COMPLETION_INDEX", k, m);
        }
        Ok(Shard::ALL)
    }

    /// The cases [start, end) of this shard in an N-case campaign.
    pub fn range(&self, cases: u64) -> (u64, u64) {
        let at = |i: u64| ((i as u128 * cases as u128) / self.count as u128) as u64;
        (at(self.index), at(self.index + 1))
    }

    /// The shard's file name (`shard-00003-of-00004.parquet`).
    pub fn file_name(&self) -> String {
        format!("shard-{:05}-of-{:05}.parquet", self.index, self.count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_cases() {
        for (n, m) in [(10, 3), (7, 7), (5, 8), (1000, 4)] {
            let mut next = 0;
            for k in 0..m {
                let (a, b) = Shard::new("t", k, m).unwrap().range(n);
                assert_eq!(a, next);
                assert!(b - a == n / m || b - a == n / m + 1);
                next = b;
            }
            assert_eq!(next, n);
        }
    }

    #[test]
    fn parse_and_environment() {
        assert_eq!(Shard::parse("2/4").unwrap(), Shard { index: 2, count: 4 });
        for bad in ["4/4", "1", "a/2", "0/0"] {
            let e = Shard::parse(bad).unwrap_err().to_string();
            assert!(e.starts_with("--shard: expected K/M"), "{e}");
        }
        let env = |pairs: &'static [(&'static str, &'static str)]| {
            move |k: &str| pairs.iter().find(|p| p.0 == k).map(|p| p.1.to_string())
        };
        assert_eq!(Shard::from_env(env(&[])).unwrap(), Shard::ALL);
        assert_eq!(
            Shard::from_env(env(&[
                ("SLURM_ARRAY_TASK_ID", "3"),
                ("SLURM_ARRAY_TASK_COUNT", "4")
            ]))
            .unwrap(),
            Shard { index: 3, count: 4 }
        );
        assert_eq!(
            Shard::from_env(env(&[
                ("JOB_COMPLETION_INDEX", "1"),
                ("DUALSPIN_SHARD_COUNT", "2")
            ]))
            .unwrap(),
            Shard { index: 1, count: 2 }
        );
        let e = Shard::from_env(env(&[("SLURM_ARRAY_TASK_ID", "3")]))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("SLURM_ARRAY_TASK_COUNT:"), "{e}");
    }
}
