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

/// Zeros or poles with every digit of their f64 (shortest round-trip form): what a design prints
/// so that its parameters, pasted into a scenario, reproduce its poles exactly.
pub fn exact_complex_list(v: &[lti::Complex64]) -> String {
    v.iter()
        .map(|z| match z.im {
            0.0 => format!("{}", z.re),
            im => format!("{}{:+}j", z.re, im),
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// Standard output was closed by its reader (`dualspin … | head`): the command ends quietly,
/// as Unix tools do ([`crate::main`]).
#[derive(Debug, thiserror::Error)]
#[error("standard output closed")]
pub struct StdoutClosed;

/// Writes to standard output; a closed pipe is [`StdoutClosed`], any other failure (a full
/// disk) an error naming standard output.
pub fn write_out(args: std::fmt::Arguments<'_>) -> anyhow::Result<()> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_fmt(args).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Err(StdoutClosed.into()),
        Err(e) => Err(anyhow::anyhow!("writing to standard output: {e}")),
    }
}

/// Pretty JSON of `value` on standard output.
pub fn print_json<T: serde::Serialize>(value: &T) -> anyhow::Result<()> {
    write_out(format_args!("{}\n", serde_json::to_string_pretty(value)?))
}

/// `print!` through [`write_out`], returning its error with `?`.
macro_rules! out {
    ($($t:tt)*) => { $crate::output::write_out(format_args!($($t)*))? };
}

/// `println!` through [`write_out`], returning its error with `?`.
macro_rules! outln {
    () => { $crate::output::write_out(format_args!("\n"))? };
    ($($t:tt)*) => { $crate::output::write_out(format_args!("{}\n", format_args!($($t)*)))? };
}

pub(crate) use {out, outln};
