//! Parameter sweeps: ranges `start:stop:step`, the (e, i) grid, and running its cases in
//! parallel (rayon), results in grid order.

use crate::SimError;
use rayon::prelude::*;

/// Largest number of values a range may expand to (a typo guard: 0:1:1e-9 is not a sweep).
pub const MAX_RANGE_VALUES: usize = 100_000;

/// Parses `value` or `start:stop:step` (inclusive of `stop` up to 1e-9 of a step) into values.
/// `what` names the argument in errors.
pub fn parse_range(what: &'static str, text: &str) -> Result<Vec<f64>, SimError> {
    let bad = |expected: &'static str| SimError::InvalidArgument {
        what,
        expected,
        found: text.to_string(),
    };
    let parts: Vec<&str> = text.split(':').map(str::trim).collect();
    let nums: Vec<f64> = parts
        .iter()
        .map(|p| p.parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| bad("a number or start:stop:step"))?;
    if nums.iter().any(|v| !v.is_finite()) {
        return Err(bad("finite numbers"));
    }
    match nums.as_slice() {
        [v] => Ok(vec![*v]),
        [start, stop, step] => {
            if *step <= 0.0 || stop < start {
                return Err(bad("start:stop:step with step > 0 and stop >= start"));
            }
            let count = ((stop - start) / step + 1e-9).floor() as usize + 1;
            if count > MAX_RANGE_VALUES {
                return Err(bad("at most 100000 values"));
            }
            Ok((0..count).map(|k| start + k as f64 * step).collect())
        }
        _ => Err(bad("a number or start:stop:step")),
    }
}

/// The grid of (e, i) pairs, e varying slowest.
pub fn grid(e_values: &[f64], i_values: &[f64]) -> Vec<(f64, f64)> {
    e_values
        .iter()
        .flat_map(|&e| i_values.iter().map(move |&i| (e, i)))
        .collect()
}

/// Runs `case(index, item)` for every item in parallel, returning the results in order.
pub fn run_parallel<T, R, F>(items: &[T], case: F) -> Vec<R>
where
    T: Sync,
    R: Send,
    F: Fn(usize, &T) -> R + Sync,
{
    items
        .par_iter()
        .enumerate()
        .map(|(k, item)| case(k, item))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_expand_inclusively() {
        assert_eq!(parse_range("e", "0:0.2:0.05").unwrap().len(), 5);
        assert_eq!(parse_range("e", "0.1").unwrap(), vec![0.1]);
        assert!(parse_range("e", "0:1").is_err());
        assert!(parse_range("e", "1:0:0.1").is_err());
        assert!(parse_range("e", "a:b:c").is_err());
        let g = grid(&[0.0, 0.1], &[0.0, 10.0, 20.0]);
        assert_eq!(g.len(), 6);
        assert_eq!(g[4], (0.1, 10.0));
    }

    #[test]
    fn parallel_results_keep_grid_order() {
        let items: Vec<u64> = (0..64).collect();
        let out = run_parallel(&items, |k, v| (k as u64) * 1000 + v);
        assert!(out.iter().enumerate().all(|(k, v)| *v == k as u64 * 1001));
    }
}
