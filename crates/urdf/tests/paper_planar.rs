//! The paper's robot written as URDF (examples/robots/paper-2link.urdf), attitude-controlled,
//! reproduces docs/SPEC.md §1's planar model.
//!
//! Derivation. With every joint axis along z, every CoM in the z = 0 plane and no products of
//! inertia coupling z with x or y, a planar state (θ = (0, 0, ψ), zero out-of-plane rates) stays
//! planar. In the rotation-vector chart `θ = ψ e_z` gives `J_r(θ) e_z = e_z`, so the chart's yaw
//! rate is the body rate `ω_z`, and the (ψ, q1, q2) block of `D = Tᵀ M T` is the planar inertia
//! matrix with `q0 = ψ`; the matching block of the Christoffel `H` at zero out-of-plane rates only
//! involves derivatives of that block, so it is the planar `H`. The same torques then give the
//! same trajectories.
use nalgebra::{SVector, Vector3};
use spacearm_model::spatial::{
    AttitudeControlled, Efforts, FloatingState, SpatialData, chart::log_quaternion, rk4_step,
    system_momentum,
};
use spacearm_model::{ChainParams, Dynamics, Matrix, PlanarChain, Vector};
use spacearm_test_support::{max_abs, rk4_held};
use spacearm_urdf::Robot;

fn paper() -> Robot {
    Robot::from_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/robots/paper-2link.urdf"
    ))
    .unwrap()
}

const PLANAR: [usize; 3] = [2, 3, 4];

fn embed(q: &Vector<3>) -> Vector<5> {
    Vector::<5>::new(0.0, 0.0, q[0], q[1], q[2])
}

fn block(m: &Matrix<5>) -> Matrix<3> {
    Matrix::<3>::from_fn(|i, j| m[(PLANAR[i], PLANAR[j])])
}

/// docs/SPEC.md §1's test vectors, copied from the table.
#[allow(clippy::type_complexity)]
fn spec_vectors() -> Vec<([f64; 3], [f64; 3], [[f64; 3]; 3], [[f64; 3]; 3])> {
    vec![
        (
            [0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0],
            [
                [43.54234042553191, 15.382978723404255, 4.819148936170213],
                [15.382978723404255, 9.851063829787234, 3.5425531914893615],
                [4.819148936170213, 3.5425531914893615, 2.202127659574468],
            ],
            [[0.0; 3]; 3],
        ),
        (
            [0.1, 0.2, 0.3],
            [0.3, -0.2, 0.5],
            [
                [42.94040289772697, 15.022141849180787, 4.603003245283735],
                [15.022141849180787, 9.731327609145241, 3.4826850811683654],
                [4.603003245283735, 3.4826850811683654, 2.202127659574468],
            ],
            [
                [
                    -0.2125909143171361,
                    -0.6498211173507388,
                    -0.6048932596074454,
                ],
                [0.23916878793079, -0.19806141510281267, -0.23767369812337522],
                [0.22322206376259765, 0.03961228302056253, 0.0],
            ],
        ),
        (
            [2.0, -1.0, 0.7],
            [1.0, 0.5, -2.0],
            [
                [38.88556205617392, 12.739378002532122, 4.446920152052321],
                [12.739378002532122, 9.220640757400968, 3.2273416552962293],
                [4.446920152052321, 3.2273416552962293, 2.202127659574468],
            ],
            [
                [2.9515257121961307, 6.909513145414421, 0.24313299889674633],
                [-2.2309357610491616, 1.7270516721691291, 0.43176291804228223],
                [0.918028915835775, 1.2952887541268467, 0.0],
            ],
        ),
    ]
}

#[test]
fn inertia_and_coriolis_match_the_planar_model_and_spec_vectors() {
    let robot = paper();
    let mut model = AttitudeControlled::<5>::new(&robot.model, [1.0, 0.0, 0.0, 0.0]).unwrap();
    let mut planar = PlanarChain::<3>::new(ChainParams::paper());
    let mut worst: f64 = 0.0;
    let mut check = |q: Vector<3>, qd: Vector<3>, spec: Option<(Matrix<3>, Matrix<3>)>| {
        let (mut d, mut h) = (Matrix::<5>::zeros(), Matrix::<5>::zeros());
        model.mass_and_coriolis(&embed(&q), &embed(&qd), &mut d, &mut h);
        let (mut dp, mut hp) = (Matrix::<3>::zeros(), Matrix::<3>::zeros());
        planar.mass_and_coriolis(&q, &qd, &mut dp, &mut hp);
        let ed = max_abs(&(block(&d) - dp));
        let eh = max_abs(&(block(&h) - hp));
        worst = worst.max(ed).max(eh);
        assert!(
            ed <= 1e-12 && eh <= 1e-12,
            "q {q}: D error {ed:e}, H error {eh:e}"
        );
        if let Some((ds, hs)) = spec {
            let es = max_abs(&(block(&d) - ds)).max(max_abs(&(block(&h) - hs)));
            assert!(es <= 1e-12, "docs/SPEC.md vector q {q}: {es:e}");
        }
        // The out-of-plane rows stay decoupled: no force is needed to keep the motion planar.
        let tau = d * embed(&Vector::<3>::new(0.3, -0.7, 1.1)) + h * embed(&qd);
        assert!(tau[0].abs() < 1e-12 && tau[1].abs() < 1e-12, "{tau}");
    };
    for (q, qd, d, h) in spec_vectors() {
        let m = |a: [[f64; 3]; 3]| Matrix::<3>::from_fn(|i, j| a[i][j]);
        check(
            Vector::<3>::from(q),
            Vector::<3>::from(qd),
            Some((m(d), m(h))),
        );
    }
    let mut x = 0.37f64;
    for _ in 0..200 {
        let mut next = || {
            x = (x * 3.7 + 0.123).fract();
            8.0 * x - 4.0
        };
        let q = Vector::<3>::new(next() * 0.75, next(), next());
        let qd = Vector::<3>::new(next() * 0.5, next() * 0.5, next() * 0.5);
        check(q, qd, None);
    }
    println!("largest |D - D_planar|, |H - H_planar| entry: {worst:e}");
}

/// Sinusoidal open-loop torques on (base yaw, joint 1, joint 2), N·m, held over each step.
fn torques(t: f64) -> Vector<3> {
    Vector::<3>::new(
        2.0 * (0.7 * t).sin(),
        0.8 * (1.1 * t).cos(),
        -0.5 * (1.3 * t + 0.4).sin(),
    )
}

#[test]
fn ten_second_open_loop_trajectory_matches_the_planar_model() {
    let robot = paper();
    let mut chart = AttitudeControlled::<5>::new(&robot.model, [1.0, 0.0, 0.0, 0.0]).unwrap();
    let mut planar = PlanarChain::<3>::new(ChainParams::paper());
    let dt = 1e-3;
    let steps = 10_000;
    let q0 = Vector::<3>::new(0.2, 2.6, 1.3);
    let v0 = Vector::<3>::new(0.0, -2.0, 0.0);
    // (a) The controllers' model in the chart, integrated like the planar model.
    let (mut qp, mut vp) = (q0, v0);
    let (mut x, mut xd) = (embed(&q0), embed(&v0));
    // (b) The full floating plant: base torque about z, quaternion RK4, zero linear momentum.
    let mut data = SpatialData::new();
    let mut s = FloatingState::<2> {
        position: Vector3::zeros(),
        orientation: [(0.5 * q0[0]).cos(), 0.0, 0.0, (0.5 * q0[0]).sin()],
        q: SVector::<f64, 2>::new(q0[1], q0[2]),
        linear_velocity: Vector3::zeros(),
        angular_velocity: Vector3::new(0.0, 0.0, v0[0]),
        qdot: SVector::<f64, 2>::new(v0[1], v0[2]),
    };
    let p = system_momentum(&robot.model, &mut data, &s).linear;
    s.linear_velocity = -p / robot.model.total_mass();
    let (mut worst_chart, mut worst_full): (f64, f64) = (0.0, 0.0);
    for step in 0..steps {
        let tau = torques(step as f64 * dt);
        rk4_held(&mut planar, &mut qp, &mut vp, &tau, dt);
        rk4_held(&mut chart, &mut x, &mut xd, &embed(&tau), dt);
        let efforts = Efforts {
            base_force: Vector3::zeros(),
            base_torque: Vector3::new(0.0, 0.0, tau[0]),
            tau: SVector::<f64, 2>::new(tau[1], tau[2]),
        };
        s = rk4_step(&robot.model, &mut data, &s, &efforts, dt).unwrap();
        let e_chart = (0..3)
            .map(|i| (x[PLANAR[i]] - qp[i]).abs())
            .fold(0.0, f64::max);
        assert!(
            x[0].abs() < 1e-14 && x[1].abs() < 1e-14,
            "out-of-plane attitude {x}"
        );
        worst_chart = worst_chart.max(e_chart);
        // Yaw from the quaternion: the principal angle, unwrapped against the planar one.
        let yaw = log_quaternion(&s.orientation).z;
        let turns = ((qp[0] - yaw) / core::f64::consts::TAU).round();
        let yaw = yaw + turns * core::f64::consts::TAU;
        let e_full = (yaw - qp[0])
            .abs()
            .max((s.q[0] - qp[1]).abs())
            .max((s.q[1] - qp[2]).abs());
        worst_full = worst_full.max(e_full);
    }
    println!(
        "10 s, dt = {dt}: largest |yaw, q1, q2| difference: chart model {worst_chart:e} rad, \
         full quaternion plant {worst_full:e} rad; final planar q = {:?}",
        qp.as_slice()
    );
    assert!(worst_chart <= 1e-12, "chart model: {worst_chart:e}");
    // The full plant integrates the attitude as a quaternion, not as an angle; for a rotation about
    // a fixed axis RK4 on the quaternion reproduces the angle's RK4 up to O((ω dt)⁵) per step,
    // far below round-off here (measured 2e-14 rad).
    assert!(worst_full <= 1e-12, "full plant: {worst_full:e}");
}
