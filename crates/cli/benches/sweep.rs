//! Criterion benchmark: sweep throughput (runs per second) on 1 and 2 worker threads.
//!
//! The sweep is a seeded Monte Carlo over the paper's Case 3 (both controllers, NFTSMC and
//! NFTSMC-WNN, per run), `kappa` and the switching gain drawn at random as in
//! `examples/sweep-kappa.toml`, shortened to 2 s per run (20 000 RK4 steps per controller) so
//! that one sweep of 16 runs takes one to two seconds on one thread. The ratio of the two
//! throughputs is the scaling from 1 to 2 threads (the issue's target is at least 1.8x).
//!
//! Run with `cargo bench -p spacearm-cli --bench sweep` (about a minute).

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use spacearm_cli::source::scenario_tree;
use spacearm_cli::sweep::run_sweep_spec;
use spacearm_cli::sweep_plan::SweepSpec;

/// Runs per sweep.
const RUNS: u64 = 16;

const SWEEP: &str = r#"
scenario = "case3"
mode = "monte_carlo"
runs = 16
seed = 1

[set]
"sim.duration" = 2.0
"metrics.window" = [1.0, 2.0]
"record.every" = 100

[[parameters]]
key = "nominal.kappa"
distribution = { kind = "uniform", low = 0.5, high = 1.0 }

[[parameters]]
key = "controllers.*.reaching.eps"
distribution = { kind = "log_uniform", low = 0.1, high = 2.0 }
"#;

fn sweep_throughput(c: &mut Criterion) {
    let spec = SweepSpec::from_toml(SWEEP).expect("a valid sweep");
    let base = scenario_tree(&spec.scenario).expect("the case3 preset");
    let mut group = c.benchmark_group("sweep_case3_2s");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(20));
    group.throughput(Throughput::Elements(RUNS));
    for jobs in [1, 2] {
        group.bench_function(
            format!("{jobs}_thread{}", if jobs > 1 { "s" } else { "" }),
            |b| {
                b.iter(|| {
                    let result = run_sweep_spec(&spec, black_box(base.clone()), Some(jobs), false)
                        .expect("ok");
                    assert_eq!(result.rows.len() as u64, RUNS);
                    assert!(result.rows.iter().all(|r| r.status == "ok"));
                    black_box(result)
                })
            },
        );
    }
    group.finish();
}

criterion_group!(benches, sweep_throughput);
criterion_main!(benches);
