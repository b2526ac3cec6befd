//! Robots of any supported size run through the same scenario path (runtime N, dispatched
//! once to a runner generic over N), and the streaming CSV writer matches the result file.

use spacearm_sim::record::CsvStream;
use spacearm_sim::{DopriSettings, Integrator, Scenario, presets, run_scenario};

fn chain_scenario(n: usize) -> String {
    let list = |v: f64, base: f64| {
        let mut items = vec![format!("{base}")];
        items.extend((1..n).map(|_| format!("{v}")));
        format!("[{}]", items.join(", "))
    };
    let coords: Vec<String> = (0..n)
        .map(|i| {
            format!(
                "{{ kind = \"exponentials\", constant = {}, terms = [{{ c = -0.3, lambda = 1.0 }}] }}",
                0.1 * i as f64
            )
        })
        .collect();
    format!(
        r#"
        name = "chain{n}"
        [robot]
        masses = {}
        inertias = {}
        lengths = {}
        com_offsets = {}
        [reference]
        kind = "custom"
        coordinates = [{}]
        [initial]
        q = 0.5
        [sim]
        duration = 3.0
        dt = 2e-4
        control_period = 4e-4
        [[controllers]]
        kind = "nftsmc"
        [[controllers]]
        kind = "computed_torque_pd"
        "#,
        list(2.0, 40.0),
        list(0.2, 16.67),
        list(0.8, 1.0),
        list(0.4, 0.0),
        coords.join(", ")
    )
}

#[test]
fn chains_of_two_to_eight_bodies_track_their_reference() {
    for n in 2..=8 {
        let scenario = Scenario::from_toml_str(&chain_scenario(n)).unwrap();
        let checked = scenario
            .validate()
            .unwrap_or_else(|e| panic!("N = {n}: {e}"));
        assert_eq!(checked.n(), n);
        let outcome = run_scenario(&checked);
        for run in &outcome.runs {
            assert!(run.stop.is_none(), "N = {n}, {}: {:?}", run.label, run.stop);
            assert_eq!(run.metrics.coordinates.len(), n);
            assert!(run.series.column(&format!("q{}", n - 1)).is_some());
            for c in &run.metrics.coordinates {
                let final_error = c.convergence_time;
                assert!(
                    final_error.is_some(),
                    "N = {n}, {}: q{} did not converge",
                    run.label,
                    c.coordinate
                );
            }
        }
    }
}

#[test]
fn dopri5_runs_a_scenario_like_rk4() {
    let mut rk4 = presets::case3();
    rk4.sim.duration = 1.0;
    rk4.sim.control_period = 1e-3;
    rk4.sim.dt = 1e-4;
    let mut dopri = rk4.clone();
    dopri.sim.dt = 1e-3;
    dopri.sim.integrator = Integrator::Dopri5(DopriSettings {
        rtol: 1e-10,
        atol: 1e-12,
        ..DopriSettings::default()
    });
    let a = run_scenario(&rk4.validate().unwrap());
    let b = run_scenario(&dopri.validate().unwrap());
    // Every coordinate and rate: DoPri keeps each step within rtol of the state, and RK4 at
    // 0.1 ms is far more accurate than that (dt^4 = 1e-16), so the two stay within a few
    // hundred steps' worth of rtol: 10 rtol of each column's size (measured: 2.5e-13 rad on q,
    // 3.8e-11 rad/s on qdot).
    for (ra, rb) in a.runs.iter().zip(&b.runs) {
        assert!(ra.stop.is_none() && rb.stop.is_none());
        for name in ["q0", "q1", "q2", "qdot0", "qdot1", "qdot2"] {
            let (qa, qb) = (
                ra.series.column(name).unwrap(),
                rb.series.column(name).unwrap(),
            );
            let size = qa.iter().fold(1.0f64, |m, x| m.max(x.abs()));
            let diff = qa
                .iter()
                .zip(qb)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            assert!(
                diff <= 10.0 * 1e-10 * size,
                "{} {name}: RK4 and DoPri differ by {diff:e}",
                ra.label
            );
        }
    }
}

#[test]
fn the_streaming_csv_writer_writes_the_same_bytes_as_the_result_file() {
    use spacearm_control::{AnyController, ControllerConfig, Vector};
    use spacearm_model::{ChainParams, ScaledModel, TwoLinkClosedForm};
    use spacearm_sim::disturbance::DisturbanceModel;
    use spacearm_sim::{DisturbanceTerm, DisturbedPlant, Recorder, Reference, SimSettings};
    use spacearm_sim::{Simulation, State};

    let model = TwoLinkClosedForm::new(ChainParams::paper());
    let mut plant = DisturbedPlant {
        model,
        disturbance: DisturbanceModel::compile(&[DisturbanceTerm::Paper], 3, "d").unwrap(),
    };
    let mut nominal = ScaledModel { model, kappa: 0.8 };
    let mut controller = AnyController::<3>::new(&ControllerConfig::default()).unwrap();
    let reference = Reference::paper();
    let settings = SimSettings::new(0.5, 1e-4, 1e-4, Integrator::Rk4).unwrap();
    let initial = State::new(Vector::<3>::new(2.0, 2.0, 2.0), Vector::zeros());
    let mut recorder = Recorder::new(7, settings.periods());
    let mut stream = CsvStream::new(Vec::new(), 7);
    let mut sim = Simulation::new(
        &mut plant,
        &mut nominal,
        &mut controller,
        &reference,
        initial,
        settings,
    );
    sim.run(&mut [&mut recorder, &mut stream]).unwrap();
    let streamed = stream.finish().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("t.csv");
    spacearm_sim::output::write_csv(recorder.series(), &path).unwrap();
    let written = std::fs::read(&path).unwrap();
    assert_eq!(
        String::from_utf8(streamed).unwrap(),
        String::from_utf8(written).unwrap()
    );
}

#[test]
fn the_size_dispatch_hands_each_call_to_the_robots_own_model() {
    use spacearm_model::{ChainParams, Dynamics, Matrix, PlanarChain, TwoLinkClosedForm, Vector};
    use spacearm_sim::scenario::{BaseMode, RobotModel};
    use spacearm_sim::spatial::SpatialRobot;

    // The general planar chain of the paper's robot against the paper's closed form (SPEC §1),
    // an independent formulation: D, and H qdot (the Coriolis vector, unique where H is not).
    let mut closed = TwoLinkClosedForm::new(ChainParams::paper());
    let mut chain = RobotModel::Chain(PlanarChain::new(ChainParams::paper()));
    let (q, qdot) = (
        Vector::<3>::new(0.4, -0.9, 1.3),
        Vector::<3>::new(0.7, -0.2, 0.5),
    );
    let (mut d_closed, mut h_closed) = (Matrix::<3>::zeros(), Matrix::<3>::zeros());
    closed.mass_matrix(&q, &mut d_closed);
    closed.coriolis_matrix(&q, &qdot, &mut h_closed);
    // NaN-filled outputs: a call that writes nothing is seen.
    let (mut d, mut h) = (Matrix::<3>::repeat(f64::NAN), Matrix::<3>::repeat(f64::NAN));
    chain.mass_matrix(&q, &mut d);
    chain.coriolis_matrix(&q, &qdot, &mut h);
    assert!((d - d_closed).abs().max() < 1e-12, "D {d} vs {d_closed}");
    let gap = (h * qdot - h_closed * qdot).abs().max();
    assert!(gap < 1e-12, "H qdot: gap {gap:e}");

    // The spatial arm: the shipped paper robot, attitude-controlled (θx, θy, θz, q1, q2), gives
    // the spatial model's own values, bit for bit.
    let robot =
        SpatialRobot::shipped("paper-2link", BaseMode::AttitudeControlled, "robot").unwrap();
    let mut spatial = robot.dynamics();
    let mut dispatched = RobotModel::<5>::Spatial(spatial.clone());
    let q = Vector::<5>::from_column_slice(&[0.0, 0.0, 0.4, -0.9, 1.3]);
    let qdot = Vector::<5>::from_column_slice(&[0.0, 0.0, 0.7, -0.2, 0.5]);
    let (mut d_own, mut h_own) = (Matrix::<5>::zeros(), Matrix::<5>::zeros());
    Dynamics::<5>::mass_matrix(&mut spatial, &q, &mut d_own);
    Dynamics::<5>::coriolis_matrix(&mut spatial, &q, &qdot, &mut h_own);
    let (mut d, mut h) = (Matrix::<5>::repeat(f64::NAN), Matrix::<5>::repeat(f64::NAN));
    dispatched.mass_matrix(&q, &mut d);
    dispatched.coriolis_matrix(&q, &qdot, &mut h);
    assert_eq!((d, h), (d_own, h_own));
    // In the plane (θx = θy = 0 and at rest about x and y) its (θz, q1, q2) block is the planar
    // robot's: D, and the Coriolis vector.
    let block = d.fixed_view::<3, 3>(2, 2).into_owned();
    assert!(
        (block - d_closed).abs().max() < 1e-10,
        "D block {block} vs {d_closed}"
    );
    let coriolis = (h * qdot).fixed_rows::<3>(2).into_owned();
    let gap = (coriolis - h_closed * Vector::<3>::new(0.7, -0.2, 0.5))
        .abs()
        .max();
    assert!(gap < 1e-10, "H qdot block: gap {gap:e}");
}
