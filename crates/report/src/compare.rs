//! Paper versus ours: the rebuilt tables and a verdict per claim.

use std::collections::BTreeMap;

use spacearm_sim::PaperReading;
use spacearm_sim::run::ScenarioOutcome;

use crate::metric::{Metric, MetricText, improvements, overall, percent};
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
        reading: PaperReading::default(),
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
/// both ([`mean_error_claim`]).
pub fn compare_table(table: &PaperTable, outcomes: &Outcomes) -> Rebuilt {
    let mut header = vec!["Joint".to_string(), "Controller".to_string()];
    for m in table.metrics {
        header.push(format!("{} paper", m.heading()));
        header.push(format!("{} ours", m.heading()));
        if let Some(c) = companion(*m) {
            header.push(format!("{} ours", c.heading()));
        }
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
            for (k, &m) in table.metrics.iter().enumerate() {
                row.push(m.format(Some(table.values[k][c][i])));
                row.push(m.format(our_values[k][c][i]));
                if let Some(a) = companion(m) {
                    row.push(a.format(abs_values[c][i]));
                }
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
                mean_error_claim(signed, ordering_claim(table, p, pc, &abs_pc))
            });
            total = total.map(|signed| {
                mean_error_claim(
                    signed,
                    overall_claim(table, p, how, recomputed, abs_overall),
                )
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
    let values = TextTable {
        id: format!("table{}", table.number),
        title: format!("Table {}. {}", table.number, table.title),
        note: format!(
            "Ours from {} (see “Cases” below). Improvement = (B − A)/B · 100 %, A = {}.{convention}{abs_note}",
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
mod tests {
    use super::*;

    fn claim(ours: Option<f64>) -> Claim {
        let (verdict, reason) = percent_verdict(63.29, ours);
        Claim {
            source: "§5.4 text".into(),
            statement: "mean error improvement".into(),
            paper: percent(Some(63.29)),
            ours: percent(ours),
            verdict,
            reason,
            reading: PaperReading::default(),
        }
    }

    /// A mean-error claim that the signed mean confirms and the mean of |e| contradicts (or the
    /// other way round) is fragile; agreeing verdicts stand.
    #[test]
    fn disagreeing_means_make_a_claim_fragile() {
        // Signed: a 55 % improvement (confirmed); mean |e|: 0.1 %, no measurable difference.
        let c = mean_error_claim(claim(Some(55.0)), claim(Some(0.1)));
        assert_eq!(c.verdict, Verdict::Fragile, "{c:?}");
        assert_eq!(c.verdict.word(), "fragile");
        assert!(
            c.ours.contains("signed mean: 55.00 %; mean |e|: 0.10 %"),
            "{}",
            c.ours
        );
        assert!(c.reason.contains("fragile"), "{}", c.reason);
        // Signed mean of the opposite sign, mean |e| confirms: fragile as well.
        let c = mean_error_claim(claim(Some(-40.0)), claim(Some(70.0)));
        assert_eq!(c.verdict, Verdict::Fragile);
        // Both confirm, both contradict, or one cannot judge.
        let both = mean_error_claim(claim(Some(60.0)), claim(Some(50.0)));
        assert_eq!(both.verdict, Verdict::Confirmed);
        let neither = mean_error_claim(claim(Some(-60.0)), claim(Some(0.0)));
        assert_eq!(neither.verdict, Verdict::Contradicted);
        let missing = mean_error_claim(claim(Some(60.0)), claim(None));
        assert_eq!(missing.verdict, Verdict::NotComparable);
    }

    /// `percent_verdict(paper, ours)`, derived by hand from the rule in the report's text:
    /// "confirmed" needs the paper's sign and `ours / paper` in the closed band [½, 2]; an
    /// `|ours|` under 0.5 % is "no measurable difference" and contradicts a paper figure of
    /// 0.5 % or more; zero has no sign, so it never confirms; a missing value cannot judge.
    #[test]
    fn percentage_claims_follow_the_factor_of_two_band_and_the_tie() {
        use Verdict::{Confirmed as C, Contradicted as X, NotComparable as N};
        // (paper, ours, verdict, start of the reason)
        let cases: [(f64, Option<f64>, Verdict, &str); 22] = [
            (
                20.0,
                None,
                N,
                "our metric is missing (a run did not converge",
            ),
            // Inside the band; 10/20 and 40/20 are exactly ½ and 2 (exact in binary): both
            // edges belong to the band.
            (
                20.0,
                Some(15.0),
                C,
                "same sign, within a factor of two (ratio 0.75)",
            ),
            (
                20.0,
                Some(10.0),
                C,
                "same sign, within a factor of two (ratio 0.50)",
            ),
            (
                20.0,
                Some(40.0),
                C,
                "same sign, within a factor of two (ratio 2.00)",
            ),
            (
                -20.0,
                Some(-10.0),
                C,
                "same sign, within a factor of two (ratio 0.50)",
            ),
            (
                -20.0,
                Some(-40.0),
                C,
                "same sign, within a factor of two (ratio 2.00)",
            ),
            // Just outside each edge, and well outside.
            (
                20.0,
                Some(9.999_999),
                X,
                "same sign but 0.50× the paper's magnitude",
            ),
            (
                20.0,
                Some(40.000_001),
                X,
                "same sign but 2.00× the paper's magnitude",
            ),
            (
                20.0,
                Some(9.0),
                X,
                "same sign but 0.45× the paper's magnitude (outside ½–2×)",
            ),
            (
                -20.0,
                Some(-50.0),
                X,
                "same sign but 2.50× the paper's magnitude",
            ),
            // Opposite signs.
            (
                20.0,
                Some(-15.0),
                X,
                "opposite sign: ours -15.00 % vs the paper's 20.00 %",
            ),
            (
                -20.0,
                Some(15.0),
                X,
                "opposite sign: ours 15.00 % vs the paper's -20.00 %",
            ),
            // The 0.5 % tie: 0.5 itself is measurable (ratio 0.5 against 1 %), 0.49 is not.
            (
                1.0,
                Some(0.5),
                C,
                "same sign, within a factor of two (ratio 0.50)",
            ),
            (
                1.0,
                Some(0.49),
                X,
                "no measurable difference: ours 0.49 % (under 0.5 %) vs the paper's 1.00 %",
            ),
            (
                20.0,
                Some(-0.3),
                X,
                "no measurable difference: ours -0.30 %",
            ),
            (20.0, Some(0.0), X, "no measurable difference: ours 0.00 %"),
            // A paper figure of exactly 0.5 % is measurable, so a tie contradicts it.
            (
                0.5,
                Some(0.3),
                X,
                "no measurable difference: ours 0.30 % (under 0.5 %)",
            ),
            // A paper figure under 0.5 % is itself a tie: the tie rule does not apply, the
            // band does (0.3 / 0.4 = 0.75), and zero still has no sign.
            (
                0.4,
                Some(0.3),
                C,
                "same sign, within a factor of two (ratio 0.75)",
            ),
            (
                0.4,
                Some(0.0),
                X,
                "opposite sign: ours 0.00 % vs the paper's 0.40 %",
            ),
            (
                -0.4,
                Some(0.0),
                X,
                "opposite sign: ours 0.00 % vs the paper's -0.40 %",
            ),
            // Not finite: never confirmed (the improvements never are, see sim's `improvement`).
            (20.0, Some(f64::NAN), X, "opposite sign: ours NaN %"),
            (
                20.0,
                Some(f64::INFINITY),
                X,
                "same sign but inf× the paper's magnitude",
            ),
        ];
        for (paper, ours, verdict, reason) in cases {
            let (v, why) = percent_verdict(paper, ours);
            assert_eq!(v, verdict, "paper {paper}, ours {ours:?}: {why}");
            assert!(
                why.starts_with(reason),
                "paper {paper}, ours {ours:?}: `{why}` should start with `{reason}`"
            );
        }
        let (v, _) = percent_verdict(f64::NAN, Some(20.0));
        assert_eq!(v, X, "a NaN paper figure is never confirmed");
    }

    /// `mean_error_verdict` over all sixteen pairs, from its doc: the common verdict when both
    /// agree, "not comparable" when exactly one could not judge, "fragile" otherwise.
    #[test]
    fn mean_error_verdicts_over_every_pair() {
        use Verdict::{Confirmed as C, Contradicted as X, Fragile as F, NotComparable as N};
        let all = [C, X, F, N];
        let expected = [
            // abs:  C  X  F  N      signed:
            [C, F, F, N], // C
            [F, X, F, N], // X
            [F, F, F, N], // F
            [N, N, N, N], // N
        ];
        for (i, &signed) in all.iter().enumerate() {
            for (j, &abs) in all.iter().enumerate() {
                assert_eq!(
                    mean_error_verdict(signed, abs),
                    expected[i][j],
                    "signed {signed:?}, abs {abs:?}"
                );
            }
        }
    }

    /// The combined claim's reason names both verdicts and explains "fragile" only when fragile.
    #[test]
    fn a_mean_error_claim_explains_fragility_only_when_fragile() {
        let c = mean_error_claim(claim(Some(60.0)), claim(Some(50.0)));
        assert_eq!(
            c.reason,
            "signed mean: confirmed (same sign, within a factor of two (ratio 0.95)); \
             mean |e|: confirmed (same sign, within a factor of two (ratio 0.79))"
        );
        assert_eq!(c.ours, "signed mean: 60.00 %; mean |e|: 50.00 %");
        assert_eq!(c.paper, "63.29 %");
        let c = mean_error_claim(claim(Some(60.0)), claim(Some(-50.0)));
        assert!(
            c.reason.ends_with("so it cannot settle the claim alone"),
            "{}",
            c.reason
        );
    }

    /// Table 4's printed claim (NFTSMC-WNN over NFTSMC, convergence time) and its label names.
    fn table4() -> (&'static PaperTable, &'static Printed) {
        let t = crate::paper::table(4).unwrap();
        (t, &t.printed[0])
    }

    /// Ordering claims: a coordinate matches when ours has the paper's sign and is at least
    /// 0.5 % (under it is a tie, which matches no printed percentage); every coordinate must
    /// match; any missing value makes the claim not comparable.
    #[test]
    fn ordering_claims_need_the_papers_sign_on_every_coordinate() {
        let (t, p) = table4();
        let pc = [18.64, 25.0, 18.59];
        let verdict = |ours: [Option<f64>; 3]| {
            let c = ordering_claim(t, p, pc, &ours);
            (c.verdict, c.reason)
        };
        assert_eq!(
            verdict([Some(10.0), Some(30.0), Some(5.0)]),
            (
                Verdict::Confirmed,
                "same pattern on every coordinate".into()
            )
        );
        // Exactly 0.5 % counts as better.
        assert_eq!(
            verdict([Some(0.5), Some(30.0), Some(5.0)]).0,
            Verdict::Confirmed
        );
        let tie = "(a difference under 0.5 % counts as a tie)";
        assert_eq!(
            verdict([Some(0.49), Some(30.0), Some(5.0)]),
            (Verdict::Contradicted, format!("differs on q0 {tie}"))
        );
        assert_eq!(
            verdict([Some(-5.0), Some(30.0), Some(-0.1)]),
            (Verdict::Contradicted, format!("differs on q0, q2 {tie}"))
        );
        assert_eq!(
            verdict([Some(10.0), None, Some(5.0)]),
            (
                Verdict::NotComparable,
                "a convergence time or metric is missing in our runs".into()
            )
        );
        // A paper figure that says "worse" is matched by a measurable negative of ours.
        let c = ordering_claim(t, p, [5.0, -3.0, 2.0], &[Some(1.0), Some(-0.5), Some(4.0)]);
        assert_eq!(c.verdict, Verdict::Confirmed, "{c:?}");
        let c = ordering_claim(t, p, [5.0, -3.0, 2.0], &[Some(1.0), Some(0.5), Some(4.0)]);
        assert_eq!(c.reason, format!("differs on q1 {tie}"));
        // NaN has no sign that matches: never confirmed.
        let c = ordering_claim(t, p, pc, &[Some(f64::NAN), Some(30.0), Some(5.0)]);
        assert_eq!(c.verdict, Verdict::Contradicted);
    }

    /// What an ordering claim says: "better" is a positive paper percentage; ties are marked
    /// under 0.5 %, and a value that rounds to ±0.00 prints as +0.00.
    #[test]
    fn ordering_claims_state_the_papers_pattern_and_ours() {
        let (t, p) = table4();
        let c = ordering_claim(t, p, [18.64, 25.0, 18.59], &[Some(1.0); 3]);
        assert_eq!(
            c.statement,
            "NFTSMC-WNN has a lower convergence time than NFTSMC on every coordinate"
        );
        assert_eq!(c.paper, "+18.64 / +25.00 / +18.59 %");
        assert_eq!(c.source, "Table 4");
        // Zero is not better: the per-coordinate statement, with q2 "worse".
        let c = ordering_claim(t, p, [5.0, 3.0, 0.0], &[Some(1.0); 3]);
        assert_eq!(
            c.statement,
            "NFTSMC-WNN vs NFTSMC, convergence time per coordinate: q0 better, q1 better, q2 worse"
        );
        let c = ordering_claim(t, p, [5.0, -3.0, 1.0], &[Some(1.0); 3]);
        assert!(
            c.statement.ends_with("q0 better, q1 worse, q2 better"),
            "{}",
            c.statement
        );
        let c = ordering_claim(t, p, [1.0; 3], &[Some(0.004), Some(-0.004), Some(-0.3)]);
        assert_eq!(
            c.ours,
            "q0 +0.00 % (tie), q1 +0.00 % (tie), q2 -0.30 % (tie)"
        );
        // -0.005 is not under 0.005 (and is a little over it in binary): it prints as -0.01.
        let c = ordering_claim(t, p, [1.0; 3], &[Some(-0.005), Some(0.5), None]);
        assert_eq!(c.ours, "q0 -0.01 % (tie), q1 +0.50 %, q2 —");
        let c = ordering_claim(t, p, [1.0; 3], &[Some(12.5), Some(-0.49), Some(-7.25)]);
        assert_eq!(c.ours, "q0 +12.50 %, q1 -0.49 % (tie), q2 -7.25 %");
    }

    /// The overall claim applies the band to the printed overall figure and notes when the
    /// paper's own values give a figure more than 0.05 points away from it.
    #[test]
    fn overall_claims_judge_the_printed_figure() {
        let (t, p) = table4();
        let how = Overall::MeanOfCoordinates;
        let c = overall_claim(t, p, how, Some(20.74), Some(15.0));
        // 15 / 20.74 = 0.7232…
        assert_eq!(c.verdict, Verdict::Confirmed);
        assert_eq!(c.reason, "same sign, within a factor of two (ratio 0.72)");
        assert_eq!(c.paper, "20.74 %");
        assert_eq!(c.ours, "15.00 %");
        assert_eq!(
            c.statement,
            "NFTSMC-WNN over NFTSMC: convergence time improvement (mean of the per-joint percentages)"
        );
        assert_eq!(c.source, p.source);
        let c = overall_claim(t, p, how, Some(20.0), Some(50.0));
        assert_eq!(c.verdict, Verdict::Contradicted);
        assert!(
            c.reason
                .ends_with("; note: the paper's own table gives 20.00 %, not the printed figure"),
            "{}",
            c.reason
        );
        assert_eq!(
            overall_claim(t, p, how, None, None).verdict,
            Verdict::NotComparable
        );
        // The note's threshold, on a printed 0 % where the differences are exact: 0.05 is not
        // over 0.05, 0.0625 is, on either side.
        let zero = Printed {
            overall: Some((0.0, how)),
            ..*p
        };
        let note = |r: f64| {
            overall_claim(t, &zero, how, Some(r), Some(1.0))
                .reason
                .contains("note:")
        };
        assert!(!note(0.05) && !note(-0.05) && !note(0.0));
        assert!(note(0.0625) && note(-0.0625));
        assert!(
            !overall_claim(t, p, how, None, Some(15.0))
                .reason
                .contains("note:")
        );
    }

    /// Without any runs every claim of every table is "not comparable".
    #[test]
    fn with_no_runs_nothing_is_judged() {
        use crate::paper::TABLES;
        for t in &TABLES {
            let r = compare_table(t, &Outcomes::new());
            assert!(!r.claims.is_empty(), "Table {}", t.number);
            // Every row has one cell per heading: label, convention, the paper's three
            // coordinates, its printed and recomputed overall, ours per coordinate and overall.
            assert_eq!(r.improvements.header.len(), 2 + 3 + 2 + 3 + 1);
            assert_eq!(r.improvements.header[0], "Improvement");
            for row in &r.improvements.rows {
                assert_eq!(row.len(), 11, "Table {}: {row:?}", t.number);
            }
            for row in &r.values.rows {
                assert_eq!(row.len(), r.values.header.len(), "Table {}", t.number);
            }
            for c in &r.claims {
                assert_eq!(c.verdict, Verdict::NotComparable, "{c:?}");
            }
        }
    }

    #[test]
    fn verdict_words() {
        assert_eq!(Verdict::Confirmed.word(), "confirmed");
        assert_eq!(Verdict::Contradicted.word(), "contradicted");
        assert_eq!(Verdict::Fragile.word(), "fragile");
        assert_eq!(Verdict::NotComparable.word(), "not comparable");
    }

    #[test]
    fn every_table_names_its_convention() {
        use crate::paper::TABLES;
        for t in &TABLES {
            let how = table_convention(t).expect("a printed overall figure");
            assert!(
                t.printed
                    .iter()
                    .all(|p| p.overall.is_none_or(|o| o.1 == how))
            );
            let r = compare_table(t, &Outcomes::new());
            assert!(r.improvements.title.contains(convention_words(how)));
            assert!(r.values.note.contains(convention_words(how)));
            let shows_mean = t.metrics.contains(&Metric::MeanError);
            assert_eq!(
                r.values.header.iter().any(|h| h == "Mean |e| (rad) ours"),
                shows_mean,
                "Table {}",
                t.number
            );
        }
        let expected = [
            (2, Overall::MeanOfCoordinates),
            (3, Overall::MeanOfCoordinates),
            (4, Overall::MeanOfCoordinates),
            (6, Overall::MeanOfCoordinates),
            (7, Overall::OfTotals),
            (8, Overall::OfTotals),
        ];
        for (n, how) in expected {
            let t = TABLES.iter().find(|t| t.number == n).unwrap();
            assert_eq!(table_convention(t), Some(how), "Table {n}");
        }
    }
}
