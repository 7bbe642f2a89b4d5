//! Root locus of your own compensator on the paper's roll-rate channel; the gain at ζ = 0.1.
use dualspin::prelude::*;

fn main() -> dualspin::Result<()> {
    let plant = Scenario::paper_default().plant(ModelId::PaperEq6)?;
    let c = Compensator::real(1.5e6, &[-4.1], &[-25.9, -2.63])?;
    let sign = FeedbackSign::Positive;
    let lp = Loop::new("mine", "paper_eq6", plant, SensedState::P, c, sign)?;
    let locus = lp.root_locus(GainSign::Both)?;
    for p in locus.damping_ray_crossings(0.1)? {
        println!("ζ = 0.1 at s = {:.5}: k = {:.6e}", p.s, p.gain);
        println!("  poles: {:.5?}", locus.closed_loop_poles(p.gain)?);
    }
    Ok(())
}
