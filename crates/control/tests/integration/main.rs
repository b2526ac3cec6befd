//! spacearm-control's integration tests: one binary, one module per concern (named by what it
//! protects), so that a change to the crate relinks one test executable instead of one per file.
//! `no_alloc.rs` stays a binary of its own: it installs a counting global allocator.
//!
//! One module alone: `cargo test -p spacearm-control --test integration <module>`.

mod common;

mod adaptive_laws;
mod anti_windup;
mod build_in_place;
mod closed_loop_exact_model;
mod config_serde;
mod config_validation;
mod controllers_by_hand;
mod general_gains;
mod numerical_safety;
mod paper_control_law;
mod reaching_laws;
