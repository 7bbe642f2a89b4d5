//! The paper's lateral loop closed on the nonlinear platform–rotor model for 100 s, beside its
//! linear twin (the consistent model): the nutation they show and how far apart they are.
use dualspin::prelude::*;

fn main() -> dualspin::Result<()> {
    let scenario = Scenario::paper_default();
    let overrides = Overrides {
        model: Some(ModelId::Nonlinear),
        span: Some(Span::Seconds(100.0)),
        ..Overrides::default()
    };
    let study = Study::new(&scenario, LoopId::Lateral, &overrides)?;
    let StudyResult::Nonlinear { nonlinear, linear } = study.run(None, &|_| {})? else {
        unreachable!("a nonlinear study gives a nonlinear result");
    };
    println!(
        "nutation angle max {:.3e} deg; roll peak nonlinear {:.6e} deg, linear {:.6e} deg",
        nonlinear.nutation_angle_max_deg, nonlinear.angles.phi.peak_deg, linear.angles.phi.peak_deg
    );
    Ok(())
}
