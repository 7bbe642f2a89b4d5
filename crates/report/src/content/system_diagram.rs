//! Part 4's block diagram: the attitude stability system (docs/attitude-system.md) as flown
//! by `sim::system`:
//!
//! ```text
//! δe = −C_θ(s)·θ − C_n(s)·r,   |e0 + δe| ≤ V_max        (despin motor: pitch loop and DANDE)
//! thruster pulses: ANC against h_n (DANDE off), precession of H (spin-axis control)
//! ```
//!
//! Laid out in [`super::diagrams`]' column units (one em of 7.5 pt text is 0.5 units at column
//! width) and sized by its `block` (text-fitted blocks), so the diagram prints at the same
//! sizes as the paper's diagrams and passes [`crate::figures::BlockDiagram::check_fit`]. Every
//! number in it is the design's or the scenario's.

use super::diagrams::{WIDTH, block, edge, node};
use super::fmt::num;
use crate::ReportError;
use crate::figures::ticks::tick_label;
use crate::figures::{BlockDiagram, NodeKind};
use design::system::DespinDesign;
use scenario::SystemSpec;

fn lines(v: &[String]) -> Vec<String> {
    v.to_vec()
}

/// The diagram of the system with design `d` and settings `spec`.
pub fn system_diagram(d: &DespinDesign, spec: &SystemSpec) -> Result<BlockDiagram, ReportError> {
    let th = &spec.thrusters;
    let pitch = block(
        "pitch",
        lines(&[
            "Pitch lead C_θ(s)".into(),
            format!("K_θ = {} V/rad", tick_label(d.pitch_gain_v_per_rad)),
            format!(
                "z = {}, p = {} rad/s",
                tick_label(d.pitch_zero_rad_s),
                tick_label(d.pitch_pole_rad_s)
            ),
        ]),
        [4.3, 1.8],
    );
    let dande = block(
        "dande",
        lines(&[
            "DANDE band-pass C_n(s)".into(),
            format!("K_n = {} V/rad", num(d.dande_gain)),
            format!("at ω_n = {} rad/s", num(d.nutation_rad_s)),
        ]),
        [12.5, 1.8],
    );
    let drive = block(
        "drive",
        lines(&[
            "Motor drive".into(),
            format!("|e0 + δe| ≤ {} V", tick_label(spec.motor_voltage_limit_v)),
        ]),
        [8.4, 6.0],
    );
    let sat = block(
        "sat",
        lines(&[
            "Satellite".into(),
            "platform + rotor,".into(),
            "despin motor,".into(),
            "gravity gradient,".into(),
            "Kepler orbit".into(),
        ]),
        [11.8, 9.0],
    );
    let thr = block(
        "thr",
        lines(&[
            format!("Thrusters: 2 × {} N", tick_label(th.thrust_n)),
            format!("on the rotor, ≥ {} ms", tick_label(1e3 * th.min_on_time_s)),
        ]),
        [4.6, 9.0],
    );
    let sens = block(
        "sens",
        lines(&[
            "Sensors".into(),
            "Earth sensor: θ, φ".into(),
            "nutation sensor: r".into(),
            "attitude: H".into(),
        ]),
        [11.8, 13.4],
    );
    let logic = block(
        "logic",
        lines(&[
            "Thruster logic".into(),
            "ANC (DANDE off): pulse".into(),
            format!("against nutation > {}°", tick_label(spec.anc.threshold_deg)),
            "spin axis: precess H when".into(),
            format!("N–S leaves {}°", tick_label(spec.spin_axis.deadband_deg)),
        ]),
        [4.6, 16.2],
    );
    let height = logic.centre[1] + 0.5 * logic.size[1] + 0.4;
    let (left, right) = (0.35, WIDTH - 0.35);
    let d = BlockDiagram {
        title: "The attitude stability system".into(),
        size: [WIDTH, height],
        nodes: vec![
            pitch,
            dande,
            node("sum", NodeKind::Sum, &[], [8.4, 3.7], [0.0, 0.0]),
            drive,
            sat,
            thr,
            sens,
            logic,
        ],
        edges: vec![
            edge("pitch", "sum", &[[4.3, 3.7]], "", "−"),
            edge("dande", "sum", &[[12.5, 3.7]], "", "−"),
            edge("sum", "drive", &[], "δe", ""),
            edge("drive", "sat", &[[11.8, 6.0]], "", ""),
            edge("thr", "sat", &[], "", ""),
            edge("sat", "sens", &[], "x", ""),
            edge(
                "sens",
                "pitch",
                &[[7.0, 13.4], [left, 13.4], [left, 1.8]],
                "θ",
                "",
            ),
            edge("sens", "dande", &[[right, 13.4], [right, 1.8]], "r", ""),
            edge("sens", "logic", &[[11.8, 16.2]], "h_n, H", ""),
            edge("logic", "thr", &[], "", ""),
        ],
    };
    d.check_fit()
        .map_err(|problem| ReportError::BadFigureData {
            figure: d.title.clone(),
            problem,
        })?;
    Ok(d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use design::system::design_despin;
    use scenario::{ModelId, Scenario};

    /// Blocks of the diagram do not overlap one another (their rectangles are disjoint), so no
    /// text is drawn over another block.
    #[test]
    fn blocks_do_not_overlap_and_the_text_fits() {
        let sc = Scenario::paper_default();
        let plant = sc.plant(ModelId::Physical).unwrap();
        let d = design_despin(&plant, &sc.system.despin, &sc.system.requirements).unwrap();
        let g = system_diagram(&d, &sc.system).unwrap();
        let blocks: Vec<_> = g
            .nodes
            .iter()
            .filter(|n| n.kind == NodeKind::Block)
            .collect();
        for (i, a) in blocks.iter().enumerate() {
            for b in &blocks[i + 1..] {
                let apart_x = (a.centre[0] - b.centre[0]).abs() >= 0.5 * (a.size[0] + b.size[0]);
                let apart_y = (a.centre[1] - b.centre[1]).abs() >= 0.5 * (a.size[1] + b.size[1]);
                assert!(apart_x || apart_y, "{} overlaps {}", a.id, b.id);
            }
            let (x0, x1) = (a.centre[0] - 0.5 * a.size[0], a.centre[0] + 0.5 * a.size[0]);
            assert!(
                x0 > 0.35 && x1 < WIDTH - 0.35,
                "{} crosses a side line",
                a.id
            );
        }
        assert!(g.to_svg().unwrap().contains("DANDE band-pass"));
    }
}
