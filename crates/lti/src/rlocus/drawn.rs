//! A computed locus at a drawing's resolution: its sampled branches rounded to a decimal
//! quantum, so that a figure (or a JSON answer drawn by a browser) carries no more digits
//! than it can show.
//!
//! A plot `W` pixels wide over the locus' view (`view.size` wide) has pixels of
//! `view.size / W`. [`pixel_quantum`] is the largest power of ten `q = 10^k` with
//! `q <= view.size / (10 W)`, a tenth of a pixel, so `q` lies between a hundredth and a tenth
//! of a pixel and every rounded point is within `q / 2` (at most a twentieth of a pixel) of
//! the computed one. Rounding to a power of ten makes the shortest decimal form of each
//! coordinate at most `-k` decimals long (at 640 px over a 26 rad/s view: `q = 0.001`,
//! `-6.802` instead of `-6.801910791788328`).
//!
//! Only the drawn samples change: the gains, the features (asymptotes, breakaway points,
//! axis crossings, angles), the poles and zeros and the polynomials behind
//! [`RootLocus::closed_loop_poles`] and [`RootLocus::gain_at`] are untouched.

use super::RootLocus;
use num_complex::Complex64;

/// The rounding quantum of a plot `width_px` wide over the locus' view (module docs); `None`
/// unless `width_px` and the view size are positive and finite.
pub fn pixel_quantum(view_size: f64, width_px: f64) -> Option<f64> {
    let tenth = view_size / (10.0 * width_px);
    (tenth.is_finite() && tenth > 0.0).then(|| 10f64.powi(tenth.log10().floor() as i32))
}

/// `x` rounded to the nearest multiple of the power of ten `q`, computed as an integer
/// divided (or multiplied) by an exact power of ten so that the result is the double nearest
/// that decimal; `-0` becomes `0`.
fn round_to(x: f64, q: f64) -> f64 {
    let r = if q < 1.0 {
        let scale = (1.0 / q).round();
        (x * scale).round() / scale
    } else {
        (x / q).round() * q
    };
    r + 0.0
}

impl RootLocus {
    /// Rounds every sampled branch point to the nearest multiple of `quantum`, a power of ten
    /// ([`pixel_quantum`]); nothing else changes (module docs). A quantum that is not
    /// positive and finite leaves the locus as it is.
    pub fn round_branches(&mut self, quantum: f64) {
        if !(quantum.is_finite() && quantum > 0.0) {
            return;
        }
        for z in self.branches.iter_mut().flatten() {
            *z = Complex64::new(round_to(z.re, quantum), round_to(z.im, quantum));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Polynomial;
    use crate::rlocus::RootLocusOptions;

    #[test]
    fn the_quantum_is_a_power_of_ten_within_a_tenth_of_a_pixel() {
        // 26 / 6400 = 0.0040625: the power of ten below it is 0.001.
        assert_eq!(pixel_quantum(26.0, 640.0), Some(0.001));
        // 1 / 6400 = 1.5625e-4 -> 1e-4; 1e5 / 6400 = 15.6 -> 10.
        assert_eq!(pixel_quantum(1.0, 640.0), Some(1e-4));
        assert_eq!(pixel_quantum(1e5, 640.0), Some(10.0));
        assert_eq!(pixel_quantum(0.0, 640.0), None);
        assert_eq!(pixel_quantum(1.0, f64::NAN), None);
    }

    #[test]
    fn rounded_branches_stay_within_half_a_quantum_and_print_short() {
        // 1/(s (s + 1)(s + 2)): every rounded point within q/2 (plus the rounding of the
        // division, 1 ulp of the coordinate) of the computed one, written with at most
        // four decimals (the view is 2√2 wide: 2.83 / 6400 = 4.4e-4, so q = 1e-4); gains,
        // features and the closed-loop poles unchanged.
        let num = Polynomial::new(vec![1.0]);
        let den = Polynomial::new(vec![0.0, 2.0, 3.0, 1.0]);
        let exact = RootLocus::compute(&num, &den, &RootLocusOptions::default()).unwrap();
        let q = pixel_quantum(exact.view.size, 640.0).unwrap();
        assert_eq!(q, 1e-4, "view {}", exact.view.size);
        let mut drawn = exact.clone();
        drawn.round_branches(q);
        for (b, e) in drawn
            .branches
            .iter()
            .flatten()
            .zip(exact.branches.iter().flatten())
        {
            for (r, x) in [(b.re, e.re), (b.im, e.im)] {
                assert!(
                    (r - x).abs() <= 0.5 * q + 2.0 * f64::EPSILON * x.abs(),
                    "{r} vs {x}"
                );
                let text = format!("{r}");
                let decimals = text.split_once('.').map_or(0, |(_, d)| d.len());
                assert!(decimals <= 4 && !text.contains('e'), "{text}");
            }
        }
        assert_eq!(drawn.gains, exact.gains);
        assert_eq!(drawn.breakaway_points, exact.breakaway_points);
        assert_eq!(
            drawn.imaginary_axis_crossings,
            exact.imaginary_axis_crossings
        );
        assert_eq!(
            drawn.closed_loop_poles(6.0).unwrap(),
            exact.closed_loop_poles(6.0).unwrap()
        );
        assert!(drawn.branches != exact.branches, "something was rounded");
    }
}
