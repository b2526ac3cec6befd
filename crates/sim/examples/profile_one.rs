//! Runs one controller of one preset once (for profilers): `profile_one PRESET INDEX [DURATION]`.

use spacearm_sim::{presets, run_controller};

fn main() {
    let mut args = std::env::args().skip(1);
    let name = args.next().unwrap_or_else(|| "case3".into());
    let index: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(1);
    let mut scenario = presets::preset(&name).expect("a preset name");
    if let Some(d) = args.next().and_then(|a| a.parse().ok()) {
        scenario.sim.duration = d;
    }
    let checked = scenario.validate().expect("valid");
    let run = run_controller(&checked, index);
    println!(
        "{} {}: {:?} ({} steps)",
        name, run.label, run.wall_time, run.counters.stats.integrator.steps
    );
}
