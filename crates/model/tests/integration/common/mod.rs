//! Helpers shared by the invariant tests: random valid parameters and states for proptest (the
//! numeric helpers and the reference RK4 are `spacearm_test_support`'s). Not every test file
//! uses every helper.
#![allow(dead_code)]

use nalgebra::SVector;
use proptest::prelude::*;
use spacearm_model::ChainParams;

/// A proptest configuration with `cases` cases that stores failing seeds beside the test file
/// (`tests/integration/<name>.proptest-regressions`); the default looks for a `lib.rs` above
/// `tests/` and warns. `PROPTEST_DISABLE_FAILURE_PERSISTENCE` (set by `scripts/mutants.sh`, whose
/// mutants fail on purpose) stores nothing.
pub fn config(cases: u32) -> ProptestConfig {
    let persist = std::env::var_os("PROPTEST_DISABLE_FAILURE_PERSISTENCE").is_none();
    ProptestConfig {
        cases,
        failure_persistence: persist.then(|| {
            Box::new(proptest::test_runner::FileFailurePersistence::WithSource(
                "proptest-regressions",
            )) as Box<dyn proptest::test_runner::FailurePersistence>
        }),
        ..ProptestConfig::default()
    }
}

/// The paper's robot with two more links (0.8 m of 2 kg and 0.5 m of 1 kg): the base plus
/// four links, for the tests that need more than the paper's two.
pub fn four_link_params() -> ChainParams<5> {
    ChainParams::new(
        [40.0, 4.0, 3.0, 2.0, 1.0],
        [16.67, 1.5, 1.5, 0.4, 0.1],
        [1.0, 1.0, 1.0, 0.8, 0.5],
        [0.0, 0.5, 0.5, 0.3, 0.25],
    )
    .expect("valid")
}

/// Random valid parameters for a base plus `N - 1` links, spanning two orders of magnitude:
/// masses 0.5…50 kg, inertias 0.05…20 kg·m², lengths 0.2…2 m, and each `Lci` anywhere on its
/// link (`Lci = frac · Li`, `frac` in [0, 1], so the bound `Lci <= Li` holds exactly).
pub fn params<const N: usize>() -> impl Strategy<Value = ChainParams<N>> {
    (
        proptest::array::uniform::<_, N>(0.5f64..50.0),
        proptest::array::uniform::<_, N>(0.05f64..20.0),
        proptest::array::uniform::<_, N>(0.2f64..2.0),
        proptest::array::uniform::<_, N>(0.0f64..=1.0),
    )
        .prop_map(|(masses, inertias, lengths, frac)| {
            let mut com = [0.0; N];
            for i in 1..N {
                com[i] = frac[i] * lengths[i];
            }
            ChainParams::new(masses, inertias, lengths, com)
                .expect("generated parameters are valid")
        })
}

/// A random configuration (rad): every coordinate in [-4, 4], more than a full turn.
pub fn angles<const N: usize>() -> impl Strategy<Value = SVector<f64, N>> {
    proptest::array::uniform::<_, N>(-4.0f64..4.0).prop_map(SVector::from)
}

/// A random velocity (rad/s): every coordinate in [-2, 2].
pub fn rates<const N: usize>() -> impl Strategy<Value = SVector<f64, N>> {
    proptest::array::uniform::<_, N>(-2.0f64..2.0).prop_map(SVector::from)
}
