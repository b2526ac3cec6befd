//! Criterion benchmark: whole runs through the simulator, as a user runs them.
//!
//! `case3_run/nftsmc_wnn` is the paper's Case 3 with the NFTSMC-WNN controller: the exact plant
//! with the docs/SPEC.md §2 disturbance, a nominal model scaled by `kappa = 0.8`, RK4 with
//! `dt = Tc = 1e-4 s` for 20 s (200 000 closed-loop steps), recording every 10th sample and
//! computing the docs/SPEC.md §5 metrics. Single-threaded; the target is at most 100 ms.
//! `case3_run/nftsmc` is the same run with the model-based controller, for scale.
//!
//! `spatial_case3_step/*` is the `spatial-case3` preset (the 7-joint free-floating satellite arm,
//! `kappa = 0.8`, a disturbance) shortened to 1 s (1 000 closed-loop steps at 1 ms), per
//! controller, with the base motion recorded: its throughput is closed-loop steps per second
//! (controller update with the nominal `D`, Christoffel `H`, and one RK4 step of the plant).
//!
//! Run with `cargo bench -p spacearm-sim --bench runs` (about a minute).

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use spacearm_sim::scenario::CheckedScenario;
use spacearm_sim::{presets, run_controller};

/// Benchmarks every controller of `scenario` as a whole run, with its closed-loop steps (which
/// must be `steps`) as the throughput.
fn bench_runs(c: &mut Criterion, group: &str, scenario: &CheckedScenario, steps: u64, secs: u64) {
    let mut group = c.benchmark_group(group);
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(secs));
    for (index, entry) in scenario.controllers().iter().enumerate() {
        let taken = run_controller(scenario, index)
            .counters
            .stats
            .integrator
            .steps;
        assert_eq!(taken, steps, "{}: closed-loop steps", entry.label);
        group.throughput(Throughput::Elements(steps));
        group.bench_function(entry.controller.kind(), |b| {
            b.iter(|| {
                let run = run_controller(black_box(scenario), index);
                assert!(run.completed());
                black_box(run.metrics)
            })
        });
    }
    group.finish();
}

fn case3_runs(c: &mut Criterion) {
    let scenario = presets::preset("case3")
        .expect("the case3 preset")
        .validate()
        .expect("a valid preset");
    // Case 3 is 200 000 RK4 steps.
    bench_runs(c, "case3_run", &scenario, 200_000, 8);
}

fn spatial_case3_steps(c: &mut Criterion) {
    let mut preset = presets::preset("spatial-case3").expect("the spatial-case3 preset");
    preset.sim.duration = 1.0;
    preset.metrics.window = Some([0.5, 1.0]);
    let scenario = preset.validate().expect("a valid preset");
    // 1 s at 1 ms.
    bench_runs(c, "spatial_case3_step", &scenario, 1_000, 6);
}

criterion_group!(benches, case3_runs, spatial_case3_steps);
criterion_main!(benches);
