//! The figures of the `simulate --svg` and `sweep --svg` commands: one run's attitude angles
//! against time, and a sweep's map of the pointing budget over e × i.
//!
//! A diverging run's angles span many decades, so its figure draws `log10 |angle|` (the y
//! label says so) instead of the angle: growth reads as a straight line, and the early
//! transient stays visible beside the late divergence.

use crate::figures::{Cell, GridMapFigure, Series, TimeSeriesPlot, YScale};

/// Names of the three angles, in the order of `angles_deg`.
pub const ANGLE_NAMES: [&str; 3] = ["φ (roll)", "θ (pitch)", "ψ (yaw)"];

/// The run's φ, θ, ψ (deg) against `t_s`; `log10 |angle|` when `diverged`.
pub fn run_angles_plot(
    title: &str,
    t_s: &[f64],
    angles_deg: &[Vec<f64>],
    diverged: bool,
) -> TimeSeriesPlot {
    let series = angles_deg
        .iter()
        .zip(ANGLE_NAMES)
        .map(|(y, name)| {
            let (x, y): (Vec<f64>, Vec<f64>) = if diverged {
                t_s.iter()
                    .zip(y)
                    .map(|(&t, &v)| (t, v.abs().log10()))
                    .filter(|(_, v)| v.is_finite())
                    .unzip()
            } else {
                t_s.iter()
                    .zip(y)
                    .filter(|(_, v)| v.is_finite())
                    .map(|(&t, &v)| (t, v))
                    .unzip()
            };
            Series {
                name: name.to_string(),
                x,
                y,
            }
        })
        .collect();
    TimeSeriesPlot {
        title: title.to_string(),
        x_label: "t (s)".into(),
        y_label: if diverged {
            "log10 |angle / deg| (the run diverges)".into()
        } else {
            "angle (deg)".into()
        },
        series,
        window: None,
        // The divergence is already on log10 |angle| (the label says so).
        y_scale: YScale::Linear,
        y_marks: Vec::new(),
    }
}

/// One case of a sweep: its orbit and whether it stayed within the pointing budget after the
/// transient (`None`: the case failed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BudgetCase {
    /// Eccentricity.
    pub e: f64,
    /// Inclination, deg.
    pub i_deg: f64,
    /// Within the budget after the transient.
    pub within_budget: Option<bool>,
}

/// The map of within / outside the pointing budget over e × i.
pub fn budget_map(title: &str, cases: &[BudgetCase]) -> GridMapFigure {
    GridMapFigure {
        title: title.to_string(),
        x_label: "e".into(),
        y_label: "i (deg)".into(),
        categories: vec![
            "within the budget after the transient".into(),
            "outside the budget".into(),
            "run failed".into(),
        ],
        colours: vec![[0, 158, 115], [213, 94, 0], [150, 150, 150]],
        cells: cases
            .iter()
            .map(|c| Cell {
                x: c.e,
                y: c.i_deg,
                category: match c.within_budget {
                    Some(true) => 0,
                    Some(false) => 1,
                    None => 2,
                },
            })
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_diverging_run_is_drawn_on_a_log_axis() {
        let t = vec![0.0, 1.0, 2.0];
        let a = vec![vec![0.0, 10.0, -1000.0], vec![1.0; 3], vec![1.0; 3]];
        let lin = run_angles_plot("r", &t, &a, false);
        assert_eq!(lin.series[0].y, vec![0.0, 10.0, -1000.0]);
        let log = run_angles_plot("r", &t, &a, true);
        // log10 |0| is -inf: left out; |10| -> 1, |-1000| -> 3.
        assert_eq!(log.series[0].x, vec![1.0, 2.0]);
        assert_eq!(log.series[0].y, vec![1.0, 3.0]);
        assert!(log.y_label.starts_with("log10"));
        assert!(log.to_svg().is_ok());
    }

    #[test]
    fn budget_cases_map_to_their_categories() {
        let m = budget_map(
            "m",
            &[
                BudgetCase {
                    e: 0.0,
                    i_deg: 0.0,
                    within_budget: Some(true),
                },
                BudgetCase {
                    e: 0.1,
                    i_deg: 0.0,
                    within_budget: Some(false),
                },
                BudgetCase {
                    e: 0.2,
                    i_deg: 0.0,
                    within_budget: None,
                },
            ],
        );
        let cats: Vec<usize> = m.cells.iter().map(|c| c.category).collect();
        assert_eq!(cats, vec![0, 1, 2]);
    }
}
