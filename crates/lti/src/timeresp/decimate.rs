//! Min–max decimation of a sampled curve for drawing: the x range `[x_min, x_max]` is cut into
//! `buckets` equal buckets and each bucket keeps its first, lowest, highest and last sample in
//! their original order (at most four points per bucket). Every point kept is a sample of the
//! curve, exactly; what is lost is only which samples between them are drawn, so the drawn
//! envelope is exact to one bucket (at two buckets per pixel, half a pixel) however many
//! samples there are.
//!
//! [`MinMax`] does it while the samples stream (nothing but the current bucket is held: a long
//! run need not be kept to be drawn); [`decimate`] does it to slices. Abscissae must ascend
//! (a time axis); points before `x_min` fall in the first bucket and after `x_max` in the last.

/// Streaming min–max decimation (module docs).
#[derive(Debug, Clone)]
pub struct MinMax {
    x_min: f64,
    width: f64,
    buckets: usize,
    current: Option<Bucket>,
    out: Vec<(f64, f64)>,
}

#[derive(Debug, Clone, Copy)]
struct Bucket {
    index: usize,
    /// First, lowest, highest, last, each with its sequence number (to keep their order).
    first: (u64, f64, f64),
    lo: (u64, f64, f64),
    hi: (u64, f64, f64),
    last: (u64, f64, f64),
}

impl MinMax {
    /// Decimation of `[x_min, x_max]` into `buckets` buckets (at least one; an empty or
    /// inverted range is one bucket).
    pub fn new(x_min: f64, x_max: f64, buckets: usize) -> Self {
        let buckets = buckets.max(1);
        let span = x_max - x_min;
        let width = if span > 0.0 && span.is_finite() {
            span / buckets as f64
        } else {
            f64::INFINITY
        };
        Self {
            x_min,
            width,
            buckets,
            current: None,
            out: Vec::with_capacity(4 * buckets),
        }
    }

    fn bucket_of(&self, x: f64) -> usize {
        (((x - self.x_min) / self.width).floor().max(0.0) as usize).min(self.buckets - 1)
    }

    /// Adds the next sample (`x` not below the previous one).
    pub fn push(&mut self, x: f64, y: f64) {
        let b = self.bucket_of(x);
        let seq = match &self.current {
            Some(c) => c.last.0 + 1,
            None => 0,
        };
        let p = (seq, x, y);
        match &mut self.current {
            Some(c) if c.index == b => {
                if y < c.lo.2 {
                    c.lo = p;
                }
                if y > c.hi.2 {
                    c.hi = p;
                }
                c.last = p;
            }
            _ => {
                self.flush();
                self.current = Some(Bucket {
                    index: b,
                    first: p,
                    lo: p,
                    hi: p,
                    last: p,
                });
            }
        }
    }

    fn flush(&mut self) {
        let Some(c) = self.current.take() else {
            return;
        };
        let mut pts = [c.first, c.lo, c.hi, c.last];
        pts.sort_by_key(|p| p.0);
        let mut last = u64::MAX;
        for (seq, x, y) in pts {
            if seq != last {
                self.out.push((x, y));
                last = seq;
            }
        }
    }

    /// The kept points, in order.
    pub fn finish(mut self) -> Vec<(f64, f64)> {
        self.flush();
        self.out
    }
}

/// Min–max decimation of `(x, y)` over `[x_min, x_max]` into `buckets` buckets (module docs).
/// Series of at most `4·buckets` points are returned whole.
pub fn decimate(x: &[f64], y: &[f64], x_min: f64, x_max: f64, buckets: usize) -> Vec<(f64, f64)> {
    let n = x.len().min(y.len());
    if n <= 4 * buckets || x_max <= x_min || buckets == 0 {
        return x.iter().copied().zip(y.iter().copied()).take(n).collect();
    }
    let mut m = MinMax::new(x_min, x_max, buckets);
    for (&xi, &yi) in x.iter().zip(y) {
        m.push(xi, yi);
    }
    m.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimation_keeps_the_extremes_of_every_bucket() {
        // A 1 Hz sine sampled at 1 kHz for 100 s: every bucket of 0.5 s holds a full half
        // period, so the decimated curve still reaches ±1 (to the sampling, cos(2π·0.5e-3)).
        let x: Vec<f64> = (0..100_001).map(|k| k as f64 * 1e-3).collect();
        let y: Vec<f64> = x
            .iter()
            .map(|t| (std::f64::consts::TAU * t).sin())
            .collect();
        let d = decimate(&x, &y, 0.0, 100.0, 200);
        assert!(d.len() <= 4 * 200 + 4);
        let max = d.iter().map(|p| p.1).fold(f64::MIN, f64::max);
        let min = d.iter().map(|p| p.1).fold(f64::MAX, f64::min);
        assert!(max > 0.99999 && min < -0.99999);
        assert!(d.windows(2).all(|w| w[0].0 <= w[1].0), "order preserved");
        // Every point kept is a sample, exactly.
        for (t, v) in &d {
            let k = (t * 1e3).round() as usize;
            assert_eq!((x[k], y[k]), (*t, *v));
        }
    }

    #[test]
    fn by_hand_first_lowest_highest_last() {
        // Two buckets over [0, 4): [0, 2) holds 0, 1 and 1.5; [2, 4] holds 2, 3, 4.
        let x = [0.0, 1.0, 1.5, 2.0, 3.0, 4.0];
        let y = [5.0, -1.0, 7.0, 2.0, 2.0, 0.0];
        let mut m = MinMax::new(0.0, 4.0, 2);
        for (a, b) in x.iter().zip(&y) {
            m.push(*a, *b);
        }
        // Bucket 1: first (0, 5), lowest (1, −1), highest (1.5, 7), last = highest.
        // Bucket 2: first = highest (2, 2), lowest = last (4, 0).
        assert_eq!(
            m.finish(),
            vec![(0.0, 5.0), (1.0, -1.0), (1.5, 7.0), (2.0, 2.0), (4.0, 0.0)]
        );
        // Short series come back whole.
        assert_eq!(decimate(&x, &y, 0.0, 4.0, 2).len(), 6);
    }
}
