//! `spacearm reproduce`: every case of SPEC §6, the paper's Tables 2, 3, 4, 6, 7, 8 rebuilt
//! with ours beside them, a verdict per claim, Figs. 3–16, a sensitivity grid and the list of
//! choices where this differs from the paper, as one HTML page (`index.html`, opens from disk),
//! `report.md`, CSV tables and every case's ordinary result folder.
//!
//! Layout of the output directory:
//!
//! ```text
//! index.html  report.md
//! tables/     table2.csv … table8.csv, table*-improvements.csv, claims.csv, sensitivity.csv
//! figures/    fig03-error.svg … fig16-torque.svg, sensitivity-*.svg
//! cases/      <preset>/ as written by `spacearm run <preset> --out …`
//! sensitivity/<factor>/ runs.csv, runs.parquet, summary.csv, summary.json (the sweep tables)
//! ```

pub mod compare;
pub mod metric;
pub mod paper;
pub mod render;
pub mod sensitivity;

use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use rayon::prelude::*;
use spacearm_sim::output::{write_dir_atomically, write_results_with};
use spacearm_sim::run::{ScenarioOutcome, run_scenario};
use toml::Value;

use crate::error::{EXIT_FAILURE, InputError};
use crate::figures::write_figures;
use crate::plots::ImageFormat;
use spacearm_sim::overrides::{Override, apply_all};
use spacearm_sim::source::{check_tree, scenario_tree};

use compare::{Claim, Outcomes, TextTable, Verdict};

/// The paper, cited.
pub const PAPER: &str = "Mei, Zheng, Ai, Xiong, Zhu, Fu: “Adaptive Nonsingular Fast Terminal \
Sliding Mode Control for Space Robot Based on Wavelet Neural Network Under Lumped \
Uncertainties”, Aerospace 2026, 13(4), 334. doi:10.3390/aerospace13040334";

/// The presets the report runs, in order (SPEC §6).
pub const CASES: [&str; 6] = [
    "case1",
    "case1-hosmc",
    "case1-params",
    "case2",
    "case3",
    "case4",
];

/// Options of `spacearm reproduce`.
#[derive(Clone, Debug, Default)]
pub struct Options {
    /// Override every case's duration (s); the metric window follows (see [`window_for`]).
    pub duration: Option<f64>,
    /// Worker threads (all cores if `None`).
    pub jobs: Option<usize>,
    /// Skip the sensitivity grid.
    pub no_sensitivity: bool,
    /// Print only errors.
    pub quiet: bool,
}

/// The steady-state window for a run of `duration` seconds: `[min(5, T/4), T]`, which is SPEC's
/// default `[5 s, T]` at the paper's T = 20 s and keeps three quarters of a shortened run.
pub fn window_for(duration: f64) -> [f64; 2] {
    [(duration / 4.0).min(5.0), duration]
}

/// The `--set` overrides that `--duration` stands for.
pub fn duration_overrides(duration: Option<f64>) -> Vec<Override> {
    let Some(t) = duration else {
        return Vec::new();
    };
    let [a, b] = window_for(t);
    vec![
        Override {
            key: "sim.duration".into(),
            value: Value::Float(t),
        },
        Override {
            key: "metrics.window".into(),
            value: Value::Array(vec![Value::Float(a), Value::Float(b)]),
        },
    ]
}

/// The command that reproduces one case alone.
pub fn run_command(preset: &str, duration: Option<f64>) -> String {
    let mut cmd = format!("spacearm run {preset} --out out/{preset}");
    if let Some(t) = duration {
        let [a, b] = window_for(t);
        cmd.push_str(&format!(
            " --set sim.duration={t} --set metrics.window=[{a},{b}]"
        ));
    }
    cmd
}

/// A block of the report after the summary.
#[derive(Clone, Debug)]
pub enum Section {
    /// A heading with paragraphs.
    Heading {
        /// HTML id.
        id: &'static str,
        /// Heading text.
        title: String,
        /// Paragraphs (`code` spans allowed).
        text: Vec<String>,
    },
    /// A table.
    Table(TextTable),
    /// A figure.
    Figure(FigureEntry),
    /// A bullet list.
    List(Vec<String>),
    /// A list of links: text, relative href, note.
    Links(Vec<(String, String, String)>),
}

/// One figure of the report.
#[derive(Clone, Debug)]
pub struct FigureEntry {
    /// HTML id, e.g. `fig10`.
    pub id: String,
    /// Title, e.g. "Fig. 10 (paper): Trajectory tracking errors".
    pub title: String,
    /// What produced it.
    pub caption: String,
    /// The command that reproduces it alone.
    pub command: String,
    /// Relative path of the SVG file beside the report.
    pub file: String,
    /// The SVG text.
    pub svg: String,
    /// Draw at half width.
    pub small: bool,
}

/// Everything the report shows.
#[derive(Clone, Debug, Default)]
pub struct Report {
    /// Key findings in words, shown at the top.
    pub findings: Vec<String>,
    /// The claims with verdicts.
    pub claims: Vec<Claim>,
    /// The run settings, one line.
    pub settings: String,
    /// Wall time of the simulations (s).
    pub wall_time: f64,
    /// The body.
    pub sections: Vec<Section>,
}

impl Report {
    /// (confirmed, contradicted, not comparable).
    pub fn verdict_counts(&self) -> (usize, usize, usize) {
        let count = |v| self.claims.iter().filter(|c| c.verdict == v).count();
        (
            count(Verdict::Confirmed),
            count(Verdict::Contradicted),
            count(Verdict::NotComparable),
        )
    }

    /// The settings line under the title.
    pub fn settings_line(&self) -> String {
        format!(
            "{} Simulated in {:.1} s wall time. Generated by `spacearm reproduce` {}.",
            self.settings,
            self.wall_time,
            env!("CARGO_PKG_VERSION")
        )
    }

    /// The claims as a table.
    pub fn claims_table(&self) -> TextTable {
        TextTable {
            id: "claims".into(),
            title: "Claims and verdicts".into(),
            note: format!(
                "A percentage is confirmed when ours has the paper's sign and lies within a factor \
                 of two of it; an ordering is confirmed when it holds on every coordinate (a \
                 difference under {} % is a tie, which does not confirm a strict ordering).",
                compare::TIE_PERCENT
            ),
            header: vec![
                "Source".into(),
                "Claim".into(),
                "Paper".into(),
                "Ours".into(),
                "Verdict".into(),
                "Reason".into(),
            ],
            rows: self
                .claims
                .iter()
                .map(|c| {
                    vec![
                        c.source.clone(),
                        c.statement.clone(),
                        c.paper.clone(),
                        c.ours.clone(),
                        c.verdict.word().to_string(),
                        c.reason.clone(),
                    ]
                })
                .collect(),
        }
    }
}

/// A paper figure and the case and standard plot that stand for it.
struct PaperFigure {
    number: u8,
    caption: &'static str,
    preset: &'static str,
    stem: &'static str,
}

const FIGURES: [PaperFigure; 14] = [
    PaperFigure {
        number: 3,
        caption: "Tracking errors under different parameters",
        preset: "case1-params",
        stem: "error",
    },
    PaperFigure {
        number: 4,
        caption: "Trajectory tracking (NFTSMC vs TSMC)",
        preset: "case1",
        stem: "tracking",
    },
    PaperFigure {
        number: 5,
        caption: "Trajectory tracking errors (NFTSMC vs TSMC)",
        preset: "case1",
        stem: "error",
    },
    PaperFigure {
        number: 6,
        caption: "Tracking error comparisons with Higher-Order Sliding Mode Controller",
        preset: "case1-hosmc",
        stem: "error_log",
    },
    PaperFigure {
        number: 7,
        caption: "Trajectory tracking under different initial states",
        preset: "case2",
        stem: "tracking",
    },
    PaperFigure {
        number: 8,
        caption: "Trajectory tracking errors (different initial states)",
        preset: "case2",
        stem: "error",
    },
    PaperFigure {
        number: 9,
        caption: "Trajectory tracking (NFTSMC vs NFTSMC-WNN)",
        preset: "case3",
        stem: "tracking",
    },
    PaperFigure {
        number: 10,
        caption: "Trajectory tracking errors (NFTSMC vs NFTSMC-WNN)",
        preset: "case3",
        stem: "error_log",
    },
    PaperFigure {
        number: 11,
        caption: "Input torques (NFTSMC vs NFTSMC-WNN)",
        preset: "case3",
        stem: "torque",
    },
    PaperFigure {
        number: 12,
        caption: "The adaptive value of ψ̂ (weight norm per coordinate)",
        preset: "case3",
        stem: "weights",
    },
    PaperFigure {
        number: 13,
        caption: "The adaptive value of N̂",
        preset: "case3",
        stem: "n_hat",
    },
    PaperFigure {
        number: 14,
        caption: "Trajectory tracking (WNN vs RBF vs DO)",
        preset: "case4",
        stem: "tracking",
    },
    PaperFigure {
        number: 15,
        caption: "Trajectory tracking errors (WNN vs RBF vs DO)",
        preset: "case4",
        stem: "error_log",
    },
    PaperFigure {
        number: 16,
        caption: "Input torques (WNN vs RBF vs DO)",
        preset: "case4",
        stem: "torque",
    },
];

/// The SPEC choices and simulation settings that separate our numbers from the paper's.
fn differences(opts: &Options) -> Vec<String> {
    let mut v = vec![
        "Desired trajectory **[choice]**: the extraction lost its signs; SPEC §2 reads `q_d0 = 5/4 − 7/5 e^−t + 7/20 e^−4t`, `q_d1 = 27/20 − e^−t + 1/4 e^−4t`, `q_d2 = −11/20 + e^−t − 1/4 e^−4t` (every `qdot_d(0) = 0`).".to_string(),
        "Initial state **[choice]**: `q(0) = [2, 2, 2] rad`, `qdot(0) = 0`; Case 2 uses 1.5, 2 and 2.5 rad in every coordinate.".into(),
        "Uncertainty bound `rho = a0 + a1 |e| + a2 |edot|`, elementwise **[choice]**; switching gain `eps = 0.5` **[choice]**.".into(),
        "WNN **[choice]**: one network per coordinate with input `(e_i, edot_i, s_i)`, 27 nodes on the grid `{−1, 0, 1}^3`, dilation 2; initial weights `[0.1, 0.2, 0.5]_i` on every node of coordinate i (**[choice of reading]** of Table 5); `N_hat(0) = 20`, `nN = 0.01` **[choice]**.".into(),
        "NFTSMC-RBF: the same as the WNN with a Gaussian basis, same centres, width, rates and initial weights.".into(),
        "NFTSMC-DO **[choice]**: Chen-type lumped-uncertainty observer, `L = 50 I`, `Gamma_hat(0) = 0`.".into(),
        "HOSMC **[choice]**: super-twisting on the same surface, `k1 = 10`, `k2 = 20`.".into(),
        "Case 1 \"TSMC\" **[choice]**: the nonsingular TSMC of Feng, Yu and Man (2002) with `beta = 1`, `p/q = 5/3`, `eta = 0.5`; the paper's ref. [34] is not specified further.".into(),
        "Fig. 3 parameter variants **[choice]**: the paper does not list them; we run the paper's set against `g2 = 1.3` and `1.9`, `N = 5` and `50`, `b1 = b2 = 0.5` and `2`, one change at a time.".into(),
        "Steady-state window **[choice]**: `[5 s, T]` for the mean error, RMSE, IAE and ITAE (the paper's text mentions 5–20 s for averages); energy and smoothness over the whole run (the paper's formula shows an integral from 0 to 2 or 20, the exponent being lost).".into(),
        "Convergence time: the first `t_c` after which `|e_i| <= delta` for good, `delta = 1e-3 rad`; the paper does not state its threshold.".into(),
    ];
    let s = scenario_tree("case3").ok().and_then(|mut t| {
        apply_all(&mut t, &duration_overrides(opts.duration)).ok()?;
        check_tree(t, "case3").ok()
    });
    if let Some(s) = s {
        let sim = s.sim();
        let m = s.metrics();
        v.push(format!(
            "Simulation: sampled-data control every `Tc = {} s` with zero-order hold; plant integrated by `{:?}` with step `dt = {} s`; duration {} s; adaptive states by forward Euler at `Tc`; metrics on every control sample, threshold `delta = {} rad`, window `[{}, {}] s`. The paper states none of its step size, solver or thresholds.",
            sim.control_period, sim.integrator, sim.dt, sim.duration, m.delta, m.window_start, m.window_end
        ));
    }
    v.push("Why exact digits cannot match: the paper's step size, solver, sampling, convergence threshold, metric window and several signs and exponents (lost in extraction) are unknown; sliding-mode chattering makes steady-state metrics (RMSE, smoothness) depend strongly on the step size and sampling; and the paper's own tables are not always consistent with its printed percentages (see the \"from its table\" columns).".into());
    v
}

/// Findings stated in words from our runs.
fn findings(outcomes: &Outcomes, claims: &[Claim]) -> Vec<String> {
    let mut f = Vec::new();
    let (ok, bad, na) = (
        claims
            .iter()
            .filter(|c| c.verdict == Verdict::Confirmed)
            .count(),
        claims
            .iter()
            .filter(|c| c.verdict == Verdict::Contradicted)
            .count(),
        claims
            .iter()
            .filter(|c| c.verdict == Verdict::NotComparable)
            .count(),
    );
    f.push(format!(
        "Of {} checked claims, our runs confirm {ok}, contradict {bad} and cannot compare {na}.",
        claims.len()
    ));
    let tc = |preset: &str, label: &str| -> Vec<Option<f64>> {
        outcomes
            .get(preset)
            .and_then(|o| o.run(label))
            .map(|r| {
                r.metrics
                    .coordinates
                    .iter()
                    .map(|c| c.convergence_time)
                    .collect()
            })
            .unwrap_or_default()
    };
    let fmt = |v: &[Option<f64>]| {
        v.iter()
            .map(|x| x.map_or("—".into(), |x| format!("{x:.3}")))
            .collect::<Vec<_>>()
            .join(" / ")
    };
    let (w, n) = (tc("case3", "NFTSMC-WNN"), tc("case3", "NFTSMC"));
    if !w.is_empty() && !n.is_empty() {
        let faster = w
            .iter()
            .zip(&n)
            .all(|(a, b)| matches!((a, b), (Some(a), Some(b)) if a < b));
        f.push(format!(
            "Case 3 (Table 4): NFTSMC-WNN converges in {} s, NFTSMC in {} s (paper: 1.92 / 1.59 / 2.54 s vs 2.36 / 2.12 / 3.12 s). {}",
            fmt(&w),
            fmt(&n),
            if faster {
                "The WNN is faster on every coordinate, as the paper says."
            } else {
                "Under SPEC's readings the WNN does not converge faster than NFTSMC: the paper's central convergence claim is not reproduced."
            }
        ));
    }
    let c1 = tc("case1", "NFTSMC");
    if let [Some(a), _, Some(c)] = c1.as_slice() {
        if (a - c).abs() < 1e-3 {
            f.push(format!(
                "Case 1 (Table 2): with the exact model each coordinate's closed loop is decoupled and `e0(0) = e2(0)`, so NFTSMC's q0 and q2 converge at the same time ({a:.4} s and {c:.4} s); the paper's 2.7 s vs 2.1 s pattern cannot be matched under these readings."
            ));
        } else {
            f.push(format!(
                "Case 1 (Table 2): NFTSMC converges in {} s.",
                fmt(&c1)
            ));
        }
    }
    f
}

/// Case 2's text claim: NFTSMC converges in about 2 s, 1.8 s and 1.83 s from q(0) = 1.5, 2, 2.5.
fn case2_claim(outcomes: &Outcomes) -> Claim {
    let paper = [("q0=1.5", 2.0), ("q0=2", 1.8), ("q0=2.5", 1.83)];
    let ours: Vec<Option<f64>> = paper
        .iter()
        .map(|(label, _)| {
            let run = outcomes.get("case2")?.run(label)?;
            run.metrics
                .coordinates
                .iter()
                .map(|c| c.convergence_time)
                .try_fold(0.0f64, |a, b| b.map(|b| a.max(b)))
        })
        .collect();
    let text = |v: &[Option<f64>]| {
        v.iter()
            .map(|x| x.map_or("—".into(), |x| format!("{x:.2} s")))
            .collect::<Vec<_>>()
            .join(" / ")
    };
    let (verdict, reason) = if ours.iter().any(Option::is_none) {
        (
            Verdict::NotComparable,
            "a run did not converge within δ".to_string(),
        )
    } else {
        let off: Vec<String> = paper
            .iter()
            .zip(&ours)
            .filter(|((_, p), o)| (o.unwrap_or(f64::INFINITY) - p).abs() > 0.5)
            .map(|((l, _), _)| l.to_string())
            .collect();
        if off.is_empty() {
            (
                Verdict::Confirmed,
                "every run within 0.5 s of the paper's time".to_string(),
            )
        } else {
            (
                Verdict::Contradicted,
                format!(
                    "more than 0.5 s from the paper's time for {}",
                    off.join(", ")
                ),
            )
        }
    };
    Claim {
        source: "§5.2 text (Figs. 7–8)".into(),
        statement: "NFTSMC converges from q(0) = 1.5 / 2 / 2.5 rad in about 2 / 1.8 / 1.83 s (slowest joint)".into(),
        paper: "2 / 1.8 / 1.83 s".into(),
        ours: text(&ours),
        verdict,
        reason,
    }
}

/// What the sensitivity grid says, in words.
fn sensitivity_findings(results: &[sensitivity::FactorResult]) -> Vec<String> {
    let mut tc_better = Vec::new();
    let mut rmse_better = Vec::new();
    for r in results {
        for (l, (label, _)) in r.factor.levels.iter().enumerate() {
            let name = format!("{} = {label}", r.factor.name);
            if r.convergence[l].is_some_and(|v| v >= compare::TIE_PERCENT) {
                tc_better.push(name.clone());
            }
            if r.rmse[l].is_some_and(|v| v > 0.0) {
                rmse_better.push(name);
            }
        }
    }
    let list = |v: &[String]| {
        if v.is_empty() {
            "none of the settings tried".to_string()
        } else {
            v.join(", ")
        }
    };
    vec![format!(
        "Sensitivity (Case 3, one factor at a time): NFTSMC-WNN converges faster than NFTSMC by at least {} % for {}; its steady-state RMSE is lower for {}.",
        compare::TIE_PERCENT,
        list(&tc_better),
        list(&rmse_better)
    )]
}

fn figure_svg(dir: &Path, preset: &str, stem: &str) -> Option<String> {
    std::fs::read_to_string(
        dir.join("cases")
            .join(preset)
            .join("plots")
            .join(format!("{stem}.svg")),
    )
    .ok()
}

/// Runs everything and writes the report into `out`. Returns the exit status (1 if a run
/// stopped early; the report is still written).
pub fn reproduce(out_dir: &Path, opts: &Options, log: &mut impl Write) -> Result<u8> {
    if let Some(t) = opts.duration {
        if !(t.is_finite() && t > 0.0) {
            return Err(InputError::new(format!(
                "--duration {t}: expected a positive number of seconds"
            ))
            .into());
        }
    }
    let overrides = duration_overrides(opts.duration);
    let mut scenarios = Vec::new();
    for preset in CASES {
        let mut tree = scenario_tree(preset)?;
        apply_all(&mut tree, &overrides)
            .map_err(|e| InputError::new(format!("{preset}: {e:#}")))?;
        scenarios.push((preset, check_tree(tree, preset)?));
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.jobs.unwrap_or(0))
        .build()
        .context("starting the worker threads")?;
    if !opts.quiet {
        writeln!(
            log,
            "reproducing Mei et al. 2026: {} cases{}{}",
            CASES.len(),
            opts.duration
                .map_or(String::new(), |t| format!(" at {t} s")),
            if opts.no_sensitivity {
                ""
            } else {
                ", then the sensitivity grid"
            }
        )?;
    }
    let start = Instant::now();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let log_lines = std::sync::Mutex::new(Vec::<String>::new());
    let results: Vec<(&'static str, ScenarioOutcome, Duration)> = pool.install(|| {
        scenarios
            .par_iter()
            .map(|(preset, s)| {
                let t0 = Instant::now();
                let o = run_scenario(s);
                let k = done.fetch_add(1, std::sync::atomic::Ordering::SeqCst) + 1;
                let line = format!(
                    "  [{k}/{}] {preset}: {} controller(s) in {:.2} s",
                    CASES.len(),
                    o.runs.len(),
                    t0.elapsed().as_secs_f64()
                );
                if !opts.quiet {
                    eprintln!("{line}");
                }
                if let Ok(mut l) = log_lines.lock() {
                    l.push(line);
                }
                (*preset, o, t0.elapsed())
            })
            .collect()
    });
    let mut outcomes: Outcomes = BTreeMap::new();
    let mut case_times = BTreeMap::new();
    for (p, o, d) in results {
        case_times.insert(p, d);
        outcomes.insert(p, o);
    }
    let sens = if opts.no_sensitivity {
        None
    } else {
        let mut base = scenario_tree("case3")?;
        apply_all(&mut base, &overrides).map_err(|e| InputError::new(format!("{e:#}")))?;
        let t0 = Instant::now();
        let r = sensitivity::run(&base, sensitivity::default_factors(), opts.jobs)?;
        if !opts.quiet {
            eprintln!(
                "  sensitivity: {} runs in {:.2} s",
                r.iter().map(|f| f.sweep.rows.len()).sum::<usize>(),
                t0.elapsed().as_secs_f64()
            );
        }
        Some(r)
    };
    let wall = start.elapsed().as_secs_f64();

    // Tables and claims.
    let mut claims = Vec::new();
    let mut rebuilt = Vec::new();
    for t in &paper::TABLES {
        let r = compare::compare_table(t, &outcomes);
        claims.extend(r.claims.clone());
        rebuilt.push(r);
    }
    claims.push(case2_claim(&outcomes));
    let stopped: Vec<String> = outcomes
        .values()
        .flat_map(|o| {
            o.runs
                .iter()
                .filter(|r| r.stop.is_some())
                .map(move |r| format!("{}/{}", o.name, r.label))
        })
        .collect();

    let settings = {
        let d = opts
            .duration
            .map_or("20 s (the paper's T)".to_string(), |t| {
                format!(
                    "{t} s (reduced with --duration; metric window [{}, {}] s)",
                    window_for(t)[0],
                    window_for(t)[1]
                )
            });
        format!("Every case of SPEC §6, duration {d}, dt = control period = 1e-4 s, RK4.")
    };
    let mut report = Report {
        findings: findings(&outcomes, &claims),
        claims,
        settings,
        wall_time: wall,
        sections: Vec::new(),
    };
    if let Some(results) = &sens {
        report.findings.extend(sensitivity_findings(results));
    }
    if !stopped.is_empty() {
        report.findings.push(format!(
            "Runs that stopped early (partial records used): {}.",
            stopped.join(", ")
        ));
    }

    let result = write_dir_atomically(out_dir, "index.html", |dir| {
        let tables = dir.join("tables");
        let figures = dir.join("figures");
        std::fs::create_dir_all(&tables)?;
        std::fs::create_dir_all(&figures)?;
        for (preset, o) in &outcomes {
            write_results_with(o, dir.join("cases").join(preset), |d| {
                let plots = d.join("plots");
                std::fs::create_dir_all(&plots)?;
                write_figures(o, &plots, ImageFormat::Svg).map_err(|e| format!("{e:#}"))?;
                Ok(())
            })?;
        }
        // Tables.
        report.sections.push(Section::Heading {
            id: "tables",
            title: "The paper's tables, rebuilt".into(),
            text: vec!["Each table lists the paper's value beside ours for every joint and controller, then the improvement percentages computed the paper's way: per joint `(B − A)/B · 100 %` (SPEC §5); Tables 2, 3, 4 and 6 take the mean of the per-joint percentages as \"overall\" (this reproduces the paper's 34.65 %, 20.74 % and 1.92 % from its own values), Tables 7 and 8 the improvement of the sum over joints (this reproduces 35.85 %, 29.37 %, 77.36 %, 87.03 % and the others from its own values). The mean error compares magnitudes. Signs of Table 7's mean errors are as extracted and may have lost a minus sign; two of its ITAE entries are negative, which cannot be.".into()],
        });
        for r in &rebuilt {
            render::write_csv(&r.values, &tables.join(format!("{}.csv", r.values.id)))?;
            render::write_csv(
                &r.improvements,
                &tables.join(format!("{}.csv", r.improvements.id)),
            )?;
            report.sections.push(Section::Table(r.values.clone()));
            report.sections.push(Section::Table(r.improvements.clone()));
        }
        render::write_csv(&report.claims_table(), &tables.join("claims.csv"))?;
        // Figures.
        report.sections.push(Section::Heading {
            id: "figures",
            title: "Figures matching the paper's Figs. 3–16".into(),
            text: vec!["Each figure is one of the standard plots of a case's result folder (`cases/<preset>/plots/`), drawn from the recorded time series; the caption names the scenario and the command that reproduces it alone. Error figures of Cases 1 (HOSMC), 3 and 4 use a log scale so the steady-state accuracy the paper discusses (10^-4 vs 10^-5 rad) is visible.".into()],
        });
        for f in &FIGURES {
            let Some(svg) = figure_svg(dir, f.preset, f.stem) else {
                continue;
            };
            let file = format!("figures/fig{:02}-{}.svg", f.number, f.stem);
            std::fs::write(dir.join(&file), &svg)?;
            let desc = outcomes
                .get(f.preset)
                .map(|o| o.description.clone())
                .unwrap_or_default();
            report.sections.push(Section::Figure(FigureEntry {
                id: format!("fig{}", f.number),
                title: format!("Fig. {} (paper: {}).", f.number, f.caption),
                caption: format!(
                    "Scenario `{}`: {} Plot `{}` of `cases/{}/plots/`.",
                    f.preset, desc, f.stem, f.preset
                ),
                command: format!(
                    "Reproduce alone: `{}`",
                    run_command(f.preset, opts.duration)
                ),
                file,
                svg,
                small: false,
            }));
        }
        // Sensitivity.
        report.sections.push(Section::Heading {
            id: "sensitivity",
            title: "Sensitivity: does the WNN's advantage depend on the settings?".into(),
            text: vec![match &sens {
                None => "Skipped (`--no-sensitivity`).".to_string(),
                Some(_) => format!("Case 3, both controllers, one factor changed at a time from the preset (dt = 1e-4 s, eps = 0.5, sign, kappa = 0.8), run through the sweep machinery (`sensitivity/<factor>/runs.csv`); duration {}. Positive values mean NFTSMC-WNN is better than NFTSMC.", opts.duration.map_or("20 s".into(), |t| format!("{t} s"))),
            }],
        });
        if let Some(results) = &sens {
            for r in results {
                spacearm_sim::sweep::write_sweep(
                    &r.sweep,
                    &dir.join("sensitivity").join(r.factor.name),
                )
                .map_err(|e| format!("{e:#}"))?;
                let svg = sensitivity::chart(r);
                let file = format!("figures/sensitivity-{}.svg", r.factor.name);
                std::fs::write(dir.join(&file), &svg)?;
                report.sections.push(Section::Figure(FigureEntry {
                    id: format!("sensitivity-{}", r.factor.name),
                    title: format!("Sensitivity to {}.", r.factor.axis),
                    caption: format!(
                        "Keys: {}.",
                        r.factor
                            .keys
                            .iter()
                            .map(|k| format!("`{k}`"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                    command: format!("Tables: `sensitivity/{}/runs.csv`.", r.factor.name),
                    file,
                    svg,
                    small: true,
                }));
            }
            let t = sensitivity::table(results);
            render::write_csv(&t, &tables.join("sensitivity.csv"))?;
            report.sections.push(Section::Table(t));
        }
        // Differences.
        report.sections.push(Section::Heading {
            id: "differences",
            title: "Where this differs from the paper".into(),
            text: vec!["Every choice marked **[choice]** in SPEC.md, and the settings the paper does not state:".into()],
        });
        report.sections.push(Section::List(differences(opts)));
        // Cases.
        report.sections.push(Section::Heading {
            id: "cases",
            title: "Cases and files".into(),
            text: vec!["Each case's complete result folder (scenario.toml, summary.csv, per-controller time series and metrics, plots), as `spacearm run` writes it:".into()],
        });
        report.sections.push(Section::Links(
            outcomes
                .iter()
                .map(|(p, o)| {
                    (
                        format!("cases/{p}/"),
                        format!("cases/{p}/summary.csv"),
                        format!(
                            "{} ({:.2} s wall; `{}`)",
                            o.description,
                            case_times.get(p).map_or(0.0, Duration::as_secs_f64),
                            run_command(p, opts.duration)
                        ),
                    )
                })
                .collect(),
        ));
        std::fs::write(dir.join("report.md"), render::markdown(&report))?;
        std::fs::write(dir.join("index.html"), render::html(&report))?;
        Ok(())
    });
    result.with_context(|| format!("writing the report to {}", out_dir.display()))?;
    if !opts.quiet {
        let (ok, bad, na) = report.verdict_counts();
        writeln!(
            log,
            "done in {:.1} s: {ok} claims confirmed, {bad} contradicted, {na} not comparable; open {}",
            start.elapsed().as_secs_f64(),
            out_dir.join("index.html").display()
        )?;
    }
    if !stopped.is_empty() {
        eprintln!("spacearm: run(s) stopped early: {}", stopped.join(", "));
        return Ok(EXIT_FAILURE);
    }
    Ok(0)
}
