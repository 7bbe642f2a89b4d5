//! Reading a scenario table into validated types, section by section. Every absent optional
//! section or field takes the paper's value, documented in `default.toml`.

use crate::input::InputKind;
use crate::reader::Section;
use crate::types::*;
use crate::{ReferenceInput, ScenarioError};
use design::{Compensator, SensedState};
use lti::FeedbackSign;
use model::identify::dimensional_example;
use model::paper::EQ6;
use model::paper_form::PaperElements;
use model::params::{GravityGradientCoeffs, ParamValues, PhysicalParams};

pub(crate) fn scenario(root: &Section) -> Result<Scenario, ScenarioError> {
    // Control characters are escaped once here, so no output can be rewritten by the name.
    let name = crate::text::escape_control(root.opt_str("name")?.unwrap_or("unnamed")).into_owned();
    let orbit = match root.opt_section("orbit")? {
        Some(s) => orbit(&s)?,
        None => DEFAULT_ORBIT,
    };
    let n0 = std::f64::consts::TAU / orbit.period_s;
    let spacecraft = match root.opt_section("spacecraft")? {
        Some(s) => spacecraft(&s, n0)?,
        None => Spacecraft {
            paper_elements: EQ6,
            physical: default_physical(root.field("spacecraft"), n0)?,
        },
    };
    let loops_section = root.section("loops")?;
    let loops = Loops {
        longitudinal: loop_spec(&loops_section.section("longitudinal")?)?,
        lateral: loop_spec(&loops_section.section("lateral")?)?,
        directional: loop_spec(&loops_section.section("directional")?)?,
    };
    loops_section.finish()?;
    let simulation = match root.opt_section("simulation")? {
        Some(s) => simulation(&s)?,
        None => DEFAULT_SIMULATION,
    };
    let system = match root.opt_section("system")? {
        Some(s) => crate::system::system(&s)?,
        None => crate::SystemSpec::default(),
    };
    let montecarlo = match root.opt_section("montecarlo")? {
        Some(s) => crate::montecarlo::montecarlo(&s)?,
        None => crate::montecarlo::MonteCarloSpec::default(),
    };
    root.finish()?;
    Ok(Scenario {
        name,
        spacecraft,
        orbit,
        loops,
        simulation,
        system,
        montecarlo,
    })
}

/// The paper's orbit: period 7225.67 s, circular, equatorial, starting at perigee.
pub(crate) const DEFAULT_ORBIT: OrbitSpec = OrbitSpec {
    period_s: model::paper::ORBIT_PERIOD_S,
    e: 0.0,
    i_deg: 0.0,
    raan_deg: 0.0,
    argp_deg: 0.0,
    mean_anomaly_deg: 0.0,
};

/// 500 s at 0.01 s output step with a 1 V, 1 s doublet (the paper's short runs).
pub(crate) const DEFAULT_SIMULATION: SimulationSpec = SimulationSpec {
    duration_s: 500.0,
    dt_s: 0.01,
    input: ReferenceInput::Doublet {
        amplitude_v: 1.0,
        width_s: 1.0,
    },
};

/// The reconstructed Palapa B2R set (dimensional example, h = 2034 N·m·s) at mean motion n0.
fn default_physical(
    field: String,
    mean_motion_rad_s: f64,
) -> Result<PhysicalParams, ScenarioError> {
    let model_error = |e: model::DualspinError| ScenarioError::Model {
        field: field.clone(),
        reason: e.to_string(),
    };
    let mut values = *dimensional_example().map_err(model_error)?.values();
    values.mean_motion_rad_s = mean_motion_rad_s;
    PhysicalParams::new(values).map_err(model_error)
}

fn spacecraft(s: &Section, mean_motion_rad_s: f64) -> Result<Spacecraft, ScenarioError> {
    let paper_elements = match s.opt_section("paper")? {
        Some(p) => paper_elements(&p)?,
        None => EQ6,
    };
    let physical = match s.opt_section("physical")? {
        Some(p) => physical(&p, mean_motion_rad_s)?,
        None => default_physical(s.field("physical"), mean_motion_rad_s)?,
    };
    s.finish()?;
    Ok(Spacecraft {
        paper_elements,
        physical,
    })
}

fn paper_elements(s: &Section) -> Result<PaperElements, ScenarioError> {
    let e = PaperElements {
        a13: s.f64("a13")?,
        a14: s.f64("a14")?,
        a21: s.f64("a21")?,
        a22: s.f64("a22")?,
        a23: s.f64("a23")?,
        a25: s.f64("a25")?,
        a31: s.f64("a31")?,
        a32: s.f64("a32")?,
        a33: s.f64("a33")?,
        a35: s.f64("a35")?,
        b21: s.f64("b21")?,
        b31: s.f64("b31")?,
    };
    // The printed elements are at most 4.03 in magnitude (a31); an entry beyond 1e3 puts plant
    // poles past 1e3 rad/s, where no output step of a run resolves them and the eigenvalue and
    // singular-value routines lose their accuracy (1e308 fails inside them).
    for (key, v) in [
        ("a13", e.a13),
        ("a14", e.a14),
        ("a21", e.a21),
        ("a22", e.a22),
        ("a23", e.a23),
        ("a25", e.a25),
        ("a31", e.a31),
        ("a32", e.a32),
        ("a33", e.a33),
        ("a35", e.a35),
        ("b21", e.b21),
        ("b31", e.b31),
    ] {
        s.check(
            key,
            v,
            v.abs() <= 1e3,
            "a magnitude of at most 1e3 (the printed entries are at most 4.03)",
        )?;
    }
    s.finish()?;
    Ok(e)
}

/// `mean_motion_rad_s` is not read from the file: it is n0 = 2π/period_s of the scenario's orbit,
/// so the two can never disagree.
fn physical(s: &Section, mean_motion_rad_s: f64) -> Result<PhysicalParams, ScenarioError> {
    let gg = s.section("paper_gg")?;
    let paper_gg = GravityGradientCoeffs {
        gx_nm_per_rad: gg.f64("gx_nm_per_rad")?,
        gy_nm_per_rad: gg.f64("gy_nm_per_rad")?,
        gz_nm_per_rad: gg.f64("gz_nm_per_rad")?,
    };
    gg.finish()?;
    let values = ParamValues {
        jx_kgm2: s.f64("jx_kgm2")?,
        jz_kgm2: s.f64("jz_kgm2")?,
        iy_platform_kgm2: s.f64("iy_platform_kgm2")?,
        is_rotor_kgm2: s.f64("is_rotor_kgm2")?,
        iyz_platform_kgm2: s.f64("iyz_platform_kgm2")?,
        rotor_rate_rel_platform_rad_s: s.f64("rotor_rate_rel_platform_rad_s")?,
        motor_gain_nm_per_v: s.f64("motor_gain_nm_per_v")?,
        motor_damping_nms_per_rad: s.f64("motor_damping_nms_per_rad")?,
        paper_gg,
        mean_motion_rad_s,
    };
    s.check(
        "motor_damping_nms_per_rad",
        values.motor_damping_nms_per_rad,
        values.motor_damping_nms_per_rad > 0.0,
        "a damping > 0 (a motor with back-EMF: the nonlinear model splits k into it)",
    )?;
    s.finish()?;
    // PhysicalParams names the field it rejects; prefix it with the section's path.
    PhysicalParams::new(values).map_err(|e| ScenarioError::Model {
        field: s.path().to_string(),
        reason: e.to_string(),
    })
}

fn orbit(s: &Section) -> Result<OrbitSpec, ScenarioError> {
    let period_s = s.positive_f64("period_s")?;
    let e = s.f64_or("e", DEFAULT_ORBIT.e)?;
    s.check(
        "e",
        e,
        (0.0..1.0).contains(&e),
        "0 <= e < 1 (an elliptical orbit)",
    )?;
    let o = OrbitSpec {
        period_s,
        e,
        i_deg: s.f64_or("i_deg", DEFAULT_ORBIT.i_deg)?,
        raan_deg: s.f64_or("raan_deg", DEFAULT_ORBIT.raan_deg)?,
        argp_deg: s.f64_or("argp_deg", DEFAULT_ORBIT.argp_deg)?,
        mean_anomaly_deg: s.f64_or("mean_anomaly_deg", DEFAULT_ORBIT.mean_anomaly_deg)?,
    };
    s.check(
        "i_deg",
        o.i_deg,
        (0.0..=180.0).contains(&o.i_deg),
        "0 <= i_deg <= 180",
    )?;
    for (key, v) in [
        ("raan_deg", o.raan_deg),
        ("argp_deg", o.argp_deg),
        ("mean_anomaly_deg", o.mean_anomaly_deg),
    ] {
        s.check(key, v, v.abs() <= 360.0, "an angle in [-360, 360] deg")?;
    }
    crate::orbit::check_flyable(&s.field("period_s"), period_s, e)?;
    s.finish()?;
    Ok(o)
}

fn loop_spec(s: &Section) -> Result<LoopSpec, ScenarioError> {
    let model = s
        .opt_choice("model", &ModelId::NAMES, ModelId::parse)?
        .ok_or_else(|| missing(s, "model", "one of paper_eq2, paper_eq6, physical"))?;
    if !model.is_linear() {
        return Err(ScenarioError::InvalidChoice {
            field: s.field("model"),
            found: model.name().to_string(),
            valid: ModelId::LINEAR.map(ModelId::name).join(", "),
        });
    }
    let sensed = s
        .opt_choice("sensed", &SensedState::NAMES, SensedState::parse)?
        .ok_or_else(|| missing(s, "sensed", "one of p, q, r, phi, theta, psi"))?;
    let feedback = s
        .opt_choice("feedback", &FeedbackSign::NAMES, FeedbackSign::parse)?
        .ok_or_else(|| missing(s, "feedback", "\"negative\" or \"positive\""))?;
    let gain = s.f64("gain")?;
    let zeros = s.opt_root_list("zeros")?.unwrap_or_default();
    let poles = s.opt_root_list("poles")?.unwrap_or_default();
    s.finish()?;
    let compensator = Compensator::new(gain, zeros, poles).map_err(|e| ScenarioError::Model {
        field: s.path().to_string(),
        reason: e.to_string(),
    })?;
    Ok(LoopSpec {
        model,
        sensed,
        compensator,
        feedback,
    })
}

fn simulation(s: &Section) -> Result<SimulationSpec, ScenarioError> {
    let duration_s = s.f64_or("duration_s", DEFAULT_SIMULATION.duration_s)?;
    s.check(
        "duration_s",
        duration_s,
        duration_s > 0.0,
        "a duration > 0 s",
    )?;
    let dt_s = s.f64_or("dt_s", DEFAULT_SIMULATION.dt_s)?;
    s.check(
        "dt_s",
        dt_s,
        dt_s > 0.0 && dt_s <= duration_s,
        "0 < dt_s <= duration_s",
    )?;
    let kind = s
        .opt_choice("input", &InputKind::NAMES, InputKind::parse)?
        .unwrap_or(InputKind::Doublet);
    let amplitude = s.f64_or("input_amplitude_v", 1.0)?;
    let width_s = s.f64_or("input_width_s", 1.0)?;
    s.check("input_width_s", width_s, width_s > 0.0, "a width > 0 s")?;
    let input = ReferenceInput::of_kind(kind, amplitude, width_s);
    s.finish()?;
    Ok(SimulationSpec {
        duration_s,
        dt_s,
        input,
    })
}

fn missing(s: &Section, key: &str, expected: &'static str) -> ScenarioError {
    ScenarioError::Missing {
        field: s.field(key),
        expected,
    }
}
