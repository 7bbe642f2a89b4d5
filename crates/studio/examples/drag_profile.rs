//! A small driver for profilers (`valgrind --tool=callgrind`, `perf record`): N drag updates of
//! the lateral loop's zero through `studio::api::design_answer`, the page's plot sizes.
//! `cargo run -p dualspin-studio --example drag_profile -- N`.

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(20);
    let src = studio::Source::new(
        scenario::Scenario::paper_default(),
        scenario::DEFAULT_TOML.to_string(),
    )
    .expect("the paper scenario");
    let mut bytes = 0;
    let mut last = Vec::new();
    for k in 0..n {
        let zero = -2.0 - 6.0 * k as f64 / n as f64;
        let b = format!(
            r#"{{"loop": "lateral", "gain": 1.5e6, "zeros": [{zero}], "poles": [-25.9, -2.63], "feedback": "positive", "requirements": {{"min_zeta": 0.1}}, "locus": {{"width_px": 640, "step_px": 16}}, "response": {{"width_px": 560}}}}"#
        );
        last = studio::api::design_answer(&src, b.as_bytes()).expect("a valid design");
        bytes += last.len();
    }
    if let Some(path) = std::env::var_os("DRAG_PROFILE_DUMP") {
        let text = String::from_utf8(last).expect("the answer is JSON text");
        sim::output::write_file(std::path::Path::new(&path), &text)
            .expect("writes the last answer");
    }
    println!("{n} answers, {} bytes each on average", bytes / n.max(1));
}
