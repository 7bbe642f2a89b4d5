//! Integrators, closed-loop simulation, metrics and sweeps.

pub mod closed_loop;
pub mod error;
pub mod floquet;
pub mod integrate;
pub mod metrics;
pub mod nonlinear;
pub mod output;
pub mod random;
pub mod study;
pub mod sweep;
pub mod system;
pub mod trend;

pub use error::SimError;
pub use study::system::{SystemOverrides, SystemStudy};
pub use study::{InitialKind, IntegratorKind, Overrides, Span, Study, StudyResult};
