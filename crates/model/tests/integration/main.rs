//! spacearm-model's integration tests: one binary, one module per concern (named by what it
//! protects), so that a change to the crate relinks one test executable instead of one per file.
//!
//! One module alone: `cargo test -p spacearm-model --test integration <module>`.

mod common;
mod spatial_support;

mod angular_momentum;
mod christoffel_skew;
mod closed_form_agrees;
mod conservation;
mod dynamics_interface;
mod forward_dynamics;
mod full_model_agrees;
mod full_system_inputs;
mod inertia_matrix_spd;
mod kinematics;
mod math_wrappers;
mod params_serde;
mod params_validation;
mod rotations_by_hand;
mod spatial_building;
mod spatial_capacity;
mod spatial_data_by_hand;
mod spatial_invariants;
mod spec_test_vectors;
