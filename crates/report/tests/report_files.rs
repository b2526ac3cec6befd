//! The report at a reduced duration writes every promised file, and its HTML holds every table
//! and figure; bad options are bad input and write nothing. (The `spacearm reproduce` command
//! around it is tested in the command's own tests.)

mod common;

use std::path::Path;

use common::{content, csv_rows, read, reproduce_into, short};
use spacearm_report::Options;
use spacearm_sim::InputError;

const TABLES: [u8; 6] = [2, 3, 4, 6, 7, 8];
const FIGURES: std::ops::RangeInclusive<u8> = 3..=16;
const CASES: [&str; 8] = [
    "case1",
    "case1-hosmc",
    "case1-params",
    "case2",
    "case3",
    "case4",
    "case1-zero-velocity",
    "case2-zero-velocity",
];

/// The sensitivity factors and their number of levels.
const FACTORS: [(&str, usize); 5] = [
    ("dt", 3),
    ("eps", 3),
    ("boundary", 3),
    ("kappa", 3),
    ("rho_min", 2),
];

/// Claims under both readings; Table 7 with its mean |e| column; the readings section; every
/// table naming its convention.
fn check_fidelity(dir: &Path, html: &str) {
    let claims = csv_rows(&read(&dir.join("tables/claims.csv")));
    let header = &claims[0];
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (source, reading, verdict) = (col("Source"), col("Reading"), col("Verdict"));
    for r in ["literal", "zero_velocity"] {
        let pattern: Vec<&Vec<String>> = claims
            .iter()
            .filter(|c| c[source] == "Table 2 (order across coordinates)" && c[reading] == r)
            .collect();
        assert_eq!(pattern.len(), 1, "one Table 2 order claim under {r}");
        assert!(
            ["confirmed", "contradicted", "not comparable"].contains(&pattern[0][verdict].as_str())
        );
        assert!(
            claims
                .iter()
                .any(|c| c[source].starts_with("§5.2 text") && c[reading] == r),
            "the Case 2 claim under {r}"
        );
    }
    for c in &claims[1..] {
        assert!(VERDICTS.contains(&c[verdict].as_str()), "{c:?}");
    }
    check_counts(dir, html);
    // Every rebuilt table shows our spreads and the ill-conditioned metrics; the
    // conditioning table lists the ensembled runs.
    for t in TABLES {
        let rows = csv_rows(&read(&dir.join(format!("tables/table{t}.csv"))));
        assert!(
            rows[0].iter().any(|h| h.ends_with(" spread")),
            "{:?}",
            rows[0]
        );
        assert_eq!(rows[0].last().map(String::as_str), Some("Ill-conditioned"));
    }
    let cond = csv_rows(&read(&dir.join("tables/conditioning.csv")));
    assert!(cond.iter().any(|r| r[1] == "HOSMC"), "{cond:?}");
    assert!(html.contains("id=\"conditioning\""));
    let t7 = csv_rows(&read(&dir.join("tables/table7.csv")));
    let abs = t7[0]
        .iter()
        .position(|h| h == "Mean |e| (rad) ours")
        .unwrap_or_else(|| panic!("Table 7 has a mean |e| column: {:?}", t7[0]));
    assert_eq!(t7.len(), 10, "nine rows of Table 7");
    for row in &t7[1..] {
        assert!(row[abs].parse::<f64>().is_ok_and(|v| v >= 0.0), "{row:?}");
    }
    let imp7 = read(&dir.join("tables/table7-improvements.csv"));
    assert!(imp7.contains("mean |e|: NFTSMC-WNN over NFTSMC"), "{imp7}");
    for id in [
        "id=\"readings\"",
        "id=\"table2-zero-velocity\"",
        "id=\"table2-zero-velocity-improvements\"",
    ] {
        assert!(html.contains(id), "HTML has {id}");
    }
    assert!(html.contains("improvements, the paper's way (mean of the per-joint percentages)"));
    assert!(html.contains("improvements, the paper's way (improvement of the sums over joints)"));
    assert!(html.contains("docs/SPEC.md §2.3"));
    assert!(
        html.contains("cases/case1-zero-velocity/summary.csv"),
        "links the zero-velocity case"
    );
    let scenario = read(&dir.join("cases/case1-zero-velocity/scenario.toml"));
    assert!(scenario.contains("zero_velocity"), "{scenario}");
}

/// Every numeric cell holds a finite number and every figure draws data; the same page with a
/// NaN cell, or with a figure emptied, fails that check.
fn check_content(html: &str) {
    let problems = content::problems_of_short_report(html);
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    let nan = content::problems_of_short_report(&content::with_cell(html, "table7", "NaN"));
    assert_eq!(nan.len(), 1, "{nan:?}");
    assert!(nan[0].starts_with("table table7, row 1, column `Mean error (rad) paper`"));
    for figure in ["fig10", "robustness-box-rmse", "robustness-cdf-rmse"] {
        let empty = content::problems_of_short_report(&content::with_empty_figure(html, figure));
        assert_eq!(empty, [format!("figure {figure}: draws no data")]);
    }
}

fn check_common(dir: &Path) -> String {
    let html = read(&dir.join("index.html"));
    let md = read(&dir.join("report.md"));
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert!(
        !html.contains("src=\"http") && !html.contains("href=\"http"),
        "no network resources"
    );
    assert!(!html.contains("<script src"), "scripts are inline");
    for t in TABLES {
        assert!(
            html.contains(&format!("id=\"table{t}\"")),
            "HTML has Table {t}"
        );
        assert!(html.contains(&format!("id=\"table{t}-improvements\"")));
        assert!(
            md.contains(&format!("### Table {t}.")),
            "Markdown has Table {t}"
        );
        for file in [
            format!("table{t}.csv"),
            format!("table{t}-improvements.csv"),
        ] {
            let p = dir.join("tables").join(&file);
            let text = read(&p);
            assert!(text.lines().count() >= 2, "{file} has rows");
        }
    }
    for f in FIGURES {
        assert!(
            html.contains(&format!("id=\"fig{f}\"")),
            "HTML has Fig. {f}"
        );
        assert!(
            md.contains(&format!("**Fig. {f} (paper")),
            "Markdown has Fig. {f}"
        );
        let svg = std::fs::read_dir(dir.join("figures"))
            .unwrap()
            .filter_map(Result::ok)
            .any(|e| {
                e.file_name()
                    .to_string_lossy()
                    .starts_with(&format!("fig{f:02}-"))
            });
        assert!(svg, "figures/ has Fig. {f}");
    }
    assert!(
        html.contains("spacearm run case3 --out out/case3"),
        "captions carry run commands"
    );
    for section in [
        "id=\"summary\"",
        "id=\"differences\"",
        "id=\"sensitivity\"",
        "id=\"cases\"",
    ] {
        assert!(html.contains(section), "HTML has {section}");
    }
    assert!(html.contains("Where this differs from the paper"));
    assert!(html.contains("[choice]"));
    let claims = read(&dir.join("tables/claims.csv"));
    assert!(claims.lines().count() > 10, "claims table:\n{claims}");
    assert!(claims.contains("confirmed") || claims.contains("contradicted"));
    check_fidelity(dir, &html);
    check_content(&html);
    assert!(
        html.contains("href=\"cases/case3/plots/replay.html\""),
        "HTML links the replay of Case 3"
    );
    for case in CASES {
        let c = dir.join("cases").join(case);
        assert_eq!(
            c.join("plots/replay.html").is_file(),
            case == "case3",
            "{case}: only Case 3 has a replay page"
        );
        assert!(c.join("summary.csv").is_file(), "{case} result folder");
        assert!(c.join("scenario.toml").is_file());
        assert!(c.join("plots/error.svg").is_file());
        assert!(
            html.contains(&format!("cases/{case}/summary.csv")),
            "HTML links {case}"
        );
    }
    html
}

/// Is `e` bad input (an [`InputError`] in its chain), with a message that contains `text`?
fn bad_input(e: &anyhow::Error, text: &str) -> bool {
    e.chain().any(|c| c.is::<InputError>()) && format!("{e:#}").contains(text)
}

#[test]
fn reproduce_writes_every_promised_file() {
    let root = tempfile::tempdir().unwrap();
    let dir = root.path().join("report");
    let options = Options {
        no_sensitivity: true,
        tuning_budget: Some(3),
        ..short(0.5)
    };
    let (report, log) = reproduce_into(&dir, &options).unwrap();
    assert!(
        log.contains("claims under the default reading: ") && log.contains(" fragile, "),
        "{log}"
    );
    assert!(report.stopped.is_empty(), "{:?}", report.stopped);
    let html = check_common(&dir);
    assert!(html.contains("Skipped (<code>--no-sensitivity</code>)"));
    // The cases record one row per 200 control samples (20 ms), the last sample included.
    let t = time_column(&dir.join("cases/case3/NFTSMC/timeseries.csv"));
    assert_eq!(t.len(), 26, "0 to 0.5 s every 20 ms: {t:?}");
    assert!(
        (t[1] - 0.02).abs() < 1e-12 && (t[25] - 0.5).abs() < 1e-12,
        "{t:?}"
    );
    assert!(html.contains("one in every 200 control samples, a row per 20 ms"));
    // ... and say so in their scenario.toml; the figures keep the presets' 1 ms.
    let toml = read(&dir.join("cases/case3/scenario.toml"));
    assert!(toml.contains("[record]\nevery = 200"), "{toml}");
    assert!(!dir.join("sensitivity").exists());
    // The robustness study: its section, findings, figures, table and sweep folder.
    assert!(html.contains("id=\"robustness\""));
    assert!(
        html.contains("degrades most in the tail"),
        "a computed finding"
    );
    for stem in ["box-rmse", "cdf-rmse", "cdf-convergence_time", "box-energy"] {
        assert!(
            html.contains(&format!("id=\"robustness-{stem}\"")),
            "{stem}"
        );
        let svg = read(&dir.join(format!("figures/robustness-{stem}.svg")));
        assert!(
            svg.contains("24 runs; "),
            "{stem}: the caption counts the runs"
        );
        assert!(read(&dir.join(format!("robustness/figures/{stem}.svg"))) == svg);
    }
    let runs = read(&dir.join("robustness/runs.csv"));
    assert_eq!(runs.lines().count(), 25, "24 runs and a header");
    let table = read(&dir.join("tables/robustness.csv"));
    assert_eq!(table.lines().count(), 5, "four controllers:\n{table}");
    assert!(table.starts_with("controller,failed runs,convergence lost,median RMSE"));
    // The tuning study: its section, finding, figure, table and the tune's own folder.
    assert!(html.contains("id=\"tuning\"") && html.contains("id=\"tuning-convergence\""));
    assert!(
        report
            .findings
            .iter()
            .any(|f| f.starts_with("Tuning: NFTSMC-WNN's gains tuned by CMA-ES in 3 evaluations")),
        "{:?}",
        report.findings
    );
    let evaluations = csv_rows(&read(&dir.join("tuning/evaluations.csv")));
    assert_eq!(evaluations.len(), 4, "3 evaluations and a header");
    assert_eq!(evaluations[1][0], "0", "evaluation 0 is the paper's gains");
    let validation = csv_rows(&read(&dir.join("tuning/validation.csv")));
    assert_eq!(
        validation.len(),
        34,
        "a header, 32 held-out draws and the mean"
    );
    assert_eq!(validation[33][0], "mean");
    for file in [
        "best.toml",
        "summary.md",
        "evaluations.parquet",
        "figures/convergence.svg",
    ] {
        assert!(dir.join("tuning").join(file).is_file(), "{file}");
    }
    let table = csv_rows(&read(&dir.join("tables/tuning.csv")));
    assert_eq!(table[0], ["key", "paper", "tuned"]);
    assert_eq!(
        table.len(),
        1 + 5 + 2,
        "five keys and the two objectives: {table:?}"
    );
    // The validation row of the table is the validation file's last line.
    assert_eq!(table[7][1..], validation[33][1..]);
    // The caption command for a reduced run names the duration and window.
    assert!(html.contains("--set sim.duration=0.5 --set metrics.window=[0.125,0.5]"));
    // A second run replaces the report atomically; quiet, it logs nothing.
    let quiet = Options {
        quiet: true,
        no_robustness: true,
        no_tuning: true,
        ..options.clone()
    };
    let (_, log) = reproduce_into(
        &dir,
        &Options {
            duration: Some(0.3),
            ..quiet
        },
    )
    .unwrap();
    assert!(log.is_empty(), "quiet logs nothing: {log}");
    let again = read(&dir.join("index.html"));
    assert!(again.contains("--set sim.duration=0.3 "), "the new report");
    assert!(
        !dir.join("robustness").exists() && !dir.join("tuning").exists(),
        "nothing left of the old one"
    );
    assert!(again.contains("Skipped (<code>--no-tuning</code>)"));
}

#[test]
fn reproduce_with_a_tiny_sensitivity_grid() {
    let root = tempfile::tempdir().unwrap();
    let dir = root.path().join("report");
    let options = Options {
        jobs: Some(2),
        no_tuning: true,
        ..short(0.4)
    };
    reproduce_into(&dir, &options).unwrap();
    let html = check_common(&dir);
    let empty =
        content::problems_of_short_report(&content::with_empty_figure(&html, "sensitivity-eps"));
    assert_eq!(empty, ["figure sensitivity-eps: draws no data"]);
    for (factor, levels) in FACTORS {
        assert!(
            html.contains(&format!("id=\"sensitivity-{factor}\"")),
            "{factor} chart"
        );
        assert!(
            dir.join(format!("figures/sensitivity-{factor}.svg"))
                .is_file()
        );
        let runs = read(&dir.join(format!("sensitivity/{factor}/runs.csv")));
        assert_eq!(
            runs.lines().count(),
            levels + 1,
            "{levels} levels of {factor}:\n{runs}"
        );
    }
    let table = read(&dir.join("tables/sensitivity.csv"));
    let rows: usize = FACTORS.iter().map(|f| f.1).sum();
    assert_eq!(table.lines().count(), rows + 1, "{table}");
    assert!(
        html.contains("max(rho_hat_i, rho_min)"),
        "says what rho_min is"
    );
}

/// The `t` column of a time series CSV.
fn time_column(path: &Path) -> Vec<f64> {
    csv_rows(&read(path))
        .iter()
        .skip(1)
        .map(|r| r[0].parse().unwrap())
        .collect()
}

#[test]
fn full_rate_series_on_request() {
    let root = tempfile::tempdir().unwrap();
    let dir = root.path().join("report");
    let options = Options {
        no_sensitivity: true,
        no_robustness: true,
        no_tuning: true,
        quiet: true,
        record_every: Some(10),
        ..short(0.1)
    };
    reproduce_into(&dir, &options).unwrap();
    let t = time_column(&dir.join("cases/case1/NFTSMC/timeseries.csv"));
    assert_eq!(t.len(), 101, "0 to 0.1 s every 1 ms");
    for (every, message) in [
        (0, "--record-every 0"),
        (
            15,
            "--record-every 15: expected a whole multiple of case1's record.every = 10",
        ),
    ] {
        let out = root.path().join(format!("every-{every}"));
        let options = Options {
            record_every: Some(every),
            ..Options::default()
        };
        let e = reproduce_into(&out, &options).unwrap_err();
        assert!(bad_input(&e, message), "{e:#}");
        assert!(!out.exists());
    }
}

#[test]
fn a_duration_that_is_not_a_positive_number_is_bad_input() {
    let root = tempfile::tempdir().unwrap();
    let dir = root.path().join("r");
    for bad in [-1.0, 0.0, f64::NAN, f64::INFINITY] {
        let e = reproduce_into(&dir, &short(bad)).unwrap_err();
        assert!(
            bad_input(&e, "expected a positive number of seconds"),
            "--duration {bad}: {e:#}"
        );
        assert!(!dir.exists());
    }
}

/// The verdicts, in this order, that [`HEADLINE_LITERAL`] and [`HEADLINE_ZERO_VELOCITY`] count.
const VERDICTS: [&str; 5] = [
    "confirmed",
    "contradicted",
    "fragile",
    "fragile (ill-conditioned)",
    "not comparable",
];

/// The summary's counts are the same in `tables/counts.csv`, in the HTML's cards and in the
/// Markdown's bold line, and they are the claims table's, verdict by verdict and near the edge.
fn check_counts(dir: &Path, html: &str) {
    let claims = csv_rows(&read(&dir.join("tables/claims.csv")));
    let col = |name: &str| claims[0].iter().position(|h| h == name).unwrap();
    let (reading, verdict, margin) = (col("Reading"), col("Verdict"), col("Margin"));
    let literal: Vec<&Vec<String>> = claims[1..]
        .iter()
        .filter(|c| c[reading] == "literal")
        .collect();
    let mut expected: Vec<(String, usize)> = VERDICTS
        .iter()
        .map(|v| {
            (
                v.to_string(),
                literal.iter().filter(|c| c[verdict] == *v).count(),
            )
        })
        .collect();
    let near = literal
        .iter()
        .filter(|c| c[margin].contains("(near the edge)"))
        .count();
    expected.push(("near the edge".into(), near));
    let csv = csv_rows(&read(&dir.join("tables/counts.csv")));
    let row = csv
        .iter()
        .find(|r| r[0] == "literal")
        .expect("a literal row");
    let from_csv: Vec<(String, usize)> = csv[0][1..csv[0].len() - 1]
        .iter()
        .zip(&row[1..])
        .map(|(h, n)| (h.clone(), n.parse().unwrap()))
        .collect();
    assert_eq!(from_csv, expected, "counts.csv against claims.csv");
    assert_eq!(row.last().unwrap().parse::<usize>().unwrap(), literal.len());
    let from_html: Vec<(String, usize)> = html
        .split("<div class=\"card ")
        .skip(1)
        .map(|card| {
            let n = card
                .split("<b>")
                .nth(1)
                .unwrap()
                .split("</b>")
                .next()
                .unwrap();
            let words = card
                .split("</b>")
                .nth(1)
                .unwrap()
                .split("</div>")
                .next()
                .unwrap();
            (words.to_string(), n.parse().unwrap())
        })
        .collect();
    assert_eq!(from_html, expected, "the HTML's cards");
    let md = read(&dir.join("report.md"));
    let line = md
        .lines()
        .find(|l| l.starts_with("**") && l.contains(" confirmed, "))
        .expect("the Markdown's counts");
    let mut text = String::new();
    for (words, n) in &expected[..VERDICTS.len()] {
        text.push_str(&format!(
            "{}{n} {words}",
            if text.is_empty() { "**" } else { ", " }
        ));
    }
    text.push_str(&format!(" ({near} near the edge).**"));
    assert!(
        line.starts_with(&text),
        "{line:?} should start with {text:?}"
    );
}

/// The report's headline at the paper's settings (20 s, `dt = 1e-4 s`), the one place its counts
/// are pinned: under the default, literal reading of the reference, 6 of the 24 claims
/// confirmed, 10 contradicted, 8 fragile (ill-conditioned), none not comparable (README's
/// Status). A change to any
/// case's result that moves a verdict fails here, as it should: update these counts and the
/// README's numbers with it.
const HEADLINE_LITERAL: [usize; 5] = [6, 10, 0, 8, 0];
/// The same under the zero-velocity reading of the reference: 2 confirmed and 2 contradicted.
const HEADLINE_ZERO_VELOCITY: [usize; 5] = [2, 2, 0, 0, 0];

/// The headline of [`HEADLINE_LITERAL`] and [`HEADLINE_ZERO_VELOCITY`], in the log and in the
/// claims table. The sensitivity grid and the robustness study hold no claims.
#[test]
fn the_headline_verdicts_at_the_papers_settings() {
    let root = tempfile::tempdir().unwrap();
    let dir = root.path().join("report");
    let options = Options {
        no_sensitivity: true,
        no_robustness: true,
        no_tuning: true,
        ..Options::default()
    };
    let (_, log) = reproduce_into(&dir, &options).unwrap();
    let [confirmed, contradicted, fragile, ill, not_comparable] = HEADLINE_LITERAL;
    let headline = format!(
        "claims under the default reading: {confirmed} confirmed, {contradicted} contradicted, \
         {fragile} fragile, {ill} fragile (ill-conditioned), {not_comparable} not comparable ("
    );
    assert!(
        log.contains(&headline),
        "{headline:?} not in the log:\n{log}"
    );
    // The table agrees with the headline, claim by claim.
    let claims = csv_rows(&read(&dir.join("tables/claims.csv")));
    let header = &claims[0];
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (reading, verdict) = (col("Reading"), col("Verdict"));
    let count = |r: &str, v: &str| {
        claims[1..]
            .iter()
            .filter(|c| c[reading] == r && c[verdict] == v)
            .count()
    };
    assert_eq!(VERDICTS.map(|v| count("literal", v)), HEADLINE_LITERAL);
    assert_eq!(
        VERDICTS.map(|v| count("zero_velocity", v)),
        HEADLINE_ZERO_VELOCITY
    );
    let claims_counted: usize = HEADLINE_LITERAL.iter().chain(&HEADLINE_ZERO_VELOCITY).sum();
    assert_eq!(
        claims.len() - 1,
        claims_counted,
        "every claim has one of the five verdicts"
    );
    assert_eq!(
        (
            HEADLINE_LITERAL.iter().sum::<usize>(),
            HEADLINE_ZERO_VELOCITY.iter().sum()
        ),
        (24, 4),
        "the claims of each reading"
    );
}
