//! Feedback on the attitude-controlled base (docs/SPEC.md §7): every feedback controller kind
//! drives the 7-joint satellite arm's ten coordinates (the base's rotation vector, then the
//! joints) from an offset start (each base angle 0.05 rad, each joint 0.2 rad off a held
//! reference) onto the reference, base angles included.
//!
//! The expected behaviour is derived, not recorded. With the exact nominal model and no
//! disturbance every controller cancels the robot's dynamics (`tau = D0 a + H0 qdot` with
//! `D0 = D`, `H0 = H`), so each coordinate's error follows the controller's law on its own, as on
//! a unit double integrator `e'' = a` that holds `a` over each control period. That loop is
//! integrated here in closed form (no robot, no integrator, no simulator), and the run must match
//! it coordinate by coordinate:
//! - it converges (`|e| <= delta` from some time on) on every coordinate, before the window;
//! - its convergence time is the unit loop's to within 1 % plus `5 Tc`: on the robot the held
//!   *torque* gives an acceleration that drifts from `a` within a period as `D` and `H` change
//!   (by a relative `Tc |qdot|`, below 1e-3 at these rates), which moves the approach by a
//!   fraction of that and the crossing of `delta` by a few periods at most (measured: 5.1 ms at
//!   most, TSMC's wrist roll);
//! - its steady-state RMSE over the window is at most the band the law's own limit cycles fill:
//!   the largest `|e|` over the window of the unit loop started anywhere from half to one and a
//!   half times the offset (41 starts). A sampled switching law chatters on a cycle set by its
//!   gains and `Tc`, which the two loops share; which cycle a coordinate settles on depends on how
//!   it arrives, so one unit run is not the bound, the family is (measured: the runs fill at most
//!   95 % of it, NFTSMC's and NFTSMC-WNN's wrist roll). The smooth laws (the PD) converge inside
//!   it by construction.

use spacearm_control::{
    AnyController, ControlInput, Controller, ControllerConfig, Dynamics, Matrix, PerCoordinate,
    Vector,
};
use spacearm_sim::NumberOrList;
use spacearm_sim::metrics::{MetricSettings, coordinate_metrics};
use spacearm_sim::presets;
use spacearm_sim::run::run_scenario;
use spacearm_sim::scenario::{BaseMode, ControllerEntry, ReferenceSpec, RobotSpec, Scenario};
use spacearm_sim::trajectory::Trajectory;

/// Coordinates: the base's rotation vector (3), then the 7 joints.
const N: usize = 10;
/// The held reference: the base at its reference attitude, the arm bent as in spatial-open-loop.
const HELD: [f64; N] = [0.0, 0.0, 0.0, 0.0, 0.6, 0.0, 1.2, 0.0, 0.5, 0.0];
/// The start's offsets from it (rad).
const OFFSET: [f64; N] = [0.05, -0.05, 0.05, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2];

/// Each feedback kind's defaults; the networks start every coordinate from one weight (the
/// paper's three initial weights fit a 3-coordinate robot only).
fn controller(kind: &str) -> ControllerConfig {
    let mut c = ControllerConfig::default_for(kind).unwrap();
    match &mut c {
        ControllerConfig::NftsmcWnn(w) => w.wnn.initial_weights = PerCoordinate::splat(0.1),
        ControllerConfig::NftsmcRbf(r) => r.rbf.initial_weights = PerCoordinate::splat(0.1),
        _ => {}
    }
    c
}

/// The satellite arm, attitude-controlled, exact nominal model, no disturbance, from the offset
/// start at rest, every feedback kind; 1 ms steps and control period, 6 s, window [3, 6] s.
fn scenario() -> Scenario {
    let mut s = presets::spatial_case3();
    s.name = "attitude-feedback".into();
    s.robot = RobotSpec::shipped("satellite-7dof", BaseMode::AttitudeControlled);
    s.nominal = Default::default();
    s.disturbance = Vec::new();
    s.reference = ReferenceSpec::Custom {
        coordinates: HELD
            .iter()
            .map(|&value| Trajectory::Constant { value })
            .collect(),
    };
    s.initial.q = NumberOrList::List(HELD.iter().zip(OFFSET).map(|(h, o)| h + o).collect());
    s.initial.qdot = NumberOrList::Number(0.0);
    s.sim.duration = 6.0;
    s.metrics.window = Some([3.0, 6.0]);
    s.controllers = ControllerConfig::feedback_kinds()
        .map(|kind| ControllerEntry::new(kind, controller(kind)))
        .collect();
    s
}

/// `D = I`, `H = 0`: the model a controller sees once the exact model has cancelled the robot.
struct Unit;

impl Dynamics<N> for Unit {
    fn mass_matrix(&mut self, _q: &Vector<N>, d: &mut Matrix<N>) {
        *d = Matrix::<N>::identity();
    }
    fn coriolis_matrix(&mut self, _q: &Vector<N>, _qdot: &Vector<N>, h: &mut Matrix<N>) {
        *h = Matrix::<N>::zeros();
    }
}

/// Per coordinate: the errors, commands and rates at each control sample of the unit loop
/// `e'' = a`, `a` held over each period (exact: `e += edot Tc + a Tc^2 / 2`, `edot += a Tc`).
fn unit_loop(kind: &str, tc: f64, samples: usize, scale: f64) -> (Vec<f64>, Vec<[Vec<f64>; 3]>) {
    let mut c = AnyController::<N>::new(&controller(kind)).unwrap();
    let mut q = Vector::<N>::from_fn(|i, _| HELD[i] + scale * OFFSET[i]);
    let mut qdot = Vector::<N>::zeros();
    let mut a = Vector::<N>::zeros();
    let mut t = Vec::with_capacity(samples + 1);
    let mut out: Vec<[Vec<f64>; 3]> = (0..N).map(|_| [vec![], vec![], vec![]]).collect();
    for k in 0..=samples {
        let now = k as f64 * tc;
        let input = ControlInput {
            t: now,
            q,
            qdot,
            q_d: Vector::<N>::from_fn(|i, _| HELD[i]),
            qdot_d: Vector::zeros(),
            qddot_d: Vector::zeros(),
        };
        c.update(&input, &mut Unit, tc, &mut a).unwrap();
        t.push(now);
        for i in 0..N {
            out[i][0].push(q[i] - HELD[i]);
            out[i][1].push(a[i]);
            out[i][2].push(qdot[i]);
        }
        q += qdot * tc + a * (0.5 * tc * tc);
        qdot += a * tc;
    }
    (t, out)
}

#[test]
fn every_controller_brings_the_base_angles_and_joints_onto_the_reference() {
    let checked = scenario().validate().unwrap();
    assert_eq!(checked.n(), N);
    let tc = checked.sim().control_period;
    let settings: MetricSettings = *checked.metrics();
    let window_start = settings.window_start;
    assert_eq!((window_start, settings.window_end), (3.0, 6.0));
    let samples = (checked.sim().duration / tc).round() as usize;
    let outcome = run_scenario(&checked);
    let mut problems = Vec::new();
    for run in &outcome.runs {
        assert!(run.completed(), "{}: {:?}", run.label, run.stop);
        let (t, unit) = unit_loop(&run.label, tc, samples, 1.0);
        let mut band = [0.0f64; N];
        for k in 0..=40 {
            let (t, family) = unit_loop(&run.label, tc, samples, 0.5 + 0.025 * k as f64);
            for (i, [e, _, _]) in family.iter().enumerate() {
                let steady = t.iter().zip(e).filter(|(t, _)| **t >= window_start);
                band[i] = steady.fold(band[i], |m, (_, e)| m.max(e.abs()));
            }
        }
        for (i, got) in run.metrics.coordinates.iter().enumerate() {
            let [e, a, qdot] = &unit[i];
            let want = coordinate_metrics(settings, &t, e, a, qdot);
            let what = format!("{} coordinate {i}", run.label);
            let (Some(tc_run), Some(tc_unit)) = (got.convergence_time, want.convergence_time)
            else {
                problems.push(format!(
                    "{what}: converges at {:?}, the unit loop at {:?}",
                    got.convergence_time, want.convergence_time
                ));
                continue;
            };
            let slack = 0.01 * tc_unit + 5.0 * tc;
            if (tc_run - tc_unit).abs() > slack || tc_run >= window_start {
                problems.push(format!(
                    "{what}: converges at {tc_run} s, the unit loop at {tc_unit} s (± {slack} s)"
                ));
            }
            let rmse = got.rmse.unwrap();
            if rmse > band[i] {
                problems.push(format!(
                    "{what}: RMSE {rmse:e} rad, above the band {:e} of the law's own cycles",
                    band[i]
                ));
            }
            println!(
                "{what}: t_c {tc_run:.4} s (unit loop {tc_unit:.4}), RMSE {rmse:.2e} (band {:.2e})",
                band[i]
            );
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}
