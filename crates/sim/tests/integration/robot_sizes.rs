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
    for (ra, rb) in a.runs.iter().zip(&b.runs) {
        assert!(ra.stop.is_none() && rb.stop.is_none());
        let (qa, qb) = (
            ra.series.column("q1").unwrap(),
            rb.series.column("q1").unwrap(),
        );
        let diff = qa
            .iter()
            .zip(qb)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        assert!(diff < 1e-6, "{}: RK4 and DoPri differ by {diff}", ra.label);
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
    let plant = DisturbedPlant {
        model,
        disturbance: DisturbanceModel::compile(&[DisturbanceTerm::Paper], 3, "d").unwrap(),
    };
    let nominal = ScaledModel { model, kappa: 0.8 };
    let mut controller = AnyController::<3>::new(&ControllerConfig::default()).unwrap();
    let reference = Reference::paper();
    let settings = SimSettings::new(0.5, 1e-4, 1e-4, Integrator::Rk4).unwrap();
    let initial = State::new(Vector::<3>::new(2.0, 2.0, 2.0), Vector::zeros());
    let mut recorder = Recorder::new(7, settings.periods());
    let mut stream = CsvStream::new(Vec::new(), 7);
    let mut sim = Simulation::new(
        &plant,
        &nominal,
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
