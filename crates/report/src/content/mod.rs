//! Report content.
