//! Typed, validated TOML scenarios, with the paper's Palapa B2R scenario embedded.
