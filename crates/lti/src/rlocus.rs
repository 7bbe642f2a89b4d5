//! Root locus of `1 + K C0(s) G(s) = 0` over both gain signs.
