//! Number formatting for tables.

/// A real number with 5 significant digits, scientific outside [1e-3, 1e5).
pub fn num(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 {
        "0".into()
    } else if (1e-3..1e5).contains(&a) {
        let decimals = (4 - a.log10().floor() as i32).clamp(0, 7) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{x:.4e}")
    }
}

/// A complex number `re ± im j` with [`num`] parts; just `re` when real.
pub fn complex(re: f64, im: f64) -> String {
    if im == 0.0 {
        num(re)
    } else {
        format!(
            "{}{}{}j",
            num(re),
            if im < 0.0 { "-" } else { "+" },
            num(im.abs())
        )
    }
}
