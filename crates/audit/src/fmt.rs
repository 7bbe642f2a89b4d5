//! Number formatting of measured values (claims) and of the report's tables and notes.

use lti::Complex64;

/// A real number with 4 significant digits, scientific outside `[1e-3, 1e5)`.
pub fn num(x: f64) -> String {
    significant(x, 4)
}

/// A real number with `digits` (at least 1) significant digits: fixed point in `[1e-3, 1e5)`
/// (at most 7 decimals), scientific outside; `0`, `NaN`, `inf` as such.
pub fn significant(x: f64, digits: usize) -> String {
    let a = x.abs();
    let after_point = digits.max(1) - 1;
    if x == 0.0 {
        "0".into()
    } else if !x.is_finite() {
        x.to_string()
    } else if (1e-3..1e5).contains(&a) {
        let decimals = (after_point as i32 - a.log10().floor() as i32).clamp(0, 7) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{x:.after_point$e}")
    }
}

/// `re ± im j` with [`num`] parts; just `re` when real.
pub fn complex(z: Complex64) -> String {
    if z.im == 0.0 {
        num(z.re)
    } else {
        format!(
            "{}{}{}j",
            num(z.re),
            if z.im < 0.0 { "−" } else { "+" },
            num(z.im.abs())
        )
    }
}

/// Poles as a list, conjugate pairs written once with `±`.
pub fn poles(v: &[Complex64]) -> String {
    let mut out = Vec::new();
    for z in v {
        if z.im < 0.0 {
            continue;
        }
        if z.im > 0.0 {
            out.push(format!("{}±{}j", num(z.re), num(z.im)));
        } else {
            out.push(num(z.re));
        }
    }
    out.join(", ")
}

/// A damping ratio with 4 decimals, `-` when there is none.
pub fn zeta(z: Option<f64>) -> String {
    z.map_or("-".into(), |z| format!("{z:.4}"))
}

/// Seconds in the most readable unit.
pub fn duration(t_s: f64) -> String {
    match t_s {
        t if t < 120.0 => format!("{t:.1} s"),
        t if t < 7200.0 => format!("{:.1} min", t / 60.0),
        t if t < 172_800.0 => format!("{:.1} h", t / 3600.0),
        t => format!("{:.1} days", t / 86_400.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats() {
        assert_eq!(num(0.12078), "0.1208");
        assert_eq!(num(4.8936e-4), "4.894e-4");
        assert_eq!(num(-29800.0), "-29800");
        assert_eq!(significant(0.12078, 5), "0.12078");
        assert_eq!(significant(4.8936e-4, 5), "4.8936e-4");
        assert_eq!(
            poles(&[
                Complex64::new(-0.1, 3.0),
                Complex64::new(-0.1, -3.0),
                Complex64::new(0.5, 0.0)
            ]),
            "-0.1000±3.000j, 0.5000"
        );
        assert_eq!(duration(1416.0), "23.6 min");
        assert_eq!(
            (zeta(Some(0.030984)), zeta(None)),
            ("0.0310".into(), "-".into())
        );
    }
}
