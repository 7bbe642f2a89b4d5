//! Tick-label formatting shared by the figures.

/// A tick label: plain decimals for magnitudes in `[1e-3, 1e5)`, scientific (`2.5e-7`)
/// outside, with trailing zeros removed. `0` is `0`.
pub fn tick_label(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 || !v.is_finite() {
        return if v.is_finite() {
            "0".into()
        } else {
            v.to_string()
        };
    }
    if (1e-3..1e5).contains(&a) {
        let decimals = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
        trim(&format!("{v:.decimals$}"))
    } else {
        let s = format!("{v:.2e}");
        match s.split_once('e') {
            Some((m, e)) => format!("{}e{e}", trim(m)),
            None => s,
        }
    }
}

/// `v`, or exactly 0 when it is rounding noise of a tick at zero: `|v| < 1e-9·span` (a tick
/// generator's arithmetic leaves about `eps·span`, far below 1e-9 of the axis span).
pub fn snap(v: f64, span: f64) -> f64 {
    if v.abs() < 1e-9 * span.abs() { 0.0 } else { v }
}

fn trim(s: &str) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::{snap, tick_label};

    #[test]
    fn labels_are_short_and_exact_enough() {
        assert_eq!(tick_label(0.0), "0");
        assert_eq!(tick_label(2.5), "2.5");
        assert_eq!(tick_label(-0.125), "-0.125");
        assert_eq!(tick_label(300000.0), "3e5");
        assert_eq!(tick_label(2.5e-7), "2.5e-7");
        assert_eq!(tick_label(100.0), "100");
        assert_eq!(tick_label(snap(-2.78e-17, 0.3)), "0");
        assert_eq!(snap(1e-4, 0.3), 1e-4);
    }
}
