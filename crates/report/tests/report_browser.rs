//! The report renders in a real browser: headless Chromium loads `index.html` from disk (no
//! server, no network), the page's own self-check finds every figure drawn with a nonzero size
//! and no script or console errors, and a screenshot of the top is not blank.
//!
//! The DOM the browser dumps is then checked for content (`common::content`): every numeric
//! table cell holds a finite number and every figure draws data. A doctored copy of the page
//! (a NaN cell, an emptied figure), loaded the same way, must fail that check.
//!
//! Skips (and passes) when no Chromium is installed, unless `SPACEARM_REQUIRE_BROWSER=1`, in
//! which case a missing browser fails the test. Run locally with `scripts/browser-check.sh`.
//! `SPACEARM_CHROMIUM` names the browser binary (default: the first of `chromium`,
//! `chromium-browser`, `google-chrome` on `PATH`). The screenshot is kept at
//! `target/report-browser/screenshot.png` for a human to look at.

mod common;

use std::path::Path;
use std::process::{Command, Output};

use common::browser::{chromium, on_path, required};
use common::{content, reproduce_into, short};
use spacearm_report::Options;

/// Headless Chromium with everything that phones home switched off, a fresh profile, and a
/// time limit.
fn browse(browser: &Path, profile: &Path, extra: &[&str], url: &str) -> Output {
    let mut cmd = if on_path("timeout").is_some() {
        let mut c = Command::new("timeout");
        c.arg("120").arg(browser);
        c
    } else {
        Command::new(browser)
    };
    cmd.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--no-default-browser-check",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--disable-extensions",
        "--disable-default-apps",
        "--metrics-recording-only",
        "--hide-scrollbars",
        "--enable-logging=stderr",
        "--v=0",
    ])
    .arg(format!("--user-data-dir={}", profile.display()))
    .args(extra)
    .arg(url);
    cmd.output().expect("the browser starts")
}

#[test]
fn report_renders_in_headless_chromium() {
    let Some(browser) = chromium() else {
        if required() {
            panic!("SPACEARM_REQUIRE_BROWSER=1 but no chromium on PATH (apt-get install chromium)");
        }
        eprintln!(
            "SKIPPED report_browser: no chromium found (install Debian's `chromium`, or set \
             SPACEARM_CHROMIUM); set SPACEARM_REQUIRE_BROWSER=1 to make this a failure"
        );
        return;
    };
    let root = tempfile::tempdir().unwrap();
    let dir = root.path().join("report");
    let options = Options {
        quiet: true,
        tuning_budget: Some(2),
        ..short(1.0)
    };
    reproduce_into(&dir, &options).unwrap();
    let index = dir.join("index.html").canonicalize().unwrap();
    let url = format!("file://{}", index.display());

    // 1. The DOM after load: the page's self-check and any console errors.
    let profile = root.path().join("profile-dom");
    let dom = browse(&browser, &profile, &["--dump-dom"], &url);
    let html = String::from_utf8_lossy(&dom.stdout);
    let log = String::from_utf8_lossy(&dom.stderr);
    assert!(dom.status.success(), "chromium --dump-dom failed:\n{log}");
    let start = html
        .find("spacearm-selfcheck=")
        .unwrap_or_else(|| panic!("no self-check result in the DOM; stderr:\n{log}"));
    let json = &html[start + "spacearm-selfcheck=".len()..];
    let json = &json[..json.find('<').unwrap_or(json.len())];
    let json = json
        .replace("&quot;", "\"")
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&amp;", "&");
    let status: serde_json::Value =
        serde_json::from_str(&json).unwrap_or_else(|e| panic!("self-check `{json}`: {e}"));
    eprintln!("self-check: {status}");
    assert_eq!(
        status["figures"], 24,
        "14 paper figures + 5 sensitivity charts (dt, eps, boundary, kappa, rho_min) + 4 \
         robustness figures (box plots and CDFs of the sweep) + the tuning's convergence"
    );
    assert_eq!(
        status["unrendered"],
        serde_json::json!([]),
        "every figure has a size"
    );
    assert_eq!(status["errors"], serde_json::json!([]), "no script errors");
    assert!(
        status["tables"].as_u64().unwrap_or(0) >= 13,
        "tables: {status}"
    );
    assert!(html.contains("data-selfcheck=\"ok\""));
    let console_errors: Vec<&str> = log
        .lines()
        .filter(|l| l.contains("CONSOLE") || l.contains("Uncaught"))
        .filter(|l| l.contains("Uncaught") || l.contains("rror"))
        .collect();
    assert!(
        console_errors.is_empty(),
        "console errors:\n{}",
        console_errors.join("\n")
    );
    assert!(
        !log.contains("net::ERR_FILE_NOT_FOUND"),
        "a resource is missing:\n{log}"
    );

    // 2. What the page holds, as the browser has it: finite numbers, figures that draw data.
    let problems = content::problems_of_short_report(&html);
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    // The same check on a doctored copy, loaded by the browser the same way, must fail.
    let page = std::fs::read_to_string(&index).unwrap();
    let doctored = content::with_empty_figure(
        &content::with_cell(&page, "table4", "NaN"),
        "robustness-cdf-rmse",
    );
    let broken = dir.join("broken.html");
    std::fs::write(&broken, doctored).unwrap();
    let profile = root.path().join("profile-broken");
    let dom = browse(
        &browser,
        &profile,
        &["--dump-dom"],
        &format!("file://{}", broken.display()),
    );
    assert!(
        dom.status.success(),
        "chromium --dump-dom on the doctored page"
    );
    let problems = content::problems_of_short_report(&String::from_utf8_lossy(&dom.stdout));
    assert_eq!(
        problems,
        [
            "table table4, row 1, column `Convergence time (s) paper`: `NaN` holds NaN",
            "figure robustness-cdf-rmse: draws no data"
        ],
        "the doctored page's problems"
    );

    // 3. A screenshot of the top of the page, not blank.
    let keep = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .parent()
        .map_or_else(|| root.path().to_path_buf(), |t| t.join("report-browser"));
    std::fs::create_dir_all(&keep).unwrap();
    let shot = keep.join("screenshot.png");
    let _ = std::fs::remove_file(&shot);
    let profile = root.path().join("profile-shot");
    let s = browse(
        &browser,
        &profile,
        &[
            &format!("--screenshot={}", shot.display()),
            "--window-size=1280,2000",
        ],
        &url,
    );
    assert!(
        s.status.success(),
        "screenshot failed:\n{}",
        String::from_utf8_lossy(&s.stderr)
    );
    let bytes = std::fs::read(&shot).expect("the screenshot was written");
    assert_eq!(&bytes[1..4], b"PNG");
    assert!(
        bytes.len() > 30_000,
        "a blank page compresses to almost nothing: {} bytes",
        bytes.len()
    );
    match on_path("identify") {
        Some(identify) => {
            let o = Command::new(identify)
                .args(["-format", "%k %w %h"])
                .arg(&shot)
                .output()
                .expect("identify runs");
            let text = String::from_utf8_lossy(&o.stdout);
            let parts: Vec<u64> = text
                .split_whitespace()
                .filter_map(|p| p.parse().ok())
                .collect();
            assert_eq!(parts.len(), 3, "identify: {text}");
            assert!(parts[0] > 50, "only {} colours: blank screenshot", parts[0]);
            assert_eq!((parts[1], parts[2]), (1280, 2000));
        }
        None if required() => panic!("SPACEARM_REQUIRE_BROWSER=1 needs ImageMagick's `identify`"),
        None => eprintln!("no `identify` (ImageMagick): checked the screenshot's size only"),
    }
    eprintln!("screenshot: {}", shot.display());
}
