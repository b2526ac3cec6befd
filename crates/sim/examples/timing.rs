//! Wall time of single runs (no parallelism): the best of several repetitions.
//!
//! `cargo run --release -p spacearm-sim --example timing [-- REPEATS]`

use spacearm_sim::{presets, run_controller};
use std::time::Instant;

fn main() {
    let repeats: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(5);
    for name in ["open-loop", "case1", "case3", "case4"] {
        let checked = presets::preset(name).unwrap().validate().unwrap();
        for (i, c) in checked.controllers().iter().enumerate() {
            let mut best = f64::INFINITY;
            let mut steps = 0;
            for _ in 0..repeats {
                let start = Instant::now();
                let run = run_controller(&checked, i);
                best = best.min(start.elapsed().as_secs_f64());
                steps = run.counters.stats.integrator.steps;
                assert!(run.stop.is_none());
            }
            println!(
                "{name:<10} {:<12} {:>8.1} ms  {:>6.0} ns/step  ({steps} steps, T = {} s)",
                c.label,
                best * 1e3,
                best * 1e9 / steps as f64,
                checked.sim().duration
            );
        }
    }
}
