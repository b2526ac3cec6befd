//! The controllers' reduced models of the shipped robots over random states.
//!
//! Derivation. `D = H*` is a Schur complement of the positive definite full inertia matrix, so it
//! is symmetric positive definite; the Christoffel symbols of a metric satisfy `H + Hᵀ = Ḋ`, so
//! `Ḋ - 2H = Hᵀ - H` is skew; and at zero momentum the reduced motion is Lagrangian with kinetic
//! energy `½ q̇ᵀ H* q̇`, so `H q̇` equals Newton–Euler's `c*` (tested, not assumed). The models'
//! own forward dynamics (articulated-body for the free-floating one, the body-rate route for the
//! attitude chart) equal `D⁻¹ (tau - H q̇)` formed from `D` and the Christoffel `H`.
use spacearm_model::spatial::{AttitudeControlled, FreeFloating};
use spacearm_model::{Dynamics, Matrix, Vector};
use spacearm_test_support::max_abs;
use spacearm_urdf::Robot;

fn load(file: &str) -> Robot {
    Robot::from_file(format!(
        "{}/../../examples/robots/{file}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

struct Lcg(u64);
impl Lcg {
    fn next(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// Returns the largest skew defect and `|H q̇ - c|` relative errors seen.
fn check<const N: usize, M: Dynamics<N>>(
    model: &mut M, mut bias: impl FnMut(&Vector<N>, &Vector<N>) -> Vector<N>, angles: usize,
    rng: &mut Lcg,
) -> (f64, f64) {
    let (mut skew_worst, mut bias_worst) = (0.0f64, 0.0f64);
    for _ in 0..50 {
        let mut q = Vector::<N>::from_fn(|_, _| rng.next(-3.0, 3.0));
        for i in 0..angles {
            q[i] *= 0.5;
        }
        let qd = Vector::<N>::from_fn(|_, _| rng.next(-1.0, 1.0));
        let (mut d, mut h) = (Matrix::<N>::zeros(), Matrix::<N>::zeros());
        model.mass_and_coriolis(&q, &qd, &mut d, &mut h);
        assert!(max_abs(&(d - d.transpose())) <= 1e-13 * max_abs(&d));
        assert!(d.cholesky().is_some(), "D not positive definite");
        let step = 1e-6;
        let (mut dp, mut dm) = (Matrix::<N>::zeros(), Matrix::<N>::zeros());
        model.mass_matrix(&(q + qd * step), &mut dp);
        model.mass_matrix(&(q - qd * step), &mut dm);
        let s = (dp - dm) / (2.0 * step) - h * 2.0;
        let defect = max_abs(&(s + s.transpose())) / (1.0 + max_abs(&h));
        assert!(defect < 1e-7, "skew defect {defect:e}");
        skew_worst = skew_worst.max(defect);
        let c = bias(&q, &qd);
        let e = (h * qd - c).norm() / (1.0 + c.norm());
        assert!(e < 1e-11, "H q̇ vs c: {e:e}");
        bias_worst = bias_worst.max(e);
        let tau = Vector::<N>::from_fn(|_, _| rng.next(-5.0, 5.0));
        let mut fast = Vector::<N>::zeros();
        model.acceleration(&q, &qd, &tau, &mut fast).unwrap();
        let slow = d.cholesky().unwrap().solve(&(tau - h * qd));
        let e = (fast - slow).norm() / (1.0 + slow.norm());
        assert!(e < 1e-10, "forward dynamics vs D⁻¹(tau - H q̇): {e:e}");
    }
    (skew_worst, bias_worst)
}

#[test]
fn seven_joint_reduced_models() {
    let robot = load("satellite-7dof.urdf");
    let mut rng = Lcg(3);
    let mut ff = FreeFloating::<7>::new(&robot.model).unwrap();
    let mut other = ff.clone();
    let (s, b) = check(&mut ff, |q, qd| other.bias(q, qd), 0, &mut rng);
    println!(
        "7-joint free floating: skew defect (central differences) {s:.1e}, |H q̇ - c*| {b:.1e}"
    );
    let mut att = AttitudeControlled::<10>::new(&robot.model, [1.0, 0.0, 0.0, 0.0]).unwrap();
    let mut other = att.clone();
    let (s, b) = check(&mut att, |x, xd| other.bias(x, xd), 3, &mut rng);
    println!("7-joint attitude controlled: skew defect {s:.1e}, |H ẋ - c| {b:.1e}");
}

#[test]
fn dual_arm_reduced_models() {
    let robot = load("satellite-dual-arm.urdf");
    let mut rng = Lcg(4);
    let mut ff = FreeFloating::<13>::new(&robot.model).unwrap();
    let mut other = ff.clone();
    let (s, b) = check(&mut ff, |q, qd| other.bias(q, qd), 0, &mut rng);
    println!("dual-arm free floating: skew defect {s:.1e}, |H q̇ - c*| {b:.1e}");
    let mut att = AttitudeControlled::<16>::new(&robot.model, [1.0, 0.0, 0.0, 0.0]).unwrap();
    let mut other = att.clone();
    let (s, b) = check(&mut att, |x, xd| other.bias(x, xd), 3, &mut rng);
    println!("dual-arm attitude controlled: skew defect {s:.1e}, |H ẋ - c| {b:.1e}");
}
