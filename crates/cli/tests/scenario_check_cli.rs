//! `scenario check` refuses what a later command would fail on, naming the field: vehicles that
//! are no rigid body, orbits whose perigee is below the Earth's surface or whose apogee leaves
//! the Earth's Hill sphere, matrix entries that would fail deep inside the linear algebra, rotor
//! rates no run resolves. The default scenario (from `scenario show`) is edited one line at a
//! time.

mod common;
use common::{dualspin, refused};

fn default_scenario() -> String {
    let out = dualspin(&["scenario", "show"]);
    assert!(out.status.success());
    String::from_utf8(out.stdout).unwrap()
}

/// Writes the default scenario with the line starting `key =` in section `[section]` replaced
/// by `key = value` (added if absent) and returns the path.
fn edited(tag: &str, section: &str, key: &str, value: &str) -> std::path::PathBuf {
    let text = default_scenario();
    let mut out = String::new();
    let (mut in_section, mut done) = (false, false);
    for line in text.lines() {
        if line.starts_with('[') {
            if in_section && !done {
                out.push_str(&format!("{key} = {value}\n"));
                done = true;
            }
            in_section = line.trim() == format!("[{section}]");
        }
        if in_section && line.starts_with(&format!("{key} =")) {
            out.push_str(&format!("{key} = {value}\n"));
            done = true;
        } else {
            out.push_str(line);
            out.push('\n');
        }
    }
    assert!(done, "[{section}] {key} not placed");
    let path =
        std::env::temp_dir().join(format!("dualspin-check-{tag}-{}.toml", std::process::id()));
    std::fs::write(&path, out).unwrap();
    path
}

fn check_refuses(tag: &str, section: &str, key: &str, value: &str, names: &[&str]) {
    let path = edited(tag, section, key, value);
    for n in names {
        refused(&["scenario", "check", path.to_str().unwrap()], n);
    }
    // The same file is refused by a command that would use it, with the same message.
    for n in names {
        refused(
            &["analyze", "--scenario", path.to_str().unwrap(), "--json"],
            n,
        );
    }
    std::fs::remove_file(path).unwrap();
}

#[test]
fn the_default_scenario_passes() {
    let path = edited("ok", "orbit", "period_s", "7225.67");
    let out = dualspin(&["scenario", "check", path.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::remove_file(path).unwrap();
}

#[test]
fn a_vehicle_that_is_no_rigid_body_is_refused() {
    // J_x = 2000 kg m² against I_Y + I_S = 495.3 and J_z = 506.6: 2000 > 1001.9.
    check_refuses(
        "triangle",
        "spacecraft.physical",
        "jx_kgm2",
        "2000.0",
        &["spacecraft.physical", "triangle inequality"],
    );
}

#[test]
fn an_orbit_below_the_surface_or_beyond_the_hill_sphere_is_refused() {
    // Paper period: a = 8078.1 km, so e = 0.25 puts the perigee at 6058.6 km < 6378.137 km.
    check_refuses(
        "perigee",
        "orbit",
        "e",
        "0.25",
        &["orbit.period_s", "e < 0.2104"],
    );
    check_refuses(
        "short",
        "orbit",
        "period_s",
        "1e-200",
        &["orbit.period_s", "5063.5"],
    );
    check_refuses(
        "long",
        "orbit",
        "period_s",
        "1e300",
        &["orbit.period_s", "Hill sphere"],
    );
}

#[test]
fn entries_that_would_fail_deep_inside_are_refused() {
    check_refuses(
        "a13",
        "spacecraft.paper",
        "a13",
        "1e308",
        &["spacecraft.paper.a13", "at most 1e3"],
    );
    check_refuses(
        "rotor",
        "spacecraft.physical",
        "rotor_rate_rel_platform_rad_s",
        "5000.0",
        &["rotor_rate_rel_platform_rad_s", "50 rad/s"],
    );
}

#[test]
fn a_sub_surface_orbit_asked_for_on_the_command_line_is_refused() {
    for names in ["--e", "e < 0.2104"] {
        refused(&["simulate", "--loop", "lateral", "--e", "0.3"], names);
    }
}

#[test]
fn control_characters_in_scenario_strings_are_escaped_in_every_output() {
    // A name that would turn the terminal red and a choice value that would retitle it.
    let text = default_scenario().replacen("name = ", "name = \"evil\\u001b[31m\\r\"\n# was: ", 1);
    let path = std::env::temp_dir().join(format!("dualspin-ctrl-{}.toml", std::process::id()));
    std::fs::write(&path, &text).unwrap();
    let p = path.to_str().unwrap();
    for args in [
        vec!["scenario", "check", p],
        vec!["analyze", "--scenario", p],
    ] {
        let out = dualspin(&args);
        assert!(out.status.success(), "{args:?}");
        let stdout = String::from_utf8(out.stdout).unwrap();
        assert!(stdout.contains("evil\\u{1b}[31m\\r"), "{args:?}: {stdout}");
        assert!(
            !stdout.contains('\u{1b}') && !stdout.contains('\r'),
            "{args:?}"
        );
    }
    let bad = text.replacen(
        "sensed = \"theta\"",
        "sensed = \"\\u001b]0;owned\\u0007\"",
        1,
    );
    std::fs::write(&path, bad).unwrap();
    let out = dualspin(&["scenario", "check", p]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("\\u{1b}]0;owned\\u{7}"), "{err}");
    assert!(!err.contains('\u{1b}') && !err.contains('\u{7}'), "{err}");
    std::fs::remove_file(path).unwrap();
}

#[test]
fn a_compensator_beyond_the_verified_order_is_refused() {
    let poles = format!("[{}]", vec!["-1.0"; 50].join(", "));
    check_refuses(
        "order",
        "loops.lateral",
        "poles",
        &poles,
        &["loops.lateral", "at most 20 poles"],
    );
}

#[test]
fn a_loop_the_spacecraft_leaves_unreachable_is_refused() {
    // a13 = 0: r no longer drives p, so δe cannot reach the lateral loop's sensed state.
    check_refuses(
        "a13zero",
        "spacecraft.paper",
        "a13",
        "0.0",
        &["loops.lateral", "check [spacecraft]"],
    );
}
