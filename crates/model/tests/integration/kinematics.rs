//! Positions (docs/SPEC.md §1 geometry): the system CoM is at the origin, chain points are link lengths
//! apart, each body CoM sits on its link at `Lci` from its joint, and the paper's robot at
//! `q = 0` lies along +x at hand-computed coordinates.
//!
//! Derivation. `c_i = f_i - f_cm` with `f_cm = (1/M) sum m_i f_i`, so
//! `sum_i m_i c_i = sum_i m_i f_i - M f_cm = 0` for every `q`. Joint 1 is `L0 u(phi_0)` from the
//! base CoM, joint i + 1 is `Li u(phi_i)` from joint i, and link i's CoM is `Lci u(phi_i)` from
//! joint i: the differences of consecutive points are known vectors, not just known lengths.
//! The last test ties positions to `D`: the kinetic energy of the bodies' velocities, taken by
//! central differences of `positions()`, equals `1/2 qdot^T D qdot`.

use approx::relative_eq;
use proptest::prelude::*;
use spacearm_model::{ChainParams, PlanarChain, Point2, Vector};

fn unit(angle: f64) -> Point2 {
    Point2::new(angle.cos(), angle.sin())
}

fn check_geometry<const N: usize>(
    params: ChainParams<N>, q: Vector<N>,
) -> Result<(), TestCaseError> {
    let chain = PlanarChain::new(params);
    let pos = chain.positions(&q);
    let (m, l, lc) = (params.masses(), params.lengths(), params.com_offsets());
    let reach: f64 = l.iter().sum();
    let eps = 1e-13 * reach;

    let moment = (0..N).fold(Point2::zeros(), |acc, i| acc + m[i] * pos.body_com[i]);
    prop_assert!(
        moment.norm() <= eps * params.total_mass(),
        "system CoM is not at the origin: sum m_i c_i = {moment}"
    );

    let mut phi = 0.0;
    let mut joint = pos.body_com[0];
    for i in 0..N {
        phi += q[i];
        let direction = unit(phi);
        if i >= 1 {
            let on_link = joint + lc[i] * direction;
            prop_assert!(
                relative_eq!(pos.body_com[i], on_link, epsilon = eps),
                "body {i} CoM {} is not Lc{i} = {} along link {i} from its joint {joint}",
                pos.body_com[i],
                lc[i]
            );
        }
        let step = pos.chain[i] - joint;
        prop_assert!(
            relative_eq!(step.norm(), l[i], epsilon = eps),
            "chain point {i} is {} from the previous one, expected L{i} = {}",
            step.norm(),
            l[i]
        );
        prop_assert!(
            relative_eq!(step, l[i] * direction, epsilon = eps),
            "chain segment {i} = {step} is not along phi_{i} = {phi}"
        );
        joint = pos.chain[i];
    }
    prop_assert_eq!(chain.base_position(&q), pos.body_com[0]);
    prop_assert_eq!(chain.end_effector(&q), pos.chain[N - 1]);
    Ok(())
}

fn check_velocity_kinematics<const N: usize>(
    params: ChainParams<N>, q: Vector<N>, qdot: Vector<N>,
) -> Result<(), TestCaseError> {
    let chain = PlanarChain::new(params);
    // Central difference of c_i(q + s qdot) at s = 0; positions are smooth and O(reach), so the
    // relative error is about h^2 |qdot|^2 + eps / h, below 1e-8 for h = 1e-5.
    let h = 1e-5;
    let ahead = chain.positions(&(q + h * qdot));
    let behind = chain.positions(&(q - h * qdot));
    let mut energy = 0.0;
    let mut phidot = 0.0;
    for i in 0..N {
        let v = (ahead.body_com[i] - behind.body_com[i]) / (2.0 * h);
        phidot += qdot[i];
        energy += 0.5 * params.masses()[i] * v.norm_squared()
            + 0.5 * params.inertias()[i] * phidot * phidot;
    }
    let expected = chain.kinetic_energy(&q, &qdot);
    prop_assert!(
        relative_eq!(energy, expected, epsilon = 1e-12, max_relative = 1e-7),
        "kinetic energy from positions {energy} vs 1/2 qdot^T D qdot {expected}"
    );
    Ok(())
}

macro_rules! kinematics_for {
    ($($geometry:ident, $velocity:ident: $n:literal;)*) => {
        proptest! {
            #![proptest_config(crate::common::config(64))]
            $(
                #[test]
                fn $geometry(params in crate::common::params::<$n>(), q in crate::common::angles::<$n>()) {
                    check_geometry(params, q)?;
                }

                #[test]
                fn $velocity(
                    params in crate::common::params::<$n>(),
                    q in crate::common::angles::<$n>(),
                    qdot in crate::common::rates::<$n>(),
                ) {
                    check_velocity_kinematics(params, q, qdot)?;
                }
            )*
        }
    };
}

kinematics_for! {
    geometry_one_link, energy_from_positions_one_link: 2;
    geometry_two_links, energy_from_positions_two_links: 3;
    geometry_five_links, energy_from_positions_five_links: 6;
}

/// The paper's robot at `q = 0`, by hand. Relative to the base CoM the bodies sit at
/// `f = (0, 1.5, 2.5)` m along x (`L0 = 1`, then `Lc1 = 0.5`; `L0 + L1 + Lc2 = 2.5`), so
/// `f_cm = (40·0 + 4·1.5 + 3·2.5) / 47 = 13.5/47 m`. Subtracting it:
/// base CoM `-13.5/47`, joint 1 `33.5/47`, link-1 CoM `57/47`, joint 2 `80.5/47`,
/// link-2 CoM `104/47`, end-effector `127.5/47` (m), all with `y = 0`.
#[test]
fn paper_robot_at_zero_lies_along_x() {
    let chain = PlanarChain::new(ChainParams::paper());
    let pos = chain.positions(&Vector::<3>::zeros());
    let x = |v: f64| Point2::new(v / 47.0, 0.0);
    let expect_com = [x(-13.5), x(57.0), x(104.0)];
    let expect_chain = [x(33.5), x(80.5), x(127.5)];
    for i in 0..3 {
        assert!(
            relative_eq!(
                pos.body_com[i],
                expect_com[i],
                epsilon = 1e-15,
                max_relative = 1e-15
            ),
            "body {i} CoM {} vs {}",
            pos.body_com[i],
            expect_com[i]
        );
        assert!(
            relative_eq!(
                pos.chain[i],
                expect_chain[i],
                epsilon = 1e-15,
                max_relative = 1e-15
            ),
            "chain point {i} {} vs {}",
            pos.chain[i],
            expect_chain[i]
        );
    }
    assert_eq!(chain.base_position(&Vector::<3>::zeros()), pos.body_com[0]);
    assert_eq!(chain.end_effector(&Vector::<3>::zeros()), pos.chain[2]);
}

/// Turning the base attitude turns the whole configuration rigidly about the (fixed) CoM.
#[test]
fn base_attitude_rotates_everything_about_the_com() {
    let chain = PlanarChain::new(ChainParams::paper());
    let q = Vector::<3>::new(0.0, 0.8, -1.9);
    let turn = 0.65;
    let turned = chain.positions(&Vector::<3>::new(turn, q[1], q[2]));
    let pos = chain.positions(&q);
    let rot = nalgebra::Rotation2::new(turn);
    for i in 0..3 {
        assert!(relative_eq!(
            turned.body_com[i],
            rot * pos.body_com[i],
            epsilon = 1e-14
        ));
        assert!(relative_eq!(
            turned.chain[i],
            rot * pos.chain[i],
            epsilon = 1e-14
        ));
    }
}
