//! Part 3's orbit check: the re-tuned loops flown in the paper's evaluation orbit (e = 0.2,
//! i = 30°, spin axis parallel to the pole: equatorially referenced stability axes) for ten
//! orbits (quick: one), on the consistent linear time-varying model (`sim::closed_loop`) and on
//! the nonlinear model (`sim::nonlinear`: quaternion attitude, rotor rate, full gravity
//! gradient of the Kepler orbit; DOP853 at rtol 1e-12, atol 1e-14), both from the linear
//! closed loop's equilibrium (which balances the roll torque bias), no reference input.
//!
//! The pointing errors are roll (N–S) and pitch (E–W) against the paper's 0.047° budget; yaw is
//! rotation about the boresight and not a pointing error (docs/physics.md §4.11).

use super::fmt::num;
use super::simulation::{POINTING_BUDGET_DEG, record_angles, scenario_orbit};
use super::tuned::TunedLoop;
use crate::ReportError;
use crate::document::{DataFile, Figure, Section, Table};
use crate::figures::{Series, TimeSeriesPlot};
use model::nonlinear::{EulerSequence, NonlinearModel, ReferenceFrame};
use model::states::{CONSISTENT_STATES, PHI, PSI, THETA};
use model::timevarying::PhysicalTimeVarying;
use orbit::Orbit;
use rayon::prelude::*;
use scenario::ReferenceInput;
use scenario::Scenario;
use sim::closed_loop::{AttitudeModel, ClosedLoop, InitialState, Integrator, RunConfig};
use sim::metrics::{AngleMetrics, Pointing};
use sim::nonlinear::report::run_nonlinear_report;
use sim::nonlinear::{NonlinearIntegrator, NonlinearRun, NonlinearSetup};

/// The evaluation orbit of the paper (Section 6).
const E: f64 = 0.2;
/// Inclination, deg.
const I_DEG: f64 = 30.0;

struct Flight {
    name: String,
    t_s: Vec<f64>,
    linear_deg: [Vec<f64>; 3],
    nonlinear_deg: [Vec<f64>; 3],
    linear: [AngleMetrics; 3],
    nonlinear: [AngleMetrics; 3],
    nonlinear_nutation_max_deg: f64,
    linear_method: String,
}

fn orbit(sc: &Scenario) -> Result<Orbit, ReportError> {
    scenario_orbit(sc, E, I_DEG, "evaluation orbit")
}

fn fly(sc: &Scenario, t: &TunedLoop, duration_s: f64, dt_s: f64) -> Result<Flight, ReportError> {
    let name = t.paper.name().to_string();
    let sim_err = |what: &str| {
        let what = format!("{name}: {what}");
        move |source| ReportError::Sim { what, source }
    };
    let orbit = orbit(sc)?;
    let params = &sc.spacecraft.physical;
    let model = AttitudeModel::Physical(
        PhysicalTimeVarying::new(params, ReferenceFrame::Equatorial)
            .map_err(ReportError::model("consistent time-varying model"))?,
    );
    let comp = t.tuned.evaluation.compensator.clone();
    let cl = ClosedLoop::new(
        &name,
        model,
        t.paper.sensed(),
        comp.clone(),
        t.paper.feedback(),
    )
    .map_err(sim_err("linear closed loop"))?;
    let cfg = RunConfig {
        duration_s,
        dt_s,
        input: ReferenceInput::None,
        integrator: Integrator::Auto,
        initial: InitialState::Equilibrium,
    };
    let rec = record_angles(&cl, &orbit, &cfg).map_err(sim_err("linear run"))?;
    let setup = NonlinearSetup {
        model: NonlinearModel::from_params(params)
            .map_err(ReportError::model("nonlinear model"))?,
        orbit,
        frame: ReferenceFrame::Equatorial,
        sequence: EulerSequence::Euler321,
    };
    let z0 = cl.equilibrium().unwrap_or_default();
    let mut x0 = model::consistent::ConsistentVector::zeros();
    for (k, v) in z0.iter().take(CONSISTENT_STATES).enumerate() {
        x0[k] = *v;
    }
    let xc0 = z0.get(CONSISTENT_STATES..).unwrap_or(&[]);
    let lp = t.paper.with_compensator(comp);
    let run = NonlinearRun {
        duration_s,
        integrator: NonlinearIntegrator::default(),
        output_step_s: dt_s,
    };
    let (nl, traj) = run_nonlinear_report(&setup, Some(&lp), &ReferenceInput::None, &x0, xc0, &run)
        .map_err(sim_err("nonlinear run"))?;
    let nonlinear_deg =
        [PHI, THETA, PSI].map(|i| traj.states.iter().map(|s| s[i].to_degrees()).collect());
    Ok(Flight {
        name,
        t_s: rec.t_s,
        linear_deg: rec.angles_deg,
        nonlinear_deg,
        linear: rec.metrics,
        nonlinear: [nl.angles.phi, nl.angles.theta, nl.angles.psi],
        nonlinear_nutation_max_deg: nl.nutation_angle_max_deg,
        linear_method: format!(
            "{}{}",
            rec.info.integrator.method,
            rec.info.integrator.rtol.map_or(String::new(), |r| format!(
                " rtol {r:e} atol {:e}",
                rec.info.integrator.atol.unwrap_or(0.0)
            ))
        ),
    })
}

fn after(m: &AngleMetrics) -> f64 {
    m.long_period_min_deg.abs().max(m.long_period_max_deg.abs())
}

/// Flies the tuned loops and appends the results to the corrected-design section.
pub fn orbit_blocks(
    sc: &Scenario,
    tuned: &[TunedLoop],
    quick: bool,
    s: &mut Section,
) -> Result<Vec<String>, ReportError> {
    let duration_s = if quick {
        sc.orbit.period_s
    } else {
        10.0 * sc.orbit.period_s
    };
    let dt_s = if quick { 5.0 } else { 2.0 };
    let flights: Vec<Flight> = tuned
        .par_iter()
        .map(|t| fly(sc, t, duration_s, dt_s))
        .collect::<Result<_, _>>()?;
    s.paragraph(format!(
        "The re-tuned loops flown for {} s in the paper's evaluation orbit (e = {E}, i = {I_DEG}°, spin axis parallel to the pole) with no reference input, on the consistent linear time-varying model and on the nonlinear model, both starting from the closed loop's equilibrium. Pointing errors: roll → N–S, pitch → E–W, budget {POINTING_BUDGET_DEG}°.",
        num(duration_s)
    ));
    let mut rows = Vec::new();
    for f in &flights {
        for (model, m) in [
            ("linear time-varying", &f.linear),
            ("nonlinear", &f.nonlinear),
        ] {
            let p = Pointing::from_metrics(&m[0], &m[1]);
            rows.push(vec![
                f.name.clone(),
                model.into(),
                num(m[0].max_abs_deg),
                num(after(&m[0])),
                num(m[1].max_abs_deg),
                num(after(&m[1])),
                num(m[2].max_abs_deg),
                if m.iter().any(|x| x.diverged) {
                    "yes"
                } else {
                    "no"
                }
                .into(),
                if p.within_budget_after_transient {
                    "within"
                } else {
                    "EXCEEDED"
                }
                .into(),
            ]);
        }
    }
    s.table(Table {
        id: "corrected-orbit".into(),
        caption: format!("Re-tuned loops in the e = {E}, i = {I_DEG}° orbit: attitude excursions (deg) and the pointing budget"),
        header: [
            "loop",
            "model",
            "max |φ| (N–S)",
            "|φ| after transient",
            "max |θ| (E–W)",
            "|θ| after transient",
            "max |ψ| (not pointing)",
            "diverged",
            "budget 0.047° after transient",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    });
    let within: Vec<&str> = flights
        .iter()
        .filter(|f| {
            !f.nonlinear.iter().any(|m| m.diverged)
                && Pointing::from_metrics(&f.nonlinear[0], &f.nonlinear[1])
                    .within_budget_after_transient
        })
        .map(|f| f.name.as_str())
        .collect();
    s.paragraph(format!(
        "On the nonlinear model {} of the {} re-tuned loops keep roll and pitch within the budget after the transient{}. Each loop senses one state through the single actuator δe: the modes it cannot see or reach (the pitch angle driven by the orbital drift δn for the p- and r-loops, the undamped orbital roll–yaw mode for the θ-loop) are left to the orbit. A design that holds the whole attitude needs the three measurements combined into one δe — and the paper's three loops combined are unstable (Part 2) — so the corrected design here is per loop, like the paper's, and this table says where that is not enough.",
        within.len(),
        flights.len(),
        if within.is_empty() {
            String::new()
        } else {
            format!(" ({})", within.join(", "))
        }
    ));
    for (n, f) in flights.iter().enumerate() {
        let mut series = Vec::new();
        for (j, sym) in ["φ_S", "θ_S"].iter().enumerate() {
            series.push(Series {
                name: format!("{sym} linear"),
                x: f.t_s.clone(),
                y: f.linear_deg[j].clone(),
            });
            let len = f.nonlinear_deg[j].len().min(f.t_s.len());
            series.push(Series {
                name: format!("{sym} nonlinear"),
                x: f.t_s[..len].to_vec(),
                y: f.nonlinear_deg[j][..len].to_vec(),
            });
        }
        let plot = TimeSeriesPlot {
            title: format!(
                "Tuned {} loop, e = {E}, i = {I_DEG}°: roll and pitch",
                f.name
            ),
            x_label: "t (s)".into(),
            y_label: "angle (deg)".into(),
            series,
            window: None,
        };
        let id = format!("corrected-orbit-{}", f.name);
        s.figure(Figure {
            id: id.clone(),
            label: format!("Figure C{}", n + 2),
            caption: format!(
                "The re-tuned {} loop in the paper's evaluation orbit: roll (N–S) and pitch (E–W) on the linear time-varying and the nonlinear model.",
                f.name
            ),
            note: format!(
                "Largest nutation angle of the nonlinear run {} deg. Linear vs nonlinear largest |φ| {} / {} deg, largest |θ| {} / {} deg.",
                num(f.nonlinear_nutation_max_deg),
                num(f.linear[0].max_abs_deg),
                num(f.nonlinear[0].max_abs_deg),
                num(f.linear[1].max_abs_deg),
                num(f.nonlinear[1].max_abs_deg)
            ),
            svg: plot.to_svg()?,
            data: vec![DataFile { name: format!("{id}.csv"), contents: plot.to_csv() }],
        });
    }
    let mut methods: Vec<String> = flights.iter().map(|f| f.linear_method.clone()).collect();
    methods.sort();
    methods.dedup();
    Ok(vec![format!(
        "corrected-design orbit runs: linear time-varying {}, nonlinear DOP853 rtol 1e-12 atol 1e-14 (sim::nonlinear default); {} s at {} s output",
        methods.join(", "),
        num(duration_s),
        dt_s
    )])
}
