//! Paper versus ours: the rebuilt tables and a verdict per claim.

use std::collections::BTreeMap;

use spacearm_sim::PaperReading;
use spacearm_sim::run::ScenarioOutcome;

use crate::conditioning::{Conditioning, Spread, spread_cell};
use crate::metric::{Metric, MetricText, improvements, known, overall, percent};
use crate::paper::{Overall, PaperTable, Printed};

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
    /// A "mean error" claim that the signed mean and the mean of `|e|` judge differently: the
    /// signed mean of a chattering steady state changes sign with round-off (docs/SPEC.md §5).
    Fragile,
    /// A claim that rests on an ill-conditioned metric, or whose verdict changes inside the
    /// ensemble of tiny changes to its runs (docs/SPEC.md §5, [`crate::conditioning`]).
    IllConditioned,
    /// Our runs cannot say (a metric is missing, or the comparison does not apply).
    NotComparable,
}

impl Verdict {
    /// Lower-case word for tables.
    pub fn word(self) -> &'static str {
        match self {
            Verdict::Confirmed => "confirmed",
            Verdict::Contradicted => "contradicted",
            Verdict::Fragile => "fragile",
            Verdict::IllConditioned => "fragile (ill-conditioned)",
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
    /// The reading of the paper's reference the runs behind it used (docs/SPEC.md §2.3).
    pub reading: PaperReading,
    /// The metrics it reads: preset, controller label and metric (every coordinate).
    pub rests_on: Vec<Rest>,
    /// How far the verdict is from the nearest edge of the band it was judged against.
    pub margin: Option<Margin>,
}

/// A metric a claim reads: the preset, the controller's label and the metric.
pub type Rest = (&'static str, String, Metric);

/// Within this fraction of an edge of its band, a verdict is near the edge.
pub const NEAR_EDGE: f64 = 0.1;

/// Where a verdict sits in the band it was judged against: the quantity compared and the
/// band's nearest edge.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Margin {
    /// The quantity compared with the band (a ratio to the paper's figure, a percentage, a
    /// difference in s).
    pub value: f64,
    /// The band's edge nearest to it (relative to the edge).
    pub edge: f64,
    /// What the quantity is, in words: `ratio`, `ours (%)`, `|ours − paper| (s)`.
    pub what: &'static str,
}

impl Margin {
    /// `|value − edge|`.
    pub fn distance(&self) -> f64 {
        (self.value - self.edge).abs()
    }

    /// The distance as a fraction of the edge's magnitude.
    pub fn relative(&self) -> f64 {
        self.distance() / self.edge.abs()
    }

    /// Within [`NEAR_EDGE`] of the edge (10 % of its magnitude), on either side.
    pub fn near(&self) -> bool {
        self.relative() <= NEAR_EDGE
    }

    /// The nearer of two margins, relative to their edges (`a` on a tie).
    pub fn nearer(a: Option<Margin>, b: Option<Margin>) -> Option<Margin> {
        match (a, b) {
            (Some(x), Some(y)) if y.relative() < x.relative() => Some(y),
            (Some(x), _) => Some(x),
            (None, y) => y,
        }
    }

    /// `ratio 0.49: 0.01 from the edge 0.5 (near the edge)`.
    pub fn words(&self) -> String {
        let g = |x: f64| {
            let r = format!("{x:.3}");
            let r = r.trim_end_matches('0').trim_end_matches('.');
            if r == "-0" {
                "0".to_string()
            } else {
                r.to_string()
            }
        };
        format!(
            "{} {}: {} from the edge {}{}",
            self.what,
            g(self.value),
            g(self.distance()),
            g(self.edge),
            if self.near() { " (near the edge)" } else { "" }
        )
    }
}

/// The margin of `value` in a band with `edges`: the nearest edge, relative to its magnitude
/// (`None` if `value` is not finite).
pub fn margin_in(value: f64, edges: &[f64], what: &'static str) -> Option<Margin> {
    edges
        .iter()
        .map(|&edge| Margin { value, edge, what })
        .filter(|m| m.relative().is_finite())
        .min_by(|a, b| a.relative().total_cmp(&b.relative()))
}

/// The verdict on a "mean error" claim from its verdicts on the signed mean and on the mean of
/// `|e|` (docs/SPEC.md §5): theirs when they agree, [`Verdict::Fragile`] when both could judge
/// and they disagree, [`Verdict::NotComparable`] when either could not.
pub fn mean_error_verdict(signed: Verdict, abs: Verdict) -> Verdict {
    match (signed, abs) {
        (a, b) if a == b => a,
        (Verdict::NotComparable, _) | (_, Verdict::NotComparable) => Verdict::NotComparable,
        _ => Verdict::Fragile,
    }
}

/// One claim about the mean error from the same claim judged on the signed mean and on the
/// mean of `|e|`: the statement and the paper's figure of `signed`, both of ours, both reasons
/// and the verdict of [`mean_error_verdict`].
pub fn mean_error_claim(signed: Claim, abs: Claim) -> Claim {
    let verdict = mean_error_verdict(signed.verdict, abs.verdict);
    let why = if verdict == Verdict::Fragile {
        "; the two disagree, so the claim is fragile: the signed mean of a chattering steady \
         state is a small difference of large excursions (it can even change sign with \
         round-off), so it cannot settle the claim alone"
    } else {
        ""
    };
    Claim {
        ours: format!("signed mean: {}; mean |e|: {}", signed.ours, abs.ours),
        reason: format!(
            "signed mean: {} ({}); mean |e|: {} ({}){why}",
            signed.verdict.word(),
            signed.reason,
            abs.verdict.word(),
            abs.reason
        ),
        verdict,
        margin: Margin::nearer(signed.margin, abs.margin),
        rests_on: signed.rests_on.into_iter().chain(abs.rests_on).collect(),
        ..signed
    }
}

/// The paper's convention for overall figures in words.
pub fn convention_words(how: Overall) -> &'static str {
    match how {
        Overall::MeanOfCoordinates => "mean of the per-joint percentages",
        Overall::OfTotals => "improvement of the sums over joints",
    }
}

/// The convention of a table's printed overall figures (the first one's; a table uses one).
pub fn table_convention(table: &PaperTable) -> Option<Overall> {
    table.printed.iter().find_map(|p| p.overall.map(|o| o.1))
}

/// The outcomes of the cases, by preset name.
pub type Outcomes<'a> = BTreeMap<&'static str, &'a ScenarioOutcome>;

/// Our value of `metric` for a column of a paper table, per coordinate.
fn ours(outcomes: &Outcomes, preset: &str, label: &str, metric: Metric) -> Vec<Option<f64>> {
    let Some(run) = outcomes.get(preset).and_then(|o| o.run(label)) else {
        return vec![None; 3];
    };
    (0..3)
        .map(|i| known(run.metrics.coordinates.get(i).and_then(|c| metric.get(c))))
        .collect()
}

fn some3(v: &[f64; 3]) -> Vec<Option<f64>> {
    v.iter().map(|&x| Some(x)).collect()
}

/// A percentage claim is confirmed when ours has the paper's sign and is within a factor of two
/// of its magnitude; contradicted otherwise; not comparable when ours is missing.
pub fn percent_verdict(paper: f64, ours: Option<f64>) -> (Verdict, String) {
    let Some(o) = known(ours) else {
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

/// The margin of [`percent_verdict`]'s verdict: the ratio to the paper's figure against the
/// factor-of-two band's edges (½ and 2), or our magnitude against the tie's edge
/// ([`TIE_PERCENT`]) where the paper's figure is not itself a tie, whichever is nearer.
pub fn percent_margin(paper: f64, ours: Option<f64>) -> Option<Margin> {
    let o = known(ours)?;
    let tie =
        (paper.abs() >= TIE_PERCENT).then(|| margin_in(o.abs(), &[TIE_PERCENT], "|ours| (%)"));
    if o.abs() < TIE_PERCENT && tie.is_some() {
        return tie.flatten();
    }
    Margin::nearer(margin_in(o / paper, &[0.5, 2.0], "ratio"), tie.flatten())
}

/// The metric `metric` of the table's first column and of `p`'s baseline.
fn rests(table: &PaperTable, p: &Printed, metric: Metric) -> Vec<Rest> {
    [&table.columns[0], &table.columns[p.baseline]]
        .iter()
        .map(|c| (c.preset, c.label.to_string(), metric))
        .collect()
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
        .map(|(i, v)| match known(*v) {
            None => format!("q{i} —"),
            Some(v) if v.abs() < TIE_PERCENT => {
                format!("q{i} {:+.2} % (tie)", if v.abs() < 0.005 { 0.0 } else { v })
            }
            Some(v) => format!("q{i} {v:+.2} %"),
        })
        .collect();
    let (verdict, reason) = if ours_pc.iter().any(|v| known(*v).is_none()) {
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
    let margin = ours_pc
        .iter()
        .filter_map(|v| known(*v))
        .map(|v| margin_in(v.abs(), &[TIE_PERCENT], "|ours| nearest the tie (%)"))
        .fold(None, Margin::nearer);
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
        reading: PaperReading::default(),
        rests_on: rests(table, p, p.metric),
        margin,
    }
}

/// The column of ours that accompanies a paper metric: the mean of `|e|` beside the signed
/// mean error (docs/SPEC.md §5), nothing beside the others.
fn companion(metric: Metric) -> Option<Metric> {
    (metric == Metric::MeanError).then_some(Metric::MeanAbsError)
}

/// A percentage claim on the printed overall figure of `p`, from our overall improvement.
fn overall_claim(
    table: &PaperTable, p: &Printed, how: Overall, recomputed: Option<f64>,
    ours_overall: Option<f64>,
) -> Claim {
    let (printed, _) = p.overall.unwrap_or((f64::NAN, how));
    let (verdict, mut reason) = percent_verdict(printed, ours_overall);
    if recomputed.is_some_and(|r| (r - printed).abs() > 0.05) {
        reason.push_str(&format!(
            "; note: the paper's own table gives {}, not the printed figure",
            percent(recomputed)
        ));
    }
    Claim {
        source: p.source.to_string(),
        statement: format!(
            "{} over {}: {} improvement ({})",
            table.columns[0].label,
            table.columns[p.baseline].label,
            p.metric.short(),
            convention_words(how)
        ),
        paper: percent(Some(printed)),
        ours: percent(ours_overall),
        verdict,
        reason,
        reading: PaperReading::default(),
        rests_on: rests(table, p, p.metric),
        margin: percent_margin(printed, ours_overall),
    }
}

/// One row of an improvements table.
fn improvement_row(
    label: String, how: Overall, paper_pc: Vec<String>, printed: Option<f64>,
    recomputed: Option<f64>, ours_pc: &[Option<f64>], ours_overall: Option<f64>,
) -> Vec<String> {
    let mut row = vec![
        label,
        match how {
            Overall::MeanOfCoordinates => "mean of per-joint %".into(),
            Overall::OfTotals => "of the sums".into(),
        },
    ];
    row.extend(paper_pc);
    row.push(percent(printed));
    row.push(percent(recomputed));
    row.extend(ours_pc.iter().map(|v| percent(*v)));
    row.push(percent(ours_overall));
    row
}

/// Rebuilds one paper table with ours beside it, and the claims it carries. A table that shows
/// the signed mean error also shows our mean of `|e|`, and its mean-error claims are judged on
/// both ([`mean_error_claim`]). With `spreads` (the ensemble's, and the reading the outcomes
/// ran under), every one of our values gets its spread beside it and each row names its
/// ill-conditioned metrics ([`crate::conditioning`]).
pub fn compare_table(
    table: &PaperTable, outcomes: &Outcomes, spreads: Option<(&Conditioning, PaperReading)>,
) -> Rebuilt {
    let mut header = vec!["Joint".to_string(), "Controller".to_string()];
    for m in table.metrics {
        header.push(format!("{} paper", m.heading()));
        header.push(format!("{} ours", m.heading()));
        if let Some(c) = companion(*m) {
            header.push(format!("{} ours", c.heading()));
        }
        if spreads.is_some() {
            header.push(format!("{} spread", m.heading()));
            if let Some(c) = companion(*m) {
                header.push(format!("{} spread", c.heading()));
            }
        }
    }
    if spreads.is_some() {
        header.push(ILL_HEADING.into());
    }
    let values_of = |m: Metric| -> Vec<Vec<Option<f64>>> {
        table
            .columns
            .iter()
            .map(|c| ours(outcomes, c.preset, c.label, m))
            .collect()
    };
    let our_values: Vec<Vec<Vec<Option<f64>>>> =
        table.metrics.iter().map(|&m| values_of(m)).collect();
    let abs_values = values_of(Metric::MeanAbsError);
    let mut rows = Vec::new();
    #[allow(clippy::needless_range_loop)] // i indexes coordinates across nested tables
    for i in 0..3 {
        for (c, col) in table.columns.iter().enumerate() {
            let mut row = vec![format!("q{i}"), col.paper.to_string()];
            let mut ill = Vec::new();
            for (k, &m) in table.metrics.iter().enumerate() {
                row.push(m.format(Some(table.values[k][c][i])));
                row.push(m.format(our_values[k][c][i]));
                if let Some(a) = companion(m) {
                    row.push(a.format(abs_values[c][i]));
                }
                if let Some((cond, reading)) = spreads {
                    for metric in std::iter::once(m).chain(companion(m)) {
                        let s = cond.of_column(col.preset, reading, col.label, i, metric);
                        row.push(spread_cell(s));
                        if s.is_some_and(Spread::ill_conditioned) {
                            ill.push(metric.short());
                        }
                    }
                }
            }
            if spreads.is_some() {
                row.push(if ill.is_empty() {
                    "—".into()
                } else {
                    ill.join(", ")
                });
            }
            rows.push(row);
        }
    }
    let mut claims = Vec::new();
    // Improvement rows: one per printed percentage (and one for mean |e| beside a mean error).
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
        let how = p.overall.map_or(Overall::MeanOfCoordinates, |o| o.1);
        let recomputed = overall(p.metric, how, &pa, &pb);
        let (ours_pc, ours_overall) =
            improvements(p.metric, how, &our_values[k][0], &our_values[k][p.baseline]);
        let pc_paper: Vec<String> = match p.per_coordinate {
            Some(v) => v.iter().map(|&x| percent(Some(x))).collect(),
            None => vec!["—".into(); 3],
        };
        let over = |m: Metric| {
            format!(
                "{}: {} over {}",
                m.short(),
                table.columns[0].label,
                table.columns[p.baseline].label
            )
        };
        imp.rows.push(improvement_row(
            over(p.metric),
            how,
            pc_paper,
            p.overall.map(|o| o.0),
            recomputed,
            &ours_pc,
            ours_overall,
        ));
        let mut ordering = p
            .per_coordinate
            .map(|pc| ordering_claim(table, p, pc, &ours_pc));
        let mut total = p
            .overall
            .map(|_| overall_claim(table, p, how, recomputed, ours_overall));
        if let Some(a) = companion(p.metric) {
            let (abs_pc, abs_overall) =
                improvements(a, how, &abs_values[0], &abs_values[p.baseline]);
            imp.rows.push(improvement_row(
                format!(
                    "{} (judged against the paper's {})",
                    over(a),
                    p.metric.short()
                ),
                how,
                vec!["—".into(); 3],
                None,
                None,
                &abs_pc,
                abs_overall,
            ));
            ordering = ordering.map(|signed| {
                let pc = p.per_coordinate.unwrap_or_default();
                let abs = Claim {
                    rests_on: rests(table, p, a),
                    ..ordering_claim(table, p, pc, &abs_pc)
                };
                mean_error_claim(signed, abs)
            });
            total = total.map(|signed| {
                let abs = Claim {
                    rests_on: rests(table, p, a),
                    ..overall_claim(table, p, how, recomputed, abs_overall)
                };
                mean_error_claim(signed, abs)
            });
        }
        claims.extend(ordering);
        claims.extend(total);
    }
    let convention = table_convention(table).map_or(String::new(), |how| {
        format!(
            " Overall figures: {} (the paper's convention for this table, docs/SPEC.md §5).",
            convention_words(how)
        )
    });
    let abs_note = if table.metrics.iter().any(|&m| companion(m).is_some()) {
        " The paper prints no mean |e|; ours stands beside the signed mean, and the paper's \
         mean-error claims are judged on both."
    } else {
        ""
    };
    let spread_note = if spreads.is_some() {
        crate::conditioning::spread_note()
    } else {
        String::new()
    };
    let values = TextTable {
        id: format!("table{}", table.number),
        title: format!("Table {}. {}", table.number, table.title),
        note: format!(
            "Ours from {} (see “Cases” below). Improvement = (B − A)/B · 100 %, A = {}.{convention}{abs_note}{spread_note}",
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
    imp.title = match table_convention(table) {
        Some(how) => format!(
            "Table {}: improvements, the paper's way ({})",
            table.number,
            convention_words(how)
        ),
        None => format!("Table {}: improvements, the paper's way", table.number),
    };
    imp.note = format!(
        "“from its table” recomputes the paper's overall figure from the paper's own \
        values with the same convention; where it differs from the printed figure, the paper is \
        inconsistent with itself (or a sign was lost in extraction).{convention}"
    );
    Rebuilt {
        values,
        improvements: imp,
        claims,
    }
}

/// The heading of a rebuilt table's last column: the row's metrics whose spread over the
/// ensemble exceeds [`crate::conditioning::FRACTION`] of their value.
pub const ILL_HEADING: &str = "Ill-conditioned";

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

#[cfg(test)]
mod tests;
