//! Runs one spatial operation of examples/robots/satellite-7dof.urdf in a loop, for instruction
//! counts that do not depend on the machine's load:
//! `valgrind --tool=callgrind target/release/examples/spatial_loop fd 20000` (then divide the
//! total by the count). Operations: `fd` (free-floating forward dynamics), `full` (full-system
//! forward dynamics), `rk4` (one RK4 step), `kin`, `crba`, `chol`, `rnea`.
use std::hint::black_box;

use nalgebra::{SVector, Vector3};
use spacearm_model::spatial::{
    Efforts, FloatingState, Motion, SpatialData, chart::attitude_from_error, crba, factorize,
    forward_dynamics_full, free_floating_forward_dynamics, kinematics, rk4_step, rnea,
};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let op = args.get(1).map(String::as_str).unwrap_or("fd");
    let count: usize = args.get(2).and_then(|c| c.parse().ok()).unwrap_or(10_000);
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/robots/satellite-7dof.urdf"
    );
    let robot = spacearm_urdf::Robot::from_file(path).expect("robot");
    let model = &robot.model;
    let s = FloatingState::<7> {
        position: Vector3::new(0.3, -0.2, 0.1),
        orientation: attitude_from_error(&[1.0, 0.0, 0.0, 0.0], &Vector3::new(0.4, -0.3, 1.2)),
        q: SVector::from_fn(|k, _| 0.5 * ((k as f64) * 1.3).sin() + 0.3),
        linear_velocity: Vector3::new(0.02, -0.01, 0.015),
        angular_velocity: Vector3::new(0.03, -0.05, 0.04),
        qdot: SVector::from_fn(|k, _| 0.3 * ((k as f64) * 0.7 + 1.0).cos()),
    };
    let tau = SVector::<f64, 7>::from_fn(|k, _| 0.5 - 0.1 * k as f64);
    let efforts = Efforts::joints(tau);
    let mut data = SpatialData::new();
    let mut qdd = [0.0; 7];
    kinematics(model, &mut data, s.q.as_slice());
    crba(model, &mut data);
    let start = std::time::Instant::now();
    for _ in 0..count {
        match op {
            "fd" => free_floating_forward_dynamics(
                model,
                &mut data,
                black_box(s.q.as_slice()),
                black_box(s.qdot.as_slice()),
                tau.as_slice(),
                &mut qdd,
            )
            .unwrap(),
            "full" => {
                black_box(
                    forward_dynamics_full(model, &mut data, black_box(&s), &efforts).unwrap(),
                );
            }
            "rk4" => {
                black_box(rk4_step(model, &mut data, black_box(&s), &efforts, 1e-3).unwrap());
            }
            "kin" => kinematics(model, &mut data, black_box(s.q.as_slice())),
            "crba" => crba(model, black_box(&mut data)),
            "chol" => factorize(model, black_box(&mut data)).unwrap(),
            "rnea" => rnea(
                model,
                black_box(&mut data),
                &Motion::ZERO,
                s.qdot.as_slice(),
                &Motion::ZERO,
                None,
            ),
            other => panic!("unknown operation {other}"),
        }
    }
    black_box(&qdd);
    let per = start.elapsed().as_secs_f64() / count as f64;
    eprintln!("{op}: {:.3} µs per call (wall clock)", per * 1e6);
}
