//! The report's content check (`common::content`) on small pages written by hand: it passes a
//! good page and names each kind of breakage (a NaN or infinite cell, an empty numeric cell,
//! text in a numeric column, a figure that draws nothing or has a non-finite coordinate). The
//! check runs on real reports in `report_files.rs` and, after a browser has loaded the page, in
//! `report_browser.rs`.

mod common;

use common::content::{is_number_cell, numeric_column, problems, with_cell, with_empty_figure};

/// Axes and a legend sample (two-point black and coloured polylines) and one data series.
const LINE_PLOT: &str = r##"<svg viewBox="0 0 100 100"><rect x="0" y="0" width="100" height="100" fill="#FFFFFF" stroke="none"/><polyline fill="none" stroke="#000000" points="10,90 10,10 "/><polyline fill="none" stroke="#0072B2" points="60,5 80,5 "/><polyline fill="none" stroke="#0072B2" points="10,80 20,60 30,50 "/></svg>"##;

/// A box plot: a grey frame, and one box drawn in a colour.
const BOX_PLOT: &str = r##"<svg><rect x="0" y="0" width="10" height="10" stroke="#BEBEBE" fill="none"/><rect x="2" y="2" width="3" height="5" stroke="#D55E00" fill="none"/></svg>"##;

fn page(cells: &[&str], svg: &str) -> String {
    let row: String = cells
        .iter()
        .enumerate()
        .map(|(i, c)| {
            if i < 2 {
                format!("<td>{c}</td>")
            } else {
                format!("<td class=\"num\">{c}</td>")
            }
        })
        .collect();
    format!(
        "<html><body><div class=\"table\" id=\"table4\"><table class=\"t-table4\"><thead><tr>\
         <th>Joint</th><th>Controller</th><th>Convergence time (s) paper</th>\
         <th>Convergence time (s) ours</th><th>Note</th></tr></thead><tbody><tr>{row}</tr></tbody>\
         </table></div><figure class=\"fig\" id=\"fig9\">{svg}<figcaption>x</figcaption></figure>\
         </body></html>"
    )
}

fn good() -> String {
    page(&["q0", "NFTSMC", "1.920", "—", "converged"], LINE_PLOT)
}

#[test]
fn a_good_page_has_no_problems() {
    assert_eq!(problems(&good()), Vec::<String>::new());
    assert!(problems(&page(&["q0", "NFTSMC", "1.920", "2.1", "x"], BOX_PLOT)).is_empty());
    let circles = r##"<svg><circle cx="3" cy="4" r="2" fill="#d55e00"/></svg>"##;
    assert!(problems(&page(&["q0", "NFTSMC", "1.920", "2.1", "x"], circles)).is_empty());
}

#[test]
fn non_finite_empty_and_textual_cells_are_named() {
    let cases = [
        (
            "NaN",
            "table table4, row 1, column `Convergence time (s) ours`: `NaN` holds NaN",
        ),
        ("inf", "column `Convergence time (s) ours`: `inf` holds inf"),
        ("-inf %", "`-inf %` holds inf"),
        ("1.2 / NaN / 3", "`1.2 / NaN / 3` holds NaN"),
        ("", "column `Convergence time (s) ours`: empty"),
        ("  ", "empty"),
        (
            "fast",
            "column `Convergence time (s) ours`: `fast` is not a number",
        ),
        ("1.2.3", "`1.2.3` is not a number"),
    ];
    for (value, expected) in cases {
        let p = problems(&page(&["q0", "NFTSMC", "1.920", value, "x"], LINE_PLOT));
        assert_eq!(p.len(), 1, "`{value}`: {p:?}");
        assert!(p[0].ends_with(expected), "`{value}`: `{}`", p[0]);
    }
    // A non-finite word is caught in a text column too; prose without one is not a problem.
    let p = problems(&page(
        &["q0", "NFTSMC", "1.920", "2.0", "ratio NaN"],
        LINE_PLOT,
    ));
    assert_eq!(
        p,
        ["table table4, row 1, column `Note`: `ratio NaN` holds NaN"]
    );
    assert!(
        problems(&page(
            &["q0", "NFTSMC", "1.920", "2.0", "information"],
            LINE_PLOT
        ))
        .is_empty()
    );
}

#[test]
fn what_counts_as_a_number() {
    for ok in [
        "1.920",
        "-3.6183e-6",
        "63.29 %",
        "-0.46 %",
        "1.3×",
        "2.7 / 1.8 / 2.1",
        "— / — / —",
        "[1.8, -0.6, 0.7]",
        "2.400 / 1.600 s",
        "—",
        "0",
    ] {
        assert!(is_number_cell(ok), "`{ok}`");
    }
    for bad in [
        "", "%", "NaN", "inf", "infinity", "-inf", "q0 > q1", "ok", "1,2x",
    ] {
        assert!(!is_number_cell(bad), "`{bad}`");
    }
    for heading in [
        "Convergence time (s) ours",
        "paper overall (printed)",
        "paper q0",
        "ours overall",
        "t_c improvement",
        "failed runs",
        "growth",
    ] {
        assert!(numeric_column(heading), "{heading}");
    }
    for heading in [
        "Claim",
        "Paper",
        "Ours",
        "Reason",
        "Controller",
        "status",
        "level",
        "Order",
    ] {
        assert!(!numeric_column(heading), "{heading}");
    }
}

#[test]
fn a_figure_that_draws_nothing_is_named() {
    // Axes and legend only: every polyline has two points.
    let axes = r##"<svg><polyline stroke="#000000" points="10,90 10,10 "/><polyline stroke="#0072B2" points="60,5 80,5"/><rect x="0" y="0" width="9" height="9" fill="#FFFFFF" stroke="#BEBEBE"/></svg>"##;
    assert_eq!(
        problems(&page(&["q0", "NFTSMC", "1.920", "2.0", "x"], axes)),
        ["figure fig9: draws no data"]
    );
    assert_eq!(
        problems(&page(&["q0", "NFTSMC", "1.920", "2.0", "x"], "")),
        ["figure fig9: no SVG or image"]
    );
    let nan = r##"<svg><polyline stroke="#0072B2" points="10,80 20,NaN 30,50"/></svg>"##;
    assert_eq!(
        problems(&page(&["q0", "NFTSMC", "1.920", "2.0", "x"], nan)),
        [
            "figure fig9: a <polyline> has the coordinate NaN",
            "figure fig9: draws no data"
        ]
    );
    let inf = r##"<svg><circle cx="inf" cy="4" r="2"/><polyline points="1,1 2,2 3,3"/></svg>"##;
    assert_eq!(
        problems(&page(&["q0", "NFTSMC", "1.920", "2.0", "x"], inf)),
        ["figure fig9: a <circle> has the coordinate inf"]
    );
    // A page without figures is a problem in itself.
    assert_eq!(
        problems("<html><body><table></table></body></html>"),
        ["the page has no figure"]
    );
}

/// The doctoring helpers break exactly what they say, and the check sees it.
#[test]
fn doctored_pages_fail_the_check() {
    let broken = with_cell(&good(), "table4", "NaN");
    assert_eq!(
        problems(&broken),
        ["table table4, row 1, column `Convergence time (s) paper`: `NaN` holds NaN"]
    );
    for svg in [LINE_PLOT, BOX_PLOT] {
        let page = page(&["q0", "NFTSMC", "1.920", "2.1", "x"], svg);
        assert!(problems(&page).is_empty());
        let empty = with_empty_figure(&page, "fig9");
        assert_eq!(problems(&empty), ["figure fig9: draws no data"], "{empty}");
        // Only the data went: the frame and axes are still there.
        assert!(
            empty.contains("<svg") && empty.contains("stroke=\"#"),
            "{empty}"
        );
    }
}

/// A short report may leave the convergence-time CDF empty, only when its caption says every
/// value is missing.
#[test]
fn a_short_report_may_leave_only_the_convergence_cdf_empty() {
    use common::content::{SHORT_RUN_EMPTY, problems_of_short_report};
    let axes = r##"<svg><polyline stroke="#000000" points="10,90 10,10"/></svg>"##;
    let figure = |id: &str, caption: &str| {
        format!(
            "<figure class=\"fig small\" id=\"{id}\">{axes}<figcaption>{caption}</figcaption></figure>"
        )
    };
    let all_missing = "Left out: NFTSMC: 72 missing values; NFTSMC-WNN: 72 missing values; \
                       NFTSMC-RBF: 72 missing values; NFTSMC-DO: 72 missing values.";
    let html = format!("{}{}", good(), figure(SHORT_RUN_EMPTY, all_missing));
    assert!(problems_of_short_report(&html).is_empty());
    assert_eq!(
        problems(&html),
        [format!("figure {SHORT_RUN_EMPTY}: draws no data")]
    );
    let html = format!(
        "{}{}",
        good(),
        figure(SHORT_RUN_EMPTY, &all_missing.replace("DO: 72", "DO: 71"))
    );
    assert_eq!(
        problems_of_short_report(&html),
        [format!("figure {SHORT_RUN_EMPTY}: draws no data")]
    );
    let html = format!("{}{}", good(), figure("robustness-cdf-rmse", all_missing));
    assert_eq!(
        problems_of_short_report(&html),
        ["figure robustness-cdf-rmse: draws no data"]
    );
}
