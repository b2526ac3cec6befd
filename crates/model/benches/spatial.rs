//! Criterion benchmarks of the spatial model on examples/robots/satellite-7dof.urdf (a 500 kg
//! bus and a 7-joint arm, free floating):
//! - `free_floating_forward_dynamics`: one evaluation of the reduced joint-space acceleration
//!   `q̈ = H*⁻¹ (tau - c*)` at zero momentum, given `q, q̇, tau` (kinematics, CRBA, `LLᵀ` of the
//!   13 × 13 matrix, the zero-momentum base twist, Newton–Euler bias, solve);
//! - `forward_dynamics_full`: the full floating system's `ν̇` from its state and efforts (what
//!   MuJoCo's `mj_forward` computes; scripts/oracle/time_mujoco.py times that);
//! - `rk4_step`: one RK4 step of the full plant (four evaluations and the quaternion rule);
//! - `mass_and_coriolis`: `D = H*` and the Christoffel `H` (7 × 7);
//! - `mass_and_bias`: what the controllers evaluate, `D = H*` and the bias `c* = H q̇` by
//!   Newton–Euler.
//!
//! Run with `cargo bench -p spacearm-model --bench spatial`; scripts/spatial-speed.sh runs it
//! beside the MuJoCo timing and prints the ratio.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{SVector, Vector3};
use spacearm_model::spatial::{
    Efforts, FloatingState, FreeFloating, Motion, SpatialData, chart::attitude_from_error, crba,
    factorize, forward_dynamics_full, free_floating_forward_dynamics, kinematics, rk4_step, rnea,
};
use spacearm_model::{Dynamics, Matrix};

const N: usize = 7;

fn state() -> FloatingState<N> {
    FloatingState {
        position: Vector3::new(0.3, -0.2, 0.1),
        orientation: attitude_from_error(&[1.0, 0.0, 0.0, 0.0], &Vector3::new(0.4, -0.3, 1.2)),
        q: SVector::from_fn(|k, _| 0.5 * ((k as f64) * 1.3).sin() + 0.3),
        linear_velocity: Vector3::new(0.02, -0.01, 0.015),
        angular_velocity: Vector3::new(0.03, -0.05, 0.04),
        qdot: SVector::from_fn(|k, _| 0.3 * ((k as f64) * 0.7 + 1.0).cos()),
    }
}

fn benches(c: &mut Criterion) {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/robots/satellite-7dof.urdf"
    );
    let robot = spacearm_urdf::Robot::from_file(path).expect("the shipped robot loads");
    let model = &robot.model;
    let s = state();
    let tau = SVector::<f64, N>::from_fn(|k, _| 0.5 - 0.1 * k as f64);
    let mut group = c.benchmark_group("spatial_7dof");
    group.bench_function("free_floating_forward_dynamics", |b| {
        let mut data = SpatialData::new();
        let mut qdd = [0.0; N];
        b.iter(|| {
            free_floating_forward_dynamics(
                model,
                &mut data,
                black_box(s.q.as_slice()),
                black_box(s.qdot.as_slice()),
                black_box(tau.as_slice()),
                &mut qdd,
            )
            .unwrap();
            black_box(&qdd);
        })
    });
    let efforts = Efforts::joints(tau);
    group.bench_function("forward_dynamics_full", |b| {
        let mut data = SpatialData::new();
        b.iter(|| {
            black_box(forward_dynamics_full(model, &mut data, black_box(&s), &efforts).unwrap())
        })
    });
    group.bench_function("rk4_step", |b| {
        let mut data = SpatialData::new();
        b.iter(|| black_box(rk4_step(model, &mut data, black_box(&s), &efforts, 1e-3).unwrap()))
    });
    let mut ff = FreeFloating::<N>::new(model).unwrap();
    group.bench_function("mass_and_coriolis", |b| {
        let (mut d, mut h) = (Matrix::<N>::zeros(), Matrix::<N>::zeros());
        b.iter(|| {
            ff.mass_and_coriolis(black_box(&s.q), black_box(&s.qdot), &mut d, &mut h);
            black_box((&d, &h));
        })
    });
    group.bench_function("mass_and_bias", |b| {
        let (mut d, mut c) = (Matrix::<N>::zeros(), SVector::<f64, N>::zeros());
        b.iter(|| {
            ff.mass_and_bias(black_box(&s.q), black_box(&s.qdot), &mut d, &mut c);
            black_box((&d, &c));
        })
    });
    // Where an evaluation's time goes.
    group.bench_function("part_kinematics", |b| {
        let mut data = SpatialData::new();
        b.iter(|| kinematics(model, &mut data, black_box(s.q.as_slice())))
    });
    group.bench_function("part_crba", |b| {
        let mut data = SpatialData::new();
        kinematics(model, &mut data, s.q.as_slice());
        b.iter(|| crba(model, black_box(&mut data)))
    });
    group.bench_function("part_factorize", |b| {
        let mut data = SpatialData::new();
        kinematics(model, &mut data, s.q.as_slice());
        crba(model, &mut data);
        b.iter(|| factorize(model, black_box(&mut data)).unwrap())
    });
    group.bench_function("part_rnea", |b| {
        let mut data = SpatialData::new();
        kinematics(model, &mut data, s.q.as_slice());
        let twist = s.base_twist_local();
        b.iter(|| {
            rnea(
                model,
                black_box(&mut data),
                &twist,
                s.qdot.as_slice(),
                &Motion::ZERO,
                None,
            )
        })
    });
    group.finish();
}

criterion_group! {
    name = spatial;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    targets = benches
}
criterion_main!(spatial);
