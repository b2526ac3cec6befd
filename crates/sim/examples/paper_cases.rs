//! Runs presets and prints their metrics and wall times.
//!
//! `cargo run --release -p spacearm-sim --example paper_cases -- case1 case3 case4 [--out DIR]`

use spacearm_sim::{Metric, presets, run_scenario, write_results};
use std::time::Instant;

fn main() {
    let mut names = Vec::new();
    let mut out = None;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        if a == "--out" {
            out = args.next();
        } else {
            names.push(a);
        }
    }
    if names.is_empty() {
        names = vec!["case1".into(), "case3".into(), "case4".into()];
    }
    for name in names {
        let Some(scenario) = presets::preset(&name) else {
            eprintln!("unknown preset {name}");
            std::process::exit(2);
        };
        let checked = match scenario.validate() {
            Ok(c) => c,
            Err(e) => {
                eprintln!("{name}: {e}");
                std::process::exit(1);
            }
        };
        let start = Instant::now();
        let outcome = run_scenario(&checked);
        let total = start.elapsed();
        println!(
            "== {name} ({:.3} s wall for all runs in parallel)",
            total.as_secs_f64()
        );
        for run in &outcome.runs {
            println!(
                "  {:<12} {:>8.3} ms  steps {}  status {}",
                run.label,
                run.wall_time.as_secs_f64() * 1e3,
                run.counters.stats.integrator.steps,
                run.stop
                    .as_ref()
                    .map_or("completed".to_string(), |e| e.to_string())
            );
            for c in &run.metrics.coordinates {
                println!(
                    "    q{}: tc {:>8} s  mean {:>11}  rmse {:>11}  iae {:>11}  itae {:>11}  energy {:>10.4}  smooth {:>11.4e}  peak {:>9.3}",
                    c.coordinate,
                    c.convergence_time.map_or("-".into(), |v| format!("{v:.4}")),
                    c.mean_error.map_or("-".into(), |v| format!("{v:.4e}")),
                    c.rmse.map_or("-".into(), |v| format!("{v:.4e}")),
                    c.iae.map_or("-".into(), |v| format!("{v:.4e}")),
                    c.itae.map_or("-".into(), |v| format!("{v:.4e}")),
                    c.energy,
                    c.smoothness,
                    c.peak_torque,
                );
            }
        }
        let first = &outcome.runs[0];
        for other in &outcome.runs[1..] {
            let imp = first.metrics.improvement_over(&other.metrics);
            let f = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.2}%"));
            println!(
                "  {} over {}: convergence per joint [{}] mean {} | of totals: conv {} mean-err {} rmse {} iae {} itae {} energy {} smooth {}",
                first.label,
                other.label,
                imp.coordinates
                    .iter()
                    .map(|c| f(c.get(Metric::ConvergenceTime)))
                    .collect::<Vec<_>>()
                    .join(", "),
                f(imp.overall.get(Metric::ConvergenceTime)),
                f(imp.of_totals.get(Metric::ConvergenceTime)),
                f(imp.of_totals.get(Metric::MeanError)),
                f(imp.of_totals.get(Metric::Rmse)),
                f(imp.of_totals.get(Metric::Iae)),
                f(imp.of_totals.get(Metric::Itae)),
                f(imp.of_totals.get(Metric::Energy)),
                f(imp.of_totals.get(Metric::Smoothness)),
            );
        }
        if let Some(dir) = &out {
            let target = std::path::Path::new(dir).join(&name);
            write_results(&outcome, &target).expect("write results");
            println!("  wrote {}", target.display());
        }
    }
}
