//! The 3D replay of a run (`plots/replay.html`): one self-contained HTML page that shows every
//! controller's run of a scenario in one three.js scene, offline from `file://`.
//!
//! [`replay_html`] is a pure function from a checked scenario (the robot's geometry and
//! kinematics) and its runs' recorded samples to the page's text; [`write_replay`] writes it.
//! The page does no kinematics of its own: every body's world pose at every embedded frame is
//! computed here with the model's forward kinematics (the spatial model's [`kinematics`] composed
//! with the recorded base pose, or the planar chain's [`PlanarChain::positions`]) and embedded.
//!
//! - **Frames**: the recorded rows thinned to [`FRAME_RATE`] frames per second of simulated
//!   time (the first row at or after each `k / FRAME_RATE`, and always the last row); the page
//!   shows, at time `t`, the last frame at or before `t` (no interpolation, so what it draws is
//!   a recorded sample).
//! - **Embedding**: per run, the frames' times as a little-endian `Float64Array` and the body
//!   poses (position, then quaternion x y z w; world frame, m), end-effector positions, errors
//!   and target poses as little-endian `Float32Array`s, each base64 text inside one JSON object.
//! - **Geometry** ([`geometry`]): a URDF's `<visual>` boxes, cylinders and spheres; a body
//!   without a visual, or whose visuals are meshes (the mesh files are not read), as its
//!   inertia-equivalent box; the planar robot from its lengths. The page lists which.
//! - **Target**: where the run recorded a task (`task_d_*` columns), the target pose per frame
//!   and the end effector's position error `|task_e|`; otherwise none.

mod geometry;
mod page;
mod read;

use std::path::Path;

use anyhow::{Context, Result, bail};
use base64::Engine;
use serde_json::{Value, json};
use spacearm_model::PlanarChain;
use spacearm_model::spatial::{
    Mat3, Pose, SpatialData, Vec3, kinematics, quaternion_to_rotation, rotation_to_quaternion,
};
use spacearm_sim::record::TimeSeries;
use spacearm_sim::run::ScenarioOutcome;
use spacearm_sim::scenario::{Built, CheckedScenario, SizeVisitor};
use spacearm_sim::spatial::SpatialRobot;

pub use geometry::{SceneGeometry, Shape, ShapeKind, geometry};
pub use read::{read_result_folder, read_timeseries_csv};

/// Frames per second of simulated time embedded in the page (30: smooth at 1x, and a 10 s run
/// of three controllers of the 7-joint arm stays well under 1 MB of samples).
pub const FRAME_RATE: f64 = 30.0;

/// One run to replay: its controller's label and its recorded samples.
#[derive(Clone, Copy, Debug)]
pub struct ReplayRun<'a> {
    /// The controller's label.
    pub label: &'a str,
    /// The recorded samples (`t`, `q*`, `e*`, the base pose of a spatial robot, …).
    pub series: &'a TimeSeries,
}

/// The rows of `times` embedded as frames: the first row at or after each `k / FRAME_RATE`,
/// and the last row.
pub fn frame_rows(times: &[f64]) -> Vec<usize> {
    let mut rows = Vec::new();
    let mut next = f64::NEG_INFINITY;
    for (i, &t) in times.iter().enumerate() {
        if t >= next - 1e-9 {
            rows.push(i);
            next = ((t * FRAME_RATE + 1e-6).floor() + 1.0) / FRAME_RATE;
        }
    }
    if let Some(last) = times.len().checked_sub(1) {
        if rows.last() != Some(&last) {
            rows.push(last);
        }
    }
    rows
}

/// A recorded column; its absence is bad input (samples not of this scenario's robot).
fn column<'a>(series: &'a TimeSeries, name: &str, label: &str) -> Result<&'a [f64]> {
    series.column(name).ok_or_else(|| {
        spacearm_sim::InputError::new(format!(
            "run `{label}`: the recorded samples have no `{name}` column"
        ))
        .into()
    })
}

/// Every body's world pose at each of `rows` of `series`, from the model's forward kinematics.
pub fn body_poses(
    scenario: &CheckedScenario, series: &TimeSeries, label: &str, rows: &[usize],
) -> Result<Vec<Vec<Pose>>> {
    let n = scenario.n();
    let q: Vec<&[f64]> = (0..n)
        .map(|i| column(series, &format!("q{i}"), label))
        .collect::<Result<_>>()?;
    let configuration = |row: usize| -> Vec<f64> { q.iter().map(|c| c[row]).collect() };
    match scenario.robot().spatial() {
        Some(robot) => spatial_poses(robot, series, label, rows, &configuration),
        None => {
            let configurations: Vec<Vec<f64>> = rows.iter().map(|&r| configuration(r)).collect();
            scenario.visit(PlanarPoses {
                configurations: &configurations,
            })
        }
    }
}

fn spatial_poses(
    robot: &SpatialRobot, series: &TimeSeries, label: &str, rows: &[usize],
    configuration: &dyn Fn(usize) -> Vec<f64>,
) -> Result<Vec<Vec<Pose>>> {
    let model = robot.model();
    let base: Vec<&[f64]> = [
        "base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz",
    ]
    .iter()
    .map(|c| column(series, c, label))
    .collect::<Result<_>>()?;
    // The joints follow the attitude chart's three coordinates of an attitude-controlled base.
    let first_joint = robot.n() - model.joint_count();
    let mut data = Box::new(SpatialData::new());
    let mut out = Vec::with_capacity(rows.len());
    for &row in rows {
        let q = configuration(row);
        let b: Vec<f64> = base.iter().map(|c| c[row]).collect();
        if q.iter().chain(&b).any(|v| !v.is_finite()) {
            bail!("run `{label}`: a recorded value at row {row} is not finite");
        }
        let base_pose = Pose::new(
            quaternion_to_rotation(&[b[3], b[4], b[5], b[6]]),
            Vec3::new(b[0], b[1], b[2]),
        );
        kinematics(model, &mut data, &q[first_joint..]);
        out.push(
            (0..model.body_count())
                .map(|i| base_pose.compose(data.body_pose(i)))
                .collect(),
        );
    }
    Ok(out)
}

/// The planar chain's body frames: the base at its centre of mass turned by `q0`, each link at
/// its joint turned by its absolute angle, in the plane z = 0 of the system's centre of mass.
struct PlanarPoses<'a> {
    configurations: &'a [Vec<f64>],
}

impl SizeVisitor for PlanarPoses<'_> {
    type Output = Result<Vec<Vec<Pose>>>;

    fn visit<const N: usize, M>(
        self, scenario: &CheckedScenario, _built: &Built<N, M>,
    ) -> Self::Output {
        let params = scenario
            .robot()
            .planar()
            .context("a planar robot")?
            .chain::<N>()
            .map_err(|e| anyhow::anyhow!("the robot's parameters: {e}"))?;
        let chain = PlanarChain::new(params);
        let turned = |angle: f64, x: f64, y: f64| {
            Pose::new(
                Mat3::new(
                    angle.cos(),
                    -angle.sin(),
                    0.0,
                    angle.sin(),
                    angle.cos(),
                    0.0,
                    0.0,
                    0.0,
                    1.0,
                ),
                Vec3::new(x, y, 0.0),
            )
        };
        self.configurations
            .iter()
            .map(|q| {
                if q.iter().any(|v| !v.is_finite()) {
                    bail!("a recorded joint angle is not finite");
                }
                let positions = chain.positions(&spacearm_model::Vector::<N>::from_column_slice(q));
                let mut angle = 0.0;
                Ok((0..N)
                    .map(|i| {
                        angle += q[i];
                        let p = if i == 0 {
                            positions.body_com[0]
                        } else {
                            positions.chain[i - 1]
                        };
                        turned(angle, p.x, p.y)
                    })
                    .collect())
            })
            .collect()
    }
}

fn encode_f32(values: impl IntoIterator<Item = f64>) -> String {
    let bytes: Vec<u8> = values
        .into_iter()
        .flat_map(|v| (v as f32).to_le_bytes())
        .collect();
    base64::engine::general_purpose::STANDARD.encode(bytes)
}

fn encode_f64(values: &[f64]) -> String {
    let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
    base64::engine::general_purpose::STANDARD.encode(bytes)
}

/// Position and quaternion (x, y, z, w) of a pose: the page's seven numbers.
fn seven(pose: &Pose) -> [f64; 7] {
    let [w, x, y, z] = rotation_to_quaternion(&pose.rotation);
    let p = pose.translation;
    [p.x, p.y, p.z, x, y, z, w]
}

/// One run's embedded frames as the page's JSON object.
fn run_json(
    scenario: &CheckedScenario, scene: &SceneGeometry, run: &ReplayRun<'_>, colour: usize,
) -> Result<Value> {
    let series = run.series;
    let label = run.label;
    let times = column(series, "t", label)?;
    if times.is_empty() {
        bail!("run `{label}`: nothing was recorded");
    }
    let rows = frame_rows(times);
    let poses = body_poses(scenario, series, label, &rows)?;
    let frame_times: Vec<f64> = rows.iter().map(|&r| times[r]).collect();
    let n = scenario.n();
    let errors: Vec<&[f64]> = (0..n)
        .map(|i| column(series, &format!("e{i}"), label))
        .collect::<Result<_>>()?;
    let mut ee = Vec::new();
    for frame in &poses {
        for (body, point) in &scene.end_effectors {
            let p = frame[*body].act_point(&Vec3::from(*point));
            ee.extend([p.x, p.y, p.z]);
        }
    }
    let task = [
        "task_d_x",
        "task_d_y",
        "task_d_z",
        "task_d_rx",
        "task_d_ry",
        "task_d_rz",
    ]
    .map(|c| series.column(c));
    let task_error = ["task_ex", "task_ey", "task_ez"].map(|c| series.column(c));
    let target = match task {
        [Some(x), Some(y), Some(z), Some(rx), Some(ry), Some(rz)] => {
            let mut out = Vec::with_capacity(rows.len() * 7);
            for &r in &rows {
                let rotation =
                    spacearm_model::spatial::chart::exp_so3(&Vec3::new(rx[r], ry[r], rz[r]));
                out.extend(seven(&Pose::new(rotation, Vec3::new(x[r], y[r], z[r]))));
            }
            Some(encode_f32(out))
        }
        _ => None,
    };
    let ee_error = match task_error {
        [Some(x), Some(y), Some(z)] => Some(encode_f32(
            rows.iter()
                .map(|&r| (x[r] * x[r] + y[r] * y[r] + z[r] * z[r]).sqrt()),
        )),
        _ => None,
    };
    Ok(json!({
        "label": label,
        "colour": crate::plots::palette_hex(colour),
        "frames": rows.len(),
        "times": encode_f64(&frame_times),
        "poses": encode_f32(poses.iter().flat_map(|f| f.iter().flat_map(seven))),
        "endEffectors": encode_f32(ee),
        "errors": encode_f32(rows.iter().flat_map(|&r| errors.iter().map(move |c| c[r]))),
        "target": target,
        "eeError": ee_error,
    }))
}

/// The replay page of `runs` of `scenario` (labels in the order given; a run without samples is
/// an error).
pub fn replay_html(scenario: &CheckedScenario, runs: &[ReplayRun<'_>]) -> Result<String> {
    if runs.is_empty() {
        bail!("no run to replay");
    }
    let scene = geometry(scenario);
    let runs_json = runs
        .iter()
        .enumerate()
        .map(|(k, run)| run_json(scenario, &scene, run, k))
        .collect::<Result<Vec<_>>>()?;
    let coordinates: Vec<String> = match scenario.robot().spatial() {
        Some(robot) => robot.coordinate_names(),
        None => (0..scenario.n()).map(|i| format!("q{i}")).collect(),
    };
    let data = json!({
        "name": scenario.name(),
        "description": scenario.source().description,
        "frameRate": FRAME_RATE,
        "planar": scenario.robot().planar().is_some(),
        "bodies": scene.bodies_json(),
        "notes": scene.notes,
        "coordinates": coordinates,
        "endEffectors": scene.end_effectors.len(),
        "scale": scene.scale,
        "runs": runs_json,
    });
    Ok(page::page(scenario.name(), &data))
}

/// The replay page of a scenario outcome's runs (every controller).
pub fn replay_outcome(scenario: &CheckedScenario, outcome: &ScenarioOutcome) -> Result<String> {
    let runs: Vec<ReplayRun<'_>> = outcome
        .runs
        .iter()
        .map(|r| ReplayRun {
            label: &r.label,
            series: &r.series,
        })
        .collect();
    replay_html(scenario, &runs)
}

/// Writes the replay page of `runs` to `path` (through a temporary file beside it, renamed into
/// place, so that `path` holds either a whole page or what it held before).
pub fn write_replay(scenario: &CheckedScenario, runs: &[ReplayRun<'_>], path: &Path) -> Result<()> {
    let html = replay_html(scenario, runs)?;
    let mut staged = path.as_os_str().to_owned();
    staged.push(".partial");
    let staged = std::path::PathBuf::from(staged);
    std::fs::write(&staged, html)
        .and_then(|()| std::fs::rename(&staged, path))
        .inspect_err(|_| {
            let _ = std::fs::remove_file(&staged);
        })
        .with_context(|| format!("writing {}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_are_thinned_to_the_frame_rate_and_keep_the_last_row() {
        let times: Vec<f64> = (0..=1000).map(|i| i as f64 * 1e-3).collect();
        let rows = frame_rows(&times);
        assert_eq!(rows.len(), 31, "0 s to 1 s at 30 frames/s");
        assert_eq!(rows[0], 0);
        assert_eq!(*rows.last().unwrap(), 1000);
        for pair in rows.windows(2) {
            let dt = times[pair[1]] - times[pair[0]];
            assert!((dt - 1.0 / 30.0).abs() < 1.1e-3, "{dt}");
        }
        // Coarser records than the frame rate keep every row.
        let coarse: Vec<f64> = (0..=10).map(|i| i as f64 * 0.1).collect();
        assert_eq!(frame_rows(&coarse), (0..=10).collect::<Vec<_>>());
        assert!(frame_rows(&[]).is_empty());
    }
}
