//! Changing one loop's design in a scenario, as a validated value and as TOML text.
//!
//! [`with_loop_design`] rewrites the `[loops.<name>]` table of a scenario file's text with a new
//! gain, zeros, poles and feedback sign and returns the whole file as TOML (the values of every
//! other field kept exactly; comments are not kept, since the text is re-serialised). Complex
//! roots are written once as `[re, im]` with `im > 0` for the pair `re ± j·im`, the form the
//! reader accepts ([`crate::reader::Section::opt_root_list`]). The result is read back and
//! validated before it is returned.

use crate::{LoopId, ModelId, Scenario, ScenarioError};
use design::Compensator;
use lti::FeedbackSign;
use toml::Value;

impl Scenario {
    /// This scenario with loop `id`'s compensator and sign replaced (its model and sensed
    /// state kept).
    pub fn with_loop_design(
        &self,
        id: LoopId,
        compensator: Compensator,
        feedback: FeedbackSign,
    ) -> Scenario {
        let mut s = self.clone();
        let spec = s.loops.of_mut(id);
        spec.compensator = compensator;
        spec.feedback = feedback;
        s
    }
}

/// The scenario text `text` with loop `id` set to `compensator` and `feedback` (and, if given,
/// its plant `model`), as TOML (module docs). Errors if `text` is not a valid scenario or the
/// result is not.
pub fn with_loop_design(
    text: &str,
    id: LoopId,
    model: Option<ModelId>,
    compensator: &Compensator,
    feedback: FeedbackSign,
) -> Result<String, ScenarioError> {
    Scenario::from_toml(text)?;
    let mut table = crate::reader::parse_table(text)?;
    let loops = table
        .entry("loops")
        .or_insert_with(|| Value::Table(toml::Table::new()));
    let Value::Table(loops) = loops else {
        return Err(ScenarioError::WrongType {
            field: "loops".into(),
            expected: "a table",
            found: crate::reader::describe(loops),
        });
    };
    let entry = loops
        .entry(id.name())
        .or_insert_with(|| Value::Table(toml::Table::new()));
    let Value::Table(lp) = entry else {
        return Err(ScenarioError::WrongType {
            field: format!("loops.{}", id.name()),
            expected: "a table",
            found: crate::reader::describe(entry),
        });
    };
    if let Some(m) = model {
        lp.insert("model".into(), Value::String(m.name().into()));
    }
    lp.insert("gain".into(), Value::Float(compensator.gain()));
    lp.insert("zeros".into(), roots(compensator.zeros()));
    lp.insert("poles".into(), roots(compensator.poles()));
    lp.insert("feedback".into(), Value::String(feedback.name().into()));
    let out = toml::to_string(&table).map_err(|e| ScenarioError::Model {
        field: format!("loops.{}", id.name()),
        reason: e.to_string(),
    })?;
    Scenario::from_toml(&out)?;
    Ok(out)
}

/// Real roots as numbers, each conjugate pair once as `[re, im]` (`im > 0`).
fn roots(set: &[lti::Complex64]) -> Value {
    Value::Array(
        set.iter()
            .filter(|r| r.im >= 0.0)
            .map(|r| {
                if r.im == 0.0 {
                    Value::Float(r.re)
                } else {
                    Value::Array(vec![Value::Float(r.re), Value::Float(r.im)])
                }
            })
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::DEFAULT_TOML;
    use lti::Complex64;

    #[test]
    fn a_new_design_round_trips_through_the_text() {
        let c = Compensator::new(
            -2.0e4,
            vec![Complex64::new(-0.3, 0.4), Complex64::new(-0.3, -0.4)],
            vec![Complex64::new(-1.0, 0.0), Complex64::new(-2.0, 0.0)],
        )
        .unwrap();
        let text = with_loop_design(
            DEFAULT_TOML,
            LoopId::Longitudinal,
            None,
            &c,
            FeedbackSign::Positive,
        )
        .unwrap();
        let back = Scenario::from_toml(&text).unwrap();
        let want = Scenario::paper_default().with_loop_design(
            LoopId::Longitudinal,
            c.clone(),
            FeedbackSign::Positive,
        );
        assert_eq!(back, want);
        assert_ne!(back, Scenario::paper_default());
        // With a model, the loop's plant changes too and nothing else.
        let text = with_loop_design(
            DEFAULT_TOML,
            LoopId::Longitudinal,
            Some(ModelId::Physical),
            &c,
            FeedbackSign::Positive,
        )
        .unwrap();
        let back = Scenario::from_toml(&text).unwrap();
        let mut want = want;
        want.loops.longitudinal.model = ModelId::Physical;
        assert_eq!(back, want);
    }

    #[test]
    fn malformed_pairs_are_named() {
        let bad = DEFAULT_TOML.replace("zeros = [-0.498]", "zeros = [[-0.498, -1.0]]");
        let e = Scenario::from_toml(&bad).unwrap_err().to_string();
        assert!(e.contains("loops.longitudinal.zeros[0]"), "{e}");
    }
}
