//! With `tau = tau_d = 0` the kinetic energy and the angular momentum about the system CoM,
//! `(D qdot)_0`, stay constant (docs/SPEC.md §1), checked over 100 s of RK4 at `dt = 1e-3 s`.
//!
//! Derivation. Energy: `dT/dt = qdot^T D qddot + 1/2 qdot^T Ddot qdot
//! = qdot^T (tau - H qdot) + 1/2 qdot^T Ddot qdot = qdot^T tau + 1/2 qdot^T (Ddot - 2H) qdot`,
//! and the last term vanishes because `Ddot - 2H` is skew; so `tau = 0` gives `dT/dt = 0`.
//! Momentum: `D` does not depend on `q0`, so `q0` is cyclic and Lagrange's equation for it reads
//! `d/dt (dT/dq0dot) = d/dt (D qdot)_0 = tau_0 = 0`. Rotating `q0` turns the whole system
//! rigidly about its fixed CoM, so `(D qdot)_0` is the total angular momentum about the CoM.
//!
//! Bound. RK4's local error is `O((omega dt)^5)`; with rates below 1 rad/s and `dt = 1e-3 s`
//! that is under `1e-15` per step, so over `1e5` steps truncation stays below `1e-10` relative
//! and the drift is in practice round-off (measured: about `5e-14` for both quantities, printed
//! by each test). Asserted: relative drift below `1e-10` of the initial value for both.

use spacearm_model::{
    ChainParams, Dynamics, PlanarChain, TwoLinkClosedForm, Vector, forward_dynamics,
};
use spacearm_test_support::{relative_error, rk4_second_order};

const DT: f64 = 1e-3;
const STEPS: usize = 100_000;
const BOUND: f64 = 1e-10;

/// Integrates the free system and returns the largest relative drift of `(T, (D qdot)_0)`.
fn free_drift<const N: usize>(
    model: &(impl Dynamics<N> + Clone), angular_momentum: impl Fn(&Vector<N>, &Vector<N>) -> f64,
    mut q: Vector<N>, mut qdot: Vector<N>,
) -> (f64, f64) {
    let (mut energy_model, mut model) = (model.clone(), model.clone());
    let mut energy = |q: &Vector<N>, qdot: &Vector<N>| {
        spacearm_model::kinetic_energy(&mut energy_model, q, qdot)
    };
    let (t0, l0) = (energy(&q, &qdot), angular_momentum(&q, &qdot));
    assert!(
        t0 > 0.1 && l0.abs() > 0.1,
        "start from a state that moves: T = {t0}, L = {l0}"
    );
    let zero = Vector::<N>::zeros();
    let mut accel = |_t: f64, q: &Vector<N>, qdot: &Vector<N>| {
        let mut qddot = Vector::<N>::zeros();
        forward_dynamics(&mut model, q, qdot, &zero, &mut qddot)
            .expect("finite, positive definite");
        qddot
    };
    let (mut energy_drift, mut momentum_drift) = (0.0_f64, 0.0_f64);
    for step in 0..STEPS {
        rk4_second_order(&mut accel, step as f64 * DT, DT, &mut q, &mut qdot);
        energy_drift = energy_drift.max(relative_error(energy(&q, &qdot), t0));
        momentum_drift = momentum_drift.max(relative_error(angular_momentum(&q, &qdot), l0));
    }
    assert!(q.iter().chain(qdot.iter()).all(|v| v.is_finite()));
    (energy_drift, momentum_drift)
}

fn assert_conserved(label: &str, (energy, momentum): (f64, f64)) {
    eprintln!(
        "{label}: 100 s RK4 dt = {DT}: max relative drift energy {energy:.3e}, angular momentum {momentum:.3e}"
    );
    assert!(
        energy < BOUND,
        "{label}: energy drift {energy:e} >= {BOUND:e}"
    );
    assert!(
        momentum < BOUND,
        "{label}: momentum drift {momentum:e} >= {BOUND:e}"
    );
}

#[test]
fn paper_robot_conserves_energy_and_angular_momentum() {
    let chain = PlanarChain::new(ChainParams::paper());
    let q = Vector::<3>::new(0.3, 0.5, -0.4);
    let qdot = Vector::<3>::new(0.2, -0.5, 0.8);
    let drift = free_drift(&chain, |q, qd| chain.angular_momentum(q, qd), q, qdot);
    assert_conserved("paper robot, PlanarChain<3>", drift);
}

#[test]
fn paper_robot_closed_form_conserves_energy_and_angular_momentum() {
    let closed = TwoLinkClosedForm::new(ChainParams::paper());
    let chain = PlanarChain::new(ChainParams::paper());
    let q = Vector::<3>::new(0.3, 0.5, -0.4);
    let qdot = Vector::<3>::new(0.2, -0.5, 0.8);
    let drift = free_drift(&closed, |q, qd| chain.angular_momentum(q, qd), q, qdot);
    assert_conserved("paper robot, TwoLinkClosedForm", drift);
}

#[test]
fn four_link_chain_conserves_energy_and_angular_momentum() {
    let params = crate::common::four_link_params();
    let chain = PlanarChain::new(params);
    let q = Vector::<5>::new(0.3, 0.5, -0.4, 1.1, -0.7);
    let qdot = Vector::<5>::new(0.2, -0.5, 0.8, -0.6, 1.0);
    let drift = free_drift(&chain, |q, qd| chain.angular_momentum(q, qd), q, qdot);
    assert_conserved("4-link chain, PlanarChain<5>", drift);
}
