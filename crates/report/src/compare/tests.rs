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
        rests_on: Vec::new(),
        margin: percent_margin(63.29, ours),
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
    let cases: [(f64, Option<f64>, Verdict, &str); 23] = [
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
        // NaN is "did not converge" or missing (`metric::known`): not comparable, never a
        // number; infinite is never confirmed.
        (20.0, Some(f64::NAN), N, "our metric is missing"),
        (-20.0, Some(-f64::NAN), N, "our metric is missing"),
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
    // NaN did not converge: not comparable, and shown as missing, never as a number.
    let c = ordering_claim(t, p, pc, &[Some(f64::NAN), Some(30.0), Some(5.0)]);
    assert_eq!(c.verdict, Verdict::NotComparable);
    assert!(c.ours.starts_with("q0 —"), "{}", c.ours);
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
        let r = compare_table(t, &Outcomes::new(), None);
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
        let r = compare_table(t, &Outcomes::new(), None);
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

/// The margin of a percentage verdict: the ratio against the band's edges ½ and 2, or our
/// magnitude against the tie's 0.5 %, whichever is nearer relative to its edge; near within
/// 10 % of the edge (inclusive), on either side. The energy verdicts that once flipped
/// (0.53 and 0.49 of the paper) are both near the edge.
#[test]
fn percentage_margins_name_the_nearest_edge() {
    let m = |paper: f64, ours: f64| percent_margin(paper, Some(ours)).unwrap();
    let near = |paper: f64, ours: f64| m(paper, ours).near();
    // 38.03 / 77.36 = 0.4916: 0.0084 below ½, near.
    let e = m(77.36, 38.03);
    assert_eq!((e.what, e.edge), ("ratio", 0.5));
    assert!((e.distance() - (0.5 - 38.03 / 77.36)).abs() < 1e-12);
    assert!(e.near());
    assert_eq!(
        e.words(),
        "ratio 0.492: 0.008 from the edge 0.5 (near the edge)"
    );
    assert!(near(77.36, 41.0) && near(20.0, 10.9) && !near(20.0, 11.1));
    assert!(near(20.0, 9.1) && !near(20.0, 8.9));
    // Around 2: 10 % of 2 is 0.2.
    assert_eq!(m(20.0, 38.0).edge, 2.0);
    assert!(near(20.0, 36.1) && !near(20.0, 35.9) && near(20.0, 43.9) && !near(20.0, 44.1));
    assert!(!near(20.0, 20.0));
    // Our 0.52 % against a paper's 20 %: the tie's edge (4 % away) is nearer than the band's.
    let t = m(20.0, 0.52);
    assert_eq!((t.what, t.edge), ("|ours| (%)", TIE_PERCENT));
    assert!(t.near());
    let t = m(20.0, -0.3);
    assert_eq!((t.what, t.value, t.edge), ("|ours| (%)", 0.3, TIE_PERCENT));
    assert!(!t.near());
    // A paper figure under the tie has no tie edge; missing and NaN have no margin.
    assert_eq!(m(0.4, 0.3).what, "ratio");
    assert_eq!(percent_margin(20.0, None), None);
    assert_eq!(percent_margin(20.0, Some(f64::NAN)), None);
    // The nearer of two margins, and `margin_in` over several edges.
    let a = margin_in(0.6, &[0.5, 2.0], "ratio");
    assert_eq!(a.unwrap().edge, 0.5);
    let b = margin_in(0.51, &[0.5], "x");
    assert_eq!(Margin::nearer(a, b), b);
    assert_eq!(Margin::nearer(None, b), b);
    assert_eq!(Margin::nearer(a, None), a);
    assert_eq!(margin_in(f64::NAN, &[0.5], "x"), None);
}

/// An ordering claim's margin is the coordinate nearest the tie; a mean-error claim takes the
/// nearer of its two margins and rests on both metrics.
#[test]
fn ordering_and_mean_error_margins() {
    let (t, p) = table4();
    let c = ordering_claim(
        t,
        p,
        [18.64, 25.0, 18.59],
        &[Some(10.0), Some(0.54), Some(-3.0)],
    );
    let m = c.margin.unwrap();
    assert_eq!((m.value, m.edge), (0.54, TIE_PERCENT));
    assert!(m.near());
    assert_eq!(
        c.rests_on,
        [
            ("case3", "NFTSMC-WNN".to_string(), Metric::ConvergenceTime),
            ("case3", "NFTSMC".to_string(), Metric::ConvergenceTime)
        ]
    );
    let c = mean_error_claim(claim(Some(60.0)), claim(Some(33.0)));
    assert_eq!(c.margin, percent_margin(63.29, Some(33.0)));
}
