//! Fixed-iteration runs for `valgrind --tool=callgrind`: repeatable instruction counts and libm
//! call counts (exp, sin/cos, pow, cbrt, …) per operation, independent of machine noise.
//!
//! ```text
//! counts <operation> <iterations>     run one operation; only `measured` is meant to be counted
//! counts --list                       the operation names
//! ```
//!
//! The operations are the criterion benchmarks' (`controllers.rs`, `crates/model/benches/`):
//! `update/<kind>` and `closed_loop_step/<kind>` on the Case 3 loop from the mid-transient state,
//! and `<model>/<function>` for the models. Each runs inside the never-inlined [`measured`], so
//!
//! ```text
//! valgrind --tool=callgrind --toggle-collect='*measured*' target/release/deps/counts-<hash> update/nftsmc_wnn 10000
//! ```
//!
//! counts exactly the operation. `crates/control/benches/callgrind.sh` does this for every
//! operation and prints instructions and libm calls per iteration. Run natively, the binary also
//! prints the thread CPU time per iteration (`cputime.sh` runs every operation so), which unlike
//! wall time does not grow when other processes compete for the cores. Under `cargo bench`
//! (argument `--bench`) it runs every operation a few times, so that the operations stay in
//! working order.

mod common;

use std::hint::black_box;
use std::sync::atomic::{AtomicU64, Ordering};

use common::{Case3, PERIOD};
use spacearm_control::{Controller, ControllerConfig};
use spacearm_model::{
    ChainParams, Dynamics, Matrix, PlanarChain, TwoLinkClosedForm, Vector, forward_dynamics,
};

/// Runs `op` `iterations` times; the only function callgrind is told to collect.
#[inline(never)]
fn measured(iterations: usize, mut op: impl FnMut()) {
    for _ in 0..iterations {
        op();
    }
}

/// Thread CPU time (ns) spent in [`measured`] so far.
static CPU_NS: AtomicU64 = AtomicU64::new(0);

/// This thread's CPU time (ns) from `/proc/thread-self/schedstat` (Linux; updated at every
/// scheduler tick, so a run of a second or more is accurate to well under 1%), or 0.
fn thread_cpu_ns() -> u64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse().ok())
        .unwrap_or(0)
}

/// [`measured`], with its thread CPU time added to [`CPU_NS`] (read outside `measured`, so that
/// callgrind does not count the reads). CPU time, unlike wall time, does not grow when other
/// processes take the core, so it gives usable timings on a busy machine.
fn timed(iterations: usize, op: impl FnMut()) {
    let start = thread_cpu_ns();
    measured(iterations, op);
    CPU_NS.fetch_add(thread_cpu_ns().saturating_sub(start), Ordering::Relaxed);
}

/// Samples per pass before a controller's state is restored (as in `controllers.rs`).
const PASS: usize = 1000;

fn update(kind: &str, iterations: usize) {
    let mut run = Case3::mid_transient(kind);
    let start = run.controller.clone();
    let inputs = run.record_inputs(PASS);
    let mut nominal = run.nominal;
    let mut controller = start.clone();
    let mut tau = Vector::<3>::zeros();
    // Whole passes only, so that every count covers the same samples.
    for _ in 0..iterations.div_ceil(PASS) {
        timed(PASS, {
            let mut k = 0;
            let controller = &mut controller;
            let (inputs, tau, nominal) = (&inputs, &mut tau, &mut nominal);
            move || {
                controller
                    .update(black_box(&inputs[k]), &mut *nominal, PERIOD, tau)
                    .expect("update");
                black_box(&tau);
                k += 1;
            }
        });
        controller.clone_from(&start);
    }
}

fn closed_loop_step(kind: &str, iterations: usize) {
    let start = Case3::mid_transient(kind);
    let mut run = start.clone();
    for _ in 0..iterations.div_ceil(PASS) {
        timed(PASS, || {
            run.step();
            black_box(&run.q);
        });
        run.clone_from(&start);
    }
}

fn model<const N: usize, M: Dynamics<N>>(model: &mut M, function: &str, iterations: usize) -> bool {
    let q = Vector::<N>::from_fn(|i, _| 0.1 * (i + 1) as f64);
    let qdot = Vector::<N>::from_fn(|i, _| [0.3, -0.2, 0.5, 0.1, -0.4, 0.25][i % 6]);
    let tau = Vector::<N>::from_fn(|i, _| 1.0 - 0.3 * i as f64);
    let (mut d, mut h, mut qddot) = (Matrix::<N>::zeros(), Matrix::<N>::zeros(), qdot);
    match function {
        "mass_matrix" => timed(iterations, || {
            model.mass_matrix(black_box(&q), &mut d);
            black_box(&d);
        }),
        "coriolis_matrix" => timed(iterations, || {
            model.coriolis_matrix(black_box(&q), black_box(&qdot), &mut h);
            black_box(&h);
        }),
        "mass_and_coriolis" => timed(iterations, || {
            model.mass_and_coriolis(black_box(&q), black_box(&qdot), &mut d, &mut h);
            black_box((&d, &h));
        }),
        "forward_dynamics" => timed(iterations, || {
            forward_dynamics(
                &mut *model,
                black_box(&q),
                black_box(&qdot),
                &tau,
                &mut qddot,
            )
            .expect("SPD");
            black_box(&qddot);
        }),
        _ => return false,
    }
    true
}

const MODELS: [&str; 3] = ["closed_form_n3", "chain_n3", "chain_n6"];
const FUNCTIONS: [&str; 4] = [
    "mass_matrix",
    "coriolis_matrix",
    "mass_and_coriolis",
    "forward_dynamics",
];
const LOOP_KINDS: [&str; 3] = ["nftsmc", "nftsmc_wnn", "computed_torque_pd"];

fn operations() -> Vec<String> {
    let mut out: Vec<String> = MODELS
        .iter()
        .flat_map(|m| FUNCTIONS.iter().map(move |f| format!("{m}/{f}")))
        .collect();
    out.extend(ControllerConfig::feedback_kinds().map(|k| format!("update/{k}")));
    out.extend(LOOP_KINDS.iter().map(|k| format!("closed_loop_step/{k}")));
    out
}

/// A five-link arm on a heavy base (`N = 6`), as in the model benchmarks.
fn six_body_params() -> ChainParams<6> {
    ChainParams::new(
        [40.0, 5.0, 4.0, 3.0, 2.0, 1.0],
        [16.67, 1.8, 1.5, 1.2, 0.6, 0.2],
        [1.0, 1.2, 1.0, 0.8, 0.6, 0.4],
        [0.0, 0.6, 0.5, 0.4, 0.3, 0.2],
    )
    .expect("valid parameters")
}

fn is_feedback(kind: &str) -> bool {
    ControllerConfig::feedback_kinds().any(|k| k == kind)
}

fn run(operation: &str, iterations: usize) -> bool {
    let Some((group, name)) = operation.split_once('/') else {
        return false;
    };
    let paper = ChainParams::paper();
    match group {
        "update" if is_feedback(name) => update(name, iterations),
        "closed_loop_step" if is_feedback(name) => closed_loop_step(name, iterations),
        "closed_form_n3" => return model(&mut TwoLinkClosedForm::new(paper), name, iterations),
        "chain_n3" => return model(&mut PlanarChain::new(paper), name, iterations),
        "chain_n6" => return model(&mut PlanarChain::new(six_body_params()), name, iterations),
        _ => return false,
    }
    true
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.as_slice() {
        [flag] if flag == "--list" => {
            for op in operations() {
                println!("{op}");
            }
        }
        [op, iterations] if iterations.parse::<usize>().is_ok() => {
            let iterations: usize = iterations.parse().expect("checked");
            if !run(op, iterations) {
                eprintln!("unknown operation `{op}`; `--list` names them");
                std::process::exit(2);
            }
            // Controller operations run in whole passes of PASS samples.
            let done = if op.starts_with("update/") || op.starts_with("closed_loop_step/") {
                iterations.div_ceil(PASS) * PASS
            } else {
                iterations
            };
            let cpu = CPU_NS.load(Ordering::Relaxed) as f64 / done as f64;
            println!("{op}: {done} iterations, {cpu:.1} ns thread CPU time per iteration");
        }
        // `cargo bench` passes `--bench` (and maybe a filter): smoke-run every operation.
        rest if rest.iter().any(|a| a == "--bench") => {
            for op in operations() {
                assert!(run(&op, 10), "{op}");
            }
            println!(
                "counts: every operation runs; count instructions with crates/control/benches/callgrind.sh"
            );
        }
        _ => {
            eprintln!("usage: counts <operation> <iterations> | counts --list");
            std::process::exit(2);
        }
    }
}
