//! The replay page in a real browser: headless Chromium (software WebGL) loads
//! `plots/replay.html` of `spatial-case3` (10 s, three controllers) and of the planar Case 3 from
//! disk, driven over the DevTools protocol by `tests/browser/cdp.py` (Python's standard library
//! only). Checked: a WebGL context exists; no console error, script error or browser log error;
//! no request other than the page's own file and the blob: modules it makes of its embedded
//! three.js; the URL parameters set the time and controller; the canvas is not blank at t = 0
//! and at the last sample, and the two differ; switching the controller changes the scene; the
//! drawn body poses (`window.spacearmReplay.linkPoses(t)`) equal the forward kinematics of
//! `timeseries.csv`, computed here with the model crate, to 1e-6 m (and 1e-6 rad). A doctored
//! page that requests the network and logs an error must be caught by the same checks.
//!
//! Skips (and passes) without Chromium or `python3`, unless `SPACEARM_REQUIRE_BROWSER=1`. Run
//! with `scripts/browser-check.sh`. The screenshot of the spatial replay is kept at
//! `target/replay-browser/spatial-case3.png` (the README's `docs/replay-spatial-case3.png`
//! is a copy of it).

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::browser::{chromium, on_path, required};
use serde_json::Value;
use spacearm_model::spatial::{Pose, SpatialData, Vec3, kinematics, quaternion_to_rotation};
use spacearm_model::{PlanarChain, Vector};
use spacearm_report::replay::replay_outcome;
use spacearm_sim::output::write_results;
use spacearm_sim::overrides::parse_override;
use spacearm_sim::run::run_scenario;
use spacearm_sim::source::load;
use spacearm_sim::spatial::{BaseMode, SpatialRobot};

/// Runs `cdp.py`: opens `url`, evaluates `expression`, saves a screenshot if asked.
fn drive(browser: &Path, url: &str, expression: &str, screenshot: Option<&Path>) -> Value {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("expression.js");
    std::fs::write(&file, expression).unwrap();
    let driver = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/browser/cdp.py");
    let mut cmd = Command::new("timeout");
    cmd.arg("240")
        .arg("python3")
        .arg(driver)
        .arg(browser)
        .arg(url)
        .arg(&file);
    if let Some(shot) = screenshot {
        cmd.arg(shot);
    }
    let out = cmd.output().expect("python3 runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "cdp.py failed ({}):\n{stdout}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_str(&stdout).unwrap_or_else(|e| panic!("cdp.py printed `{stdout}`: {e}"))
}

/// Console errors, script errors, browser log errors and requests to anything but the page's
/// own file, a blob: or a data: URL.
fn problems(report: &Value, page: &str) -> Vec<String> {
    let mut out = Vec::new();
    for c in report["console"].as_array().unwrap() {
        if matches!(c["type"].as_str(), Some("error" | "assert")) {
            let (kind, text) = (c["type"].as_str(), c["text"].as_str());
            out.push(format!(
                "console {}: {}",
                kind.unwrap_or(""),
                text.unwrap_or("")
            ));
        }
    }
    for e in report["exceptions"].as_array().unwrap() {
        out.push(format!("exception: {e}"));
    }
    for l in report["log"].as_array().unwrap() {
        if l["level"] == "error" {
            out.push(format!("log: {l}"));
        }
    }
    for r in report["requests"].as_array().unwrap() {
        let url = r.as_str().unwrap_or("");
        let own = url.split('?').next() == Some(page);
        if !(own || url.starts_with("blob:") || url.starts_with("data:")) {
            out.push(format!("request: {url}"));
        }
    }
    out
}

/// The page's checks, evaluated in the browser: the state the URL set, the WebGL context,
/// pixels at t = 0, at the end and after a controller switch, and the drawn poses of every
/// controller at every frame. Leaves the scene at `shot` = (controller, t).
fn checks(first: &str, second: &str, shot: (&str, f64)) -> String {
    format!(
        r#"(async () => {{
  const r = window.spacearmReplay;
  const canvas = document.querySelector('#scene canvas');
  async function snap() {{
    const img = new Image();
    img.src = canvas.toDataURL('image/png');
    await img.decode();
    const c = document.createElement('canvas');
    c.width = img.width; c.height = img.height;
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    return g.getImageData(0, 0, c.width, c.height).data;
  }}
  const colours = (d) => {{ const s = new Set(); for (let i = 0; i < d.length; i += 4) s.add(((d[i] >> 3) << 10) | ((d[i + 1] >> 3) << 5) | (d[i + 2] >> 3)); return s.size; }};
  const differing = (a, b) => {{ let n = 0; for (let i = 0; i < a.length; i += 4) if (a[i] !== b[i] || a[i + 1] !== b[i + 1] || a[i + 2] !== b[i + 2]) n++; return n; }};
  const start = {{ t: r.time(), controller: r.controller() }};
  const context = !!(canvas.getContext('webgl2') || canvas.getContext('webgl'));
  r.setController('{first}'); r.setTime(0); const a = await snap();
  r.setTime(r.endTime()); const b = await snap();
  r.setController('{second}'); const c = await snap();
  const poses = [];
  for (const label of r.controllers()) {{
    r.setController(label);
    const times = r.frameTimes();
    for (const t of times) poses.push(r.linkPoses(t));
  }}
  r.setController('{}'); r.setTime({});
  return {{ start, webgl: r.webgl, context, error: r.error, pixels: a.length / 4, coloursStart: colours(a), coloursEnd: colours(b), startVsEnd: differing(a, b), switched: differing(b, c), poses }};
}})()"#,
        shot.0, shot.1
    )
}

/// The recorded samples of a `timeseries.csv`: the header and the rows.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|rec| rec.unwrap().iter().map(|c| c.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// Largest position (m) and rotation (rad) differences between the drawn poses and `expected`.
fn pose_error(drawn: &Value, expected: &[Pose]) -> (f64, f64) {
    let bodies = drawn["bodies"].as_array().unwrap();
    assert_eq!(bodies.len(), expected.len(), "one pose per body");
    let mut worst = (0.0f64, 0.0f64);
    for (b, e) in bodies.iter().zip(expected) {
        let v = |k: &str| -> Vec<f64> {
            b[k].as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        };
        let (p, q) = (v("position"), v("quaternion"));
        let dp = (Vec3::new(p[0], p[1], p[2]) - e.translation).norm();
        let r = quaternion_to_rotation(&[q[3], q[0], q[1], q[2]]);
        // The angle of R_expectedᵀ R_drawn.
        let c = (((e.rotation.transpose() * r).trace() - 1.0) / 2.0).clamp(-1.0, 1.0);
        worst = (worst.0.max(dp), worst.1.max(c.acos()));
    }
    worst
}

/// Compares every drawn pose with `fk` of its sample's row (found by its time), and checks that
/// the comparison would see the neighbouring row's poses as different.
fn compare_poses(
    result: &Value, csv: &Path, bodies: usize, fk: impl Fn(&[String], &[f64]) -> Vec<Pose>,
) {
    let (header, rows) = read_csv(csv);
    let mut worst = (0.0f64, 0.0f64);
    let mut compared = 0;
    for drawn in result["poses"].as_array().unwrap() {
        let t = drawn["t"].as_f64().unwrap();
        let i = rows
            .iter()
            .position(|r| (r[0] - t).abs() < 1e-12)
            .unwrap_or_else(|| panic!("no recorded row at t = {t}"));
        let expected = fk(&header, &rows[i]);
        assert_eq!(expected.len(), bodies);
        let e = pose_error(drawn, &expected);
        worst = (worst.0.max(e.0), worst.1.max(e.1));
        compared += 1;
        if i > 0 && i + 1 == rows.len() {
            let before = pose_error(drawn, &fk(&header, &rows[i - 1]));
            assert!(
                before.0 > 1e-6,
                "the previous row's poses differ: {before:?}"
            );
        }
    }
    eprintln!("{compared} drawn poses vs the FK of timeseries.csv: {worst:?} (m, rad)");
    assert!(compared >= 30, "{compared} frames");
    assert!(worst.0 < 1e-6 && worst.1 < 1e-6, "drawn vs FK: {worst:?}");
}

fn column(header: &[String], row: &[f64], name: &str) -> f64 {
    row[header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("{name}"))]
}

/// Runs `preset` (with `overrides`) into `dir` and writes its replay page; returns the page.
fn run_with_replay(preset: &str, overrides: &[&str], dir: &Path) -> PathBuf {
    let overrides: Vec<_> = overrides
        .iter()
        .map(|o| parse_override(o).unwrap())
        .collect();
    let scenario = load(preset, &overrides).unwrap();
    let outcome = run_scenario(&scenario);
    write_results(&outcome, dir).unwrap();
    let page = dir.join("replay.html");
    std::fs::write(&page, replay_outcome(&scenario, &outcome).unwrap()).unwrap();
    page.canonicalize().unwrap()
}

fn common_asserts(report: &Value, page: &Path, start: (f64, &str)) -> Value {
    let url = format!("file://{}", page.display());
    let problems = problems(report, &url);
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    let r = &report["result"];
    assert_eq!(r["webgl"], "webgl2", "a WebGL 2 context: {r:?}");
    assert_eq!(r["context"], true);
    assert_eq!(r["error"], Value::Null);
    assert_eq!(r["start"]["t"].as_f64(), Some(start.0), "?t=");
    assert_eq!(r["start"]["controller"], start.1, "?controller=");
    let pixels = r["pixels"].as_u64().unwrap();
    assert!(pixels >= 640 * 480, "{pixels} pixels");
    for key in ["coloursStart", "coloursEnd"] {
        assert!(
            r[key].as_u64().unwrap() > 50,
            "{key}: {} colours: blank?",
            r[key]
        );
    }
    assert!(
        r["startVsEnd"].as_u64().unwrap() > pixels / 200,
        "t = 0 and the end differ in {} pixels",
        r["startVsEnd"]
    );
    assert!(
        r["switched"].as_u64().unwrap() > pixels / 2000,
        "a controller switch changes {} pixels",
        r["switched"]
    );
    r.clone()
}

#[test]
fn replay_renders_the_recorded_poses_in_headless_chromium() {
    let (Some(browser), Some(_)) = (chromium(), on_path("python3")) else {
        if required() {
            panic!("SPACEARM_REQUIRE_BROWSER=1 but no chromium or python3 on PATH");
        }
        eprintln!(
            "SKIPPED replay_browser: no chromium or python3 (set SPACEARM_REQUIRE_BROWSER=1 to fail)"
        );
        return;
    };
    let root = tempfile::tempdir().unwrap();
    let keep = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .parent()
        .map_or_else(|| root.path().to_path_buf(), |t| t.join("replay-browser"));
    std::fs::create_dir_all(&keep).unwrap();

    // The spatial arm: 10 s, three controllers.
    let dir = root.path().join("spatial-case3");
    let page = run_with_replay("spatial-case3", &[], &dir);
    let size = std::fs::metadata(&page).unwrap().len();
    eprintln!("spatial-case3 replay.html: {size} bytes");
    assert!(
        size < 3_000_000,
        "at most 3 MB for 10 s of three controllers: {size}"
    );
    let shot = keep.join("spatial-case3.png");
    let report = drive(
        &browser,
        &format!("file://{}?t=2.5&controller=NFTSMC-DO", page.display()),
        &checks("NFTSMC", "NFTSMC-WNN", ("NFTSMC", 0.8)),
        Some(&shot),
    );
    let result = common_asserts(&report, &page, (2.5, "NFTSMC-DO"));
    let robot = SpatialRobot::shipped("satellite-7dof", BaseMode::FreeFloating, "robot").unwrap();
    let model = robot.model();
    let fk = |header: &[String], row: &[f64]| {
        let q: Vec<f64> = (0..7)
            .map(|i| column(header, row, &format!("q{i}")))
            .collect();
        let b = |k: &str| column(header, row, &format!("base_{k}"));
        let base = Pose::new(
            quaternion_to_rotation(&[b("qw"), b("qx"), b("qy"), b("qz")]),
            Vec3::new(b("x"), b("y"), b("z")),
        );
        let mut data = Box::new(SpatialData::new());
        kinematics(model, &mut data, &q);
        (0..model.body_count())
            .map(|i| base.compose(data.body_pose(i)))
            .collect::<Vec<_>>()
    };
    for label in ["NFTSMC", "NFTSMC-WNN", "NFTSMC-DO"] {
        let mine = Value::Array(
            result["poses"]
                .as_array()
                .unwrap()
                .iter()
                .filter(|p| p["controller"] == label)
                .cloned()
                .collect(),
        );
        assert_eq!(
            mine.as_array().unwrap().len(),
            301,
            "{label}: 10 s at 30 frames/s"
        );
        compare_poses(
            &serde_json::json!({ "poses": mine }),
            &dir.join(label).join("timeseries.csv"),
            model.body_count(),
            fk,
        );
    }
    let png = std::fs::read(&shot).expect("the screenshot was written");
    assert_eq!(&png[1..4], b"PNG");
    eprintln!("screenshot: {}", shot.display());

    // The paper's planar robot (Case 3, both controllers), 3 s.
    let dir = root.path().join("case3");
    let page = run_with_replay("case3", &["sim.duration=3", "metrics.window=[1, 3]"], &dir);
    let report = drive(
        &browser,
        &format!("file://{}?t=1.0&controller=NFTSMC-WNN", page.display()),
        &checks("NFTSMC", "NFTSMC-WNN", ("NFTSMC", 0.5)),
        Some(&keep.join("case3.png")),
    );
    let result = common_asserts(&report, &page, (1.0, "NFTSMC-WNN"));
    let scenario = load("case3", &[]).unwrap();
    let chain = PlanarChain::new(scenario.robot().planar().unwrap().chain::<3>().unwrap());
    let planar_fk = |header: &[String], row: &[f64]| {
        let q: Vec<f64> = (0..3)
            .map(|i| column(header, row, &format!("q{i}")))
            .collect();
        let p = chain.positions(&Vector::<3>::from_column_slice(&q));
        let mut angle = 0.0;
        (0..3)
            .map(|i| {
                angle += q[i];
                let at = if i == 0 {
                    p.body_com[0]
                } else {
                    p.chain[i - 1]
                };
                Pose::new(
                    spacearm_model::spatial::algebra::rotation_about(&Vec3::z(), angle),
                    Vec3::new(at.x, at.y, 0.0),
                )
            })
            .collect::<Vec<_>>()
    };
    for label in ["NFTSMC", "NFTSMC-WNN"] {
        let mine: Vec<Value> = result["poses"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|p| p["controller"] == label)
            .cloned()
            .collect();
        compare_poses(
            &serde_json::json!({ "poses": mine }),
            &dir.join(label).join("timeseries.csv"),
            3,
            planar_fk,
        );
    }

    // The same checks catch a page that asks the network for something and logs an error.
    let text = std::fs::read_to_string(&page).unwrap();
    let csp = text
        .lines()
        .find(|l| l.contains("Content-Security-Policy"))
        .unwrap()
        .to_string();
    let doctored = text.replace(&csp, "").replace(
        "<aside id=\"side\">",
        "<aside id=\"side\"><img src=\"http://127.0.0.1:9/probe.png\"><script>console.error('probe')</script>",
    );
    let broken = dir.join("broken.html");
    std::fs::write(&broken, doctored).unwrap();
    let report = drive(&browser, &format!("file://{}", broken.display()), "1", None);
    let found = problems(&report, &format!("file://{}", broken.display()));
    assert!(
        found
            .iter()
            .any(|p| p == "request: http://127.0.0.1:9/probe.png"),
        "{found:?}"
    );
    assert!(
        found.iter().any(|p| p == "console error: probe"),
        "{found:?}"
    );
}
