//! Keplerian orbits: elements, Kepler's equation, propagation, frames.
