//! Serialisation of complex numbers as `[re, im]` (num-complex's own serde support is not
//! enabled in the workspace).

use num_complex::Complex64;
use serde::Serializer;
use serde::ser::SerializeTuple;

struct C<'a>(&'a Complex64);

impl serde::Serialize for C<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut t = s.serialize_tuple(2)?;
        t.serialize_element(&self.0.re)?;
        t.serialize_element(&self.0.im)?;
        t.end()
    }
}

struct Cs<'a>(&'a [Complex64]);

impl serde::Serialize for Cs<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(self.0.iter().map(C))
    }
}

pub(super) fn complex<S: Serializer>(z: &Complex64, s: S) -> Result<S::Ok, S::Error> {
    serde::Serialize::serialize(&C(z), s)
}

pub(super) fn complex_vec<S: Serializer>(v: &[Complex64], s: S) -> Result<S::Ok, S::Error> {
    serde::Serialize::serialize(&Cs(v), s)
}

pub(super) fn complex_vec_vec<S: Serializer>(
    v: &[Vec<Complex64>],
    s: S,
) -> Result<S::Ok, S::Error> {
    s.collect_seq(v.iter().map(|b| Cs(b)))
}
