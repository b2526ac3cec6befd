//! `PlanarChain::angular_momentum` against values that do not come from the model: the rows of
//! docs/SPEC.md §1.5's inertia matrices, and a second formulation written here from the geometry
//! of docs/SPEC.md §1.1–1.2 (the sum of each body's orbital and spin angular momentum about the
//! system centre of mass). The conservation test only checks that the value does not change, so
//! a constant passes it; these do not.
//!
//! The second formulation. With `phi_k = q0 + … + qk`, `u(a) = [cos a, sin a]` and
//! `u'(a) = [-sin a, cos a]`:
//!
//! ```text
//! f_0 = 0,  f_i = L0 u(phi_0) + sum_{k=1}^{i-1} Lk u(phi_k) + Lci u(phi_i)
//! fdot_i = L0 phidot_0 u'(phi_0) + sum_{k=1}^{i-1} Lk phidot_k u'(phi_k) + Lci phidot_i u'(phi_i)
//! c_i = f_i - (1/M) sum_j m_j f_j,  cdot_i = fdot_i - (1/M) sum_j m_j fdot_j
//! L = sum_i [ m_i (c_i x cdot_i) + I_i phidot_i ],  with a x b = a_x b_y - a_y b_x.
//! ```

use spacearm_model::{ChainParams, PlanarChain, Vector};

/// The angular momentum about the system centre of mass from the bodies' motion (see above).
fn momentum_from_geometry<const N: usize>(
    p: &ChainParams<N>, q: &Vector<N>, qdot: &Vector<N>,
) -> f64 {
    let (m, inertia, l, lc) = (p.masses(), p.inertias(), p.lengths(), p.com_offsets());
    let mut phi = [0.0; N];
    let mut phidot = [0.0; N];
    let (mut a, mut ad) = (0.0, 0.0);
    for k in 0..N {
        a += q[k];
        ad += qdot[k];
        phi[k] = a;
        phidot[k] = ad;
    }
    let u = |a: f64| [a.cos(), a.sin()];
    let du = |a: f64, w: f64| [-w * a.sin(), w * a.cos()];
    let mut f = vec![[0.0; 2]; N];
    let mut fd = vec![[0.0; 2]; N];
    for i in 1..N {
        // (lever, angle index) of every unit vector in body i's position.
        let mut levers = vec![(l[0], 0)];
        levers.extend((1..i).map(|k| (l[k], k)));
        levers.push((lc[i], i));
        for (len, k) in levers {
            let (v, dv) = (u(phi[k]), du(phi[k], phidot[k]));
            for x in 0..2 {
                f[i][x] += len * v[x];
                fd[i][x] += len * dv[x];
            }
        }
    }
    let total: f64 = m.iter().sum();
    let mut cm = [0.0; 2];
    let mut cmd = [0.0; 2];
    for i in 0..N {
        for x in 0..2 {
            cm[x] += m[i] * f[i][x] / total;
            cmd[x] += m[i] * fd[i][x] / total;
        }
    }
    (0..N)
        .map(|i| {
            let c = [f[i][0] - cm[0], f[i][1] - cm[1]];
            let cd = [fd[i][0] - cmd[0], fd[i][1] - cmd[1]];
            m[i] * (c[0] * cd[1] - c[1] * cd[0]) + inertia[i] * phidot[i]
        })
        .sum()
}

#[test]
fn paper_robot_momentum_is_row_zero_of_specs_inertia_matrix_times_qdot() {
    // docs/SPEC.md §1.3: the angular momentum about the CoM is (D qdot)_0. Row 0 of D at the
    // §1.5 test vectors, typed in from SPEC, times qdot:
    let chain = PlanarChain::new(ChainParams::paper());
    let cases = [
        // State 1, q = 0, one rate at a time: L = D00, D01, -D02.
        ([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], 43.54234042553191),
        ([0.0, 0.0, 0.0], [0.0, 1.0, 0.0], 15.382978723404255),
        ([0.0, 0.0, 0.0], [0.0, 0.0, -1.0], -4.819148936170213),
        // State 2.
        (
            [0.1, 0.2, 0.3],
            [0.3, -0.2, 0.5],
            42.94040289772697 * 0.3 - 15.022141849180787 * 0.2 + 4.603003245283735 * 0.5,
        ),
        // State 3.
        (
            [2.0, -1.0, 0.7],
            [1.0, 0.5, -2.0],
            38.88556205617392 * 1.0 + 12.739378002532122 * 0.5 - 4.446920152052321 * 2.0,
        ),
    ];
    for (q, qdot, expected) in cases {
        let (q, qdot) = (Vector::<3>::from(q), Vector::<3>::from(qdot));
        let got = chain.angular_momentum(&q, &qdot);
        assert!(
            (got - expected).abs() <= 1e-12 * expected.abs(),
            "q = {q:?}, qdot = {qdot:?}: {got} != {expected}"
        );
        // The geometric formulation agrees with SPEC's numbers too (a check of this test).
        let geo = momentum_from_geometry(chain.params(), &q, &qdot);
        assert!((geo - expected).abs() <= 1e-12 * expected.abs(), "{geo}");
    }
    // At rest there is no momentum.
    let zero = Vector::<3>::zeros();
    assert_eq!(chain.angular_momentum(&Vector::repeat(0.4), &zero), 0.0);
}

#[test]
fn four_body_chain_momentum_matches_the_sum_over_bodies() {
    // A base and three unequal links, at states where every body moves.
    let params = ChainParams::<4>::new(
        [30.0, 5.0, 2.5, 1.2],
        [9.0, 0.8, 0.4, 0.1],
        [0.7, 1.3, 0.9, 0.6],
        [0.0, 0.4, 0.55, 0.3],
    )
    .unwrap();
    let chain = PlanarChain::new(params);
    for (q, qdot) in [
        ([0.3, -1.1, 0.8, 2.4], [0.5, -0.7, 1.9, -0.3]),
        ([-2.0, 0.4, -0.9, 0.1], [-1.2, 0.0, 0.6, 2.2]),
        ([1.0, 1.0, 1.0, 1.0], [0.0, 0.0, 0.0, -3.0]),
    ] {
        let (q, qdot) = (Vector::<4>::from(q), Vector::<4>::from(qdot));
        let expected = momentum_from_geometry(&params, &q, &qdot);
        let got = chain.angular_momentum(&q, &qdot);
        assert!(
            (got - expected).abs() <= 1e-12 * (1.0 + expected.abs()),
            "q = {q:?}, qdot = {qdot:?}: {got} != {expected}"
        );
        // Momentum is linear in the rates: doubling them doubles it, reversing them negates it.
        let twice = chain.angular_momentum(&q, &(2.0 * qdot));
        assert!((twice - 2.0 * expected).abs() <= 1e-12 * (1.0 + expected.abs()));
        let back = chain.angular_momentum(&q, &(-qdot));
        assert!((back + expected).abs() <= 1e-12 * (1.0 + expected.abs()));
    }
}
