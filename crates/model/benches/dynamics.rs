//! Criterion benchmarks of the plant model: `D(q)` and `H(q, qdot)` for the general chain
//! (`N = 3`, the paper's robot, and `N = 6`) and the `N = 3` closed form, both matrices together,
//! forward dynamics, and the SPD solve inside it (`LDLᵀ` against nalgebra's Cholesky).
//!
//! Run with `cargo bench -p spacearm-model` (about 40 s); filter with e.g.
//! `cargo bench -p spacearm-model -- forward_dynamics`. For repeatable numbers on a noisy machine
//! count instructions instead: see `crates/control/benches/counts.rs`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use spacearm_model::{
    ChainParams, Dynamics, Matrix, PlanarChain, TwoLinkClosedForm, Vector, forward_dynamics,
    solve_spd,
};

/// A five-link arm on a heavy base (`N = 6`), arbitrary but physical.
fn six_body_params() -> ChainParams<6> {
    ChainParams::new(
        [40.0, 5.0, 4.0, 3.0, 2.0, 1.0],
        [16.67, 1.8, 1.5, 1.2, 0.6, 0.2],
        [1.0, 1.2, 1.0, 0.8, 0.6, 0.4],
        [0.0, 0.6, 0.5, 0.4, 0.3, 0.2],
    )
    .expect("valid parameters")
}

/// docs/SPEC.md §1's second test state (rad, rad/s), extended for the six-body arm.
fn state<const N: usize>() -> (Vector<N>, Vector<N>) {
    let q = Vector::<N>::from_fn(|i, _| 0.1 * (i + 1) as f64);
    let qdot = Vector::<N>::from_fn(|i, _| [0.3, -0.2, 0.5, 0.1, -0.4, 0.25][i % 6]);
    (q, qdot)
}

/// The benchmarks of one model: `D`, `H`, both, and forward dynamics.
fn model_group<const N: usize, M: Dynamics<N>>(c: &mut Criterion, name: &str, model: &mut M) {
    let (q, qdot) = state::<N>();
    let tau = Vector::<N>::from_fn(|i, _| 1.0 - 0.3 * i as f64);
    let mut group = c.benchmark_group(name);
    group.bench_function("mass_matrix", |b| {
        let mut d = Matrix::<N>::zeros();
        b.iter(|| {
            model.mass_matrix(black_box(&q), &mut d);
            black_box(&d);
        })
    });
    group.bench_function("coriolis_matrix", |b| {
        let mut h = Matrix::<N>::zeros();
        b.iter(|| {
            model.coriolis_matrix(black_box(&q), black_box(&qdot), &mut h);
            black_box(&h);
        })
    });
    group.bench_function("mass_and_coriolis", |b| {
        let (mut d, mut h) = (Matrix::<N>::zeros(), Matrix::<N>::zeros());
        b.iter(|| {
            model.mass_and_coriolis(black_box(&q), black_box(&qdot), &mut d, &mut h);
            black_box((&d, &h));
        })
    });
    group.bench_function("forward_dynamics", |b| {
        let mut qddot = Vector::<N>::zeros();
        b.iter(|| {
            forward_dynamics(
                model,
                black_box(&q),
                black_box(&qdot),
                black_box(&tau),
                &mut qddot,
            )
            .expect("SPD");
            black_box(&qddot);
        })
    });
    group.finish();
}

/// The SPD solve inside forward dynamics: the crate's `LDLᵀ` against nalgebra's Cholesky.
fn solve_group<const N: usize, M: Dynamics<N>>(c: &mut Criterion, name: &str, model: &mut M) {
    let (q, _) = state::<N>();
    let mut d = Matrix::<N>::zeros();
    model.mass_matrix(&q, &mut d);
    let rhs = Vector::<N>::from_fn(|i, _| 1.0 - 0.3 * i as f64);
    let mut group = c.benchmark_group(name);
    group.bench_function("ldlt", |b| {
        b.iter(|| {
            let mut x = black_box(rhs);
            solve_spd(black_box(&d), &mut x).expect("SPD");
            x
        })
    });
    group.bench_function("nalgebra_cholesky", |b| {
        b.iter(|| {
            let mut x = black_box(rhs);
            black_box(d).cholesky().expect("SPD").solve_mut(&mut x);
            x
        })
    });
    group.finish();
}

fn dynamics(c: &mut Criterion) {
    let paper = ChainParams::paper();
    model_group(c, "closed_form_n3", &mut TwoLinkClosedForm::new(paper));
    model_group(c, "chain_n3", &mut PlanarChain::new(paper));
    model_group(c, "chain_n6", &mut PlanarChain::new(six_body_params()));
    solve_group(c, "spd_solve_n3", &mut TwoLinkClosedForm::new(paper));
    solve_group(c, "spd_solve_n6", &mut PlanarChain::new(six_body_params()));
}

criterion_group! {
    name = benches;
    // Short runs: these functions take tens of nanoseconds, so 2 s per benchmark is plenty.
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sample_size(50);
    targets = dynamics
}
criterion_main!(benches);
