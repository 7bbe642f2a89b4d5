//! Part 4, the attitude stability system (docs/attitude-system.md): the block diagram, the
//! joint despin design (`design::system`, sequential loop closure on root loci) with its modes,
//! margins and requirements, the flights in the three orbits × every fault and the ANC case
//! (all computed by [`audit::system`]), the budget and propellant table, and the side-by-side
//! with the paper's three loops (Parts 2 and 3, [`audit::summary`]).

use super::fmt::{complex, duration, num};
use super::simulation::POINTING_BUDGET_DEG;
use super::system_figures::{locus_figures, nutation_figure, pointing_figures, voltage_figure};
use crate::ReportError;
use crate::document::{DataFile, Figure, Section, Table};
use crate::figures::ticks::tick_label;
use audit::published::PublishedAudit;
use audit::summary::{CorrectedSummary, Summary};
use audit::system::{SystemAudit, SystemFlight};
use design::system::DespinDesign;
use scenario::{Fault, OrbitPreset, Scenario};
use sim::Span;

pub use super::summary::SYSTEM_SECTION;

/// Altitude below which an orbit is inside the atmosphere, km: the Kármán line (FAI), where
/// aerodynamic lift would need orbital speed; drag decays an orbit long before (issue 11: the
/// paper's perigee at 84 km).
pub const KARMAN_LINE_KM: f64 = 100.0;

/// The anchor of the budget and propellant table.
pub const BUDGET_TABLE: &str = "system-budget";

fn strings<const N: usize>(v: [&str; N]) -> Vec<String> {
    v.map(String::from).to_vec()
}

/// A span in words.
pub fn span_text(span: Span) -> String {
    match span {
        Span::Orbits(n) => format!("{n} orbit{}", if n == 1.0 { "" } else { "s" }),
        Span::Seconds(s) => format!("{s} s"),
    }
}

/// A real part as the modes table writes it: `≈ 0` when within the eigenvalue rounding floor
/// `floor` of the joint closed loop (`lti::StateSpace::pole_noise_floor`), else [`num`].
fn re_text(re: f64, floor: f64) -> String {
    if re.abs() <= floor {
        "≈ 0".into()
    } else {
        num(re)
    }
}

/// The symbol of a sensed state.
fn symbol(name: &str) -> &str {
    match name {
        "theta" => "θ",
        "phi" => "φ",
        "psi" => "ψ",
        other => other,
    }
}

/// The fault as the table writes it.
fn fault_text(sc: &Scenario, fault: Fault) -> String {
    let at = sc.system.faults.at_s;
    match fault {
        Fault::None => "none".into(),
        Fault::DandeFails => format!("DANDE fails at {at} s"),
        Fault::MotorStuck => format!("motor stuck at {at} s"),
        Fault::MotorSaturated => format!(
            "drive saturates at {} V from {at} s",
            sc.system.faults.saturated_limit_v
        ),
    }
}

/// The budget and propellant table: one row per orbit × fault.
pub fn budget_table(sc: &Scenario, a: &SystemAudit) -> Table {
    let rows = a
        .flights
        .iter()
        .map(|f| {
            let r = &f.result;
            let p = &r.pointing;
            let t = &r.thrusters;
            let diverged = match r.diverged_at_s {
                Some(t) => format!("yes, at {} s", num(t)),
                None if r.diverged => "yes".into(),
                None => "no".into(),
            };
            vec![
                f.orbit.to_string(),
                fault_text(sc, f.fault),
                num(p.ns_after_transient_max_abs_deg),
                num(p.ew_after_transient_max_abs_deg),
                if p.within_budget_after_transient {
                    "yes"
                } else {
                    "no"
                }
                .into(),
                num(r.nutation.after_transient_max_deg),
                num(r.max_abs_voltage_v),
                format!("{} ({})", t.pulses, t.anc_pulses),
                num(t.impulse_per_day_n_s),
                num(1e3 * t.propellant_kg),
                diverged,
            ]
        })
        .collect();
    Table {
        id: BUDGET_TABLE.into(),
        caption: format!(
            "The attitude system on the nonlinear model, {} of each orbit: pointing after the {} s transient against the {POINTING_BUDGET_DEG}° budget, nutation, voltage and thrusters (impulse per day over the span flown, the start's manoeuvre included)",
            span_text(a.span),
            sc.system.evaluation.transient_s
        ),
        header: strings([
            "orbit",
            "fault",
            "N–S max (°)",
            "E–W max (°)",
            "within budget",
            "nutation max (°)",
            "peak |e0 + δe| (V)",
            "pulses (ANC)",
            "impulse per day (N·s)",
            "propellant (g)",
            "diverged",
        ]),
        rows,
    }
}

/// The design's parameters, modes, margins and requirement checks.
fn design_tables(d: &DespinDesign, floor: f64) -> [Table; 3] {
    let modes = d
        .modes
        .iter()
        .filter(|m| m.pole.im >= 0.0)
        .map(|m| {
            vec![
                if m.pole.im > 0.0 {
                    format!("{}±{}j", re_text(m.pole.re, floor), num(m.pole.im))
                } else {
                    re_text(m.pole.re, floor)
                },
                re_text(m.decay_per_s, floor),
                num(m.reach),
                if m.motor_reachable { "yes" } else { "no" }.into(),
                m.kind.to_string(),
            ]
        })
        .collect();
    let margins = d
        .break_points
        .iter()
        .map(|b| {
            let list = |v: &[lti::margins::crossings::Crossing], unit: &str| {
                if v.is_empty() {
                    "none (infinite)".to_string()
                } else {
                    v.iter()
                        .map(|c| format!("{} {unit} at {} rad/s", num(c.margin), num(c.w_rad_s)))
                        .collect::<Vec<_>>()
                        .join("; ")
                }
            };
            vec![
                b.name.to_string(),
                list(&b.margins.gain_margins_db, "dB"),
                list(&b.margins.phase_margins_deg, "°"),
            ]
        })
        .collect();
    let checks = d
        .checks
        .iter()
        .map(|c| {
            vec![
                format!("{} {}", c.requirement, num(c.limit)),
                num(c.measured),
                if c.met { "met" } else { "NOT met" }.into(),
            ]
        })
        .collect();
    [
        Table {
            id: "system-modes".into(),
            caption: format!("Closed-loop modes of the joint despin design on the consistent model (reach: PBH σ from δe_ref relative to the largest; ≈ 0: within the eigenvalue rounding floor {} 1/s)", num(floor)),
            header: strings(["pole (1/s)", "decay (1/s)", "reach", "motor-reachable", "mode"]),
            rows: modes,
        },
        Table {
            id: "system-margins".into(),
            caption: "Gain and phase margins at each break point (1 + L convention)".into(),
            header: strings(["break point", "gain margins", "phase margins"]),
            rows: margins,
        },
        Table {
            id: "system-requirements".into(),
            caption: "The despin controller's requirements, measured (strict inequalities: no design on a boundary)".into(),
            header: strings(["requirement", "measured", "verdict"]),
            rows: checks,
        },
    ]
}

/// The side-by-side with the paper's three loops: what each achieves, and the system.
pub fn comparison_table(
    published: &PublishedAudit,
    corrected: &CorrectedSummary,
    a: &SystemAudit,
) -> Table {
    let budget = POINTING_BUDGET_DEG;
    let pointing = |ns: f64, ew: f64, diverged: bool| {
        if diverged {
            "diverges".to_string()
        } else {
            format!(
                "N–S {}°, E–W {}°: {}",
                num(ns),
                num(ew),
                if ns <= budget && ew <= budget {
                    "within"
                } else {
                    "outside"
                }
            )
        }
    };
    let mut rows: Vec<Vec<String>> = published
        .loop_signs
        .iter()
        .map(|s| {
            let c = corrected.loops.iter().find(|l| l.name == s.loop_name);
            vec![
                format!("paper's {} loop", s.loop_name),
                format!("{} → δe", symbol(s.sensed.name())),
                format!(
                    "{} ({}, {} feedback)",
                    if s.with_sign_used.stable {
                        "stable"
                    } else {
                        "NOT stable"
                    },
                    s.model,
                    s.used.name()
                ),
                c.map_or("-".into(), |c| c.paper_verdict.to_string()),
                c.map_or("-".into(), |c| {
                    format!(
                        "{}; {}",
                        c.tuned_verdict,
                        pointing(
                            c.pointing.ns_after_transient_max_abs_deg,
                            c.pointing.ew_after_transient_max_abs_deg,
                            c.diverged
                        )
                    )
                }),
            ]
        })
        .collect();
    if let Some(sh) = published.shared_actuator.first() {
        let z = sh.rightmost();
        rows.push(vec![
            "the paper's three loops on one δe".into(),
            "θ, p, r → δe".into(),
            format!(
                "{} (rightmost pole {} 1/s, {})",
                if z.re > 0.0 { "NOT stable" } else { "stable" },
                super::fmt::poles(&[lti::Complex64::new(z.re, z.im.abs())]),
                sh.model
            ),
            "-".into(),
            "-".into(),
        ]);
    }
    let d = &a.design;
    let paper = a.flight(OrbitPreset::Paper, Fault::None).map(|f| &f.result);
    rows.push(vec![
        "the attitude stability system".into(),
        "θ, r → δe; H, h_n → thrusters".into(),
        "-".into(),
        format!(
            "{}: every motor-reachable mode decays at ≥ {} 1/s, nutation 2 % time {} s",
            if d.meets_requirements() {
                "meets every requirement"
            } else {
                "misses a requirement"
            },
            num(d.slowest_reachable_decay_per_s),
            num(d.nutation_settling_2pct_s)
        ),
        paper.map_or("-".into(), |r| {
            format!(
                "{} ({}, nonlinear)",
                pointing(
                    r.pointing.ns_after_transient_max_abs_deg,
                    r.pointing.ew_after_transient_max_abs_deg,
                    r.diverged
                ),
                span_text(a.span)
            )
        }),
    ]);
    Table {
        id: "system-vs-paper".into(),
        caption: format!(
            "The paper's three loops and the attitude stability system side by side (pointing in the paper's orbit after the transient, budget {budget}°)"
        ),
        header: strings([
            "design",
            "senses → drives",
            "as printed (the paper's model and sign)",
            "on the consistent model",
            "re-tuned (Part 3) / designed (Part 4): pointing",
        ]),
        rows,
    }
}

fn pulses_text(f: &SystemFlight) -> String {
    let t = &f.result.thrusters;
    format!(
        "thruster pulses: {}, {} N·s, {} g",
        t.pulses,
        num(t.impulse_n_s),
        num(1e3 * t.propellant_kg)
    )
}

/// Part 4 (anchor [`SYSTEM_SECTION`]) and its three subsections.
pub fn system_sections(
    sc: &Scenario,
    a: &SystemAudit,
    published: &PublishedAudit,
    summary: &Summary,
) -> Result<Vec<Section>, ReportError> {
    let d = &a.design;
    let spec = &sc.system;
    let mut s = Section::new(2, SYSTEM_SECTION, "Part 4 — The attitude stability system");
    s.paragraph(format!(
        "What the paper set out to build: one despin-motor controller (pitch pointing and DANDE on the one actuator δe) designed jointly on the consistent model, and thrusters for what the motor cannot do. The motor's torque is internal and cannot change the total angular momentum H: the direction of the spin axis (N–S) is the thrusters' (spin-axis precession when the N–S error leaves {}°, ANC when DANDE is off); pitch (E–W) is the motor's. Sensors assumed: platform pitch θ and roll φ from the despun platform's Earth sensor, the nutation signal as the platform's transverse rate r (the DANDE accelerometer idealised, as the paper idealises its sensors), the direction of H from attitude determination. Details: docs/attitude-system.md; commands: dualspin design --system, dualspin simulate --system --orbit paper|e02|molniya --fault none|dande_fails|motor_stuck|motor_saturated.",
        spec.spin_axis.deadband_deg
    ));
    let diagram = super::system_diagram::system_diagram(d, spec)?;
    s.figure(Figure {
        id: "system-diagram".into(),
        label: "Figure S1".into(),
        caption: "The attitude stability system: the despin motor driven by the pitch lead on θ and DANDE on r through a voltage-limited drive; the thrusters fired by ANC and the spin-axis control.".into(),
        note: format!(
            "δe = −C_θ(s)·θ − C_n(s)·r (negative feedback on both), DANDE's share clipped to ±{} of the voltage room about e0; the thrusters' minimum on-time {} ms in quanta of {} ms, Isp {} s.",
            sim::system::DANDE_SHARE,
            1e3 * spec.thrusters.min_on_time_s,
            1e3 * spec.thrusters.quantum_s,
            spec.thrusters.isp_s
        ),
        svg: diagram.to_svg()?,
        data: vec![DataFile {
            name: "system-diagram.json".into(),
            contents: serde_json::to_string(&diagram)
                .map_err(ReportError::serialize("system diagram"))?,
        }],
    });

    let floor = d
        .closed_loop()
        .map_err(|e| ReportError::BadFigureData {
            figure: "system-modes".into(),
            problem: e.to_string(),
        })?
        .pole_noise_floor();
    let mut design = Section::new(
        3,
        "part-4-design",
        "The despin controller: sequential loop closure on root loci",
    );
    design.paragraph(format!(
        "Designed on the consistent 7-state model in the scenario's circular orbit. Step 1, the pitch loop on the open plant: a lead with its phase peak at the crossover ω_c = {} rad/s (ratio {}), z = {}, p = {} rad/s, K_θ = {} V/rad. With the pitch loop alone the nutation pair sits at {} 1/s. Step 2, the DANDE loop on that plant: a band-pass at its nutation frequency ω_n = {} rad/s (ζ_f = {}, zero DC gain, so DANDE does not fight the orbit-rate motion), its gain K_n = {} V/rad the smallest on the locus at which nutation decays at {} 1/s{}. Nutation decay {} 1/s (2 % time {} s); slowest motor-reachable decay {} 1/s; the modes the motor cannot reach (the direction of H, the axial momentum) have Re λ ≤ {} 1/s and are the thrusters' job.",
        d.spec.pitch_crossover_rad_s,
        d.spec.pitch_lead_ratio,
        num(d.pitch_zero_rad_s),
        num(d.pitch_pole_rad_s),
        num(d.pitch_gain_v_per_rad),
        d.pitch_only_poles
            .iter()
            .filter(|p| p.im > 0.3 * d.nutation_rad_s)
            .map(|p| complex(*p))
            .collect::<Vec<_>>()
            .join(", "),
        num(d.nutation_rad_s),
        d.spec.dande_filter_damping,
        num(d.dande_gain),
        d.spec.nutation_decay_target_per_s,
        if d.nutation_target_reached { "" } else { " (beyond the locus: its best gain)" },
        num(d.nutation_decay_per_s),
        num(d.nutation_settling_2pct_s),
        num(d.slowest_reachable_decay_per_s),
        re_text(d.unreachable_max_re_per_s, floor)
    ));
    for f in locus_figures(a, 2)? {
        design.figure(f);
    }
    for t in design_tables(d, floor) {
        design.table(t);
    }

    let mut flights = Section::new(3, "part-4-flights", "Flights in the three orbits");
    let orbits: Vec<String> = OrbitPreset::ALL
        .iter()
        .filter_map(|o| {
            let f = a.flight(*o, Fault::None)?;
            let orbit = o.orbit().ok()?;
            let r = &f.result;
            let h = r.perigee_altitude_km;
            Some(format!(
                "{o} (period {} s, e = {}, i = {}°, perigee altitude {} km{})",
                num(r.period_s),
                tick_label(orbit.eccentricity()),
                tick_label(orbit.inclination_rad().to_degrees()),
                num(h),
                if h < KARMAN_LINE_KM {
                    format!(", below the {KARMAN_LINE_KM} km Kármán line: inside the atmosphere, not a physical orbit")
                } else {
                    String::new()
                }
            ))
        })
        .collect();
    flights.paragraph(format!(
        "On the nonlinear model (quaternion platform–rotor equations, exact gravity gradient, Kepler orbit; RK4 at {} s), LVLH stability frame, from {}° of roll and pitch error and {}° of nutation, in three orbits: {}. The paper's is the one its Section 6 flies; e02 has the same eccentricity with a physical perigee; Molniya is the orbit the paper's motivation (coverage of southern latitudes) points to. Span flown here: {} of each orbit{}; the {}-orbit evaluation of the scenario's [system.evaluation] orbits is dualspin simulate --system --orbit O --fault F (docs/attitude-system.md §4), too long for a report.",
        spec.evaluation.step_s,
        spec.evaluation.initial_pointing_deg,
        spec.evaluation.initial_nutation_deg,
        orbits.join("; "),
        span_text(a.span),
        if matches!(a.span, Span::Seconds(s) if s == audit::system::QUICK_SPAN_S) {
            " (quick report)"
        } else {
            ""
        },
        spec.evaluation.orbits
    ));
    for f in pointing_figures(a, 4)? {
        flights.figure(f);
    }
    flights.figure(nutation_figure(a, "Figure S7".into())?);
    flights.figure(voltage_figure(
        a,
        "Figure S8".into(),
        spec.motor_voltage_limit_v,
    )?);
    flights.table(budget_table(sc, a));
    let mut faults: Vec<String> = Vec::new();
    for orbit in OrbitPreset::ALL {
        if let Some(f) = a.flight(orbit, Fault::DandeFails) {
            let r = &f.result;
            faults.push(format!(
                "{orbit}: nutation after the transient at most {}°, N–S {}°, E–W {}° ({})",
                num(r.nutation.after_transient_max_deg),
                num(r.pointing.ns_after_transient_max_abs_deg),
                num(r.pointing.ew_after_transient_max_abs_deg),
                pulses_text(f)
            ));
        }
    }
    let stuck: Vec<String> = OrbitPreset::ALL
        .iter()
        .filter_map(|o| a.flight(*o, Fault::MotorStuck))
        .map(|f| match f.result.diverged_at_s {
            Some(t) => format!(
                "{}: E–W beyond {}° at {}",
                f.orbit,
                sim::system::DIVERGED_DEG,
                duration(t)
            ),
            None => format!(
                "{}: E–W {}° by the end of the span, not yet diverged",
                f.orbit,
                num(f.result.pointing.ew_after_transient_max_abs_deg)
            ),
        })
        .collect();
    flights.paragraph(format!(
        "The DANDE failure: {}. With DANDE failed from the start and no manoeuvre running, ANC's pulses alone bring the nutation to {}° (Figure S7). A stuck motor: the platform no longer follows the orbit's frame rate, which the thrusters cannot replace; {}.",
        faults.join("; "),
        num(a.anc.result.nutation.after_transient_max_deg),
        stuck.join(", ")
    ));

    let mut cmp = Section::new(3, "part-4-paper", "The paper's three loops and the system");
    cmp.paragraph("What each design achieves: the paper's loops as printed (Part 2), their compensators on the consistent model and re-tuned (Part 3), and the attitude stability system designed and flown here.");
    cmp.table(comparison_table(published, &summary.corrected, a));
    Ok(vec![s, design, flights, cmp])
}
