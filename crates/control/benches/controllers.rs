//! Criterion benchmarks: one update of each docs/SPEC.md §3 controller, and one closed-loop step
//! (controller update + one RK4 step of the exact plant), on the paper's Case 3.
//!
//! Both run from a representative mid-transient state: the Case 3 loop (`kappa = 0.8`, external
//! disturbance, docs/SPEC.md §2 reference, `Tc = dt = 1e-4 s`) simulated for 1 s, when every error is
//! still converging and every adaptive law is active. The update benchmark cycles through the
//! controller inputs of the next 1000 samples (0.1 s of the real trajectory, so signs and branches
//! vary as they do in a run), restoring the controller's state after each pass; the closed-loop
//! benchmark runs the loop itself for 1000 steps and then restores the snapshot.
//!
//! Run with `cargo bench -p spacearm-control --bench controllers` (about 40 s). For repeatable
//! instruction and libm-call counts, see `counts.rs`.

mod common;

use std::hint::black_box;
use std::time::Duration;

use common::{Case3, PERIOD};
use criterion::{Criterion, criterion_group, criterion_main};
use spacearm_control::{Controller, ControllerConfig, Vector};

/// Samples per pass before the state is restored.
const PASS: usize = 1000;

fn updates(c: &mut Criterion) {
    let mut group = c.benchmark_group("update");
    for kind in ControllerConfig::feedback_kinds() {
        let mut run = Case3::mid_transient(kind);
        let start = run.controller.clone();
        let inputs = run.record_inputs(PASS);
        let mut nominal = run.nominal;
        group.bench_function(kind, |b| {
            let mut controller = start.clone();
            let mut tau = Vector::<3>::zeros();
            let mut k = 0;
            b.iter(|| {
                controller
                    .update(black_box(&inputs[k]), &mut nominal, PERIOD, &mut tau)
                    .expect("update");
                black_box(&tau);
                k += 1;
                if k == PASS {
                    k = 0;
                    controller.clone_from(&start);
                }
            })
        });
    }
    group.finish();
}

fn closed_loop(c: &mut Criterion) {
    let mut group = c.benchmark_group("closed_loop_step");
    for kind in ["nftsmc", "nftsmc_wnn", "computed_torque_pd"] {
        let start = Case3::mid_transient(kind);
        group.bench_function(kind, |b| {
            let mut run = start.clone();
            let mut k = 0;
            b.iter(|| {
                run.step();
                black_box(&run.q);
                k += 1;
                if k == PASS {
                    k = 0;
                    run.clone_from(&start);
                }
            })
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    // Short runs: one update takes well under a microsecond.
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sample_size(50);
    targets = updates, closed_loop
}
criterion_main!(benches);
