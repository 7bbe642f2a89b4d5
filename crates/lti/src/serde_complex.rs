//! Serialising complex numbers as `[re, im]`, the JSON convention of every dualspin output
//! (num-complex's own serde support is not enabled in the workspace).

use crate::Complex64;
use serde::Serializer;
use serde::ser::SerializeTuple;

/// `[re, im]` wrapper.
struct Pair<'a>(&'a Complex64);

impl serde::Serialize for Pair<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut t = s.serialize_tuple(2)?;
        t.serialize_element(&self.0.re)?;
        t.serialize_element(&self.0.im)?;
        t.end()
    }
}

/// Serialises one complex number as `[re, im]`.
pub fn one<S: Serializer>(value: &Complex64, s: S) -> Result<S::Ok, S::Error> {
    serde::Serialize::serialize(&Pair(value), s)
}

/// Serialises a list of complex numbers as `[[re, im], ...]`.
pub fn list<S: Serializer>(values: &[Complex64], s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(values.iter().map(Pair))
}

/// Serialises a list of lists of complex numbers as `[[[re, im], ...], ...]` (e.g. branches).
pub fn nested<S: Serializer>(values: &[Vec<Complex64>], s: S) -> Result<S::Ok, S::Error> {
    struct List<'a>(&'a [Complex64]);
    impl serde::Serialize for List<'_> {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            list(self.0, s)
        }
    }
    s.collect_seq(values.iter().map(|v| List(v)))
}
