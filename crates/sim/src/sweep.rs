//! Parameter sweeps: ranges `start:stop:step`, the (e, i) grid, and running its cases in
//! parallel (rayon), results in grid order.

use crate::SimError;
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};

/// Largest number of values a range may expand to (a typo guard: 0:1:1e-9 is not a sweep).
pub const MAX_RANGE_VALUES: usize = 100_000;

/// Parses `value` or `start:stop:step` (inclusive of `stop` up to 1e-9 of a step) into values.
/// `what` names the argument in errors.
///
/// Each value is `start + k·step` rounded to the decimals written in `start` and `step`
/// ([`decimals`]), so `0:0.2:0.05` gives exactly the doubles nearest 0.15 and 0.2 (not
/// `0.15000000000000002`): grid values print as they were typed.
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
            let places = decimals(parts[0]).max(decimals(parts[2]));
            Ok((0..count)
                .map(|k| round_to(start + k as f64 * step, places))
                .collect())
        }
        _ => Err(bad("a number or start:stop:step")),
    }
}

/// The number of decimal places a number is written with: `0.05` → 2, `2.5e-3` → 4,
/// `1e2` → 0 (never negative, at most 17: the digits an `f64` holds).
pub fn decimals(text: &str) -> usize {
    let t = text.trim().to_ascii_lowercase();
    let (mantissa, exponent) = match t.split_once('e') {
        Some((m, e)) => (m.to_string(), e.parse::<i64>().unwrap_or(0)),
        None => (t.clone(), 0),
    };
    let fraction = mantissa
        .split_once('.')
        .map_or(0, |(_, f)| f.chars().filter(char::is_ascii_digit).count())
        as i64;
    (fraction - exponent).clamp(0, 17) as usize
}

/// `v` rounded to `places` decimals (the nearest double to the decimal number).
fn round_to(v: f64, places: usize) -> f64 {
    format!("{v:.places$}").parse().unwrap_or(v)
}

/// Most cases a sweep grid may hold (checked before any is built: 1e5 cases of even a short run
/// are hours of work, and the product of two long axes would not fit in memory).
pub const MAX_GRID_CASES: usize = 100_000;

/// Checks that the grid of `e_count × i_count` cases is at most [`MAX_GRID_CASES`].
pub fn check_grid_size(e_count: usize, i_count: usize) -> Result<(), SimError> {
    match e_count.checked_mul(i_count) {
        Some(n) if n <= MAX_GRID_CASES => Ok(()),
        _ => Err(SimError::InvalidArgument {
            what: "--e × --i-deg",
            expected: "at most 100000 cases (use larger steps)",
            found: format!("{e_count} × {i_count} cases"),
        }),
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

/// Runs `case(index, item)` for every item in parallel and hands each result to `sink` **in
/// index order, as soon as it and every earlier one are done** (a reorder buffer), so a long
/// sweep streams its rows and an interrupted one keeps every row already written. The first
/// error of `sink` stops the sweep: cases not yet started are skipped, and the error returned.
pub fn run_ordered<T, R, E, F, S>(items: &[T], case: F, sink: S) -> Result<(), E>
where
    T: Sync,
    R: Send,
    E: Send,
    F: Fn(usize, &T) -> R + Sync,
    S: FnMut(usize, R) -> Result<(), E> + Send,
{
    struct Order<R, S, E> {
        next: usize,
        pending: BTreeMap<usize, R>,
        sink: S,
        error: Option<E>,
    }
    let state = Mutex::new(Order {
        next: 0,
        pending: BTreeMap::new(),
        sink,
        error: None,
    });
    let failed = AtomicBool::new(false);
    items.par_iter().enumerate().for_each(|(k, item)| {
        if failed.load(Ordering::Relaxed) {
            return;
        }
        let r = case(k, item);
        let mut g = state.lock().unwrap_or_else(|p| p.into_inner());
        let o = &mut *g;
        if o.error.is_some() {
            return;
        }
        o.pending.insert(k, r);
        while let Some(r) = o.pending.remove(&o.next) {
            if let Err(e) = (o.sink)(o.next, r) {
                o.error = Some(e);
                failed.store(true, Ordering::Relaxed);
                return;
            }
            o.next += 1;
        }
    });
    match state.into_inner().unwrap_or_else(|p| p.into_inner()).error {
        Some(e) => Err(e),
        None => Ok(()),
    }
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
    fn grid_values_are_the_decimals_typed() {
        let e = parse_range("--e", "0:0.2:0.05").unwrap();
        assert_eq!(e, [0.0, 0.05, 0.1, 0.15, 0.2]);
        assert_eq!(e[3].to_string(), "0.15");
        let i = parse_range("--i-deg", "0.1:0.7:0.1").unwrap();
        assert_eq!(
            i.iter().map(f64::to_string).collect::<Vec<_>>(),
            ["0.1", "0.2", "0.3", "0.4", "0.5", "0.6", "0.7"]
        );
        assert_eq!(
            parse_range("--e", "0:5e-3:2.5e-3").unwrap(),
            [0.0, 0.0025, 0.005]
        );
        assert_eq!(
            (decimals("0.05"), decimals("2.5e-3"), decimals("1e2")),
            (2, 4, 0)
        );
        assert_eq!(decimals("30"), 0);
    }

    #[test]
    fn ordered_sink_sees_every_index_once_in_order_and_stops_at_its_error() {
        let items: Vec<u64> = (0..200).collect();
        let mut seen = Vec::new();
        run_ordered(
            &items,
            |_, v| v * 2,
            |k, r| {
                seen.push((k, r));
                Ok::<(), ()>(())
            },
        )
        .unwrap();
        assert!(
            seen.iter()
                .enumerate()
                .all(|(i, (k, r))| *k == i && *r == 2 * i as u64)
        );
        assert_eq!(seen.len(), 200);
        let mut written = 0;
        let err = run_ordered(
            &items,
            |_, v| *v,
            |k, _| {
                if k == 50 {
                    return Err(k);
                }
                written += 1;
                Ok(())
            },
        );
        assert_eq!(err, Err(50));
        assert_eq!(written, 50, "rows 0..50 were delivered before the error");
    }

    #[test]
    fn parallel_results_keep_grid_order() {
        let items: Vec<u64> = (0..64).collect();
        let out = run_parallel(&items, |k, v| (k as u64) * 1000 + v);
        assert!(out.iter().enumerate().all(|(k, v)| *v == k as u64 * 1001));
    }
}
