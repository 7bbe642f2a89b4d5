//! The scenario format: the embedded default, and every error path of the reader.

use scenario::{DEFAULT_TOML, ModelId, ReferenceInput, Scenario, ScenarioError};

/// The default scenario with `from` replaced by `to` (which must occur exactly once).
fn edited(from: &str, to: &str) -> String {
    assert_eq!(
        DEFAULT_TOML.matches(from).count(),
        1,
        "edit target {from:?} must be unique"
    );
    DEFAULT_TOML.replacen(from, to, 1)
}

fn error_of(text: &str) -> String {
    Scenario::from_toml(text)
        .expect_err("must be refused")
        .to_string()
}

#[test]
fn default_scenario_is_the_paper() {
    let s = Scenario::paper_default();
    assert_eq!(s.spacecraft.paper_elements, model::paper::EQ6);
    assert_eq!(s.orbit.period_s, 7225.67);
    assert_eq!(s.loops.longitudinal.model, ModelId::PaperEq2);
    assert_eq!(s.loops.longitudinal.compensator.gain(), -29800.0);
    assert_eq!(s.loops.lateral.compensator.poles().len(), 2);
    assert_eq!(s.loops.directional.compensator.gain(), 300000.0);
    assert!(matches!(s.simulation.input, ReferenceInput::Doublet { .. }));
}

#[test]
fn default_physical_parameters_are_the_reconstructed_set() {
    // The file prints 10 significant digits of model::dimensional_example(): agreement to
    // 1e-9 relative (rounding of the 10th digit is at most 5e-10).
    let file = *Scenario::paper_default().spacecraft.physical.values();
    let want = *model::dimensional_example().unwrap().values();
    let pairs = [
        (file.jx_kgm2, want.jx_kgm2),
        (file.jz_kgm2, want.jz_kgm2),
        (file.iy_platform_kgm2, want.iy_platform_kgm2),
        (file.is_rotor_kgm2, want.is_rotor_kgm2),
        (file.iyz_platform_kgm2, want.iyz_platform_kgm2),
        (
            file.rotor_rate_rel_platform_rad_s,
            want.rotor_rate_rel_platform_rad_s,
        ),
        (file.motor_gain_nm_per_v, want.motor_gain_nm_per_v),
        (
            file.motor_damping_nms_per_rad,
            want.motor_damping_nms_per_rad,
        ),
        (file.paper_gg.gx_nm_per_rad, want.paper_gg.gx_nm_per_rad),
        (file.paper_gg.gy_nm_per_rad, want.paper_gg.gy_nm_per_rad),
        (file.paper_gg.gz_nm_per_rad, want.paper_gg.gz_nm_per_rad),
        (file.mean_motion_rad_s, want.mean_motion_rad_s),
    ];
    for (i, (f, w)) in pairs.iter().enumerate() {
        assert!(
            ((f - w) / w).abs() < 1e-9,
            "field {i}: file {f} vs reconstructed {w}"
        );
    }
}

#[test]
fn minimal_file_takes_the_paper_defaults() {
    let loops_start = DEFAULT_TOML.find("[loops.longitudinal]").unwrap();
    let sim_start = DEFAULT_TOML.find("# Simulation settings").unwrap();
    let minimal = &DEFAULT_TOML[loops_start..sim_start];
    let s = Scenario::from_toml(minimal).unwrap();
    let d = Scenario::paper_default();
    assert_eq!(s.spacecraft.paper_elements, d.spacecraft.paper_elements);
    // Absent [spacecraft.physical] takes the reconstructed set at full precision.
    assert_eq!(s.spacecraft.physical, model::dimensional_example().unwrap());
    assert_eq!(s.orbit, d.orbit);
    assert_eq!(s.simulation, d.simulation);
}

#[test]
fn wrong_type_in_a_list_names_the_index() {
    let text = edited("poles = [-25.9, -2.63]", "poles = [-25.9, \"abc\"]");
    assert_eq!(
        error_of(&text),
        "loops.lateral.poles[1]: expected a finite number, found \"abc\""
    );
}

#[test]
fn wrong_type_of_a_number() {
    let text = edited("period_s = 7225.67", "period_s = \"long\"");
    assert_eq!(
        error_of(&text),
        "orbit.period_s: expected a number, found \"long\""
    );
}

#[test]
fn eccentricity_out_of_range() {
    let text = edited("e = 0.0 ", "e = 1.0 ");
    assert_eq!(
        error_of(&text),
        "orbit.e: expected 0 <= e < 1 (an elliptical orbit), found 1"
    );
}

#[test]
fn negative_and_zero_durations() {
    for bad in ["-5.0", "0"] {
        let text = edited("duration_s = 500.0", &format!("duration_s = {bad}"));
        assert!(error_of(&text).starts_with("simulation.duration_s: expected a duration > 0 s"));
    }
    let text = edited("dt_s = 0.01", "dt_s = 0.0");
    assert!(error_of(&text).starts_with("simulation.dt_s: expected 0 < dt_s <= duration_s"));
}

#[test]
fn unknown_choice_lists_the_valid_ones() {
    let text = edited("sensed = \"theta\"", "sensed = \"omega\"");
    assert_eq!(
        error_of(&text),
        "loops.longitudinal.sensed: expected one of p, q, r, phi, theta, psi, found \"omega\""
    );
    let text = edited("feedback = \"positive\"\n", "feedback = \"up\"\n");
    assert!(
        error_of(&text).starts_with("loops.lateral.feedback: expected one of negative, positive")
    );
    let text = edited("model = \"paper_eq2\"", "model = \"eq2\"");
    assert!(error_of(&text).contains("paper_eq2, paper_eq6, physical"));
    let text = edited("input = \"doublet\"", "input = \"chirp\"");
    assert!(
        error_of(&text)
            .starts_with("simulation.input: expected one of none, impulse, step, doublet")
    );
}

#[test]
fn misspelt_key_is_refused_not_ignored() {
    let text = edited("zeros = [-4.1]", "zeroes = [-4.1]");
    let msg = error_of(&text);
    assert!(
        msg.starts_with("loops.lateral.zeroes: unknown field"),
        "{msg}"
    );
    assert!(msg.contains("zeros"), "{msg}");
}

#[test]
fn missing_required_field_and_section() {
    let text = edited("gain = 1.5e6\n", "");
    assert_eq!(
        error_of(&text),
        "loops.lateral.gain: missing; expected a number"
    );
    let text = edited("[loops.directional]", "[loops.directionall]");
    assert!(error_of(&text).starts_with("loops.directional: missing; expected a table"));
}

#[test]
fn invalid_model_parameters_are_named() {
    let text = edited("jx_kgm2 = 548.0559373", "jx_kgm2 = -1.0");
    let msg = error_of(&text);
    assert!(msg.starts_with("spacecraft.physical: "), "{msg}");
    assert!(msg.contains("jx_kgm2"), "{msg}");
}

#[test]
fn improper_compensator_is_refused() {
    let text = edited("zeros = [-0.498]", "zeros = [-0.498, -0.2]");
    let msg = error_of(&text);
    assert!(
        msg.starts_with("loops.longitudinal: compensator has 2 zeros but only 1 poles"),
        "{msg}"
    );
}

#[test]
fn syntax_error_and_missing_file() {
    let msg = error_of("name = [unclosed");
    assert!(msg.starts_with("scenario is not valid TOML"), "{msg}");
    let err = Scenario::from_file(std::path::Path::new("/nonexistent/x.toml")).unwrap_err();
    assert!(matches!(err, ScenarioError::Io { .. }));
    assert!(
        err.to_string()
            .starts_with("cannot read scenario file /nonexistent/x.toml")
    );
}

#[test]
fn wrong_shapes_are_named() {
    let text = edited("[spacecraft.paper]\n", "[spacecraft.paper]\nfoo = 1\n");
    assert!(error_of(&text).starts_with("spacecraft.paper.foo: unknown field"));
    let msg = error_of("loops = 3");
    assert_eq!(msg, "loops: expected a table, found 3");
}

#[test]
fn the_three_loops_on_one_actuator_are_unstable() {
    // docs/physics.md §4.10: closing all three printed loops at once on δe of Eq. 6 is unstable,
    // rightmost pair +0.76 ± 2.51j (two printed digits, so 0.005 absolute).
    let p = Scenario::paper_default()
        .shared_actuator_poles(ModelId::PaperEq6)
        .expect("the default scenario's loops close");
    let worst = p
        .iter()
        .max_by(|a, b| a.re.total_cmp(&b.re))
        .expect("a 6-state plant has poles");
    assert!(
        (worst.re - 0.76).abs() < 0.005 && (worst.im.abs() - 2.51).abs() < 0.005,
        "{worst}"
    );
}

#[test]
fn the_system_section_of_the_file_is_the_typed_default() {
    // default.toml prints every [system] field; an absent section takes SystemSpec::default().
    let from_file = Scenario::paper_default().system;
    assert_eq!(from_file, scenario::SystemSpec::default());
    let loops_start = DEFAULT_TOML.find("[loops.longitudinal]").unwrap();
    let sim_start = DEFAULT_TOML.find("# Simulation settings").unwrap();
    let minimal = Scenario::from_toml(&DEFAULT_TOML[loops_start..sim_start]).unwrap();
    assert_eq!(minimal.system, from_file);
}

#[test]
fn bad_system_fields_are_named() {
    let text = edited("thrust_n = 22.0", "thrust_n = -1.0");
    assert!(
        error_of(&text).starts_with("system.thrusters.thrust_n:"),
        "{}",
        error_of(&text)
    );
    let text = edited(
        "pitch_crossover_rad_s = 0.3 ",
        "pitch_crossover_rad_s = 30.0 ",
    );
    assert!(
        error_of(&text).starts_with("system.despin.pitch_crossover_rad_s:"),
        "{}",
        error_of(&text)
    );
    let text = edited("quantum_s = 0.02 ", "quantum_s = 0.01 ");
    assert!(
        error_of(&text).contains("system.thrusters.quantum_s"),
        "{}",
        error_of(&text)
    );
    let text = edited("deadband_deg = 0.02 ", "deadband_deg = 0.02 \nbogus = 1");
    assert!(
        error_of(&text).contains("system.spin_axis.bogus"),
        "{}",
        error_of(&text)
    );
}
