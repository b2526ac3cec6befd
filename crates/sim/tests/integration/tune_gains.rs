//! Gain tuning: an evaluation's objective is the statistic, over its draws, of the weighted
//! metrics of runs made by hand; the tune is the same whatever the thread count; failures get
//! the documented penalty; a key both tuned and drawn is refused.

use std::path::Path;

use spacearm_sim::overrides::{Override, parse_override};
use spacearm_sim::source::load;
use spacearm_sim::tune::{TuneResult, TuneSpec, Tuner};
use spacearm_sim::{Metric, run_scenario};

/// A short robust tune of Case 3's NFTSMC-WNN: 0.5 s runs, two draws of kappa.
fn short(extra: &str) -> String {
    spacearm_test_support::tune::case3_tune(12, 2, 3, extra)
}

fn tuner(text: &str) -> Tuner {
    Tuner::new(TuneSpec::from_toml(text).unwrap(), Path::new("tune.toml")).unwrap()
}

fn tune(text: &str, jobs: usize) -> TuneResult {
    tuner(text)
        .run(Some(jobs), None, vec![], &|_, _, _| {})
        .unwrap()
}

/// The objective of one draw, by hand: Case 3 with the tune's settings, the draw's kappa and the
/// candidate's gains, run through the ordinary scenario path.
fn by_hand(kappa: f64, b1: f64, n_hat: f64) -> f64 {
    let mut set: Vec<Override> = ["sim.duration=0.5", "metrics.window=[0.1, 0.5]"]
        .iter()
        .map(|s| parse_override(s).unwrap())
        .collect();
    set.push(parse_override(&format!("nominal.kappa={kappa:?}")).unwrap());
    set.push(parse_override(&format!("controllers.NFTSMC-WNN.surface.b1={b1:?}")).unwrap());
    set.push(
        parse_override(&format!(
            "controllers.NFTSMC-WNN.wnn.n_hat_initial={n_hat:?}"
        ))
        .unwrap(),
    );
    let outcome = run_scenario(&load("case3", &set).unwrap());
    let run = outcome.run("NFTSMC-WNN").unwrap();
    assert!(run.completed());
    let c = &run.metrics.coordinates;
    let rmse: f64 = c.iter().map(|m| Metric::Rmse.of(m).unwrap()).sum();
    let energy = c.iter().map(|m| m.energy).fold(f64::MIN, f64::max);
    rmse + 1e-3 * energy
}

#[test]
fn an_evaluation_is_the_mean_of_its_draws_run_by_hand_and_jobs_do_not_matter() {
    let text = short("");
    let one = tune(&text, 1);
    let two = tune(&text, 2);
    assert_eq!(
        one.evaluations_csv().unwrap(),
        two.evaluations_csv().unwrap()
    );
    assert_eq!(one.evaluations.len(), 12);
    // Evaluation 0 is the paper's gains (b1 = 1, N̂(0) = 20), then generations of 4.
    let e0 = &one.evaluations[0];
    assert_eq!(
        (e0.generation, e0.values.as_slice()),
        (0, [1.0, 20.0].as_slice())
    );
    assert_eq!(one.evaluations[4].generation, 1);
    assert_eq!(one.evaluations[5].generation, 2);
    // The draws' kappas, from the sweep plan with seed 0.
    let plan = spacearm_sim::sweep::SweepSpec::from_toml(
        "scenario = \"case3\"\nmode = \"monte_carlo\"\nruns = 2\n[[parameters]]\nkey = \
         \"nominal.kappa\"\ndistribution = { kind = \"uniform\", low = 0.6, high = 1.0 }",
    )
    .unwrap()
    .plan()
    .unwrap();
    let kappas: Vec<f64> = plan
        .iter()
        .map(|p| p.swept[0].value.as_float().unwrap())
        .collect();
    for e in [&one.evaluations[0], &one.evaluations[7]] {
        assert_eq!(e.status, "ok", "{}", e.reason);
        let draws: Vec<f64> = kappas
            .iter()
            .map(|&k| by_hand(k, e.values[0], e.values[1]))
            .collect();
        for (got, want) in e.draws.iter().zip(&draws) {
            assert_eq!(got.unwrap(), *want);
        }
        assert_eq!(e.objective, (draws[0] + draws[1]) / 2.0);
    }
    for e in &one.evaluations {
        assert!((0.2..=5.0).contains(&e.values[0]) && (5.0..=60.0).contains(&e.values[1]));
    }
    let best = one.best().unwrap();
    assert!(
        one.evaluations
            .iter()
            .all(|e| e.objective >= best.objective)
    );
    // The validation compares the starting and best gains on fresh draws (another seed).
    let v = one.validation.as_ref().unwrap();
    assert_eq!(v.start_draws.len(), 2);
    assert_ne!(
        v.start_draws, e0.draws,
        "validation draws are not the tuning draws"
    );
    // best.toml runs as is and gives the best gains.
    let best_tree: toml::Table = toml::from_str(one.best_toml.as_ref().unwrap()).unwrap();
    let scenario = spacearm_sim::source::check_tree(best_tree, "best.toml").unwrap();
    assert_eq!(scenario.controllers().len(), 1);
    // The worst statistic differs from the mean, and Nelder–Mead runs the same loop.
    let worst = tune(
        &text.replace("seed = 3", "seed = 3\nstatistic = \"worst\""),
        2,
    );
    let w0 = &worst.evaluations[0];
    assert_eq!(w0.objective, w0.draws[0].unwrap().max(w0.draws[1].unwrap()));
    let nm = tune(
        &text.replace("seed = 3", "seed = 3\noptimiser = \"nelder_mead\""),
        2,
    );
    assert_eq!(nm.evaluations.len(), 12);
    assert_eq!(nm.evaluations[1].generation, 1);
    assert_eq!(
        nm.evaluations[3].generation, 1,
        "the initial simplex is one generation"
    );
    assert_eq!(nm.evaluations[4].generation, 2);
}

#[test]
fn failed_evaluations_get_the_penalty_and_the_tune_goes_on() {
    // A negative kappa is an invalid scenario: those candidates fail, the others do not (the
    // scenario itself, no draws).
    let text = short("sigma = 0.8")
        .replace("draws = 2\nvalidation_draws = 2\n", "")
        .replace(
            "[[parameters]]\nkey = \"nominal.kappa\"\ndistribution = { kind = \"uniform\", low = 0.6, high = 1.0 }\n",
            "",
        )
        .replace(
            "key = \"controllers.NFTSMC-WNN.surface.b1\"\nlow = 0.2\nhigh = 5.0\nscale = \"log\"",
            "key = \"nominal.kappa\"\nlow = -1.0\nhigh = 1.0\nstart = 0.8",
        );
    let r = tune(&text, 2);
    let failed: Vec<_> = r
        .evaluations
        .iter()
        .filter(|e| e.status == "failed")
        .collect();
    assert!(
        !failed.is_empty() && failed.len() < 12,
        "{}",
        r.evaluations_csv().unwrap()
    );
    for e in &failed {
        assert!(e.values[0] <= 0.0, "{e:?}");
        assert!(e.draws == [None]);
        assert!(e.reason.starts_with("invalid"), "{}", e.reason);
        let worst = r
            .evaluations
            .iter()
            .filter(|o| o.status == "ok" && o.generation <= e.generation)
            .map(|o| o.objective)
            .reduce(f64::max)
            .unwrap();
        assert_eq!(e.objective, worst + 10.0 * worst.abs().max(1.0));
    }
    // A torque rating no run keeps: every evaluation fails, none is best, nothing is fatal.
    let none = tune(&short("torque_rating = 1e-3"), 1);
    assert!(none.best().is_none() && none.best_toml.is_none());
    assert!(
        none.evaluations
            .iter()
            .all(|e| e.objective == 1e12 && e.reason.contains("exceeds torque_rating = 0.001"))
    );
}

#[test]
fn a_key_both_tuned_and_drawn_is_refused() {
    let text = short("").replace(
        "key = \"nominal.kappa\"\ndistribution",
        "key = \"controllers.*.wnn.n_hat_initial\"\ndistribution",
    );
    let e = Tuner::new(TuneSpec::from_toml(&text).unwrap(), Path::new("t.toml")).unwrap_err();
    assert!(
        e.to_string()
            .contains("keys[1] `controllers.NFTSMC-WNN.wnn.n_hat_initial`: the draws")
            && e.to_string().contains("tune it or draw it"),
        "{e}"
    );
}
