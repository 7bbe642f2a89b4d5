//! Serialising complex numbers as `[re, im]`, the JSON convention of every dualspin output.

use crate::Complex64;
use serde::Serializer;
use serde::ser::SerializeSeq;

/// Serialises a list of complex numbers as `[[re, im], ...]`.
pub fn list<S: Serializer>(values: &[Complex64], s: S) -> Result<S::Ok, S::Error> {
    let mut seq = s.serialize_seq(Some(values.len()))?;
    for v in values {
        seq.serialize_element(&[v.re, v.im])?;
    }
    seq.end()
}

/// Serialises one complex number as `[re, im]`.
pub fn one<S: Serializer>(value: &Complex64, s: S) -> Result<S::Ok, S::Error> {
    serde::Serialize::serialize(&[value.re, value.im], s)
}
