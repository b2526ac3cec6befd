//! The simulator's integration tests: one binary, one module per concern (named by what it
//! protects), so that a change to the crate relinks one test executable instead of one per file.
//! `no_allocation.rs` stays a binary of its own: it installs a counting global allocator.
//!
//! One module alone: `cargo test -p spacearm-sim --test integration limits`.

mod common;

mod atomic_replace;
mod attitude_feedback;
mod base_attitude_sensor;
mod disturbances;
mod drifting_base;
mod end_effector_tasks;
mod hardware_loop;
mod integrator_accuracy;
mod limits;
mod metrics_analytic;
mod metrics_by_hand;
mod metrics_edges;
mod output_safety;
mod paper_case3;
mod presets_spec;
mod recording;
mod result_files;
mod robot_sizes;
mod robust_preset;
mod runner_by_hand;
mod sampled_loop;
mod scenario_files;
mod spatial_scenarios;
mod sweep_plans;
mod task_space;
mod task_waypoints;
mod tune_gains;
mod zero_order_hold;
