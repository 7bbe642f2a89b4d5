//! The statistics of a merged campaign.
//!
//! * Wilson score interval of a proportion (Wilson 1927): with p̂ = x/n and z the normal quantile,
//!   ```text
//!   centre = (p̂ + z²/(2n)) / (1 + z²/n),   half-width = z/(1 + z²/n) · √(p̂(1 − p̂)/n + z²/(4n²))
//!   ```
//!   (unlike p̂ ± z√(p̂(1−p̂)/n) it stays inside [0, 1] and keeps its coverage at p̂ = 0 or 1, the
//!   usual case of a pass rate). [`Z95`] = Φ⁻¹(0.975).
//! * Spearman rank correlation: the Pearson correlation of the ranks, ties given their average
//!   rank; pairs with a non-finite value are left out; `None` below 3 pairs or for a constant
//!   series.

/// Φ⁻¹(0.975), the two-sided 95 % normal quantile.
pub const Z95: f64 = 1.959_963_984_540_054;

/// The Wilson score interval (lo, hi) of `successes` out of `n` at quantile `z`; `None` for n = 0.
pub fn wilson(successes: u64, n: u64, z: f64) -> Option<(f64, f64)> {
    if n == 0 {
        return None;
    }
    let nf = n as f64;
    let p = successes as f64 / nf;
    let z2 = z * z;
    let denom = 1.0 + z2 / nf;
    let centre = (p + z2 / (2.0 * nf)) / denom;
    let half = z / denom * (p * (1.0 - p) / nf + z2 / (4.0 * nf * nf)).sqrt();
    Some(((centre - half).max(0.0), (centre + half).min(1.0)))
}

/// Average ranks (1-based) of `x`.
fn ranks(x: &[f64]) -> Vec<f64> {
    let mut idx: Vec<usize> = (0..x.len()).collect();
    idx.sort_by(|&a, &b| x[a].total_cmp(&x[b]));
    let mut r = vec![0.0; x.len()];
    let mut i = 0;
    while i < idx.len() {
        let mut j = i;
        while j + 1 < idx.len() && x[idx[j + 1]] == x[idx[i]] {
            j += 1;
        }
        let avg = (i + j) as f64 / 2.0 + 1.0;
        for &t in &idx[i..=j] {
            r[t] = avg;
        }
        i = j + 1;
    }
    r
}

/// Spearman's rank correlation of `x` and `y` (module docs).
pub fn spearman(x: &[f64], y: &[f64]) -> Option<f64> {
    let (xs, ys): (Vec<f64>, Vec<f64>) = x
        .iter()
        .zip(y)
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .map(|(a, b)| (*a, *b))
        .unzip();
    if xs.len() < 3 {
        return None;
    }
    let (rx, ry) = (ranks(&xs), ranks(&ys));
    let n = rx.len() as f64;
    let (mx, my) = (rx.iter().sum::<f64>() / n, ry.iter().sum::<f64>() / n);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in rx.iter().zip(&ry) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
    }
    if sxx == 0.0 || syy == 0.0 {
        return None;
    }
    Some(sxy / (sxx * syy).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spearman_of_monotone_and_reversed_series() {
        let x = [1.0, 2.0, 3.0, 4.0, 5.0];
        let y = [1.0, 4.0, 9.0, 16.0, 100.0];
        assert_eq!(spearman(&x, &y), Some(1.0));
        let r: Vec<f64> = y.iter().rev().copied().collect();
        assert_eq!(spearman(&x, &r), Some(-1.0));
        assert_eq!(spearman(&x, &[2.0; 5]), None);
    }

    #[test]
    fn spearman_with_ties_matches_the_rank_formula() {
        // x ranks [1, 2.5, 2.5, 4], y ranks [2, 1, 4, 3], both of mean 2.5: by hand
        // Σ dx·dy = 1.5, Σ dx² = 4.5, Σ dy² = 5.
        let x = [1.0, 2.0, 2.0, 3.0];
        let y = [20.0, 10.0, 40.0, 30.0];
        let expect = 1.5 / (4.5f64 * 5.0).sqrt();
        assert!((spearman(&x, &y).unwrap() - expect).abs() < 1e-15);
    }
}
