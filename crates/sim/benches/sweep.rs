//! Criterion benchmark: sweep throughput (runs per second) on 1 and 2 worker threads.
//!
//! The sweep is `sweep-case3.toml` beside this file: 16 seeded Monte Carlo runs of the paper's
//! Case 3, shortened to 5 s, both controllers per run, so that one sweep takes two to four
//! seconds on one thread. The ratio of the two throughputs is the scaling from 1 to 2 threads (the
//! issue's target is at least 1.8x); `scripts/sweep-scaling.sh` measures it on the same sweep
//! with the thread counts alternating.
//!
//! Run with `cargo bench -p spacearm-sim --bench sweep` (about two minutes).

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use spacearm_sim::source::scenario_tree;
use spacearm_sim::sweep::SweepSpec;
use spacearm_sim::sweep::run_sweep_spec;

/// The sweep, shared with `scripts/sweep-scaling.sh`.
const SWEEP: &str = include_str!("sweep-case3.toml");

fn sweep_throughput(c: &mut Criterion) {
    let spec = SweepSpec::from_toml(SWEEP).expect("a valid sweep");
    let runs = spec.plan().expect("a plannable sweep").len() as u64;
    let base = scenario_tree(&spec.scenario).expect("the case3 preset");
    let mut group = c.benchmark_group("sweep_case3_5s");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(30));
    group.throughput(Throughput::Elements(runs));
    for jobs in [1, 2] {
        group.bench_function(
            format!("{jobs}_thread{}", if jobs > 1 { "s" } else { "" }),
            |b| {
                b.iter(|| {
                    let result = run_sweep_spec(&spec, black_box(base.clone()), Some(jobs), &|| {})
                        .expect("ok");
                    assert_eq!(result.rows.len() as u64, runs);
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
