//! The integrators against independent formulations: RK4 against its closed forms on a
//! quadrature and on a harmonic oscillator, Dormand–Prince 5(4) against a generic explicit
//! Runge–Kutta driver that reads the tableau as printed in Hairer, Nørsett and Wanner (Table
//! II.5.2), whose transcription is checked by the order conditions; and the step control against
//! its formula (Hairer, Nørsett and Wanner, eq. II.4.13, with `fac = 0.9`, `facmin = 0.2`,
//! `facmax = 5`).

use super::*;
use crate::plant::DisturbedPlant;
use spacearm_test_support::models::UnitMasses;
use std::cell::Cell;

/// `qddot_i = -sin(q_i) - 0.2 qdot_i + 0.1 q_{i+1} qdot_i + tau_i + tau_d_i(t)`, with
/// `tau_d(t) = (cos 3t, sin 2t, t^2)`: nonlinear, coupled and time-dependent. It counts its
/// disturbance evaluations.
#[derive(Default)]
struct Pendulums {
    disturbance_calls: Cell<u32>,
}

impl Plant<3> for Pendulums {
    fn disturbance(&self, t: f64, out: &mut Vector<3>) {
        self.disturbance_calls.set(self.disturbance_calls.get() + 1);
        *out = Vector::<3>::new((3.0 * t).cos(), (2.0 * t).sin(), t * t);
    }

    fn acceleration_with(
        &mut self, _t: f64, q: &Vector<3>, qdot: &Vector<3>, tau: &Vector<3>, tau_d: &Vector<3>,
        qddot: &mut Vector<3>,
    ) -> Result<(), ModelError> {
        for i in 0..3 {
            qddot[i] =
                -q[i].sin() - 0.2 * qdot[i] + 0.1 * q[(i + 1) % 3] * qdot[i] + tau[i] + tau_d[i];
        }
        Ok(())
    }
}

/// `f(t) = (e^t, cos 5t, t^3)`, the push on [`forced`].
fn forcing(t: f64) -> Vector<3> {
    Vector::<3>::new(t.exp(), (5.0 * t).cos(), t * t * t)
}

/// `qddot = tau + f(t)`, unit double integrators pushed by [`forcing`]: RK4 reduces to
/// Simpson's rule.
fn forced() -> DisturbedPlant<UnitMasses, fn(f64) -> Vector<3>> {
    DisturbedPlant {
        model: UnitMasses,
        disturbance: forcing,
    }
}

/// An undisturbed plant, `qddot = f(q, qdot, tau)`.
struct Undisturbed<F>(F);

impl<F: Fn(&Vector<3>, &Vector<3>, &Vector<3>) -> Vector<3>> Plant<3> for Undisturbed<F> {
    fn disturbance(&self, _t: f64, out: &mut Vector<3>) {
        *out = Vector::zeros();
    }

    fn acceleration_with(
        &mut self, _t: f64, q: &Vector<3>, qdot: &Vector<3>, tau: &Vector<3>, tau_d: &Vector<3>,
        qddot: &mut Vector<3>,
    ) -> Result<(), ModelError> {
        *qddot = (self.0)(q, qdot, &(tau + tau_d));
        Ok(())
    }
}

/// `qddot_i = -omega_i^2 q_i + tau_i`, three undamped oscillators.
fn oscillators(
    omega: [f64; 3],
) -> Undisturbed<impl Fn(&Vector<3>, &Vector<3>, &Vector<3>) -> Vector<3>> {
    Undisturbed(move |q: &Vector<3>, _: &Vector<3>, tau: &Vector<3>| {
        Vector::<3>::from_fn(|i, _| -omega[i] * omega[i] * q[i] + tau[i])
    })
}

/// Undamped unit oscillators, `qddot = -q`, whose accelerations are NaN wherever `|q| > 1.5`
/// (outside the range of the solutions from `|q| <= 1` at rest).
fn walled() -> Undisturbed<impl Fn(&Vector<3>, &Vector<3>, &Vector<3>) -> Vector<3>> {
    Undisturbed(|q: &Vector<3>, _: &Vector<3>, _: &Vector<3>| {
        q.map(|x| if x.abs() > 1.5 { f64::NAN } else { -x })
    })
}

fn start() -> State<3> {
    State::new(
        Vector::<3>::new(0.4, -0.7, 1.1),
        Vector::<3>::new(-0.3, 0.9, 0.2),
    )
}

fn torque() -> Vector<3> {
    Vector::<3>::new(0.5, -0.25, 0.125)
}

fn close(a: &State<3>, b: &State<3>, tol: f64) -> bool {
    (a.q - b.q).amax() <= tol && (a.qdot - b.qdot).amax() <= tol
}

// ---------------------------------------------------------------------------------------------
// RK4

fn rk4(plant: &mut impl Plant<3>, start: f64, h: f64, x: &mut State<3>) -> IntegratorStats {
    let mut stats = IntegratorStats::default();
    let times = StepTimes {
        start,
        h,
        end: start + h,
    };
    rk4_step(
        plant,
        times,
        &torque(),
        x,
        &mut stats,
        &mut DisturbanceCarry::default(),
    )
    .unwrap();
    stats
}

#[test]
fn rk4_is_simpsons_rule_on_a_pure_quadrature() {
    // k1 = (v0, f0), k2 = (v0 + h/2 f0, fm), k3 = (v0 + h/2 fm, fm), k4 = (v0 + h fm, f1), so
    // v1 = v0 + h/6 (f0 + 4 fm + f1) and q1 = q0 + h v0 + h^2/6 (f0 + 2 fm).
    let (t0, h) = (0.3, 0.2);
    let mut x = start();
    let stats = rk4(&mut forced(), t0, h, &mut x);
    let f = |t: f64| torque() + forcing(t);
    let (f0, fm, f1) = (f(t0), f(t0 + 0.5 * h), f(t0 + h));
    let x0 = start();
    let expected = State::new(
        x0.q + h * x0.qdot + h * h / 6.0 * (f0 + 2.0 * fm),
        x0.qdot + h / 6.0 * (f0 + 4.0 * fm + f1),
    );
    assert!(close(&x, &expected, 1e-15), "{x:?} against {expected:?}");
    assert_eq!(
        stats,
        IntegratorStats {
            steps: 1,
            rejected: 0,
            evaluations: 4
        }
    );
}

#[test]
fn rk4_is_the_fourth_order_taylor_polynomial_on_a_linear_system() {
    // For x' = A x with A = [[0, 1], [-w^2, 0]], one step is sum_{k<=4} (hA)^k / k! x0; with
    // A^2 = -w^2 I: q1 = c q0 + h s v0 and v1 = c v0 - h w^2 s q0, where z = h w,
    // c = 1 - z^2/2 + z^4/24 and s = 1 - z^2/6.
    let omega = [0.5, 2.0, 7.0];
    let h = 0.1;
    let mut x = start();
    let mut plant = oscillators(omega);
    let mut stats = IntegratorStats::default();
    let zero = Vector::<3>::zeros();
    rk4_step(
        &mut plant,
        StepTimes {
            start: 0.0,
            h,
            end: h,
        },
        &zero,
        &mut x,
        &mut stats,
        &mut DisturbanceCarry::default(),
    )
    .unwrap();
    let x0 = start();
    for (i, &w) in omega.iter().enumerate() {
        let z = h * w;
        let c = 1.0 - z * z / 2.0 + z.powi(4) / 24.0;
        let s = 1.0 - z * z / 6.0;
        let q = c * x0.q[i] + h * s * x0.qdot[i];
        let v = c * x0.qdot[i] - h * w * w * s * x0.q[i];
        assert!((x.q[i] - q).abs() < 1e-15, "q{i}: {} against {q}", x.q[i]);
        assert!(
            (x.qdot[i] - v).abs() < 1e-14,
            "qdot{i}: {} against {v}",
            x.qdot[i]
        );
    }
}

#[test]
fn rk4_evaluates_the_disturbance_once_per_distinct_stage_time_and_carries_the_last() {
    let mut plant = Pendulums::default();
    let mut x = start();
    let mut stats = IntegratorStats::default();
    let mut carry = DisturbanceCarry::default();
    let h = 0.05;
    for k in 0..4 {
        let times = StepTimes {
            start: k as f64 * h,
            h,
            end: (k + 1) as f64 * h,
        };
        rk4_step(&mut plant, times, &torque(), &mut x, &mut stats, &mut carry).unwrap();
        // Start, middle and end on the first step; the start comes from the carry after that.
        assert_eq!(plant.disturbance_calls.get(), 3 + 2 * k);
    }
    assert_eq!(
        stats,
        IntegratorStats {
            steps: 4,
            rejected: 0,
            evaluations: 16
        }
    );
    // The carried steps give the same bits as fresh ones.
    let mut fresh = start();
    for k in 0..4 {
        rk4(&mut plant, k as f64 * h, h, &mut fresh);
    }
    assert_eq!(x, fresh);
}

/// [`Pendulums`] on a base turning at the constant body rate [`SPIN`] (rad/s):
/// `Q̇ = ½ Q ⊗ (0, ω)`, whose solution is `R(t) = R(0) exp([ω]× t)`.
#[derive(Default)]
struct Turning(Pendulums);

const SPIN: [f64; 3] = [0.3, -0.8, 1.1];

impl Plant<3> for Turning {
    fn disturbance(&self, t: f64, out: &mut Vector<3>) {
        self.0.disturbance(t, out);
    }

    fn acceleration_with(
        &mut self, t: f64, q: &Vector<3>, qdot: &Vector<3>, tau: &Vector<3>, tau_d: &Vector<3>,
        qddot: &mut Vector<3>,
    ) -> Result<(), ModelError> {
        self.0.acceleration_with(t, q, qdot, tau, tau_d, qddot)
    }

    fn rate_with(
        &mut self, t: f64, x: &AttitudeState<3>, tau: &Vector<3>, tau_d: &Vector<3>,
    ) -> Result<AttitudeState<3>, ModelError> {
        Ok(AttitudeState {
            joints: State::rate(&mut self.0, t, &x.joints, tau, tau_d)?,
            attitude: spacearm_model::spatial::quaternion_rate(&x.attitude, &SPIN.into()),
        })
    }

    fn carries_attitude(&self) -> bool {
        true
    }
}

/// `n` RK4 steps of `h` from `t = 0` under [`torque`], `after` seeing each step's result.
fn rk4_steps<S: PlantState<3>>(
    plant: &mut impl Plant<3>, x: &mut S, h: f64, n: usize, mut after: impl FnMut(&S),
) {
    let (mut stats, mut carry) = (IntegratorStats::default(), DisturbanceCarry::default());
    for k in 0..n {
        let times = StepTimes {
            start: k as f64 * h,
            h,
            end: (k + 1) as f64 * h,
        };
        rk4_step(plant, times, &torque(), x, &mut stats, &mut carry).unwrap();
        after(x);
    }
}

#[test]
fn the_attitude_state_integrates_the_joints_as_the_joint_state_does_and_turns_the_attitude() {
    use spacearm_model::spatial::chart::exp_so3;
    use spacearm_model::spatial::{Vec3, quaternion_to_rotation};
    let (h, n) = (0.01, 100);
    let q0 = normalize_quaternion(&[0.9, 0.2, -0.3, 0.25]);
    let mut joints = start();
    rk4_steps(&mut Pendulums::default(), &mut joints, h, n, |_| {});
    // A plant whose dynamics do not depend on the attitude: the joints bit for bit, the attitude
    // at rest where it started (up to the renormalisations' round-off).
    let mut still = AttitudeState {
        joints: start(),
        attitude: q0,
    };
    rk4_steps(&mut Pendulums::default(), &mut still, h, n, |_| {});
    assert_eq!(still.joints, joints);
    let moved = still.attitude.iter().zip(q0).map(|(a, b)| (a - b).abs());
    assert!(moved.fold(0.0, f64::max) < 1e-15, "{:?}", still.attitude);
    // A turning base: the same joints, the attitude the rotation at the constant rate to RK4's
    // accuracy (a local error of about (h |ω|)^5 / 120), of unit norm after every step.
    let mut spun = AttitudeState {
        joints: start(),
        attitude: q0,
    };
    rk4_steps(&mut Turning::default(), &mut spun, h, n, |x| {
        let norm = x.attitude.iter().map(|c| c * c).sum::<f64>().sqrt();
        assert!((norm - 1.0).abs() < 1e-15, "|Q| = {norm}");
    });
    assert_eq!(spun.joints, joints);
    let exact = quaternion_to_rotation(&q0) * exp_so3(&(Vec3::from(SPIN) * (h * n as f64)));
    let gap = (quaternion_to_rotation(&spun.attitude) - exact).amax();
    assert!(gap < 1e-9, "attitude off by {gap:e}");
    let turned = (quaternion_to_rotation(&q0) - exact).amax();
    assert!(turned > 0.5, "the base turned by only {turned}");
}

#[test]
fn a_carry_from_another_time_is_not_used() {
    let mut plant = Pendulums::default();
    let mut carry = DisturbanceCarry {
        last: Some((0.5, Vector::<3>::new(1e3, -1e3, 1e3))),
    };
    let mut carried = start();
    let times = StepTimes {
        start: 0.7,
        h: 0.1,
        end: 0.8,
    };
    let mut stats = IntegratorStats::default();
    rk4_step(
        &mut plant,
        times,
        &torque(),
        &mut carried,
        &mut stats,
        &mut carry,
    )
    .unwrap();
    let mut fresh = start();
    rk4(&mut plant, 0.7, 0.1, &mut fresh);
    assert_eq!(carried, fresh);
    assert_eq!(plant.disturbance_calls.get(), 6);
    // And a carry from exactly the start is used as it is, even when it is not the plant's.
    let mut planted = start();
    carry.last = Some((0.7, Vector::<3>::new(1e3, -1e3, 1e3)));
    rk4_step(
        &mut plant,
        times,
        &torque(),
        &mut planted,
        &mut stats,
        &mut carry,
    )
    .unwrap();
    assert!((planted.qdot - fresh.qdot).amax() > 1.0, "{planted:?}");
}

mod dopri;
