//! Dormand–Prince 5(4) against a generic explicit Runge–Kutta driver that reads the tableau as
//! printed (Hairer, Nørsett and Wanner, Table II.5.2), and its step control against its formula.

use super::*;

/// The Dormand–Prince 5(4) tableau as printed (Hairer, Nørsett and Wanner, Table II.5.2):
/// seven stages, the seventh at `c = 1` with `a_7j = b_j` (first same as last).
struct Tableau {
    a: [[f64; 7]; 7],
    c: [f64; 7],
    /// Fifth-order weights.
    b: [f64; 7],
    /// Embedded fourth-order weights.
    b_hat: [f64; 7],
}

fn printed_tableau() -> Tableau {
    let b = [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
        0.0,
    ];
    Tableau {
        a: [
            [0.0; 7],
            [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0, 0.0],
            [
                19372.0 / 6561.0,
                -25360.0 / 2187.0,
                64448.0 / 6561.0,
                -212.0 / 729.0,
                0.0,
                0.0,
                0.0,
            ],
            [
                9017.0 / 3168.0,
                -355.0 / 33.0,
                46732.0 / 5247.0,
                49.0 / 176.0,
                -5103.0 / 18656.0,
                0.0,
                0.0,
            ],
            b,
        ],
        c: [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0],
        b,
        b_hat: [
            5179.0 / 57600.0,
            0.0,
            7571.0 / 16695.0,
            393.0 / 640.0,
            -92097.0 / 339200.0,
            187.0 / 2100.0,
            1.0 / 40.0,
        ],
    }
}

#[test]
fn the_printed_tableau_meets_the_order_conditions() {
    // Butcher's conditions for every rooted tree up to order 5 for b, up to order 4 for b_hat,
    // and c_i = sum_j a_ij: a check of the transcription above, independent of the integrator.
    let t = printed_tableau();
    let a = |v: &[f64; 7]| -> [f64; 7] {
        core::array::from_fn(|i| (0..7).map(|j| t.a[i][j] * v[j]).sum())
    };
    let mul = |u: &[f64; 7], v: &[f64; 7]| -> [f64; 7] { core::array::from_fn(|i| u[i] * v[i]) };
    let dot = |w: &[f64; 7], v: &[f64; 7]| -> f64 { (0..7).map(|i| w[i] * v[i]).sum() };
    let one = [1.0; 7];
    let c = t.c;
    for (i, row) in t.a.iter().enumerate() {
        assert!((row.iter().sum::<f64>() - c[i]).abs() < 1e-14, "row {i}");
    }
    let c2 = mul(&c, &c);
    let c3 = mul(&c2, &c);
    let ac = a(&c);
    let ac2 = a(&c2);
    let aac = a(&ac);
    let up_to_four = [
        (one, 1.0),
        (c, 1.0 / 2.0),
        (c2, 1.0 / 3.0),
        (ac, 1.0 / 6.0),
        (c3, 1.0 / 4.0),
        (mul(&c, &ac), 1.0 / 8.0),
        (ac2, 1.0 / 12.0),
        (aac, 1.0 / 24.0),
    ];
    let fifth = [
        (mul(&c3, &c), 1.0 / 5.0),
        (mul(&c2, &ac), 1.0 / 10.0),
        (mul(&ac, &ac), 1.0 / 20.0),
        (mul(&c, &ac2), 1.0 / 15.0),
        (mul(&c, &aac), 1.0 / 30.0),
        (a(&c3), 1.0 / 20.0),
        (a(&mul(&c, &ac)), 1.0 / 40.0),
        (a(&ac2), 1.0 / 60.0),
        (a(&aac), 1.0 / 120.0),
    ];
    for (k, (v, value)) in up_to_four.iter().chain(fifth.iter()).enumerate() {
        assert!((dot(&t.b, v) - value).abs() < 1e-14, "b, condition {k}");
    }
    for (k, (v, value)) in up_to_four.iter().enumerate() {
        assert!(
            (dot(&t.b_hat, v) - value).abs() < 1e-14,
            "b_hat, condition {k}"
        );
    }
    // The embedded pair is a fourth-order method, not a fifth: the error estimate is not zero.
    assert!((dot(&t.b_hat, &fifth[0].0) - 0.2).abs() > 1e-4);
}

/// One step of size `h` from `(t, x)` of the explicit method `tableau`: the fifth-order
/// solution and the difference between it and the embedded fourth-order one.
fn generic_step(
    plant: &mut impl Plant<3>, tableau: &Tableau, t: f64, h: f64, x: &State<3>,
) -> (State<3>, State<3>) {
    let mut k = [State::new(Vector::zeros(), Vector::zeros()); 7];
    for i in 0..7 {
        let mut stage = *x;
        for (a, kj) in tableau.a[i].iter().zip(&k[..i]) {
            stage.q += h * a * kj.q;
            stage.qdot += h * a * kj.qdot;
        }
        let mut acceleration = Vector::zeros();
        plant
            .acceleration(
                t + tableau.c[i] * h,
                &stage.q,
                &stage.qdot,
                &torque(),
                &mut acceleration,
            )
            .unwrap();
        k[i] = State::new(stage.qdot, acceleration);
    }
    let combine = |w: &[f64; 7]| {
        let mut out = *x;
        for i in 0..7 {
            out.q += h * w[i] * k[i].q;
            out.qdot += h * w[i] * k[i].qdot;
        }
        out
    };
    let (fifth, fourth) = (combine(&tableau.b), combine(&tableau.b_hat));
    let error = State::new(fifth.q - fourth.q, fifth.qdot - fourth.qdot);
    (fifth, error)
}

/// `rms(err_i / (atol + rtol max(|x_i|, |x_new_i|)))` over the `2N` components.
fn error_norm(error: &State<3>, x: &State<3>, x_new: &State<3>, settings: &DopriSettings) -> f64 {
    let mut sum = 0.0;
    for (e, (a, b)) in error.q.iter().chain(error.qdot.iter()).zip(
        x.q.iter()
            .chain(x.qdot.iter())
            .zip(x_new.q.iter().chain(x_new.qdot.iter())),
    ) {
        let scale = settings.atol + settings.rtol * a.abs().max(b.abs());
        sum += (e / scale).powi(2);
    }
    (sum / 6.0).sqrt()
}

/// The size of the first accepted step from `(t, x)` when `size` is tried first, and the number
/// of rejections on the way: each rejected try shrinks by `clamp(0.9 norm^(-1/5), 0.2, 1)`.
fn accepted_size(
    plant: &mut impl Plant<3>, tableau: &Tableau, t: f64, x: &State<3>, mut size: f64,
    settings: &DopriSettings,
) -> (f64, u64) {
    let mut rejections = 0;
    loop {
        let (trial, error) = generic_step(plant, tableau, t, size, x);
        let norm = error_norm(&error, x, &trial, settings);
        if norm <= 1.0 {
            return (size, rejections);
        }
        size *= (0.9 * norm.powf(-0.2)).clamp(0.2, 1.0);
        rejections += 1;
    }
}

fn tolerances(rtol: f64, atol: f64) -> DopriSettings {
    DopriSettings {
        rtol,
        atol,
        ..DopriSettings::default()
    }
}

/// A stop requested by `after_step`, or the integrator's error.
#[derive(Debug, PartialEq)]
enum Stopped {
    Here(f64, State<3>),
    Step(StepError),
}

impl From<StepError> for Stopped {
    fn from(e: StepError) -> Self {
        Stopped::Step(e)
    }
}

/// What one `dopri5_interval` call under `torque()` left: its result, the state, the next
/// proposal and the counters.
struct Ran {
    result: Result<(), Stopped>,
    x: State<3>,
    h: f64,
    stats: IntegratorStats,
}

/// Runs `dopri5_interval` from `x` over `span`, first proposal `h0`, with `after_step` watching.
#[allow(clippy::too_many_arguments)]
fn dopri_watched(
    plant: &mut impl Plant<3>, x: State<3>, span: (f64, f64), h0: f64, h_max: f64,
    settings: &DopriSettings, after_step: impl FnMut(f64, &State<3>) -> Result<(), Stopped>,
) -> Ran {
    let (mut x, mut h, mut stats) = (x, h0, IntegratorStats::default());
    let result = dopri5_interval(
        plant,
        span.0,
        span.1,
        &torque(),
        &mut x,
        &mut h,
        h_max,
        settings,
        &mut stats,
        after_step,
    );
    Ran {
        result,
        x,
        h,
        stats,
    }
}

/// Runs `dopri5_interval` over `[t0, t1]` from `start()` and returns the final state, the next
/// proposal and the counters.
fn dopri(
    plant: &mut impl Plant<3>, t0: f64, t1: f64, h0: f64, h_max: f64, settings: &DopriSettings,
) -> Result<(State<3>, f64, IntegratorStats), Stopped> {
    let ran = dopri_watched(plant, start(), (t0, t1), h0, h_max, settings, |_, _| Ok(()));
    ran.result.map(|()| (ran.x, ran.h, ran.stats))
}

/// Runs from `start()` over `[t0, t0 + 10]` (`h_max = 10`), first proposal `h0`, stopped by the
/// `steps`-th accepted step: the accepted times and states, and the run.
fn first_steps(
    plant: &mut impl Plant<3>, t0: f64, h0: f64, settings: &DopriSettings, steps: usize,
) -> (Vec<(f64, State<3>)>, Ran) {
    let mut seen = Vec::new();
    let ran = dopri_watched(
        plant,
        start(),
        (t0, t0 + 10.0),
        h0,
        10.0,
        settings,
        |t, x| {
            seen.push((t, *x));
            if seen.len() == steps {
                Err(Stopped::Here(t, *x))
            } else {
                Ok(())
            }
        },
    );
    assert!(
        matches!(ran.result, Err(Stopped::Here(..))),
        "not stopped by its step {steps}: {:?}",
        ran.result
    );
    (seen, ran)
}

/// The integrator's own error from a run over `[t0, t1]` from `start()` (first proposal `h0`,
/// `h_max = 1`) that must stop with one.
fn stop(
    plant: &mut impl Plant<3>, t0: f64, t1: f64, h0: f64, settings: &DopriSettings,
) -> StepError {
    match dopri(plant, t0, t1, h0, 1.0, settings) {
        Err(Stopped::Step(e)) => e,
        other => panic!("expected the integrator to stop with an error, got {other:?}"),
    }
}

#[test]
fn one_accepted_step_is_the_printed_methods_fifth_order_solution() {
    let mut plant = Pendulums::default();
    let tableau = printed_tableau();
    let (t0, h) = (0.4, 0.3);
    // Loose tolerances: the step is accepted and the proposal grows by the largest factor.
    let settings = tolerances(1.0, 1.0);
    let (x, h_next, stats) = dopri(&mut plant, t0, t0 + h, h, 10.0, &settings).unwrap();
    let (expected, error) = generic_step(&mut plant, &tableau, t0, h, &start());
    assert!(close(&x, &expected, 1e-14), "{x:?} against {expected:?}");
    let norm = error_norm(&error, &start(), &expected, &settings);
    assert!(norm < 1e-4, "norm {norm}");
    // The step actually taken is `(t0 + h) - t0`, within an ulp of `h`.
    assert_eq!(h_next, 5.0 * ((t0 + h) - t0));
    // Seven evaluations: k1 and six more, the last at the new state (first same as last).
    assert_eq!(
        stats,
        IntegratorStats {
            steps: 1,
            rejected: 0,
            evaluations: 7
        }
    );
}

#[test]
fn an_accepted_step_proposes_the_next_from_its_error_estimate() {
    // h_new = h * clamp(0.9 norm^(-1/5), 0.2, 5), the norm taken from the printed embedded pair.
    // The error estimate is a difference of nearly equal solutions, so the norm agrees to about
    // 1e-10 and the proposal to better than 1e-9.
    let mut plant = Pendulums::default();
    let tableau = printed_tableau();
    let (t0, h) = (0.0, 0.25);
    let (expected, error) = generic_step(&mut plant, &tableau, t0, h, &start());
    for (rtol, atol) in [(1e-5, 1e-7), (1e-6, 1e-4), (0.0, 1e-5)] {
        let settings = tolerances(rtol, atol);
        let norm = error_norm(&error, &start(), &expected, &settings);
        assert!(
            (0.9f64 / 5.0).powi(5) < norm && norm < 1.0,
            "tolerances ({rtol}, {atol}): norm {norm} not in the unclamped accepted range"
        );
        // The interval is longer than the steps: neither is the clipped last one. The second
        // accepted step stops the integration; its size is the first step's proposal.
        let (seen, Ran { x, stats, .. }) = first_steps(&mut plant, t0, h, &settings, 2);
        assert_eq!(seen[0].0, t0 + h);
        assert!(close(&seen[0].1, &expected, 1e-14));
        assert_eq!(x, seen[1].1);
        // The second step starts from the proposal, shrunk by any rejection on the way.
        let proposal = h * 0.9 * norm.powf(-0.2);
        let (t1, x1) = seen[0];
        let (size, rejections) = accepted_size(&mut plant, &tableau, t1, &x1, proposal, &settings);
        let taken = seen[1].0 - t1;
        assert!(
            (taken - size).abs() < 1e-9 * size,
            "tolerances ({rtol}, {atol}): second step {taken}, expected {size}"
        );
        assert_eq!(stats.rejected, rejections);
        assert_eq!(stats.steps, 2);
    }
}

#[test]
fn a_rejected_step_shrinks_by_its_error_estimate_and_retries_from_the_same_state() {
    let mut plant = Pendulums::default();
    let tableau = printed_tableau();
    let (t0, h) = (0.0, 0.5);
    let settings = tolerances(1e-6, 1e-6);
    let (fifth, error) = generic_step(&mut plant, &tableau, t0, h, &start());
    let norm = error_norm(&error, &start(), &fifth, &settings);
    assert!(1.0 < norm && norm < (0.9f64 / 0.2).powi(5), "norm {norm}");
    let retry = h * 0.9 * norm.powf(-0.2);
    let (seen, Ran { stats, .. }) = first_steps(&mut plant, t0, h, &settings, 1);
    // The retry's own error decides whether it is accepted.
    let (t_first, x_first) = seen[0];
    let (size, rejections) = accepted_size(&mut plant, &tableau, t0, &start(), retry, &settings);
    assert_eq!(stats.rejected, rejections + 1);
    assert!(
        (t_first - size).abs() < 1e-9 * size,
        "{t_first} against {size}"
    );
    // t0 = 0: the step taken is t_first.
    let (expected, _) = generic_step(&mut plant, &tableau, t0, t_first, &start());
    assert!(close(&x_first, &expected, 1e-14));
    assert_eq!(stats.steps, 1);
    // k1 once, then six evaluations per try.
    assert_eq!(stats.evaluations, 1 + 6 * (stats.rejected + 1));
}

#[test]
fn a_whole_interval_lands_exactly_on_its_end_and_counts_its_work() {
    let mut plant = Pendulums::default();
    let tableau = printed_tableau();
    let (t0, t1) = (0.2, 1.7);
    let settings = tolerances(1e-9, 1e-11);
    let mut times = Vec::new();
    let Ran {
        result,
        x,
        h,
        stats,
    } = dopri_watched(
        &mut plant,
        start(),
        (t0, t1),
        0.05,
        0.3,
        &settings,
        |t, _| {
            times.push(t);
            Ok(())
        },
    );
    result.unwrap();
    assert_eq!(*times.last().unwrap(), t1);
    assert!(times.windows(2).all(|w| w[0] < w[1] && w[1] - w[0] <= 0.3));
    assert_eq!(times.len() as u64, stats.steps);
    assert!(stats.steps > 3);
    assert_eq!(
        stats.evaluations,
        1 + 6 * (stats.steps + stats.rejected),
        "{stats:?}"
    );
    assert!(h <= 0.3);
    // Against the printed fifth-order method with 3000 equal steps.
    let mut reference = start();
    let n = 3000;
    for k in 0..n {
        let t = t0 + (t1 - t0) * k as f64 / n as f64;
        reference = generic_step(&mut plant, &tableau, t, (t1 - t0) / n as f64, &reference).0;
    }
    assert!(close(&x, &reference, 1e-8), "{x:?} against {reference:?}");
}

#[test]
fn a_step_within_a_relative_1e_12_of_the_end_is_clipped_onto_it() {
    // From t0 = 0 to t1 = 2, a proposal of 2 - 1e-12 ends within 1e-12 * span = 2e-12 of t1: it
    // is the last step, clipped to exactly 2. A proposal of 2 - 1e-9 is not: one more short step
    // follows.
    let mut plant = Pendulums::default();
    let tableau = printed_tableau();
    let settings = tolerances(1e3, 1e3);
    let (x, h_next, stats) = dopri(&mut plant, 0.0, 2.0, 2.0 - 1e-12, 10.0, &settings).unwrap();
    let (exact_step, _) = generic_step(&mut plant, &tableau, 0.0, 2.0, &start());
    assert!(
        close(&x, &exact_step, 1e-14),
        "{x:?} against {exact_step:?}"
    );
    assert_eq!(stats.steps, 1);
    // A clipped last step keeps the larger of the proposal and its own grown size.
    assert_eq!(h_next, 10.0);
    let (_, _, stats) = dopri(&mut plant, 0.0, 2.0, 2.0 - 1e-9, 10.0, &settings).unwrap();
    assert_eq!(stats.steps, 2);
    // The clipped step's proposal stays at the caller's when that is the larger one, and never
    // exceeds h_max.
    let (_, h_next, _) = dopri(&mut plant, 0.0, 0.01, 1.0, 10.0, &settings).unwrap();
    assert_eq!(h_next, 1.0);
    let (_, h_next, _) = dopri(&mut plant, 0.0, 0.5, 0.5, 0.5, &settings).unwrap();
    assert_eq!(h_next, 0.5);
    // An unclipped step's proposal is its own grown size, also capped by h_max.
    let (_, h_next, stats) = dopri(&mut plant, 0.0, 1.0, 0.3, 0.5, &settings).unwrap();
    assert_eq!(h_next, 0.5);
    assert_eq!(stats.steps, 3);
}

#[test]
fn the_step_limit_counts_tries_in_one_interval() {
    let mut plant = Pendulums::default();
    let one_try = DopriSettings {
        max_steps_per_sample: 1,
        ..tolerances(1.0, 1.0)
    };
    // One accepted step is one try: allowed.
    dopri(&mut plant, 0.0, 0.1, 0.1, 1.0, &one_try).unwrap();
    // Two steps are not; the error names the interval's start.
    let err = stop(&mut plant, 0.3, 0.5, 0.1, &one_try);
    assert_eq!(err, StepError::TooManySteps { t: 0.3, max: 1 });
    // A rejection is a try too.
    let tight = DopriSettings {
        max_steps_per_sample: 1,
        ..tolerances(1e-12, 1e-12)
    };
    let err = stop(&mut plant, 0.0, 1.0, 1.0, &tight);
    assert_eq!(err, StepError::TooManySteps { t: 0.0, max: 1 });
}

#[test]
fn a_step_below_h_min_stops_with_its_size_and_time() {
    // A huge error shrinks the step by the smallest factor, 0.2: from 1 to exactly 0.2, then
    // to 0.2 * 0.2.
    let mut plant = Pendulums::default();
    let settings = DopriSettings {
        h_min: 0.2,
        ..tolerances(1e-30, 1e-30)
    };
    // 0.2 is not below h_min = 0.2: the second try runs, and is rejected in its turn.
    let err = stop(&mut plant, 0.0, 1.0, 1.0, &settings);
    assert_eq!(
        err,
        StepError::StepTooSmall {
            t: 0.0,
            h: 0.2 * 0.2
        }
    );
    let settings = DopriSettings {
        h_min: 0.2000001,
        ..settings
    };
    let err = stop(&mut plant, 0.25, 1.25, 1.0, &settings);
    assert_eq!(err, StepError::StepTooSmall { t: 0.25, h: 0.2 });
}

#[test]
fn a_step_whose_error_is_not_a_number_shrinks_by_the_smallest_factor() {
    // From q = 1 at rest, a step of 10 puts its third stage at q = 1 + 10 (9/40) (-2) = -3.5:
    // the error is NaN, and the step is retried at a fifth of its size, 2.
    let settings = DopriSettings {
        max_steps_per_sample: 200,
        ..tolerances(1e-3, 1e-3)
    };
    let rest = State::new(Vector::<3>::repeat(1.0), Vector::<3>::zeros());
    let mut accepted = Vec::new();
    // The walled oscillators ignore the torque.
    let Ran {
        result, x, stats, ..
    } = dopri_watched(
        &mut walled(),
        rest,
        (0.0, 10.0),
        10.0,
        10.0,
        &settings,
        |t, _| {
            accepted.push(t);
            Ok(())
        },
    );
    result.unwrap();
    assert!(stats.rejected >= 1);
    assert!(
        accepted[0] <= 2.0,
        "first accepted step ended at {}",
        accepted[0]
    );
    // The solution is cos t, to the tolerance.
    assert!(
        (x.q - Vector::<3>::repeat(10f64.cos())).amax() < 1e-2,
        "{x:?}"
    );
}

#[test]
fn the_end_clip_is_relative_to_the_intervals_span_not_its_end_time() {
    // From t0 = 100 to t1 = 101 the span is 1: a proposal 5e-13 short of the end is within
    // 1e-12 * span and is clipped onto it, one short by 1e-10 is not (a bound scaled by the
    // end time, 101e-12, or by t0 + t1, 201e-12, would clip both).
    let mut plant = Pendulums::default();
    let settings = tolerances(1e3, 1e3);
    let mut steps = |h0: f64| {
        let mut times = Vec::new();
        let ran = dopri_watched(
            &mut plant,
            start(),
            (100.0, 101.0),
            h0,
            10.0,
            &settings,
            |t, _| {
                times.push(t);
                Ok(())
            },
        );
        ran.result.unwrap();
        assert_eq!(*times.last().unwrap(), 101.0);
        times.len()
    };
    assert_eq!(steps(1.0 - 5e-13), 1);
    assert_eq!(steps(1.0 - 1e-10), 2);
}
