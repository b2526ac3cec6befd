//! Numerical safety: non-finite inputs give an error value, not a torque; no input
//! ever produces a NaN torque; the classic TSM singularity is guarded and counted; torque limits
//! clip, are counted, and the observer sees the applied torque.

use proptest::prelude::*;
use spacearm_control::{
    AdaptivePart, AnyController, CentreLevels, ControlError, ControlInput, Controller,
    ControllerConfig, NetworkParams, NftsmcDo, NftsmcDoConfig, PerCoordinate, StepContext, Tsmc,
    TsmcConfig, UncertaintyBound, WaveletNetwork,
};
use spacearm_model::{ChainParams, Dynamics, Matrix, TwoLinkClosedForm, Vector};

fn plant() -> TwoLinkClosedForm {
    TwoLinkClosedForm::new(ChainParams::paper())
}

fn sample() -> ControlInput<3> {
    ControlInput {
        t: 0.5,
        q: Vector::<3>::new(2.0, 2.0, 2.0),
        qdot: Vector::<3>::new(0.1, -0.3, 0.2),
        q_d: Vector::<3>::new(0.2, 0.6, 0.2),
        qdot_d: Vector::<3>::new(0.5, 0.1, -0.1),
        qddot_d: Vector::<3>::new(-0.3, 0.2, 0.0),
    }
}

fn all_controllers() -> Vec<AnyController<3>> {
    ControllerConfig::feedback_kinds()
        .map(|k| AnyController::new(&ControllerConfig::default_for(k).unwrap()).unwrap())
        .collect()
}

/// After a failed update, the controller behaves exactly as one that never saw it.
fn assert_unchanged_by_failure(before: &AnyController<3>, after: &mut AnyController<3>) {
    let mut model = plant();
    let mut twin = before.clone();
    assert_eq!(twin.signals(), after.signals());
    let (mut a, mut b) = (Vector::<3>::zeros(), Vector::<3>::zeros());
    for k in 0..3 {
        let mut x = sample();
        x.t += k as f64 * 1e-4;
        twin.update(&x, &mut model, 1e-4, &mut a).unwrap();
        after.update(&x, &mut model, 1e-4, &mut b).unwrap();
        assert_eq!(a, b, "{}", after.kind());
        assert_eq!(twin.signals(), after.signals());
    }
}

#[test]
fn non_finite_inputs_are_errors_naming_the_field() {
    let mut model = plant();
    for mut c in all_controllers() {
        // Warm up so that adaptive states are not at their initial values.
        let mut tau = Vector::<3>::zeros();
        c.update(&sample(), &mut model, 1e-4, &mut tau).unwrap();
        let before = c.clone();
        let sentinel = Vector::<3>::new(7.0, 8.0, 9.0);
        for (field, bad) in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY]
            .into_iter()
            .flat_map(|v| {
                ["t", "q", "qdot", "q_d", "qdot_d", "qddot_d"]
                    .into_iter()
                    .map(move |f| (f, v))
            })
        {
            let mut x = sample();
            match field {
                "t" => x.t = bad,
                "q" => x.q[2] = bad,
                "qdot" => x.qdot[2] = bad,
                "q_d" => x.q_d[2] = bad,
                "qdot_d" => x.qdot_d[2] = bad,
                _ => x.qddot_d[2] = bad,
            }
            let mut tau = sentinel;
            let err = c.update(&x, &mut model, 1e-4, &mut tau).unwrap_err();
            match err {
                ControlError::NonFiniteInput {
                    field: f, index, ..
                } => {
                    assert_eq!(f, field);
                    assert_eq!(index, if field == "t" { 0 } else { 2 });
                }
                other => panic!("{}: {other:?}", c.kind()),
            }
            assert_eq!(tau, sentinel, "the torque buffer must be left alone");
        }
        for period in [0.0, -1e-4, f64::NAN, f64::INFINITY] {
            let mut tau = sentinel;
            assert!(matches!(
                c.update(&sample(), &mut model, period, &mut tau),
                Err(ControlError::InvalidPeriod(_))
            ));
            assert_eq!(tau, sentinel);
        }
        assert_unchanged_by_failure(&before, &mut c);
    }
}

/// Finite numbers from everyday magnitudes to the extremes of `f64`.
fn any_finite() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -5.0f64..5.0,
        1 => -1e3f64..1e3,
        1 => prop::num::f64::NORMAL | prop::num::f64::SUBNORMAL | prop::num::f64::ZERO,
        1 => Just(0.0),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// Whatever finite sample comes in, a controller either writes a finite torque or returns an
    /// error and leaves the buffer alone: never NaN, never inf.
    #[test]
    fn no_finite_input_produces_a_non_finite_torque(v in prop::array::uniform15(any_finite())) {
        let mut model = plant();
        let vec = |k: usize| Vector::<3>::new(v[k], v[k + 1], v[k + 2]);
        let x = ControlInput { t: 0.0, q: vec(0), qdot: vec(3), q_d: vec(6), qdot_d: vec(9), qddot_d: vec(12) };
        for mut c in all_controllers() {
            let before = c.clone();
            let sentinel = Vector::<3>::new(1.0, 2.0, 3.0);
            let mut tau = sentinel;
            match c.update(&x, &mut model, 1e-4, &mut tau) {
                Ok(()) => {
                    prop_assert!(tau.iter().all(|t| t.is_finite()), "{}: {tau:?}", c.kind());
                    let s = c.signals();
                    for v in [s.s, s.rho_hat, s.n_hat, s.disturbance_estimate, s.weight_norm, s.reaching_state].into_iter().flatten() {
                        prop_assert!(v.iter().all(|x| x.is_finite()), "{}: {s:?}", c.kind());
                    }
                }
                Err(e) => {
                    prop_assert!(matches!(e, ControlError::NonFiniteOutput { .. }), "{e:?}");
                    prop_assert_eq!(tau, sentinel);
                    assert_unchanged_by_failure(&before, &mut c);
                }
            }
        }
    }
}

#[test]
fn classic_tsm_singularity_is_guarded_counted_and_reported() {
    // At e = 0 with edot != 0 the classic TSM's equivalent control contains
    // |e|^(q/p - 1) edot = 0^(-2/5) * edot = inf. The guard floors |e| at 1e-6 rad.
    assert!(0.0f64.powf(3.0 / 5.0 - 1.0).is_infinite());
    let mut model = plant();
    let mut c = Tsmc::<3>::from_config(&TsmcConfig::default()).unwrap();
    let mut x = sample();
    x.q = x.q_d; // e = 0 on every coordinate, edot != 0
    let mut tau = Vector::<3>::zeros();
    c.update(&x, &mut model, 1e-4, &mut tau).unwrap();
    assert!(tau.iter().all(|t| t.is_finite()));
    assert_eq!(c.signals().singular_guard_hits, 3);
    // Away from e = 0 nothing is guarded.
    c.reset();
    c.update(&sample(), &mut model, 1e-4, &mut tau).unwrap();
    assert_eq!(c.signals().singular_guard_hits, 0);
    // The nonsingular surfaces never need a guard, even at e = 0.
    for kind in ["nftsmc", "nonsingular_tsmc", "hosmc"] {
        let mut c = AnyController::<3>::new(&ControllerConfig::default_for(kind).unwrap()).unwrap();
        c.update(&x, &mut model, 1e-4, &mut tau).unwrap();
        assert_eq!(c.signals().singular_guard_hits, 0);
        assert!(tau.iter().all(|t| t.is_finite()));
    }
}

#[test]
fn torque_limits_clip_count_and_feed_the_observer() {
    let mut model = plant();
    let limit = [30.0, 20.0, 10.0];
    let config = NftsmcDoConfig {
        torque_limit: Some(PerCoordinate::from_slice(&limit).unwrap()),
        ..NftsmcDoConfig::default()
    };
    let mut c = NftsmcDo::<3>::from_config(&config).unwrap();
    let x1 = sample();
    let mut tau = Vector::<3>::zeros();
    c.update(&x1, &mut model, 1e-3, &mut tau).unwrap();
    for i in 0..3 {
        assert!(tau[i].abs() <= limit[i]);
    }
    assert_eq!(
        tau.abs(),
        Vector::<3>::from(limit),
        "this sample saturates every coordinate"
    );
    assert_eq!(c.signals().torque_clips, 3);

    // Observer by hand with the applied (clipped) torque, docs/SPEC.md §3 with L = 50, Tc = 1e-3:
    //   z0 = -L qdot1,  z1 = z0 + Tc (-L z0 - L (D0^-1 (tau - H0 qdot1) + L qdot1)),
    //   Gamma_hat at the next sample = z1 + L qdot2.
    let (l, tc) = (50.0, 1e-3);
    let mut d0 = Matrix::<3>::zeros();
    let mut h0 = Matrix::<3>::zeros();
    model.mass_and_coriolis(&x1.q, &x1.qdot, &mut d0, &mut h0);
    let a_nom = d0.cholesky().unwrap().solve(&(tau - h0 * x1.qdot));
    let z0 = -l * x1.qdot;
    let z1 = z0 + tc * (-l * z0 - l * (a_nom + l * x1.qdot));
    let mut x2 = x1;
    x2.qdot = Vector::<3>::new(0.2, -0.1, 0.4);
    c.update(&x2, &mut model, 1e-3, &mut tau).unwrap();
    let expected = z1 + l * x2.qdot;
    let got = c.signals().disturbance_estimate.unwrap();
    for i in 0..3 {
        approx::assert_relative_eq!(
            got[i],
            expected[i],
            epsilon = 1e-12 * (1.0 + expected[i].abs())
        );
    }
}

#[test]
fn an_indefinite_nominal_inertia_is_an_error_for_the_observer() {
    struct Broken;
    impl Dynamics<3> for Broken {
        fn mass_matrix(&mut self, _q: &Vector<3>, d: &mut Matrix<3>) {
            *d = -Matrix::<3>::identity();
        }
        fn coriolis_matrix(&mut self, _q: &Vector<3>, _qdot: &Vector<3>, h: &mut Matrix<3>) {
            *h = Matrix::<3>::zeros();
        }
    }
    let mut c = NftsmcDo::<3>::from_config(&NftsmcDoConfig::default()).unwrap();
    let mut tau = Vector::<3>::new(1.0, 1.0, 1.0);
    assert_eq!(
        c.update(&sample(), &mut Broken, 1e-4, &mut tau),
        Err(ControlError::NominalNotPositiveDefinite)
    );
    assert_eq!(tau, Vector::<3>::new(1.0, 1.0, 1.0));
    assert_eq!(c.signals().disturbance_estimate, None);
}

/// Catches `&&` -> `||` in the adaptive step's finiteness check (`network.rs`, `euler_step`): a
/// finite gain whose step overflows a weight must be refused, not stored as infinity.
///
/// One node (centre 0, so `omega(0) = 1` for the Mexican hat), every weight at 0.9999 of
/// `f64::MAX`, learning rate 1e308, `Tc = 1e-4` and drive `ds_dedot |s| = 10`: the gain
/// `1e-4 * 1e308 * 10 = 1e305` is finite, and `0.9999 f64::MAX + 1e305 > f64::MAX` overflows.
#[test]
fn a_finite_gain_that_overflows_a_weight_is_refused() {
    let params = NetworkParams {
        centres: CentreLevels::from_slice(&[0.0]).unwrap(),
        learning_rate: 1e308,
        initial_weights: PerCoordinate::splat(0.9999 * f64::MAX),
        ..NetworkParams::default()
    };
    let mut net = WaveletNetwork::<3>::new(&params, "wnn").unwrap();
    // The estimate fills the node values the step uses: one node of value 1, so
    // rho_hat = 0.9999 f64::MAX (finite).
    for i in 0..3 {
        let rho_hat = net.bound(i, 0.0, 0.0, 0.0);
        assert_eq!(rho_hat, 0.9999 * f64::MAX);
    }
    let (zero, one, ten) = (
        Vector::<3>::zeros(),
        Vector::<3>::repeat(1.0),
        Vector::<3>::repeat(10.0),
    );
    let d0 = Matrix::<3>::identity();
    let h0_qdot = Vector::<3>::zeros();
    let ctx = StepContext {
        e: &zero,
        edot: &zero,
        s: &one,
        ds_dedot: &ten,
        qdot: &zero,
        d0: &d0,
        h0_qdot: &h0_qdot,
        tau: &zero,
        saturated: &[false; 3],
        period: 1e-4,
    };
    match net.prepare(&ctx) {
        Err(ControlError::NonFiniteOutput { field, index }) => {
            assert_eq!((field, index), ("weights", 0));
        }
        other => panic!("an overflowing weight step was accepted: {other:?}"),
    }
}
