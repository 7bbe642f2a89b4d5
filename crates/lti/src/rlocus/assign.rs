//! Optimal assignment of new roots to branches (Hungarian algorithm).
//!
//! Between two gains every branch must continue to exactly one new root. Greedy nearest-root
//! matching (python-control) can give two branches the same root or swap branches where they
//! pass close to each other; the assignment that minimises the *sum* of distances cannot.
//! Kuhn–Munkres with row/column potentials (Jonker–Volgenant shortest augmenting paths), `O(n^3)`,
//! microseconds for the `n <= 10` of a root locus.

use super::polish::modulus;
use num_complex::Complex64;

/// Returns `perm` with `perm[i]` the index in `next` assigned to branch `i` (whose predicted
/// position is `predicted[i]`), minimising `sum_i |predicted[i] - next[perm[i]]|`.
pub(super) fn assign(predicted: &[Complex64], next: &[Complex64]) -> Vec<usize> {
    let n = predicted.len();
    debug_assert_eq!(n, next.len());
    if n <= 1 {
        return (0..n).collect();
    }
    // The n² distances once (the augmenting paths read each of them up to n times).
    let costs: Vec<f64> = predicted
        .iter()
        .flat_map(|a| next.iter().map(move |b| modulus(a - b)))
        .collect();
    let cost = |i: usize, j: usize| costs[i * n + j];
    // Every assignment costs at least the sum of the row minima; when the rows' nearest
    // columns are all different, that permutation attains the bound and is optimal (along a
    // locus, where steps are short compared with the distances between branches, it nearly
    // always is), so the augmenting paths are needed only when two rows want one column.
    let nearest: Vec<usize> = (0..n)
        .map(|i| {
            (0..n)
                .min_by(|&a, &b| cost(i, a).total_cmp(&cost(i, b)))
                .expect("n > 1")
        })
        .collect();
    let mut taken = vec![false; n];
    if costs.iter().all(|c| c.is_finite())
        && nearest
            .iter()
            .all(|&j| !std::mem::replace(&mut taken[j], true))
    {
        return nearest;
    }
    hungarian(&costs, n)
}

/// The optimal assignment of the `n × n` costs (row-major) by augmenting paths.
fn hungarian(costs: &[f64], n: usize) -> Vec<usize> {
    let cost = |i: usize, j: usize| costs[i * n + j];
    // 1-based arrays as in the classic formulation; index 0 is the virtual column.
    let inf = f64::INFINITY;
    let mut u = vec![0.0; n + 1];
    let mut v = vec![0.0; n + 1];
    let mut p = vec![0usize; n + 1]; // p[j]: row matched to column j
    let mut way = vec![0usize; n + 1];
    let mut minv = vec![inf; n + 1];
    let mut used = vec![false; n + 1];
    for i in 1..=n {
        p[0] = i;
        let mut j0 = 0;
        minv.fill(inf);
        used.fill(false);
        loop {
            used[j0] = true;
            let i0 = p[j0];
            let mut delta = inf;
            let mut j1 = 0;
            for j in 1..=n {
                if !used[j] {
                    let cur = cost(i0 - 1, j - 1) - u[i0] - v[j];
                    if cur < minv[j] {
                        minv[j] = cur;
                        way[j] = j0;
                    }
                    if minv[j] < delta {
                        delta = minv[j];
                        j1 = j;
                    }
                }
            }
            if j1 == 0 {
                // Only non-finite costs remain (NaN input): stop augmenting this row.
                break;
            }
            for j in 0..=n {
                if used[j] {
                    u[p[j]] += delta;
                    v[j] -= delta;
                } else {
                    minv[j] -= delta;
                }
            }
            j0 = j1;
            if p[j0] == 0 {
                break;
            }
        }
        loop {
            let j1 = way[j0];
            p[j0] = p[j1];
            j0 = j1;
            if j0 == 0 {
                break;
            }
        }
    }
    let mut perm = vec![usize::MAX; n];
    for j in 1..=n {
        if p[j] > 0 {
            perm[p[j] - 1] = j - 1;
        }
    }
    // Any row left unmatched (only with NaN costs) takes the unused columns in order.
    let taken = perm.clone();
    let mut free = (0..n).filter(|j| !taken.contains(j));
    for slot in perm.iter_mut() {
        if *slot == usize::MAX {
            *slot = free.next().expect("as many free columns as unmatched rows");
        }
    }
    perm
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(re: f64, im: f64) -> Complex64 {
        Complex64::new(re, im)
    }

    #[test]
    fn beats_greedy_where_greedy_steals_a_root() {
        // Greedy would give branch 0 the root at 1.0 (distance 0.1) and leave branch 1 with the
        // far root at 3.0 (total 2.1 + 0.1). The optimum is 0 -> 0.0 (0.9), 1 -> 1.0 (0.2).
        let predicted = [c(0.9, 0.0), c(1.2, 0.0)];
        let next = [c(1.0, 0.0), c(0.0, 0.0)];
        assert_eq!(assign(&predicted, &next), vec![1, 0]);
    }

    #[test]
    fn the_nearest_root_shortcut_is_the_optimal_assignment() {
        // Random sets (a fixed linear congruential sequence): whenever every branch's nearest
        // root differs, the shortcut's permutation has the optimal cost (the augmenting paths'
        // result, compared to 1e-12: the same distances summed in another order).
        let mut state = 12345u64;
        let mut rnd = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut shortcuts = 0;
        for _ in 0..200 {
            let n = 2 + (rnd() * 6.0) as usize;
            let predicted: Vec<_> = (0..n).map(|_| c(rnd(), rnd())).collect();
            let next: Vec<_> = predicted
                .iter()
                .map(|p| p + c(0.3 * rnd(), 0.3 * rnd()))
                .collect();
            let costs: Vec<f64> = predicted
                .iter()
                .flat_map(|a| next.iter().map(move |b| (a - b).norm()))
                .collect();
            let total = |perm: &[usize]| {
                perm.iter()
                    .enumerate()
                    .map(|(i, &j)| costs[i * n + j])
                    .sum::<f64>()
            };
            let fast = assign(&predicted, &next);
            let full = hungarian(&costs, n);
            assert!(
                (total(&fast) - total(&full)).abs() <= 1e-12,
                "{fast:?} vs {full:?}"
            );
            let mut seen = vec![false; n];
            assert!(fast.iter().all(|&j| !std::mem::replace(&mut seen[j], true)));
            shortcuts += usize::from(fast == full);
        }
        assert!(shortcuts > 100, "{shortcuts}");
    }

    #[test]
    fn matches_exhaustive_search_on_a_scrambled_set() {
        let predicted: Vec<_> = (0..7)
            .map(|k| c(k as f64 * 0.37, (k * k) as f64 * 0.11))
            .collect();
        let order = [3, 6, 0, 5, 1, 4, 2];
        let next: Vec<_> = order
            .iter()
            .map(|&k| predicted[k] + c(0.05, -0.02))
            .collect();
        let perm = assign(&predicted, &next);
        for (i, &j) in perm.iter().enumerate() {
            assert_eq!(order[j], i);
        }
    }
}
