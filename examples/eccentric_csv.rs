//! The paper's lateral loop in an inclined elliptical orbit (e = 0.2, i = 30°) for one orbit,
//! its time series written to a CSV file (argument 1, default `lateral_e02.csv`) and its metrics
//! printed.
use dualspin::prelude::*;

fn main() -> dualspin::Result<()> {
    let path = std::env::args().nth(1).unwrap_or("lateral_e02.csv".into());
    let scenario = Scenario::paper_default();
    let overrides = Overrides {
        e: Some(0.2),
        i_deg: Some(30.0),
        span: Some(Span::Orbits(1.0)),
        dt_s: Some(1.0),
        ..Overrides::default()
    };
    let study = Study::new(&scenario, LoopId::Lateral, &overrides)?;
    let mut csv = study.csv_writer(std::path::Path::new(&path))?;
    let result = study.run(Some(&mut csv), &|_| {})?;
    csv.finish()?;
    let r = result.linear();
    println!(
        "{} samples to {path}; roll peak {:.3e} deg, N-S after the transient {:.3e} deg",
        r.samples, r.angles.phi.peak_deg, r.pointing.ns_after_transient_max_abs_deg
    );
    Ok(())
}
