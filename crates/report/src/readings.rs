//! The two readings of the paper's desired trajectory (docs/SPEC.md §2.3) side by side: the
//! Table 2 claim on the order of NFTSMC's convergence times across coordinates, Table 2 and
//! Case 2 again under every other reading the cases ran, and the paragraph on why the literal
//! reading is the default, its numbers read from the runs. Pure.

use spacearm_sim::PaperReading;
use spacearm_sim::scenario::CheckedScenario;

use crate::build::{Inputs, convergence, seconds, slashed};
use crate::case2::case2_claim;
use crate::compare::{self, Claim, Margin, Outcomes, TIE_PERCENT, TextTable, Verdict, margin_in};
use crate::conditioning::Conditioning;
use crate::document::Section;
use crate::metric::{Metric, known};
use crate::paper::{self, PaperTable};

/// The paper table shown under both readings.
pub const TABLE: u8 = 2;

/// The source of the order-across-coordinates claim.
pub const PATTERN_SOURCE: &str = "Table 2 (order across coordinates)";

/// Two times count as a tie when they differ by less than [`TIE_PERCENT`] % of the larger.
fn tied(a: f64, b: f64) -> bool {
    (a - b).abs() < TIE_PERCENT / 100.0 * a.abs().max(b.abs())
}

/// The coordinates by decreasing value.
fn order(v: &[f64]) -> Vec<usize> {
    let mut i: Vec<usize> = (0..v.len()).collect();
    i.sort_by(|&a, &b| v[b].total_cmp(&v[a]));
    i
}

/// `q0 > q2 > q1`, with `=` between ties.
pub fn order_text(v: &[f64]) -> String {
    let o = order(v);
    let mut s = o.first().map_or(String::new(), |i| format!("q{i}"));
    for w in o.windows(2) {
        let op = if tied(v[w[0]], v[w[1]]) { " = " } else { " > " };
        s.push_str(&format!("{op}q{}", w[1]));
    }
    s
}

/// `q1 0.69, q2 0.75 of q0`: every other coordinate's time as a fraction of the slowest's.
fn ratios(v: &[f64]) -> String {
    let o = order(v);
    let Some(&slowest) = o.first() else {
        return String::new();
    };
    let mut others: Vec<usize> = o[1..].to_vec();
    others.sort_unstable();
    let parts: Vec<String> = others
        .iter()
        .map(|&i| format!("q{i} {:.2}", v[i] / v[slowest]))
        .collect();
    format!("{} of q{slowest}", parts.join(", "))
}

/// Does the order of `ours` match the order of `paper`? Every pair of coordinates must be
/// ordered as the paper orders it (a tie, within [`TIE_PERCENT`] %, matches only a tie).
pub fn pattern_verdict(paper: &[f64], ours: &[Option<f64>]) -> (Verdict, String) {
    let Some(o) = ours
        .iter()
        .map(|&v| known(v))
        .collect::<Option<Vec<f64>>>()
        .filter(|o| o.len() == paper.len())
    else {
        return (
            Verdict::NotComparable,
            "a coordinate did not converge within δ (or the run is missing)".into(),
        );
    };
    let relation = |v: &[f64], i: usize, j: usize| {
        if tied(v[i], v[j]) {
            std::cmp::Ordering::Equal
        } else {
            v[i].total_cmp(&v[j])
        }
    };
    let word = |r: std::cmp::Ordering, i: usize, j: usize| match r {
        std::cmp::Ordering::Greater => format!("q{i} > q{j}"),
        std::cmp::Ordering::Less => format!("q{j} > q{i}"),
        std::cmp::Ordering::Equal => format!("q{i} = q{j}"),
    };
    let mut off = Vec::new();
    // Each pair once, `i < j`, in the order (0, 1), (0, 2), (1, 2), ...: `j` in the outer loop so
    // that no bound is an expression (`i + 1..` would also admit the pair `(i, i)`, which always
    // agrees, so a mutation of it could not be caught).
    for j in 1..o.len() {
        for i in 0..j {
            let (p, r) = (relation(paper, i, j), relation(&o, i, j));
            if p != r {
                let how = if r == std::cmp::Ordering::Equal {
                    format!(
                        "q{i} and q{j} tie ({:.4} s and {:.4} s, within {TIE_PERCENT} %)",
                        o[i], o[j]
                    )
                } else {
                    word(r, i, j)
                };
                off.push(format!("{how} where the paper has {}", word(p, i, j)));
            }
        }
    }
    if off.is_empty() {
        (
            Verdict::Confirmed,
            format!("the same order, {}", order_text(&o)),
        )
    } else {
        (Verdict::Contradicted, off.join("; "))
    }
}

/// The claim that the controller's convergence times (`ours`, per coordinate) keep the
/// paper's order across coordinates (`paper`).
pub fn pattern_claim_of(
    label: &str, paper: &[f64], ours: &[Option<f64>], reading: PaperReading,
) -> Claim {
    let (verdict, reason) = pattern_verdict(paper, ours);
    let margin = pattern_margin(ours);
    let times: Option<Vec<f64>> = ours.iter().map(|&v| known(v)).collect();
    Claim {
        source: PATTERN_SOURCE.into(),
        statement: format!(
            "{label}'s convergence times keep the paper's order across coordinates, {} (Case 1, exact model)",
            order_text(paper)
        ),
        paper: format!(
            "{} s: {} ({})",
            slashed(paper),
            order_text(paper),
            ratios(paper)
        ),
        ours: match times {
            Some(v) if !v.is_empty() => {
                format!("{} s: {} ({})", seconds(ours), order_text(&v), ratios(&v))
            }
            _ => format!("{} s", seconds(ours)),
        },
        verdict,
        reason,
        reading,
        rests_on: Vec::new(),
        margin,
    }
}

/// The margin of an order claim: the pair of coordinates whose times are closest to a tie,
/// their difference (% of the larger) against the tie's edge [`TIE_PERCENT`].
pub fn pattern_margin(ours: &[Option<f64>]) -> Option<Margin> {
    let o: Vec<f64> = ours.iter().map(|&v| known(v)).collect::<Option<_>>()?;
    let mut m = None;
    for j in 1..o.len() {
        for i in 0..j {
            let d = (o[i] - o[j]).abs() / o[i].abs().max(o[j].abs()) * 100.0;
            m = Margin::nearer(
                m,
                margin_in(d, &[TIE_PERCENT], "closest pair's difference (%)"),
            );
        }
    }
    m
}

/// The Table 2 pattern claim of the table's first column under `reading` (`outcomes` by preset).
pub fn pattern_claim(table: &PaperTable, outcomes: &Outcomes, reading: PaperReading) -> Claim {
    let column = &table.columns[0];
    let paper = table
        .values_of(Metric::ConvergenceTime, 0)
        .unwrap_or_default();
    let ours = convergence(outcomes, column.preset, column.label);
    Claim {
        rests_on: vec![(
            column.preset,
            column.label.to_string(),
            Metric::ConvergenceTime,
        )],
        ..pattern_claim_of(column.label, &paper, &ours, reading)
    }
}

/// `[1.8, -0.6, 0.7]`, rounded to 4 decimals.
fn vector(v: &[f64]) -> String {
    let t: Vec<String> = v
        .iter()
        .map(|&x| {
            let r = (x * 1e4).round() / 1e4;
            format!("{}", if r == 0.0 { 0.0 } else { r })
        })
        .collect();
    format!("[{}]", t.join(", "))
}

/// The initial error and error rate of the run labelled `label`: `e(0) = q(0) − q_d(0)`,
/// `edot(0) = qdot(0) − qdot_d(0)`.
pub fn initial_error(s: &CheckedScenario, label: &str) -> Option<(Vec<f64>, Vec<f64>)> {
    let c = s.controllers().iter().find(|c| c.label == label)?;
    let r = s.reference().coordinates();
    if r.len() != c.q0.len() || r.len() != c.qdot0.len() {
        return None;
    }
    let e = c.q0.iter().zip(r).map(|(q, t)| q - t.jet(0.0).0).collect();
    let edot = c
        .qdot0
        .iter()
        .zip(r)
        .map(|(v, t)| v - t.jet(0.0).1)
        .collect();
    Some((e, edot))
}

/// The pairs of coordinates that start from the same `(e, edot)`.
fn same_start(e: &[f64], edot: &[f64]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    for i in 0..e.len() {
        for j in i + 1..e.len() {
            if (e[i] - e[j]).abs() < 1e-12 && (edot[i] - edot[j]).abs() < 1e-12 {
                out.push((i, j));
            }
        }
    }
    out
}

/// One reading in the explanation: its initial errors, the controller's times and what follows.
fn reading_sentence(input: &Inputs, reading: PaperReading, claim: Option<&Claim>) -> String {
    let column = paper::table(TABLE).map(|t| t.columns[0]);
    let Some(column) = column else {
        return String::new();
    };
    let outcomes = input.outcomes_for(reading);
    let times = convergence(&outcomes, column.preset, column.label);
    let start = input
        .case(column.preset, reading)
        .and_then(|c| initial_error(&c.scenario, column.label));
    let mut s = format!("Under the `{}` reading", reading.name());
    if let Some((e, edot)) = &start {
        s.push_str(&format!(
            " `e(0) = {}` rad and `edot(0) = {}` rad/s",
            vector(e),
            vector(edot)
        ));
    }
    s.push_str(&format!(
        ", and {} converges in {} s",
        column.label,
        seconds(&times)
    ));
    if let Some((e, edot)) = &start {
        let pairs = same_start(e, edot);
        if pairs.is_empty() {
            s.push_str("; no two coordinates start from the same `(e, edot)`");
        }
        for (i, j) in pairs {
            let t = |k: usize| {
                times
                    .get(k)
                    .copied()
                    .flatten()
                    .map_or("—".into(), |x| format!("{x:.4} s"))
            };
            s.push_str(&format!(
                "; q{i} and q{j} start from the same `(e, edot)` and so converge together, up to round-off ({} and {})",
                t(i),
                t(j)
            ));
        }
    }
    if let Some(c) = claim {
        s.push_str(&format!(
            ": the order-across-coordinates claim is **{}** ({})",
            c.verdict.word(),
            c.reason
        ));
    }
    s.push('.');
    s
}

/// The summary table: per reading, Case 1's times and their order, Case 2's, and the verdicts.
fn summary_table(input: &Inputs, claims: &[Claim]) -> TextTable {
    let find = |source: &str, reading: PaperReading| {
        claims
            .iter()
            .find(|c| c.source == source && c.reading == reading)
    };
    let mut rows = Vec::new();
    if let Some(t) = paper::table(TABLE) {
        let p = t.values_of(Metric::ConvergenceTime, 0).unwrap_or_default();
        let c2: Vec<f64> = paper::CASE2_TIMES.iter().map(|c| c.time).collect();
        rows.push(vec![
            "paper".into(),
            "—".into(),
            "—".into(),
            slashed(&p),
            order_text(&p),
            "—".into(),
            slashed(&c2),
            "—".into(),
        ]);
        let column = t.columns[0];
        for reading in input.readings() {
            let outcomes = input.outcomes_for(reading);
            let times = convergence(&outcomes, column.preset, column.label);
            let start = input
                .case(column.preset, reading)
                .and_then(|c| initial_error(&c.scenario, column.label));
            let all: Option<Vec<f64>> = times.iter().copied().collect();
            let pattern = find(PATTERN_SOURCE, reading);
            let case2 = find(paper::CASE2_SOURCE, reading);
            rows.push(vec![
                format!("`{}`", reading.name()),
                start.as_ref().map_or("—".into(), |(e, _)| vector(e)),
                start.as_ref().map_or("—".into(), |(_, d)| vector(d)),
                seconds(&times),
                all.filter(|v| !v.is_empty())
                    .map_or("—".into(), |v| order_text(&v)),
                pattern.map_or("—".into(), |c| c.verdict.word().into()),
                case2.map_or("—".into(), |c| c.ours.clone()),
                case2.map_or("—".into(), |c| c.verdict.word().into()),
            ]);
        }
    }
    TextTable {
        id: "readings".into(),
        title: "Cases 1 and 2 under both readings of the paper's reference".into(),
        note: format!(
            "Case 1: {} of `case1` (`e`, `edot` at t = 0 from the run's scenario); Case 2: {} from q(0) = 1.5, 2 and 2.5 rad, slowest joint. Verdicts as in the claims table.",
            paper::table(TABLE).map_or("", |t| t.columns[0].label),
            paper::CASE2_COLUMN.label
        ),
        header: vec![
            "Reading".into(),
            "e(0) (rad)".into(),
            "edot(0) (rad/s)".into(),
            "Case 1 t_c q0 / q1 / q2 (s)".into(),
            "Order".into(),
            "Table 2 order claim".into(),
            "Case 2 t_c (s)".into(),
            "Case 2 claim".into(),
        ],
        rows,
    }
}

/// Adds the claims judged under every reading other than the default (Table 2's, its order
/// claim and Case 2's) to `claims`, and the section that compares the readings to `sections`.
pub fn sections(
    input: &Inputs, spreads: Option<&Conditioning>, claims: &mut Vec<Claim>,
    sections: &mut Vec<Section>,
) {
    let Some(t2) = paper::table(TABLE) else {
        return;
    };
    let default = PaperReading::default();
    let mut tables = Vec::new();
    for reading in input.readings().into_iter().filter(|r| *r != default) {
        let outcomes = input.outcomes_for(reading);
        let mut r = compare::compare_table(t2, &outcomes, spreads.map(|c| (c, reading)));
        for c in &mut r.claims {
            c.reading = reading;
        }
        claims.extend(r.claims);
        claims.push(pattern_claim(t2, &outcomes, reading));
        let case2 = input.case(paper::CASE2_COLUMN.preset, reading);
        claims.push(case2_claim(&outcomes, case2.map(|c| &c.scenario), reading));
        let suffix = reading.name().replace('_', "-");
        let folders: Vec<String> = input
            .cases
            .iter()
            .filter(|c| c.def.reading == reading)
            .map(|c| format!("`cases/{}/`", c.def.name))
            .collect();
        for (t, kind) in [(&mut r.values, ""), (&mut r.improvements, "-improvements")] {
            t.id = format!("table{}-{suffix}{kind}", t2.number);
            t.title = format!("{} — `{}` reading", t.title, reading.name());
            t.note = format!(
                "{} Runs under the `{}` reading: {}.",
                t.note,
                reading.name(),
                folders.join(", ")
            );
        }
        tables.push(r.values);
        tables.push(r.improvements);
    }
    let find = |reading: PaperReading| {
        claims
            .iter()
            .find(|c| c.source == PATTERN_SOURCE && c.reading == reading)
    };
    let qdot_d = |reading: PaperReading| {
        let v: Vec<f64> = spacearm_sim::trajectory::paper_trajectories(reading)
            .iter()
            .map(|t| t.jet(0.0).1)
            .collect();
        vector(&v)
    };
    let mut text = vec![format!(
        "The extraction of the paper lost the signs of its desired trajectory, and docs/SPEC.md §2.3 restores them in two ways: the literal reading (`reference.reading = \"{}\"`, the default), which restores only the signs the text visibly lost and has `qdot_d(0) = {}` rad/s, and the zero-velocity reading (`reference.reading = \"{}\"`), which flips two more signs and has `qdot_d(0) = {}` rad/s. With the exact model (Case 1) NFTSMC's model terms cancel, so the closed loop splits into one loop per coordinate whose error obeys an autonomous equation in `(e_i, edot_i)`: a coordinate's convergence time depends only on its `e_i(0)` and `edot_i(0)`.",
        PaperReading::Literal.name(),
        qdot_d(PaperReading::Literal),
        PaperReading::ZeroVelocity.name(),
        qdot_d(PaperReading::ZeroVelocity)
    )];
    text.push(
        input
            .readings()
            .into_iter()
            .map(|r| reading_sentence(input, r, find(r)))
            .collect::<Vec<_>>()
            .join(" "),
    );
    let paper_times = t2.values_of(Metric::ConvergenceTime, 0).unwrap_or_default();
    let verdict = |r: PaperReading| find(r).map_or(Verdict::NotComparable, |c| c.verdict);
    let (literal, zero) = (
        verdict(PaperReading::Literal),
        verdict(PaperReading::ZeroVelocity),
    );
    let why = if literal == Verdict::Confirmed && zero != Verdict::Confirmed {
        format!(
            "Here the `{}` reading orders the coordinates as the paper does and the `{}` reading does not: this is why the literal reading is the default.",
            PaperReading::Literal.name(),
            PaperReading::ZeroVelocity.name()
        )
    } else {
        format!(
            "In these runs the order claim is {} under the `{}` reading and {} under the `{}` reading (a shortened run can end before every coordinate has converged); the default follows docs/SPEC.md §2.3, whose argument is the one above at the paper's T.",
            literal.word(),
            PaperReading::Literal.name(),
            zero.word(),
            PaperReading::ZeroVelocity.name()
        )
    };
    text.push(format!(
        "The paper's Table 2 has {} s ({}). {why} Every other table of this report uses the default reading. Cases 1 and 2 ran under both (`cases/<case>/` and `cases/<case>-zero-velocity/`).",
        slashed(&paper_times),
        order_text(&paper_times)
    ));
    sections.push(Section::Heading {
        id: "readings",
        title: "Two readings of the paper's reference".into(),
        text,
    });
    sections.push(Section::Table(summary_table(input, claims)));
    sections.extend(tables.into_iter().map(Section::Table));
}

#[cfg(test)]
mod tests {
    use super::*;

    const PAPER: [f64; 3] = [2.7, 1.8, 2.1];

    /// Under the literal reading, at full length, NFTSMC's times (about 2.45 / 1.69 / 1.84 s)
    /// keep the paper's order: the claim is confirmed.
    #[test]
    fn the_papers_order_is_confirmed() {
        let c = pattern_claim_of(
            "NFTSMC",
            &PAPER,
            &[Some(2.4523), Some(1.6904), Some(1.8412)],
            PaperReading::Literal,
        );
        assert_eq!(c.verdict, Verdict::Confirmed, "{c:?}");
        assert!(c.ours.contains("q0 > q2 > q1"), "{}", c.ours);
        assert!(c.paper.contains("q0 > q2 > q1"), "{}", c.paper);
        assert_eq!(c.source, PATTERN_SOURCE);
    }

    /// Under the zero-velocity reading q0 and q2 converge together: a tie does not confirm the
    /// paper's strict order.
    #[test]
    fn a_tie_or_a_swap_contradicts() {
        let (v, why) = pattern_verdict(&PAPER, &[Some(2.4523), Some(2.29), Some(2.4523)]);
        assert_eq!(v, Verdict::Contradicted);
        assert!(why.contains("q0 and q2 tie"), "{why}");
        let (v, why) = pattern_verdict(&PAPER, &[Some(2.4), Some(2.0), Some(1.9)]);
        assert_eq!(v, Verdict::Contradicted);
        assert!(why.contains("q1 > q2 where the paper has q2 > q1"), "{why}");
        let (v, _) = pattern_verdict(&PAPER, &[Some(2.4), None, Some(1.9)]);
        assert_eq!(v, Verdict::NotComparable);
        // A NaN time did not converge: it sorts nowhere (`total_cmp` would put it above
        // every number, a q1 > q0 that was never measured).
        for nan in [f64::NAN, -f64::NAN] {
            let (v, why) = pattern_verdict(&PAPER, &[Some(2.4), Some(nan), Some(1.9)]);
            assert_eq!(
                (v, why.as_str()),
                (
                    Verdict::NotComparable,
                    "a coordinate did not converge within δ (or the run is missing)"
                )
            );
            let c = pattern_claim_of(
                "NFTSMC",
                &PAPER,
                &[Some(nan), Some(1.6), Some(1.8)],
                PaperReading::Literal,
            );
            assert_eq!(c.verdict, Verdict::NotComparable);
        }
        assert_eq!(order_text(&[2.4523, 2.29, 2.4523]), "q0 = q2 > q1");
    }

    /// The tie: `|a − b| < 0.5 % of the larger`. With 200 the threshold is 0.005 · 200, which
    /// rounds to exactly 1.0, so 200 against 199 sits on the edge (strict: not a tie);
    /// 199.004 is within 1.0 of 200 but not within 0.5 % of 199.004 (0.995…): the larger
    /// sets the scale.
    #[test]
    fn a_tie_is_under_half_a_percent_of_the_larger() {
        assert!(!tied(200.0, 199.0) && !tied(199.0, 200.0));
        assert!(tied(200.0, 199.004) && tied(199.004, 200.0));
        assert!(tied(200.0, 199.5) && tied(2.0, 2.0));
        assert!(!tied(-200.0, -199.0) && tied(-200.0, -199.5));
        assert!(!tied(f64::NAN, 1.0) && !tied(1.0, f64::NAN));
    }

    /// Every pair must keep the paper's relation (greater, less, or a tie); one pair off is
    /// enough to contradict, and each pair off is named.
    #[test]
    fn an_order_matches_pair_by_pair() {
        let ok = |v: [f64; 3]| pattern_verdict(&PAPER, &v.map(Some));
        assert_eq!(
            ok([2.4, 1.6, 1.8]),
            (Verdict::Confirmed, "the same order, q0 > q2 > q1".into())
        );
        // On the tie's edge (200 vs 199, see above) the order is strict: confirmed.
        assert_eq!(ok([200.0, 100.0, 199.0]).0, Verdict::Confirmed);
        assert_eq!(ok([200.0, 100.0, 199.5]).0, Verdict::Contradicted);
        // Reversed: two pairs off, q1 vs q2 still as the paper has it.
        assert_eq!(
            ok([1.0, 2.0, 3.0]),
            (
                Verdict::Contradicted,
                "q1 > q0 where the paper has q0 > q1; q2 > q0 where the paper has q0 > q2".into()
            )
        );
        // A paper tie is matched only by a tie.
        let paper = [2.0, 2.0, 1.0];
        let (v, why) = pattern_verdict(&paper, &[Some(3.0), Some(3.01), Some(1.0)]);
        assert_eq!(
            (v, why.as_str()),
            (Verdict::Confirmed, "the same order, q1 = q0 > q2")
        );
        let (v, why) = pattern_verdict(&paper, &[Some(3.0), Some(2.0), Some(1.0)]);
        assert_eq!(
            (v, why.as_str()),
            (Verdict::Contradicted, "q0 > q1 where the paper has q0 = q1")
        );
        let (_, why) = pattern_verdict(&PAPER, &[Some(2.0), Some(1.0), Some(2.005)]);
        assert_eq!(
            why,
            "q0 and q2 tie (2.0000 s and 2.0050 s, within 0.5 %) where the paper has q0 > q2"
        );
        // Missing or of the wrong length: not comparable.
        for ours in [
            &[Some(2.4), Some(1.6)][..],
            &[],
            &[None, Some(1.6), Some(1.8)],
        ] {
            let (v, why) = pattern_verdict(&PAPER, ours);
            assert_eq!(v, Verdict::NotComparable, "{ours:?}");
            assert_eq!(
                why,
                "a coordinate did not converge within δ (or the run is missing)"
            );
        }
        // Two coordinates: the single pair decides.
        assert_eq!(
            pattern_verdict(&[2.0, 1.0], &[Some(1.0), Some(2.0)]).1,
            "q1 > q0 where the paper has q0 > q1"
        );
        // A NaN did not converge: it is not sorted above every number (`total_cmp` would).
        assert_eq!(
            pattern_verdict(&PAPER, &[Some(f64::NAN), Some(1.6), Some(1.8)]).0,
            Verdict::NotComparable
        );
    }

    /// The order text and the ratios to the slowest coordinate, by hand: 1.6 / 2.4 = 0.67 and
    /// 1.8 / 2.4 = 0.75.
    #[test]
    fn the_claim_states_both_orders() {
        let c = pattern_claim_of(
            "NFTSMC",
            &PAPER,
            &[Some(2.4), Some(1.6), Some(1.8)],
            PaperReading::ZeroVelocity,
        );
        assert_eq!(
            c.paper,
            "2.7 / 1.8 / 2.1 s: q0 > q2 > q1 (q1 0.67, q2 0.78 of q0)"
        );
        assert_eq!(
            c.ours,
            "2.400 / 1.600 / 1.800 s: q0 > q2 > q1 (q1 0.67, q2 0.75 of q0)"
        );
        assert_eq!(c.reading, PaperReading::ZeroVelocity);
        assert_eq!(
            c.statement,
            "NFTSMC's convergence times keep the paper's order across coordinates, \
             q0 > q2 > q1 (Case 1, exact model)"
        );
        let c = pattern_claim_of(
            "NFTSMC",
            &PAPER,
            &[Some(2.4), None, Some(1.8)],
            PaperReading::Literal,
        );
        assert_eq!(c.ours, "2.400 / — / 1.800 s");
        // No coordinates at all (a run that is missing): the times alone, no order.
        let c = pattern_claim_of("NFTSMC", &PAPER, &[], PaperReading::Literal);
        assert_eq!(c.ours, " s");
        assert_eq!(c.verdict, Verdict::NotComparable);
        assert_eq!(order_text(&[1.0, 3.0, 2.0]), "q1 > q2 > q0");
        assert_eq!(order_text(&[]), "");
        assert_eq!(ratios(&[1.0, 4.0, 2.0]), "q0 0.25, q2 0.50 of q1");
        assert_eq!(ratios(&[]), "");
    }

    #[test]
    fn the_same_start_is_found() {
        assert_eq!(same_start(&[1.8, 1.4, 1.8], &[0.0, 0.0, 0.0]), vec![(0, 2)]);
        assert!(same_start(&[1.8, -0.6, 0.7], &[0.0, 2.0, 0.0]).is_empty());
        assert_eq!(vector(&[1.8000000000000003, -0.0, 0.7]), "[1.8, 0, 0.7]");
    }
}
