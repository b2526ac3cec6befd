//! The reduced free-floating model (`PlanarChain`, base translation eliminated) agrees with an
//! independently written full model that keeps the base position `(x0, y0)` as coordinates
//! (docs/SPEC.md §1: "the reduced model agrees with the full (x0, y0, q) model started at zero linear
//! momentum").
//!
//! The full model, written here from the geometry only. Coordinates `x = [x0, y0, q0, …, qn]`.
//! Walking out from the base CoM `(x0, y0)`: joint 1 is at `L0 u(phi_0)` from it, link i's CoM at
//! `Lci u(phi_i)` from joint i, joint i + 1 at `Li u(phi_i)` from joint i. Its Jacobian is the
//! geometric one: translating the base moves every body by the same vector, and `q_j` turns
//! bodies `j…n` rigidly about its pivot `p_j` (the base CoM for `j = 0`, joint j otherwise), so
//! `d c_i / d q_j = e_z × (c_i - p_j)` for `j <= i` and 0 otherwise; body i turns at
//! `phidot_i = a_i · xdot`. Equations of motion by Kane's method (projected Newton–Euler):
//!
//! ```text
//! sum_i [ m_i J_i^T (J_i xddot + b_i) + I_i a_i a_i^T xddot ] = [0, 0, tau],
//! b_i = (J_i-dot) xdot = -(L0 phidot_0^2 u(phi_0) + sum_{1<=k<i} Lk phidot_k^2 u(phi_k)
//!                         + Lci phidot_i^2 u(phi_i))     (centripetal; planar angular rates)
//! ```
//!
//! It shares nothing with `PlanarChain` but the parameter values: no `G`/`W` coefficients, no
//! Christoffel shortcut, no elimination of the base. Linear momentum `sum_i m_i J_i xdot` is
//! conserved (no external force), so when it starts at 0 with the system CoM at the origin, the
//! CoM stays there and the `q` motion must be the reduced model's. Both are integrated by the
//! same RK4; they differ only by each one's `O(dt^4)` discretisation and round-off.

use nalgebra::{SMatrix, SVector};
use spacearm_model::{ChainParams, PlanarChain, Point2, Vector, forward_dynamics};

/// Full model of a base plus `N - 1` links on `F = N + 2` coordinates `[x0, y0, q0, …, qn]`.
struct FullModel<const N: usize, const F: usize> {
    masses: [f64; N],
    inertias: [f64; N],
    lengths: [f64; N],
    com_offsets: [f64; N],
}

/// Body CoMs, their Jacobians `d c_i / d x` and centripetal accelerations `b_i` at a state.
struct Bodies<const N: usize, const F: usize> {
    com: [Point2; N],
    jacobian: [SMatrix<f64, 2, F>; N],
    bias: [Point2; N],
}

fn unit(angle: f64) -> Point2 {
    Point2::new(angle.cos(), angle.sin())
}

/// `e_z × v` in the plane.
fn perp(v: Point2) -> Point2 {
    Point2::new(-v.y, v.x)
}

impl<const N: usize, const F: usize> FullModel<N, F> {
    fn new(params: &ChainParams<N>) -> Self {
        const { assert!(F == N + 2, "F counts the base translation and the N angles") };
        Self {
            masses: *params.masses(),
            inertias: *params.inertias(),
            lengths: *params.lengths(),
            com_offsets: *params.com_offsets(),
        }
    }

    fn bodies(&self, x: &SVector<f64, F>, xdot: &SVector<f64, F>) -> Bodies<N, F> {
        let base = Point2::new(x[0], x[1]);
        let mut com = [Point2::zeros(); N];
        let mut pivot = [Point2::zeros(); N];
        let mut bias = [Point2::zeros(); N];
        com[0] = base;
        pivot[0] = base;
        let (mut phi, mut phidot) = (x[2], xdot[2]);
        // Joint 1, and its centripetal acceleration from the base's rotation.
        let mut joint = base + self.lengths[0] * unit(phi);
        let mut joint_bias = -self.lengths[0] * phidot * phidot * unit(phi);
        for i in 1..N {
            phi += x[2 + i];
            phidot += xdot[2 + i];
            pivot[i] = joint;
            let spin = phidot * phidot * unit(phi);
            com[i] = joint + self.com_offsets[i] * unit(phi);
            bias[i] = joint_bias - self.com_offsets[i] * spin;
            joint += self.lengths[i] * unit(phi);
            joint_bias -= self.lengths[i] * spin;
        }
        let mut jacobian = [SMatrix::<f64, 2, F>::zeros(); N];
        for (i, jac) in jacobian.iter_mut().enumerate() {
            jac[(0, 0)] = 1.0;
            jac[(1, 1)] = 1.0;
            for j in 0..=i {
                let column = perp(com[i] - pivot[j]);
                jac[(0, 2 + j)] = column.x;
                jac[(1, 2 + j)] = column.y;
            }
        }
        Bodies {
            com,
            jacobian,
            bias,
        }
    }

    /// `a_i`: body i's angular rate is `a_i · xdot`.
    fn rate_row(i: usize) -> SVector<f64, F> {
        SVector::<f64, F>::from_fn(|k, _| if (2..=2 + i).contains(&k) { 1.0 } else { 0.0 })
    }

    fn mass_matrix(&self, bodies: &Bodies<N, F>) -> SMatrix<f64, F, F> {
        let mut m = SMatrix::<f64, F, F>::zeros();
        for i in 0..N {
            let a = Self::rate_row(i);
            m += self.masses[i] * bodies.jacobian[i].transpose() * bodies.jacobian[i]
                + self.inertias[i] * a * a.transpose();
        }
        m
    }

    /// `xddot` for joint torques `tau` (no force on the base translation).
    fn accel(
        &self, x: &SVector<f64, F>, xdot: &SVector<f64, F>, tau: &Vector<N>,
    ) -> SVector<f64, F> {
        let bodies = self.bodies(x, xdot);
        let mut rhs = SVector::<f64, F>::zeros();
        for k in 0..N {
            rhs[2 + k] = tau[k];
        }
        for i in 0..N {
            rhs -= self.masses[i] * bodies.jacobian[i].transpose() * bodies.bias[i];
        }
        self.mass_matrix(&bodies)
            .cholesky()
            .expect("full mass matrix is SPD")
            .solve(&rhs)
    }

    /// Total linear momentum `sum_i m_i J_i xdot` (kg·m/s) and `sum_i m_i |c_i dot|`, its scale.
    fn linear_momentum(&self, x: &SVector<f64, F>, xdot: &SVector<f64, F>) -> (Point2, f64) {
        let bodies = self.bodies(x, xdot);
        let (mut p, mut scale) = (Point2::zeros(), 0.0);
        for i in 0..N {
            let v = bodies.jacobian[i] * xdot;
            p += self.masses[i] * v;
            scale += self.masses[i] * v.norm();
        }
        (p, scale)
    }

    /// The full state for angles `q`, rates `qdot`: system CoM at the origin, zero momentum.
    fn start(&self, q: &Vector<N>, qdot: &Vector<N>) -> (SVector<f64, F>, SVector<f64, F>) {
        let mut x = SVector::<f64, F>::zeros();
        let mut xdot = SVector::<f64, F>::zeros();
        for k in 0..N {
            x[2 + k] = q[k];
            xdot[2 + k] = qdot[k];
        }
        let total: f64 = self.masses.iter().sum();
        let bodies = self.bodies(&x, &xdot);
        let cm = (0..N).fold(Point2::zeros(), |acc, i| {
            acc + self.masses[i] * bodies.com[i]
        }) / total;
        let (p, _) = self.linear_momentum(&x, &xdot);
        x[0] = -cm.x;
        x[1] = -cm.y;
        xdot[0] = -p.x / total;
        xdot[1] = -p.y / total;
        (x, xdot)
    }
}

/// Largest differences seen over the run.
#[derive(Debug, Default)]
struct Report {
    q: f64,
    qdot: f64,
    base: f64,
    momentum: f64,
    momentum_relative: f64,
}

/// Integrates the reduced model built from `reduced_params` and the full model built from
/// `params` side by side under the same torques, recording their largest differences.
fn run<const N: usize, const F: usize>(
    params: ChainParams<N>, reduced_params: ChainParams<N>, q0: Vector<N>, qdot0: Vector<N>,
    tau: impl Fn(f64) -> Vector<N>, dt: f64, duration: f64,
) -> Report {
    let reduced = PlanarChain::new(reduced_params);
    let mut reduced_dynamics = reduced.clone();
    let full = FullModel::<N, F>::new(&params);
    let (mut q, mut qdot) = (q0, qdot0);
    let (mut x, mut xdot) = full.start(&q0, &qdot0);
    let mut reduced_accel = |t: f64, q: &Vector<N>, qdot: &Vector<N>| {
        let mut qddot = Vector::<N>::zeros();
        forward_dynamics(&mut reduced_dynamics, q, qdot, &tau(t), &mut qddot)
            .expect("reduced model");
        qddot
    };
    let mut full_accel =
        |t: f64, x: &SVector<f64, F>, xdot: &SVector<f64, F>| full.accel(x, xdot, &tau(t));
    let steps = (duration / dt).round() as usize;
    let mut report = Report::default();
    let mut observe =
        |q: &Vector<N>, qdot: &Vector<N>, x: &SVector<f64, F>, xdot: &SVector<f64, F>| {
            for k in 0..N {
                report.q = report.q.max((x[2 + k] - q[k]).abs());
                report.qdot = report.qdot.max((xdot[2 + k] - qdot[k]).abs());
            }
            let base = Point2::new(x[0], x[1]);
            report.base = report.base.max((base - reduced.base_position(q)).norm());
            let (p, scale) = full.linear_momentum(x, xdot);
            report.momentum = report.momentum.max(p.norm());
            report.momentum_relative = report.momentum_relative.max(p.norm() / scale);
        };
    observe(&q, &qdot, &x, &xdot);
    for step in 0..steps {
        let t = step as f64 * dt;
        spacearm_test_support::rk4_second_order(&mut reduced_accel, t, dt, &mut q, &mut qdot);
        spacearm_test_support::rk4_second_order(&mut full_accel, t, dt, &mut x, &mut xdot);
        observe(&q, &qdot, &x, &xdot);
    }
    report
}

fn assert_agrees(label: &str, r: &Report) {
    eprintln!(
        "{label}: max |q_full - q_reduced| = {:.3e} rad, max |qdot_full - qdot_reduced| = {:.3e} rad/s, \
         max |base_full - base_position(q)| = {:.3e} m, max |P_full| = {:.3e} kg·m/s ({:.3e} of sum m_i |v_i|)",
        r.q, r.qdot, r.base, r.momentum, r.momentum_relative
    );
    assert!(
        r.q < 1e-8,
        "{label}: q trajectories differ by {:e} rad",
        r.q
    );
    assert!(
        r.qdot < 1e-8,
        "{label}: qdot trajectories differ by {:e} rad/s",
        r.qdot
    );
    assert!(
        r.base < 1e-8,
        "{label}: base positions differ by {:e} m",
        r.base
    );
    // Linear momentum is conserved exactly in continuous time; RK4 and round-off leave it at
    // about 1e-12 kg·m/s here. Bound: 1e-10 of the momentum scale sum_i m_i |c_i dot|.
    assert!(
        r.momentum_relative < 1e-10,
        "{label}: linear momentum {:e} kg·m/s ({:e} relative)",
        r.momentum,
        r.momentum_relative
    );
}

/// The open-loop torques (N·m) applied to the paper robot's three coordinates.
fn paper_torques(t: f64) -> Vector<3> {
    Vector::<3>::new(
        3.0 * (1.3 * t).sin(),
        2.0 * (0.7 * t).cos(),
        -1.5 * (2.1 * t).sin() + 0.5,
    )
}

#[test]
fn paper_robot_full_and_reduced_models_agree() {
    let tau = paper_torques;
    let report = run::<3, 5>(
        ChainParams::paper(),
        ChainParams::paper(),
        Vector::<3>::new(0.3, 0.5, -0.4),
        Vector::<3>::new(0.2, -0.5, 0.8),
        tau,
        1e-3,
        10.0,
    );
    assert_agrees("paper robot, 10 s, dt = 1e-3", &report);
}

#[test]
fn four_link_chain_full_and_reduced_models_agree() {
    let params = crate::common::four_link_params();
    let tau = |t: f64| {
        Vector::<5>::new(
            3.0 * (1.3 * t).sin(),
            2.0 * (0.7 * t).cos(),
            -1.5 * (2.1 * t).sin() + 0.5,
            0.6 * (1.7 * t).sin(),
            -0.2 * (0.9 * t).cos(),
        )
    };
    let report = run::<5, 7>(
        params,
        params,
        Vector::<5>::new(0.3, 0.5, -0.4, 1.1, -0.7),
        Vector::<5>::new(0.2, -0.5, 0.8, -0.6, 1.0),
        tau,
        1e-3,
        10.0,
    );
    assert_agrees("4-link chain, 10 s, dt = 1e-3", &report);
}

/// The comparison is not vacuous: a reduced model whose link-2 mass is off by one part in a
/// million already separates from the full model by far more than the 1e-8 rad bound.
#[test]
fn comparison_detects_a_one_ppm_model_error() {
    let params = ChainParams::paper();
    let off = params.perturbed([0.0, 0.0, 1e-6], [0.0; 3]).expect("valid");
    let report = run::<3, 5>(
        params,
        off,
        Vector::<3>::new(0.3, 0.5, -0.4),
        Vector::<3>::new(0.2, -0.5, 0.8),
        paper_torques,
        1e-3,
        10.0,
    );
    eprintln!(
        "1 ppm mass error: max |q_full - q_reduced| = {:.3e} rad",
        report.q
    );
    assert!(
        report.q > 1e-7,
        "a 1 ppm mass error went unnoticed: {:e} rad",
        report.q
    );
}
