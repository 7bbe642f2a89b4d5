//! The dual-spin satellite: parameters, the paper's model, consistent linear models, time-varying terms, nonlinear equations of motion.
