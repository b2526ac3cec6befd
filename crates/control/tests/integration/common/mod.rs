//! Shared test harness: the paper's robot, docs/SPEC.md §2's reference and a minimal sampled-data RK4
//! loop (the simulator crate is separate; these tests must not depend on it).
#![allow(dead_code)]

use spacearm_control::{ControlError, ControlInput, Controller};
use spacearm_model::{ChainParams, Dynamics, TwoLinkClosedForm, Vector, forward_dynamics};
use spacearm_test_support::rk4_second_order;

/// The paper's robot (Table 1), closed form.
pub fn paper_robot() -> TwoLinkClosedForm {
    TwoLinkClosedForm::new(ChainParams::paper())
}

/// docs/SPEC.md §2 reference `q_d(t)` (the default, literal reading) and its first two derivatives:
/// `q_d0 = 5/4 - 7/5 e^-t + 7/20 e^-4t`, `q_d1 = 27/20 + e^-t + 1/4 e^-4t`,
/// `q_d2 = 11/20 + e^-t - 1/4 e^-4t`.
#[inline]
pub fn reference(t: f64) -> (Vector<3>, Vector<3>, Vector<3>) {
    let (a, b) = ((-t).exp(), (-4.0 * t).exp());
    // Each q_d = c0 + c1 e^-t + c4 e^-4t.
    let coeffs = [(1.25, -1.4, 0.35), (1.35, 1.0, 0.25), (0.55, 1.0, -0.25)];
    let mut q = Vector::<3>::zeros();
    let mut qd = Vector::<3>::zeros();
    let mut qdd = Vector::<3>::zeros();
    for (i, (c0, c1, c4)) in coeffs.into_iter().enumerate() {
        q[i] = c0 + c1 * a + c4 * b;
        qd[i] = -c1 * a - 4.0 * c4 * b;
        qdd[i] = c1 * a + 16.0 * c4 * b;
    }
    (q, qd, qdd)
}

/// docs/SPEC.md §2 external disturbance `tau_d(t)` (N·m), `w = 200 pi t`.
#[inline]
pub fn disturbance(t: f64) -> Vector<3> {
    let w = 200.0 * core::f64::consts::PI * t;
    let (st, ct) = t.sin_cos();
    let (sw, cw) = w.sin_cos();
    Vector::<3>::new(
        0.5 * st + 0.5 * sw,
        0.5 * ct - 0.5 * sw,
        0.5 * ct - 0.5 * cw,
    )
}

/// Options of one closed-loop run.
pub struct Run<'a> {
    /// Initial coordinates (rad); docs/SPEC.md: [2, 2, 2].
    pub q0: Vector<3>,
    /// Final time (s).
    pub t_end: f64,
    /// Control period Tc = RK4 step (s).
    pub period: f64,
    /// The controller's nominal model.
    pub nominal: &'a mut dyn Dynamics<3>,
    /// Whether docs/SPEC.md's external disturbance acts on the plant.
    pub disturbance: bool,
}

/// What a run measured.
pub struct Outcome {
    /// Per coordinate: the last sample time at which `|e_i| > delta` (0 if never).
    pub last_above: [f64; 3],
    /// Largest `|e_i|` over `t >= 5 s`.
    pub max_after_5s: [f64; 3],
    /// Largest `|tau_i|` over the run (N·m).
    pub peak_torque: [f64; 3],
    /// Number of samples.
    pub samples: usize,
}

/// Runs `controller` on the paper's robot from rest at `q0`: zero-order-hold torque, one RK4 step
/// per control period, the controller's adaptive states advanced inside `update`.
pub fn run<C: Controller<3> + ?Sized>(
    controller: &mut C, opts: &mut Run<'_>,
    mut observe: impl FnMut(f64, &Vector<3>, &Vector<3>, &C),
) -> Result<Outcome, ControlError> {
    let mut plant = paper_robot();
    let delta = 1e-3;
    let mut q = opts.q0;
    let mut qdot = Vector::<3>::zeros();
    let mut tau = Vector::<3>::zeros();
    let mut out = Outcome {
        last_above: [0.0; 3],
        max_after_5s: [0.0; 3],
        peak_torque: [0.0; 3],
        samples: 0,
    };
    let h = opts.period;
    let steps = (opts.t_end / h).round() as usize;
    let mut accel = |t: f64, q: &Vector<3>, qd: &Vector<3>, tau: &Vector<3>| {
        let mut total = *tau;
        if opts.disturbance {
            total += disturbance(t);
        }
        let mut a = Vector::<3>::zeros();
        forward_dynamics(&mut plant, q, qd, &total, &mut a).expect("plant dynamics");
        a
    };
    for k in 0..=steps {
        let t = k as f64 * h;
        let (q_d, qdot_d, qddot_d) = reference(t);
        let e = q - q_d;
        for i in 0..3 {
            if e[i].abs() > delta {
                out.last_above[i] = t;
            }
            if t >= 5.0 {
                out.max_after_5s[i] = out.max_after_5s[i].max(e[i].abs());
            }
        }
        if k == steps {
            break;
        }
        let input = ControlInput {
            t,
            q,
            qdot,
            q_d,
            qdot_d,
            qddot_d,
        };
        controller.update(&input, &mut *opts.nominal, h, &mut tau)?;
        for i in 0..3 {
            out.peak_torque[i] = out.peak_torque[i].max(tau[i].abs());
        }
        observe(t, &e, &tau, controller);
        // RK4 on (q, qdot) with tau held.
        rk4_second_order(|t, q, qd| accel(t, q, qd, &tau), t, h, &mut q, &mut qdot);
        out.samples += 1;
    }
    Ok(out)
}

/// `sign(x)` with `sign(0) = 0` (docs/SPEC.md notation), written here independently of the
/// crates' own `math::sign`.
pub fn sgn(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// `sig(x)^a = |x|^a sign(x)` (docs/SPEC.md notation), independently of `math::sig`.
pub fn sig(x: f64, a: f64) -> f64 {
    x.abs().powf(a) * sgn(x)
}

/// The sample of the hand-checked adaptive steps: `e = 0`, `edot = 1` on every coordinate.
///
/// Then `s = 0 + 0 + 1 * sig(1)^(5/3) = 1`, `b2 g2 |edot|^(g2-1) = 5/3`, network input
/// `x = (0, 1, 1)`.
pub fn unit_rate_sample() -> ControlInput<3> {
    ControlInput {
        t: 0.0,
        q: Vector::zeros(),
        qdot: Vector::repeat(1.0),
        q_d: Vector::zeros(),
        qdot_d: Vector::zeros(),
        qddot_d: Vector::zeros(),
    }
}
