//! A scenario built in code: the embedded Palapa B2R file with the lateral gain halved and the
//! orbit made eccentric, validated (a bad value is refused with the field named), then analysed.
use dualspin::prelude::*;

fn main() -> dualspin::Result<()> {
    let text = scenario::DEFAULT_TOML
        .replace("gain = 1.5e6", "gain = 7.5e5")
        .replace("e = 0.0", "e = 0.1");
    let s = Scenario::from_toml(&text)?;
    println!(
        "scenario \"{}\": lateral K = {}, e = {}",
        s.name,
        s.loops.lateral.compensator.gain(),
        s.orbit.e
    );
    let bad = Scenario::from_toml(&text.replace("e = 0.1", "e = 1.5"));
    println!("with e = 1.5: {}", bad.expect_err("e >= 1 is refused"));
    let poles = s.loop_named("lateral")?.closed_loop()?.poles()?;
    println!("lateral closed-loop poles at K/2: {poles:.4?}");
    Ok(())
}
