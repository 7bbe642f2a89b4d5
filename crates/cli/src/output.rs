//! Number formatting for tables.

/// A real number with 5 significant digits, scientific outside [1e-3, 1e5)
/// ([`report::content::fmt::significant`]).
pub fn num(x: f64) -> String {
    report::content::fmt::significant(x, 5)
}

/// A damping ratio with 5 decimals, `-` when there is none.
pub fn zeta(z: Option<f64>) -> String {
    z.map_or("-".into(), |z| format!("{z:.5}"))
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

/// Complex numbers as [`complex`], joined by `, `.
pub fn complex_list(v: &[lti::Complex64]) -> String {
    v.iter()
        .map(|z| complex(z.re, z.im))
        .collect::<Vec<_>>()
        .join(", ")
}
