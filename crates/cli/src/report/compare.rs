//! Paper versus ours: the rebuilt tables and a verdict per claim.

use std::collections::BTreeMap;

use spacearm_sim::run::ScenarioOutcome;

use super::metric::{Metric, MetricText, improvements, overall, percent};
use super::paper::{Overall, PaperTable, Printed};

/// A rendered table: a title, a note, a header and rows of text cells.
#[derive(Clone, Debug, Default)]
pub struct TextTable {
    /// File stem and HTML id, e.g. `table4`.
    pub id: String,
    /// Title shown above the table.
    pub title: String,
    /// A note shown below it.
    pub note: String,
    /// Column headings.
    pub header: Vec<String>,
    /// Rows of cells.
    pub rows: Vec<Vec<String>>,
}

/// The verdict on one claim.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// Our runs show the same thing.
    Confirmed,
    /// Our runs show otherwise.
    Contradicted,
    /// Our runs cannot say (a metric is missing, or the comparison does not apply).
    NotComparable,
}

impl Verdict {
    /// Lower-case word for tables.
    pub fn word(self) -> &'static str {
        match self {
            Verdict::Confirmed => "confirmed",
            Verdict::Contradicted => "contradicted",
            Verdict::NotComparable => "not comparable",
        }
    }
}

/// One claim of the paper and what our runs say about it.
#[derive(Clone, Debug)]
pub struct Claim {
    /// Where the paper makes it.
    pub source: String,
    /// The claim in words.
    pub statement: String,
    /// The paper's figure.
    pub paper: String,
    /// Ours.
    pub ours: String,
    /// The verdict.
    pub verdict: Verdict,
    /// Why.
    pub reason: String,
}

/// The outcomes of the cases, by preset name.
pub type Outcomes<'a> = BTreeMap<&'static str, &'a ScenarioOutcome>;

/// Our value of `metric` for a column of a paper table, per coordinate.
fn ours(outcomes: &Outcomes, preset: &str, label: &str, metric: Metric) -> Vec<Option<f64>> {
    let Some(run) = outcomes.get(preset).and_then(|o| o.run(label)) else {
        return vec![None; 3];
    };
    (0..3)
        .map(|i| run.metrics.coordinates.get(i).and_then(|c| metric.get(c)))
        .collect()
}

fn some3(v: &[f64; 3]) -> Vec<Option<f64>> {
    v.iter().map(|&x| Some(x)).collect()
}

/// A percentage claim is confirmed when ours has the paper's sign and is within a factor of two
/// of its magnitude; contradicted otherwise; not comparable when ours is missing.
pub fn percent_verdict(paper: f64, ours: Option<f64>) -> (Verdict, String) {
    let Some(o) = ours else {
        return (
            Verdict::NotComparable,
            "our metric is missing (a run did not converge within δ or has no window)".into(),
        );
    };
    if o.abs() < TIE_PERCENT && paper.abs() >= TIE_PERCENT {
        return (
            Verdict::Contradicted,
            format!(
                "no measurable difference: ours {} (under {TIE_PERCENT} %) vs the paper's {}",
                percent(Some(o)),
                percent(Some(paper))
            ),
        );
    }
    if paper.signum() != o.signum() || o == 0.0 {
        return (
            Verdict::Contradicted,
            format!(
                "opposite sign: ours {} vs the paper's {}",
                percent(Some(o)),
                percent(Some(paper))
            ),
        );
    }
    let ratio = o / paper;
    if (0.5..=2.0).contains(&ratio) {
        (
            Verdict::Confirmed,
            format!("same sign, within a factor of two (ratio {ratio:.2})"),
        )
    } else {
        (
            Verdict::Contradicted,
            format!("same sign but {ratio:.2}× the paper's magnitude (outside ½–2×)"),
        )
    }
}

/// Improvements within this many percent count as "no difference" in an ordering claim.
pub const TIE_PERCENT: f64 = 0.5;

fn ordering_claim(
    table: &PaperTable, p: &Printed, paper_pc: [f64; 3], ours_pc: &[Option<f64>],
) -> Claim {
    let a = table.columns[0].label;
    let b = table.columns[p.baseline].label;
    let better = |v: f64| if v > 0.0 { "better" } else { "worse" };
    let all_better = paper_pc.iter().all(|&v| v > 0.0);
    let statement = if all_better {
        format!(
            "{a} has a lower {} than {b} on every coordinate",
            p.metric.short()
        )
    } else {
        format!(
            "{a} vs {b}, {} per coordinate: {}",
            p.metric.short(),
            paper_pc
                .iter()
                .enumerate()
                .map(|(i, &v)| format!("q{i} {}", better(v)))
                .collect::<Vec<_>>()
                .join(", ")
        )
    };
    let words: Vec<String> = ours_pc
        .iter()
        .enumerate()
        .map(|(i, v)| match v {
            None => format!("q{i} —"),
            Some(v) if v.abs() < TIE_PERCENT => {
                format!(
                    "q{i} {:+.2} % (tie)",
                    if v.abs() < 0.005 { 0.0 } else { *v }
                )
            }
            Some(v) => format!("q{i} {v:+.2} %"),
        })
        .collect();
    let (verdict, reason) = if ours_pc.iter().any(Option::is_none) {
        (
            Verdict::NotComparable,
            "a convergence time or metric is missing in our runs".to_string(),
        )
    } else {
        let mismatches: Vec<String> = paper_pc
            .iter()
            .zip(ours_pc)
            .enumerate()
            .filter_map(|(i, (&pp, o))| {
                let o = o.unwrap_or(0.0);
                let same = o.abs() >= TIE_PERCENT && o.signum() == pp.signum();
                (!same).then(|| format!("q{i}"))
            })
            .collect();
        if mismatches.is_empty() {
            (
                Verdict::Confirmed,
                "same pattern on every coordinate".to_string(),
            )
        } else {
            (
                Verdict::Contradicted,
                format!(
                    "differs on {} (a difference under {TIE_PERCENT} % counts as a tie)",
                    mismatches.join(", ")
                ),
            )
        }
    };
    Claim {
        source: format!("Table {}", table.number),
        statement,
        paper: paper_pc
            .iter()
            .map(|v| format!("{v:+.2}"))
            .collect::<Vec<_>>()
            .join(" / ")
            + " %",
        ours: words.join(", "),
        verdict,
        reason,
    }
}

/// Rebuilds one paper table with ours beside it, and the claims it carries.
pub fn compare_table(table: &PaperTable, outcomes: &Outcomes) -> Rebuilt {
    let mut header = vec!["Joint".to_string(), "Controller".to_string()];
    for m in table.metrics {
        header.push(format!("{} paper", m.heading()));
        header.push(format!("{} ours", m.heading()));
    }
    let mut rows = Vec::new();
    let our_values: Vec<Vec<Vec<Option<f64>>>> = table
        .metrics
        .iter()
        .map(|&m| {
            table
                .columns
                .iter()
                .map(|c| ours(outcomes, c.preset, c.label, m))
                .collect()
        })
        .collect();
    #[allow(clippy::needless_range_loop)] // i indexes coordinates across nested tables
    for i in 0..3 {
        for (c, col) in table.columns.iter().enumerate() {
            let mut row = vec![format!("q{i}"), col.paper.to_string()];
            for (k, &m) in table.metrics.iter().enumerate() {
                row.push(m.format(Some(table.values[k][c][i])));
                row.push(m.format(our_values[k][c][i]));
            }
            rows.push(row);
        }
    }
    let mut claims = Vec::new();
    // Improvement rows: one per printed percentage.
    let mut imp = TextTable {
        header: vec![
            "Improvement".into(),
            "Convention".into(),
            "paper q0".into(),
            "paper q1".into(),
            "paper q2".into(),
            "paper overall (printed)".into(),
            "paper overall (from its table)".into(),
            "ours q0".into(),
            "ours q1".into(),
            "ours q2".into(),
            "ours overall".into(),
        ],
        ..TextTable::default()
    };
    for p in table.printed {
        let k = table
            .metrics
            .iter()
            .position(|&m| m == p.metric)
            .unwrap_or(0);
        let pa = some3(&table.values[k][0]);
        let pb = some3(&table.values[k][p.baseline]);
        let oa = &our_values[k][0];
        let ob = &our_values[k][p.baseline];
        let (printed, how) = p.overall.unwrap_or((f64::NAN, Overall::MeanOfCoordinates));
        let recomputed = overall(p.metric, how, &pa, &pb);
        let (ours_pc, ours_overall) = improvements(p.metric, how, oa, ob);
        let pc_paper: Vec<String> = match p.per_coordinate {
            Some(v) => v.iter().map(|&x| percent(Some(x))).collect(),
            None => vec!["—".into(); 3],
        };
        let mut row = vec![
            format!(
                "{}: {} over {}",
                p.metric.short(),
                table.columns[0].label,
                table.columns[p.baseline].label
            ),
            match how {
                Overall::MeanOfCoordinates => "mean of per-joint %".into(),
                Overall::OfTotals => "of the sums".into(),
            },
        ];
        row.extend(pc_paper);
        row.push(percent(p.overall.map(|o| o.0)));
        row.push(percent(recomputed));
        row.extend(ours_pc.iter().map(|v| percent(*v)));
        row.push(percent(ours_overall));
        imp.rows.push(row);
        if let Some(pc) = p.per_coordinate {
            claims.push(ordering_claim(table, p, pc, &ours_pc));
        }
        if p.overall.is_some() {
            let (verdict, mut reason) = percent_verdict(printed, ours_overall);
            if recomputed.is_some_and(|r| (r - printed).abs() > 0.05) {
                reason.push_str(&format!(
                    "; note: the paper's own table gives {}, not the printed figure",
                    percent(recomputed)
                ));
            }
            claims.push(Claim {
                source: p.source.to_string(),
                statement: format!(
                    "{} over {}: {} improvement ({})",
                    table.columns[0].label,
                    table.columns[p.baseline].label,
                    p.metric.short(),
                    match how {
                        Overall::MeanOfCoordinates => "mean of per-joint %",
                        Overall::OfTotals => "of the sums over joints",
                    }
                ),
                paper: percent(Some(printed)),
                ours: percent(ours_overall),
                verdict,
                reason,
            });
        }
    }
    let values = TextTable {
        id: format!("table{}", table.number),
        title: format!("Table {}. {}", table.number, table.title),
        note: format!(
            "Ours from {} (see “Cases” below). Improvement = (B − A)/B · 100 %, A = {}.",
            table
                .columns
                .iter()
                .map(|c| format!("`{}` / {}", c.preset, c.label))
                .collect::<Vec<_>>()
                .join(", "),
            table.columns[0].paper
        ),
        header,
        rows,
    };
    imp.id = format!("table{}-improvements", table.number);
    imp.title = format!("Table {}: improvements, the paper's way", table.number);
    imp.note = "“from its table” recomputes the paper's overall figure from the paper's own \
        values with the same convention; where it differs from the printed figure, the paper is \
        inconsistent with itself (or a sign was lost in extraction)."
        .into();
    Rebuilt {
        values,
        improvements: imp,
        claims,
    }
}

/// One paper table rebuilt: values side by side, improvements, claims.
#[derive(Clone, Debug)]
pub struct Rebuilt {
    /// Paper and ours per joint and controller.
    pub values: TextTable,
    /// The improvement percentages.
    pub improvements: TextTable,
    /// The claims with verdicts.
    pub claims: Vec<Claim>,
}
