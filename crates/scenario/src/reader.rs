//! A path-tracking reader over a parsed TOML table.
//!
//! The scenario is parsed in two steps (ripgrep's low-/high-level arguments): TOML text →
//! [`toml::Table`], then each section is read through a [`Section`] that knows its dotted path,
//! so every error names the exact field (`loops.lateral.poles[1]`). A section also records which
//! keys were read; [`Section::finish`] rejects any key left over, listing the valid ones, so a
//! misspelt key never silently falls back to a default.

use crate::ScenarioError;
use std::cell::RefCell;
use toml::{Table, Value};

/// One TOML table together with its dotted path and the keys read so far.
pub struct Section<'a> {
    path: String,
    table: &'a Table,
    read: RefCell<Vec<&'static str>>,
}

/// Describes a TOML value the way a user wrote it, for "found ..." messages.
pub fn describe(value: &Value) -> String {
    match value {
        Value::String(s) => format!("\"{s}\""),
        Value::Integer(i) => i.to_string(),
        Value::Float(f) => f.to_string(),
        Value::Boolean(b) => b.to_string(),
        Value::Datetime(d) => d.to_string(),
        Value::Array(_) => "an array".to_string(),
        Value::Table(_) => "a table".to_string(),
    }
}

fn as_f64(value: &Value) -> Option<f64> {
    match value {
        Value::Float(f) => Some(*f),
        // TOML integers are accepted where a number is expected (`gain = 300000`).
        Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

impl<'a> Section<'a> {
    /// The root section of a document.
    pub fn root(table: &'a Table) -> Self {
        Self::at(String::new(), table)
    }

    fn at(path: String, table: &'a Table) -> Self {
        Self {
            path,
            table,
            read: RefCell::new(Vec::new()),
        }
    }

    /// Dotted path of `key` in this section.
    pub fn field(&self, key: &str) -> String {
        if self.path.is_empty() {
            key.to_string()
        } else {
            format!("{}.{key}", self.path)
        }
    }

    /// The dotted path of this section itself.
    pub fn path(&self) -> &str {
        &self.path
    }

    fn get(&self, key: &'static str) -> Option<&'a Value> {
        self.read.borrow_mut().push(key);
        self.table.get(key)
    }

    /// Whether `key` is present (does not count as reading it).
    pub fn has(&self, key: &str) -> bool {
        self.table.contains_key(key)
    }

    /// An optional number.
    pub fn opt_f64(&self, key: &'static str) -> Result<Option<f64>, ScenarioError> {
        match self.get(key) {
            None => Ok(None),
            Some(v) => match as_f64(v) {
                Some(x) if x.is_finite() => Ok(Some(x)),
                Some(x) => Err(ScenarioError::OutOfRange {
                    field: self.field(key),
                    expected: "a finite number".into(),
                    found: x.to_string(),
                }),
                None => Err(self.wrong_type(key, "a number", v)),
            },
        }
    }

    /// A required number.
    pub fn f64(&self, key: &'static str) -> Result<f64, ScenarioError> {
        self.opt_f64(key)?
            .ok_or_else(|| self.missing(key, "a number"))
    }

    /// A number with a default used when the key is absent.
    pub fn f64_or(&self, key: &'static str, default: f64) -> Result<f64, ScenarioError> {
        Ok(self.opt_f64(key)?.unwrap_or(default))
    }

    /// A required number that must be strictly positive.
    pub fn positive_f64(&self, key: &'static str) -> Result<f64, ScenarioError> {
        let x = self.f64(key)?;
        self.check(key, x, x > 0.0, "a number > 0")
    }

    /// Returns `x` if `ok`, otherwise an out-of-range error for `key`.
    pub fn check(&self, key: &str, x: f64, ok: bool, expected: &str) -> Result<f64, ScenarioError> {
        if ok {
            Ok(x)
        } else {
            Err(ScenarioError::OutOfRange {
                field: self.field(key),
                expected: expected.to_string(),
                found: x.to_string(),
            })
        }
    }

    /// An optional array of numbers; an element of the wrong type is named by its index.
    pub fn opt_f64_list(&self, key: &'static str) -> Result<Option<Vec<f64>>, ScenarioError> {
        let Some(v) = self.get(key) else {
            return Ok(None);
        };
        let Value::Array(items) = v else {
            return Err(self.wrong_type(key, "an array of numbers", v));
        };
        items
            .iter()
            .enumerate()
            .map(|(i, item)| match as_f64(item) {
                Some(x) if x.is_finite() => Ok(x),
                _ => Err(ScenarioError::WrongType {
                    field: format!("{}[{i}]", self.field(key)),
                    expected: "a finite number",
                    found: describe(item),
                }),
            })
            .collect::<Result<Vec<_>, _>>()
            .map(Some)
    }

    /// An optional array of compensator roots: each element a real number, or `[re, im]` with
    /// `im > 0` standing for the conjugate pair `re ± j·im` (both are returned, `+` first).
    pub fn opt_root_list(
        &self,
        key: &'static str,
    ) -> Result<Option<Vec<lti::Complex64>>, ScenarioError> {
        let Some(v) = self.get(key) else {
            return Ok(None);
        };
        let Value::Array(items) = v else {
            return Err(self.wrong_type(key, "an array of numbers and [re, im] pairs", v));
        };
        let mut out = Vec::with_capacity(items.len());
        for (i, item) in items.iter().enumerate() {
            let bad = || ScenarioError::WrongType {
                field: format!("{}[{i}]", self.field(key)),
                expected: if matches!(item, Value::Array(_)) {
                    "[re, im]: two finite numbers with im > 0, for the pair re ± j im"
                } else {
                    "a finite number"
                },
                found: describe(item),
            };
            match item {
                Value::Array(pair) => {
                    let [re, im] = pair.as_slice() else {
                        return Err(bad());
                    };
                    match (as_f64(re), as_f64(im)) {
                        (Some(re), Some(im)) if re.is_finite() && im.is_finite() && im > 0.0 => {
                            out.push(lti::Complex64::new(re, im));
                            out.push(lti::Complex64::new(re, -im));
                        }
                        _ => return Err(bad()),
                    }
                }
                other => match as_f64(other) {
                    Some(x) if x.is_finite() => out.push(lti::Complex64::new(x, 0.0)),
                    _ => return Err(bad()),
                },
            }
        }
        Ok(Some(out))
    }

    /// An array of numbers, empty when absent.
    pub fn f64_list_or_empty(&self, key: &'static str) -> Result<Vec<f64>, ScenarioError> {
        Ok(self.opt_f64_list(key)?.unwrap_or_default())
    }

    /// A required matrix: an array of equally long arrays of numbers.
    pub fn matrix(&self, key: &'static str) -> Result<Vec<Vec<f64>>, ScenarioError> {
        let v = self
            .get(key)
            .ok_or_else(|| self.missing(key, "a matrix (array of rows)"))?;
        let Value::Array(rows) = v else {
            return Err(self.wrong_type(key, "a matrix (array of rows)", v));
        };
        let mut out = Vec::with_capacity(rows.len());
        for (i, row) in rows.iter().enumerate() {
            let field = format!("{}[{i}]", self.field(key));
            let Value::Array(items) = row else {
                return Err(ScenarioError::WrongType {
                    field,
                    expected: "a row (array of numbers)",
                    found: describe(row),
                });
            };
            let mut r = Vec::with_capacity(items.len());
            for (j, item) in items.iter().enumerate() {
                match as_f64(item) {
                    Some(x) if x.is_finite() => r.push(x),
                    _ => {
                        return Err(ScenarioError::WrongType {
                            field: format!("{field}[{j}]"),
                            expected: "a finite number",
                            found: describe(item),
                        });
                    }
                }
            }
            if let Some(first) = out.first().map(|f: &Vec<f64>| f.len())
                && first != r.len()
            {
                return Err(ScenarioError::OutOfRange {
                    field,
                    expected: format!("a row of {first} numbers like row 0"),
                    found: format!("{} numbers", r.len()),
                });
            }
            out.push(r);
        }
        Ok(out)
    }

    /// An optional string.
    pub fn opt_str(&self, key: &'static str) -> Result<Option<&'a str>, ScenarioError> {
        match self.get(key) {
            None => Ok(None),
            Some(Value::String(s)) => Ok(Some(s.as_str())),
            Some(v) => Err(self.wrong_type(key, "a string", v)),
        }
    }

    /// An optional choice among named values: parsed by `parse`, which returns `None` for an
    /// unknown value; the error lists `valid`.
    pub fn opt_choice<T>(
        &self,
        key: &'static str,
        valid: &[&str],
        parse: impl Fn(&str) -> Option<T>,
    ) -> Result<Option<T>, ScenarioError> {
        match self.opt_str(key)? {
            None => Ok(None),
            Some(s) => parse(s)
                .map(Some)
                .ok_or_else(|| ScenarioError::InvalidChoice {
                    field: self.field(key),
                    found: s.to_string(),
                    valid: valid.join(", "),
                }),
        }
    }

    /// An optional boolean.
    pub fn opt_bool(&self, key: &'static str) -> Result<Option<bool>, ScenarioError> {
        match self.get(key) {
            None => Ok(None),
            Some(Value::Boolean(b)) => Ok(Some(*b)),
            Some(v) => Err(self.wrong_type(key, "true or false", v)),
        }
    }

    /// An optional sub-table.
    pub fn opt_section(&self, key: &'static str) -> Result<Option<Section<'a>>, ScenarioError> {
        match self.get(key) {
            None => Ok(None),
            Some(Value::Table(t)) => Ok(Some(Section::at(self.field(key), t))),
            Some(v) => Err(self.wrong_type(key, "a table", v)),
        }
    }

    /// A required sub-table.
    pub fn section(&self, key: &'static str) -> Result<Section<'a>, ScenarioError> {
        self.opt_section(key)?
            .ok_or_else(|| self.missing(key, "a table"))
    }

    /// Rejects every key that was not read, naming the valid ones.
    pub fn finish(&self) -> Result<(), ScenarioError> {
        let read = self.read.borrow();
        if let Some(extra) = self.table.keys().find(|k| !read.contains(&k.as_str())) {
            let mut valid: Vec<&str> = read.clone();
            valid.sort_unstable();
            valid.dedup();
            return Err(ScenarioError::UnknownField {
                field: self.field(extra),
                valid: valid.join(", "),
            });
        }
        Ok(())
    }

    fn wrong_type(&self, key: &str, expected: &'static str, v: &Value) -> ScenarioError {
        ScenarioError::WrongType {
            field: self.field(key),
            expected,
            found: describe(v),
        }
    }

    fn missing(&self, key: &str, expected: &'static str) -> ScenarioError {
        ScenarioError::Missing {
            field: self.field(key),
            expected,
        }
    }
}

/// Parses TOML text into a table, mapping syntax errors to [`ScenarioError::Syntax`].
pub fn parse_table(text: &str) -> Result<Table, ScenarioError> {
    text.parse::<Table>().map_err(|e| ScenarioError::Syntax {
        message: e.to_string().trim_end().to_string(),
    })
}
