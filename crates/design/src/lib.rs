//! Compensators, feedback loops, root-locus design and automatic tuning.
