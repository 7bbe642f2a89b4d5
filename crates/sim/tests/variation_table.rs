//! The tabulated time-varying quantities and the "compiled" closed-loop right-hand side against
//! the model evaluated at the exact Kepler rates (`Orbit::rates_at`, no table).

use model::timevarying::{
    PaperTimeVarying, PhysicalTimeVarying, ReferenceFrame, TimeVaryingModel, Variation,
};
use orbit::Orbit;
use scenario::ReferenceInput;
use scenario::Scenario;
use sim::closed_loop::orbit_table::DEFAULT_NODES;
use sim::closed_loop::varying::{VariationTable, VaryingClosedLoop};
use sim::closed_loop::{AttitudeModel, ClosedLoop};
use sim::integrate::OdeSystem;

fn loops(orbit: &Orbit) -> Vec<ClosedLoop> {
    let s = Scenario::paper_default();
    let mut out = Vec::new();
    for name in ["longitudinal", "lateral", "directional"] {
        let spec = s.loops.get(name).expect("paper loop");
        let paper = PaperTimeVarying::new(
            &s.spacecraft.paper_elements,
            orbit.mean_motion_rad_s(),
            orbit.mu_km3_s2(),
        )
        .expect("valid");
        let mut models = vec![AttitudeModel::Paper(paper)];
        for frame in [ReferenceFrame::Lvlh, ReferenceFrame::Equatorial] {
            let m = PhysicalTimeVarying::new(&s.spacecraft.physical, frame).expect("valid");
            models.push(AttitudeModel::Physical(m));
        }
        for m in models {
            let cl = ClosedLoop::new(
                name,
                m,
                spec.sensed,
                spec.compensator.clone(),
                spec.feedback,
            )
            .expect("closes");
            out.push(cl);
        }
    }
    out
}

/// Irregular times over three periods, off the nodes.
fn times() -> impl Iterator<Item = f64> {
    (0..2000).map(|k| k as f64 * 10.839_197_3)
}

#[test]
fn tabulated_quantities_match_the_model_at_exact_rates() {
    for (e, i_deg, tol) in [(0.2, 30.0, 1e-12), (0.5, 60.0, 1e-11)] {
        let orbit = Orbit::paper(e, f64::to_radians(i_deg)).unwrap();
        for cl in loops(&orbit) {
            let model = cl.model();
            let table = VariationTable::new(model, &orbit, DEFAULT_NODES);
            if matches!(model, AttitudeModel::Paper(_)) {
                // Eq. 6 time-varying form: A14, A25, A35 ∝ w2/n0² − 1 and ±δn, δn input: two
                // independent functions of time.
                assert_eq!(table.tabulated_fields(), 2);
            }
            let m = model.varying_entries().len();
            let (mut a, mut b) = (Variation::default(), Variation::default());
            // Scale per field: its largest magnitude over the samples (an entry that varies
            // with w2 has scale |A14|·w2/n0², δn has n0·e, ...).
            let mut worst = 0.0f64;
            let mut scale = vec![1e-300f64; m + 1];
            let mut diff = vec![0.0f64; m + 1];
            for t in times() {
                table.eval(t, &mut a);
                model.eval(&orbit.rates_at(t), &mut b);
                for k in 0..m {
                    scale[k] = scale[k].max(b.delta_a[k].abs());
                    diff[k] = diff[k].max((a.delta_a[k] - b.delta_a[k]).abs());
                }
                scale[m] = scale[m].max(b.delta_n_rad_s.abs());
                diff[m] = diff[m].max((a.delta_n_rad_s - b.delta_n_rad_s).abs());
                for (x, y) in a.bias.iter().zip(&b.bias) {
                    worst = worst.max((x - y).abs() / y.abs().max(1e-300));
                }
            }
            for (d, s) in diff.iter().zip(&scale) {
                worst = worst.max(d / s);
            }
            // Interpolation error of the degree-7 table (orbit_table module docs), relative
            // to each field's scale; measured at 2048 nodes: < 1e-14 at e = 0.2, 1.8e-12 at
            // e = 0.5 (the equatorial model; 7.5e-11 at 1024 nodes).
            assert!(
                worst < tol,
                "{} {} e {e}: {worst:e}",
                cl.name(),
                model.model_id()
            );
        }
    }
}

#[test]
fn compiled_right_hand_side_is_the_closed_loop_equation() {
    let orbit = Orbit::paper(0.2, 30f64.to_radians()).unwrap();
    let input = ReferenceInput::Step { amplitude_v: 0.7 };
    for cl in loops(&orbit) {
        let n = cl.n_states();
        let np = cl.n_plant_states();
        let mut sys = VaryingClosedLoop::new(&cl, orbit, &input);
        sys.start_segment(0.0);
        let a0 = cl.nominal().a().clone();
        let b = cl.nominal().b().clone();
        let entries = cl.model().varying_entries().to_vec();
        let z: Vec<f64> = (0..n).map(|i| 1e-3 * (i as f64 + 1.0).sin()).collect();
        let mut dz = vec![0.0; n];
        let mut var = Variation::default();
        for t in times().step_by(37) {
            sys.rhs(t, &z, &mut dz);
            // ż = (A_cl0 + P ΔA Pᵀ) z + b_ref u + b_δn δn + P bias, from the module docs.
            cl.model().eval(&orbit.rates_at(t), &mut var);
            let mut a = a0.clone();
            for (k, &(i, j)) in entries.iter().enumerate() {
                a[(i, j)] += var.delta_a[k];
            }
            let zv = nalgebra::DVector::from_column_slice(&z);
            let mut want = &a * &zv + b.column(0) * 0.7 + b.column(1) * var.delta_n_rad_s;
            for i in 0..np {
                want[i] += var.bias[i];
            }
            let scale = want.amax().max((&a0 * &zv).amax());
            for i in 0..n {
                // Table interpolation (< 1e-12 of each field) and summation order: 1e-11.
                assert!(
                    (dz[i] - want[i]).abs() <= 1e-11 * scale,
                    "{} {} t {t} row {i}: {} vs {}",
                    cl.name(),
                    cl.model().model_id(),
                    dz[i],
                    want[i]
                );
            }
        }
    }
}
