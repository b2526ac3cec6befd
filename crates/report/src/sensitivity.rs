//! One-factor-at-a-time sensitivity of the WNN's advantage in Case 3, through the sweep
//! machinery: integration step, switching gain eps, boundary layer, nominal-model kappa and the
//! floor `rho_min` on the WNN's estimate `rho_hat` (docs/SPEC.md §3.4); a table, and a chart per
//! factor.

use anyhow::Result;
use toml::{Table, Value};

use spacearm_sim::overrides::Override;
use spacearm_sim::sweep::RunPlan;
use spacearm_sim::sweep::{SweepResult, run_sweep_plans};

use crate::compare::TextTable;
use crate::metric::{Metric, MetricText, percent};
use crate::paper::Overall;
use crate::plots::{Arrangement, Axis, Figure, GREY, LegendAt, Line, Markers, Panel, render_svg};

/// One factor: its name, the keys it changes together, and its levels (one value per key).
#[derive(Clone, Debug)]
pub struct Factor {
    /// Short name, also the folder under `sensitivity/`.
    pub name: &'static str,
    /// Axis label.
    pub axis: &'static str,
    /// The keys set at every level.
    pub keys: Vec<&'static str>,
    /// The levels: a display label and one value per key.
    pub levels: Vec<(String, Vec<Value>)>,
}

/// The key of NFTSMC-WNN's floor on `rho_hat` in the Case 3 preset.
pub const RHO_MIN_KEY: &str = "controllers.NFTSMC-WNN.wnn.rho_min";

/// The value that stands for "no floor" in the `rho_min` factor: the most negative finite
/// number, below any finite `rho_hat`, so the law `max(rho_hat, rho_min)` returns `rho_hat`
/// unchanged and the run is the preset's (a sweep level must give every key a value, and the
/// setting itself takes only finite numbers).
pub const RHO_MIN_OFF: f64 = f64::MIN;

/// The default grid: dt ∈ {1e-4, 5e-4, 1e-3} (control period = dt), eps ∈ {0.1, 0.5, 2},
/// boundary layer phi ∈ {0 (sign), 0.01, 0.1} (sat), kappa ∈ {0.6, 0.8, 1.0}, and NFTSMC-WNN's
/// floor `rho_min` ∈ {off (the preset's), 0}.
pub fn default_factors() -> Vec<Factor> {
    let f = Value::Float;
    let s = |x: &str| Value::String(x.into());
    vec![
        Factor {
            name: "dt",
            axis: "integration step dt = control period (s)",
            keys: vec!["sim.dt", "sim.control_period"],
            levels: [1e-4, 5e-4, 1e-3]
                .iter()
                .map(|&v| (format!("{v:e}"), vec![f(v), f(v)]))
                .collect(),
        },
        Factor {
            name: "eps",
            axis: "switching gain eps",
            keys: vec!["controllers.*.reaching.eps"],
            levels: [0.1, 0.5, 2.0]
                .iter()
                .map(|&v| (format!("{v}"), vec![f(v)]))
                .collect(),
        },
        Factor {
            name: "boundary",
            axis: "boundary layer phi (0 = sign)",
            keys: vec![
                "controllers.*.reaching.boundary.kind",
                "controllers.*.reaching.boundary.phi",
            ],
            levels: vec![
                ("0 (sign)".into(), vec![s("sign"), f(0.0)]),
                ("0.01 (sat)".into(), vec![s("sat"), f(0.01)]),
                ("0.1 (sat)".into(), vec![s("sat"), f(0.1)]),
            ],
        },
        Factor {
            name: "kappa",
            axis: "nominal model kappa (D0 = kappa D)",
            keys: vec!["nominal.kappa"],
            levels: [0.6, 0.8, 1.0]
                .iter()
                .map(|&v| (format!("{v}"), vec![f(v)]))
                .collect(),
        },
        Factor {
            name: "rho_min",
            axis: "NFTSMC-WNN floor rho_min on rho_hat (rad/s²)",
            keys: vec![RHO_MIN_KEY],
            levels: vec![
                ("off (preset)".into(), vec![f(RHO_MIN_OFF)]),
                ("0".into(), vec![f(0.0)]),
            ],
        },
    ]
}

/// The result of one factor.
#[derive(Clone, Debug)]
pub struct FactorResult {
    /// The factor.
    pub factor: Factor,
    /// The sweep's table.
    pub sweep: SweepResult,
    /// Per level: improvement of NFTSMC-WNN over NFTSMC in convergence time (mean of per-joint %).
    pub convergence: Vec<Option<f64>>,
    /// Per level: improvement in RMSE (of the sum over joints, Table 7's way).
    pub rmse: Vec<Option<f64>>,
    /// Per level: max convergence time of NFTSMC and NFTSMC-WNN (s).
    pub tc: Vec<(Option<f64>, Option<f64>)>,
}

fn column(sweep: &SweepResult, row: usize, name: &str) -> Option<f64> {
    let c = sweep.metric_columns.iter().position(|n| n == name)?;
    sweep.rows.get(row)?.metrics[c]
}

fn values(sweep: &SweepResult, row: usize, label: &str, stem: &str) -> Vec<Option<f64>> {
    (0..3)
        .map(|i| column(sweep, row, &format!("{label}.{stem}{i}")))
        .collect()
}

/// Runs every factor over `base` (the Case 3 tree, duration already set) on `jobs` threads.
pub fn run(base: &Table, factors: Vec<Factor>, jobs: Option<usize>) -> Result<Vec<FactorResult>> {
    let mut out = Vec::new();
    for factor in factors {
        let plans: Vec<RunPlan> = factor
            .levels
            .iter()
            .enumerate()
            .map(|(index, (_, vals))| RunPlan {
                index,
                swept: factor
                    .keys
                    .iter()
                    .zip(vals)
                    .map(|(k, v)| Override {
                        key: (*k).to_string(),
                        value: v.clone(),
                    })
                    .collect(),
            })
            .collect();
        let keys = factor.keys.iter().map(|k| (*k).to_string()).collect();
        let sweep = run_sweep_plans(base, "case3", keys, &plans, jobs, &|| {})?;
        let mut convergence = Vec::new();
        let mut rmse = Vec::new();
        let mut tc = Vec::new();
        for r in 0..plans.len() {
            let wnn_t = values(&sweep, r, "NFTSMC-WNN", "convergence_time");
            let nft_t = values(&sweep, r, "NFTSMC", "convergence_time");
            convergence.push(crate::metric::overall(
                Metric::ConvergenceTime,
                Overall::MeanOfCoordinates,
                &wnn_t,
                &nft_t,
            ));
            rmse.push(crate::metric::overall(
                Metric::Rmse,
                Overall::OfTotals,
                &values(&sweep, r, "NFTSMC-WNN", "rmse"),
                &values(&sweep, r, "NFTSMC", "rmse"),
            ));
            let max = |v: &[Option<f64>]| -> Option<f64> {
                v.iter()
                    .copied()
                    .try_fold(0.0f64, |a, b| b.map(|b| a.max(b)))
            };
            tc.push((max(&nft_t), max(&wnn_t)));
        }
        out.push(FactorResult {
            factor,
            sweep,
            convergence,
            rmse,
            tc,
        });
    }
    Ok(out)
}

/// All factors in one table.
pub fn table(results: &[FactorResult]) -> TextTable {
    let mut rows = Vec::new();
    for r in results {
        for (l, (label, _)) in r.factor.levels.iter().enumerate() {
            let status = r.sweep.rows.get(l).map_or("missing", |row| row.status);
            let tc = r.tc[l];
            rows.push(vec![
                r.factor.name.to_string(),
                label.clone(),
                status.to_string(),
                Metric::ConvergenceTime.format(tc.0),
                Metric::ConvergenceTime.format(tc.1),
                percent(r.convergence[l]),
                percent(r.rmse[l]),
            ]);
        }
    }
    TextTable {
        id: "sensitivity".into(),
        title: "Sensitivity of the WNN's advantage (Case 3, one factor at a time)".into(),
        note: "Improvement of NFTSMC-WNN over NFTSMC: convergence time as the mean of per-joint % \
               (Table 4's way), RMSE of the sum over joints (Table 7's way). Positive: the WNN is better."
            .into(),
        header: vec![
            "factor".into(),
            "level".into(),
            "status".into(),
            "max t_c NFTSMC (s)".into(),
            "max t_c NFTSMC-WNN (s)".into(),
            "t_c improvement".into(),
            "RMSE improvement".into(),
        ],
        rows,
    }
}

/// A small chart of the two improvements against the factor's levels, with the zero line.
pub fn chart(r: &FactorResult) -> Result<String> {
    let n = r.factor.levels.len();
    let series: [(&str, &Vec<Option<f64>>); 2] =
        [("convergence time", &r.convergence), ("RMSE", &r.rmse)];
    // The range holds zero and at least one percentage point, with a margin.
    let finite = series
        .iter()
        .flat_map(|s| s.1.iter().flatten().copied())
        .filter(|v| v.is_finite());
    let (mut lo, mut hi) = finite.fold((0.0f64, 0.0f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if hi - lo < 1.0 {
        lo -= 0.5;
        hi += 0.5;
    }
    let pad = (hi - lo) * 0.08;
    let levels: Vec<f64> = (0..n).map(|i| i as f64).collect();
    let (left, right) = (-0.5, n.max(1) as f64 - 0.5);
    let mut lines = vec![Line {
        x: vec![left, right].into(),
        y: vec![0.0, 0.0].into(),
        colour: GREY,
        dashed: true,
        ..Line::default()
    }];
    lines.extend(series.iter().enumerate().map(|(k, (name, values))| {
        Line {
            label: (*name).to_string(),
            x: levels.as_slice().into(),
            y: values
                .iter()
                .map(|v| v.unwrap_or(f64::NAN))
                .collect::<Vec<_>>()
                .into(),
            colour: k,
            markers: Markers::Every,
            ..Line::default()
        }
    }));
    let figure = Figure {
        title: format!("WNN advantage vs {}", r.factor.name),
        panels: vec![Panel {
            x: Axis {
                categories: r.factor.levels.iter().map(|(l, _)| l.clone()).collect(),
                ..Axis::labelled(r.factor.axis)
            },
            y: Axis {
                range: Some((lo - pad, hi + pad)),
                ticks: Some(6),
                ..Axis::labelled("improvement (%)")
            },
            lines,
            legend: LegendAt::Below,
            ..Panel::default()
        }],
        arrangement: Arrangement::Row,
        width: 440,
        panel_height: 238,
        ..Figure::default()
    };
    render_svg(&figure)
}
