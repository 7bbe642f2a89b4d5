//! `dualspin design --system` and `dualspin simulate --system`: the complete attitude stability
//! system (docs/attitude-system.md). The design is `design::system::design_despin` on the
//! scenario's consistent model with its `[system.despin]` targets; the flight is
//! built by `sim::Study::system` and flown on the nonlinear model in one of the three evaluation orbits.

use crate::args::SimulateArgs;
use crate::commands::load;
use crate::output::{num, outln};
use anyhow::{Context, Result, bail};
use design::lqg::{LqgCrossCheck, LqgSpec, lqg_cross_check};
use design::system::{DespinDesign, design_despin};
use scenario::{Fault, ModelId, OrbitPreset, Scenario};
use serde::Serialize;
use sim::system::SystemResult;
use sim::{Span, Study, SystemOverrides};

/// The despin design of `sc`.
pub fn despin_design(sc: &Scenario) -> Result<DespinDesign> {
    let plant = sc.plant(ModelId::Physical)?;
    design_despin(&plant, &sc.system.despin, &sc.system.requirements)
        .context("[system.despin] design")
}

#[derive(Serialize)]
struct DesignOut<'a> {
    scenario: &'a str,
    controller: &'static str,
    sensors: &'static str,
    #[serde(flatten)]
    design: &'a DespinDesign,
    meets_requirements: bool,
    cross_check: &'a LqgCrossCheck,
}

/// The LQG cross-check of `d` (design::lqg), its voltage figure read from the evaluation's
/// initial nutation (p0 = ν |H|/J_x, as `sim::system` starts its flights).
fn cross_check(sc: &Scenario, d: &DespinDesign) -> Result<LqgCrossCheck> {
    let plant = sc.plant(ModelId::Physical)?;
    let p = sc.spacecraft.physical;
    let h = p.jy_total_kgm2() * p.mean_motion_rad_s() + p.rotor_momentum_rel_nms();
    let p0 = sc.system.evaluation.initial_nutation_deg.to_radians() * h / p.jx_kgm2();
    lqg_cross_check(&plant, d, &LqgSpec::default(), p0)
        .context("LQG cross-check of [system.despin]")
}

/// `dualspin design --system`.
pub fn design(sc: &Scenario, json: bool) -> Result<()> {
    let d = despin_design(sc)?;
    let x = cross_check(sc, &d)?;
    if json {
        let doc = DesignOut {
            scenario: &sc.name,
            controller: CONTROLLER,
            sensors: SENSORS,
            design: &d,
            meets_requirements: d.meets_requirements(),
            cross_check: &x,
        };
        outln!("{}", serde_json::to_string_pretty(&doc)?);
        return Ok(());
    }
    outln!(
        "despin controller of the attitude stability system (scenario {})",
        sc.name
    );
    outln!("  {CONTROLLER}");
    outln!("  sensors: {SENSORS}");
    outln!(
        "  pitch:  K_θ = {} V/rad, z = {} rad/s, p = {} rad/s (crossover {} rad/s)",
        num(d.pitch_gain_v_per_rad),
        num(d.pitch_zero_rad_s),
        num(d.pitch_pole_rad_s),
        num(d.spec.pitch_crossover_rad_s)
    );
    outln!(
        "  DANDE:  K_n = {} V/rad, ω_n = {} rad/s, ζ_f = {} (|C_n(jω_n)| = {} V per rad/s){}",
        num(d.dande_gain),
        num(d.nutation_rad_s),
        num(d.spec.dande_filter_damping),
        num(d.dande_gain / (2.0 * d.spec.dande_filter_damping * d.nutation_rad_s)),
        if d.nutation_target_reached {
            String::new()
        } else {
            format!(
                "; the nutation target {} 1/s is beyond the locus: its best gain",
                num(d.spec.nutation_decay_target_per_s)
            )
        }
    );
    outln!();
    outln!("closed-loop modes (reach: PBH σ from δe_ref relative to the largest)");
    outln!(
        "  {:>28}  {:>11}  {:>10}  {}",
        "pole (1/s)",
        "decay (1/s)",
        "reach",
        "mode"
    );
    for m in &d.modes {
        outln!(
            "  {:>28}  {:>11}  {:>10}  {}",
            format!(
                "{} {}{}j",
                re_str(m.pole.re),
                if m.pole.im < 0.0 { "-" } else { "+" },
                num(m.pole.im.abs())
            ),
            re_str(m.decay_per_s),
            num(m.reach),
            m.kind
        );
    }
    outln!(
        "  nutation decay {} 1/s (2 % time {} s); slowest motor-reachable {} 1/s; the modes the \
         motor cannot reach have Re λ ≤ {} 1/s: undamped or barely, the thrusters' job",
        num(d.nutation_decay_per_s),
        num(d.nutation_settling_2pct_s),
        num(d.slowest_reachable_decay_per_s),
        re_str(d.unreachable_max_re_per_s)
    );
    outln!();
    outln!("margins (1 + L convention)");
    for bp in &d.break_points {
        let gms: Vec<String> = bp
            .margins
            .gain_margins_db
            .iter()
            .map(|c| format!("{} dB at {} rad/s", num(c.margin), num(c.w_rad_s)))
            .collect();
        let pms: Vec<String> = bp
            .margins
            .phase_margins_deg
            .iter()
            .map(|c| format!("{}° at {} rad/s", num(c.margin), num(c.w_rad_s)))
            .collect();
        outln!("  {}: GM {}; PM {}", bp.name, list(&gms), list(&pms));
    }
    outln!();
    outln!("requirements");
    for c in &d.checks {
        outln!(
            "  {} {}: {} {}",
            c.requirement,
            num(c.limit),
            num(c.measured),
            if c.met { "met" } else { "NOT met" }
        );
    }
    outln!();
    outln!(
        "LQG cross-check (LQR + Kalman filter on the motor-reachable part, the orbital pair \
         dropped; Bryson weights, state weight ×{} for the same nutation decay)",
        num(x.state_weight_scale)
    );
    outln!(
        "  {:>10}  {:>16}  {:>12}  {:>14}  {:>14}  {:>18}",
        "design",
        "nutation (1/s)",
        "2 % time (s)",
        "GM at δe (dB)",
        "PM at δe (°)",
        "peak |δe| (V)"
    );
    for (name, f) in [("classical", &x.classical), ("LQG", &x.lqg)] {
        let opt = |v: Option<f64>| v.map_or("none".to_string(), num);
        outln!(
            "  {:>10}  {:>16}  {:>12}  {:>14}  {:>14}  {:>18}",
            name,
            num(f.nutation_decay_per_s),
            num(f.nutation_settling_2pct_s),
            opt(f.actuator_min_gain_margin_db),
            opt(f.actuator_min_phase_margin_deg),
            format!(
                "{} (from {}°)",
                num(f.peak_delta_e_v),
                num(sc.system.evaluation.initial_nutation_deg)
            )
        );
    }
    let slow: Vec<String> = x
        .lqg
        .modes
        .iter()
        .filter(|m| m.decay_per_s < 0.01)
        .map(|m| format!("{} (reach {})", re_str(-m.decay_per_s), num(m.reach)))
        .collect();
    outln!(
        "  LQG modes slower than 0.01 1/s (real parts): {}",
        list(&slow)
    );
    Ok(())
}

/// Eigenvalue rounding: ε ‖A‖ ≈ 2.2e-16 × 26 1/s ≈ 6e-15 1/s for the joint closed loop, so a
/// real part below 1e-14 1/s is not a measured decay: shown as ≈ 0.
const RE_ROUNDING_PER_S: f64 = 1e-14;

fn re_str(re: f64) -> String {
    if re.abs() < RE_ROUNDING_PER_S {
        "≈0".into()
    } else {
        num(re)
    }
}

fn list(v: &[String]) -> String {
    if v.is_empty() {
        "none (infinite)".into()
    } else {
        v.join(", ")
    }
}

const CONTROLLER: &str = "δe = −K_θ (s + z)/(s + p) θ − K_n s/(s² + 2 ζ_f ω_n s + ω_n²) r, \
                          armature |e0 + δe| ≤ [system] motor_voltage_limit_v";
const SENSORS: &str = "θ: platform pitch from the Earth sensor; r: platform yaw rate, the \
                       DANDE nutation sensor's signal (docs/attitude-system.md §1)";

#[derive(Serialize)]
struct SimulateOut<'a> {
    scenario: &'a str,
    model: &'static str,
    integrator: String,
    #[serde(flatten)]
    result: &'a SystemResult,
}

/// `dualspin simulate --system`.
pub fn simulate(args: &SimulateArgs) -> Result<()> {
    if let Some(m) = args.run.model.filter(|m| *m != ModelId::Nonlinear) {
        bail!(
            "--model: the system flies on the nonlinear model only (--model nonlinear), found {m}"
        );
    }
    let sc = load(args.run.scenario.as_deref())?;
    let d = despin_design(&sc)?;
    let preset = args.orbit.unwrap_or(OrbitPreset::Paper);
    let fault = args.fault.unwrap_or(Fault::None);
    let span = match (args.run.duration, args.run.orbits) {
        (Some(t), _) => Some(Span::Seconds(t)),
        (None, Some(n)) => Some(Span::Orbits(n)),
        (None, None) => None,
    };
    if let Some(path) = &args.csv {
        crate::commands::refuse_input_as_output("--csv", path, &args.run.input_files())?;
    }
    let study = Study::system(
        &sc,
        &SystemOverrides {
            orbit: Some(preset),
            fault: Some(fault),
            span,
            design: Some(d),
            ..SystemOverrides::default()
        },
    )
    .map_err(|e| match e {
        sim::SimError::InvalidOverride {
            field: "duration_s" | "orbits",
            expected,
            found,
        } => anyhow::anyhow!("--duration/--orbits: expected {expected}, found {found}"),
        other => other.into(),
    })?;
    let r = study.run();
    if let Some(path) = &args.csv {
        let mut text = String::from("t_s,roll_deg,pitch_deg,nutation_deg,delta_e_v,impulse_n_s\n");
        for s in &r.samples {
            text.push_str(&format!(
                "{},{:e},{:e},{:e},{:e},{:e}\n",
                s.t_s, s.roll_deg, s.pitch_deg, s.nutation_deg, s.delta_e_v, s.impulse_n_s
            ));
        }
        sim::output::write_file(path, &text)
            .with_context(|| format!("--csv {}", path.display()))?;
    }
    let integrator = format!("rk4 (step {} s)", sc.system.evaluation.step_s);
    if args.json {
        let doc = SimulateOut {
            scenario: &sc.name,
            model: "nonlinear",
            integrator,
            result: &r,
        };
        outln!("{}", serde_json::to_string_pretty(&doc)?);
        return Ok(());
    }
    outln!(
        "attitude stability system, nonlinear model, orbit {} (period {} s, perigee altitude {} km{}), fault {}",
        preset,
        num(r.period_s),
        num(r.perigee_altitude_km),
        if r.perigee_altitude_km < 100.0 {
            ": inside the atmosphere, not a physical orbit"
        } else {
            ""
        },
        fault
    );
    outln!(
        "  {} s = {} orbits, {integrator}{}",
        num(r.duration_s),
        num(r.orbits),
        match r.diverged_at_s {
            Some(t) => format!("; DIVERGED at {} s", num(t)),
            None => String::new(),
        }
    );
    let p = &r.pointing;
    outln!(
        "  pointing after {} s: N-S (roll) {}°, E-W (pitch) {}° against {}°: {}",
        num(p.transient_s),
        num(p.ns_after_transient_max_abs_deg),
        num(p.ew_after_transient_max_abs_deg),
        num(p.budget_deg),
        if p.within_budget_after_transient {
            "within"
        } else {
            "NOT within"
        }
    );
    let n = &r.nutation;
    outln!(
        "  nutation: initial {}°, 2 % time {} s, max after the transient {}°",
        num(n.initial_deg),
        n.settling_2pct_s.map_or("-".into(), num),
        num(n.after_transient_max_deg)
    );
    outln!(
        "  motor: peak |e0 + δe| {} V (limit {} V, at the limit for {} s), peak |δe| {} V",
        num(r.max_abs_voltage_v),
        num(r.voltage_limit_v),
        num(r.saturated_s),
        num(r.max_abs_delta_e_v)
    );
    let t = &r.thrusters;
    outln!(
        "  thrusters: {} pulses ({} ANC), {} manoeuvres, {} N s ({} N s/day), {} kg propellant",
        t.pulses,
        t.anc_pulses,
        t.manoeuvres,
        num(t.impulse_n_s),
        num(t.impulse_per_day_n_s),
        num(t.propellant_kg)
    );
    Ok(())
}
