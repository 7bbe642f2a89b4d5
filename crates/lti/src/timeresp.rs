//! Time responses by exact discretisation.
