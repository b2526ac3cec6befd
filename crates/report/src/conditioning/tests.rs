use super::*;

/// The spread is max − min over the nominal and the members; NaN and `None` are missing,
/// and any missing value makes a defined metric ill-conditioned.
#[test]
fn a_spread_is_max_minus_min_and_missing_values_count() {
    let s = Spread::of(Some(2.0), [Some(2.5), Some(1.0), None, Some(f64::NAN)]).unwrap();
    assert_eq!((s.min, s.max, s.width()), (1.0, 2.5, 1.5));
    assert_eq!((s.defined, s.missing), (3, 2));
    assert!(s.ill_conditioned());
    assert_eq!(Spread::of(None, [None, Some(f64::NAN)]), None);
    let s = Spread::of(Some(f64::NAN), [Some(1.0)]).unwrap();
    assert_eq!((s.nominal, s.missing, s.relative()), (None, 1, 0.0));
}

/// The rule: wider than 1e-4 of the nominal magnitude is ill-conditioned, under it is
/// not; a zero nominal with any width is; no width never is.
#[test]
fn ill_conditioned_above_the_fraction() {
    let s = |nominal: f64, other: f64| Spread::of(Some(nominal), [Some(other)]).unwrap();
    assert!(!s(1.0, 1.0 + 0.5e-4).ill_conditioned());
    assert!(s(1.0, 1.0 + 2e-4).ill_conditioned());
    assert!(s(-4e-4, -4e-4 + 1e-7).ill_conditioned());
    assert!(!s(-4e-4, -4e-4 + 1e-8).ill_conditioned());
    assert!(!s(0.0, 0.0).ill_conditioned());
    assert!(s(0.0, 1e-300).ill_conditioned());
    assert_eq!(s(2.0, 1.0).relative(), 0.5);
}

/// `q(0)` moves by k ulp in the scenario's and every controller's own initial state, lists
/// element by element; `dt` and `Tc` scale together; a missing key is named.
#[test]
fn perturbations_change_what_they_say() {
    let mut tree: Table = toml::from_str(
        "[initial]\nq = 2.0\n[sim]\ndt = 1e-4\ncontrol_period = 2e-4\n\
         [[controllers]]\nlabel = \"a\"\n[controllers.initial]\nq = [1.5, 0]\n\
         [[controllers]]\nlabel = \"b\"\n",
    )
    .unwrap();
    let orig = tree.clone();
    Perturbation::InitialUlp(3).apply(&mut tree).unwrap();
    let q = tree["initial"]["q"].as_float().unwrap();
    assert_eq!(q.to_bits() - 2.0f64.to_bits(), 3);
    let own = tree["controllers"][0]["initial"]["q"].as_array().unwrap();
    assert_eq!(own[0].as_float().unwrap().to_bits() - 1.5f64.to_bits(), 3);
    assert_eq!(own[1].as_float().unwrap(), 3.0 * f64::from_bits(1));
    assert_eq!(tree["sim"], orig["sim"]);
    let mut tree = orig.clone();
    Perturbation::Step(2).apply(&mut tree).unwrap();
    let dt = tree["sim"]["dt"].as_float().unwrap();
    let tc = tree["sim"]["control_period"].as_float().unwrap();
    assert!(((dt / 1e-4 - 1.0) / 2e-12 - 1.0).abs() < 1e-3, "{dt}");
    assert_eq!(tc / dt, 2e-4 / 1e-4);
    assert_eq!(tree["initial"], orig["initial"]);
    let mut bare: Table = toml::from_str("[sim]\ndt = 1e-4\n").unwrap();
    assert_eq!(
        Perturbation::InitialUlp(1).apply(&mut bare),
        Err("initial.q: missing".into())
    );
    assert_eq!(
        Perturbation::Step(1).apply(&mut bare),
        Err("sim.control_period: missing".into())
    );
    assert_eq!(Perturbation::all().len(), 16);
    for x in [-2.5, -f64::from_bits(1), -0.0, 0.0, 1e-300, 2.0] {
        let up = next_up(x);
        let mid = (x + up) / 2.0;
        assert!(
            up > x && (mid == x || mid == up),
            "{x}: nothing between x and its next"
        );
    }
}

/// The ensembled controllers are those that Tables 3, 7 and 8 name.
#[test]
fn the_ensemble_runs_what_the_tables_read() {
    let labels = |name: &str| {
        let def = crate::case_def(name).unwrap();
        let s = spacearm_sim::source::load(def.preset, &def.overrides()).unwrap();
        ensembled_labels(def, &s)
    };
    assert_eq!(labels("case1-hosmc"), ["NFTSMC", "HOSMC"]);
    assert_eq!(labels("case3"), ["NFTSMC", "NFTSMC-WNN"]);
    assert_eq!(labels("case4"), ["NFTSMC-RBF"]);
    for name in [
        "case1",
        "case1-params",
        "case2",
        "case1-zero-velocity",
        "case2-zero-velocity",
    ] {
        assert!(labels(name).is_empty(), "{name}");
    }
}

/// `judge` by hand: a claim on a well-conditioned metric whose members agree stands; one
/// whose member flips, or that reads an ill-conditioned metric, becomes fragile
/// (ill-conditioned) with the reason; members are ignored for a claim whose metrics were not
/// ensembled; "not comparable" stays.
#[test]
fn judge_marks_ill_conditioned_and_flipping_claims() {
    let reading = PaperReading::default();
    let claim = |label: &str, metric: Metric, verdict: Verdict| Claim {
        source: "s".into(),
        statement: label.into(),
        paper: String::new(),
        ours: String::new(),
        verdict,
        reason: "why".into(),
        reading,
        rests_on: vec![("case3", label.to_string(), metric)],
        margin: None,
    };
    let mut cond = Conditioning::default();
    let put = |cond: &mut Conditioning, label: &str, metric: Metric, a: f64, b: f64| {
        let s = Spread::of(Some(a), [Some(b)]).unwrap();
        cond.spreads
            .insert(("case3", label.to_string(), 0, metric), s);
    };
    put(&mut cond, "good", Metric::Rmse, 1.0, 1.0 + 1e-9);
    put(&mut cond, "bad", Metric::Rmse, 1.0, 1.01);
    use Verdict::{Confirmed as C, Contradicted as X, NotComparable as N};
    let mut claims = vec![
        claim("good", Metric::Rmse, C),
        claim("good", Metric::Rmse, C),
        claim("bad", Metric::Rmse, X),
        claim("unensembled", Metric::Rmse, C),
        claim("bad", Metric::Rmse, N),
    ];
    let member = vec![
        claim("good", Metric::Rmse, C),
        claim("good", Metric::Rmse, X),
        claim("bad", Metric::Rmse, X),
        claim("unensembled", Metric::Rmse, N),
        claim("bad", Metric::Rmse, N),
    ];
    judge(&mut claims, &[member], &cond);
    let v: Vec<Verdict> = claims.iter().map(|c| c.verdict).collect();
    let ill = Verdict::IllConditioned;
    assert_eq!(v, [C, ill, ill, C, N]);
    assert_eq!(
        claims[1].reason,
        "confirmed (why); ill-conditioned: the verdict changes inside the ensemble: \
         confirmed in 1, contradicted in 1 of 2 runs"
    );
    assert_eq!(
        claims[2].reason,
        "contradicted (why); ill-conditioned: it rests on ill-conditioned metrics (spread \
         over 1e-4 of the value): bad q0 RMSE: spread 1.0e-2 rad over 2 runs (1.0e-2 of its \
         value)"
    );
}
