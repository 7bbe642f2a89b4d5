//! Integrators, closed-loop simulation, metrics and sweeps.
