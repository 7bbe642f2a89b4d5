//! The report header: version, scenario, parameters, models, loops, integrators and
//! tolerances, so a report says how it was made.

use super::fmt::{complex, num};
use audit::loci::FAST_WN_RAD_S;
use lti::rlocus::RootLocusOptions;
use scenario::Scenario;

/// The header lines of a report of `sc`; `integrators` describes every integrator used.
pub fn header(sc: &Scenario, quick: bool, integrators: &[String]) -> Vec<(String, String)> {
    let p = &sc.spacecraft.physical;
    let o = &sc.orbit;
    let rl = RootLocusOptions::default();
    let mut h = vec![
        (
            "dualspin".to_string(),
            format!("version {}", env!("CARGO_PKG_VERSION")),
        ),
        (
            "report".to_string(),
            if quick {
                "quick (short runs: a smoke test, not the full reproduction)".into()
            } else {
                "full".into()
            },
        ),
        ("scenario".to_string(), sc.name.clone()),
        (
            "orbit".to_string(),
            format!(
                "period {} s, e = {}, i = {}°, Ω = {}°, ω = {}°, M0 = {}° (the evaluation runs vary e and i as the paper does)",
                num(o.period_s),
                o.e,
                o.i_deg,
                o.raan_deg,
                o.argp_deg,
                o.mean_anomaly_deg
            ),
        ),
        (
            "printed model".to_string(),
            sc.spacecraft
                .paper_elements
                .entries()
                .iter()
                .map(|(k, v)| format!("{k} = {}", num(*v)))
                .collect::<Vec<_>>()
                .join(", "),
        ),
        (
            "physical parameters".to_string(),
            format!(
                "J_x = {} kg·m², J_z = {} kg·m², I_Y = {} kg·m², I_S = {} kg·m², I_YZ = {} kg·m², Ω_R0 = {} rad/s (relative to the platform), b = {} N·m/V, k = {} N·m·s/rad",
                num(p.jx_kgm2()),
                num(p.jz_kgm2()),
                num(p.iy_platform_kgm2()),
                num(p.is_rotor_kgm2()),
                num(p.iyz_platform_kgm2()),
                num(p.rotor_rate_rel_platform_rad_s()),
                num(p.motor_gain_nm_per_v()),
                num(p.motor_damping_nms_per_rad())
            ),
        ),
    ];
    for (name, l) in sc.loops.iter() {
        h.push((
            format!("loop {name}"),
            format!(
                "{}-feedback on {}, K = {}, zeros [{}], poles [{}], {} feedback",
                l.sensed.name(),
                l.model.name(),
                num(l.compensator.gain()),
                complex_list(l.compensator.zeros()),
                complex_list(l.compensator.poles()),
                l.feedback
            ),
        ));
    }
    h.push(("integrators".into(), integrators.join("; ")));
    h.push((
        "tolerances".into(),
        format!(
            "marginal pole |Re λ| ≤ max({:e}, n²·ε·‖A‖_F of the balanced closed loop) 1/s; PBH rank tolerance {:e}; near pole–zero cancellation {:.2e} relative; root locus step ≤ {} of the view, turn ≤ {}°; fast modes |s| > {} rad/s",
            design::analysis::MARGINAL_TOL,
            lti::PBH_DEFAULT_TOL,
            rl.cancellation_rel_tol,
            rl.step_fraction,
            rl.max_turn_deg,
            FAST_WN_RAD_S
        ),
    ));
    h
}

/// Complex numbers as a comma-separated list.
fn complex_list(v: &[lti::Complex64]) -> String {
    v.iter().map(|z| complex(*z)).collect::<Vec<_>>().join(", ")
}
