//! End-effector tasks in a scenario (docs/SPEC.md §7.9): the `[task]` table, its rules, and the
//! minimum-jerk path a run follows from the frame's initial pose to the target, or through timed
//! waypoints ([`TaskPath`]).
//!
//! ```toml
//! [task]
//! frame = "gripper"                       # a link of the URDF that moves with a joint
//! target.position = [1.2, 0.3, 0.4]       # m, world
//! target.rotation_vector = [0.0, 0.5, 0.0] # rad, world from frame (or target.quaternion)
//! duration = 8.0                          # s, of the minimum-jerk path
//! # Or, instead of target and duration, poses passed at given times (s from the start):
//! # waypoints = [{ time = 3.0, position = [1.1, 0.2, 0.4], rotation_vector = [0.0, 0.2, 0.0] },
//! #              { time = 6.0, position = [1.2, 0.3, 0.4], quaternion = [1.0, 0.0, 0.0, 0.0] }]
//! coordinates = "pose"                    # or "position" (3 task rows, no orientation)
//! gain = 5.0                              # 1/s, the layer's error gain K
//! centring = 0.5                          # 1/s, the null-space joint centring k_c
//! damping = { threshold = 0.02, max = 0.05 } # damped least squares near singularities
//! base_attitude = "measured"              # or "estimated" (dead reckoning, nominal model)
//! # A moving target (a grasp frame on a client): the client's centre moves at target.velocity
//! # and the client turns at target.angular_velocity about it (world; both default to zero).
//! # target.velocity = [0.0, 0.0, 0.0]     # m/s
//! # target.angular_velocity = [0.0, 0.0, 0.035] # rad/s
//! # target.centre = [1.5, 0.4, -0.1]      # m, the client's centre at t = 0 (default: the target)
//! null_space = "centring"                 # or "reaction" (keep the base still, then centre)
//! keep_rate_limits = true                 # slow the approach to keep the URDF's joint rates
//! rate_margin = 0.85                      # the fraction of each rate limit kept to
//! ```

use serde::{Deserialize, Serialize};
use spacearm_model::spatial::chart::exp_so3;
use spacearm_model::spatial::{
    Damping, JointKind, Mat3, Pose, SpatialData, SpatialModel, TargetMotion, Vec3, crba,
    frame_pose_at, kinematics, quaternion_to_rotation,
};

use crate::error::InputError;
use crate::numbers::{echo_list, echo_number};
use crate::scenario::CheckedRobot;
use crate::spatial::{BaseMode, SpatialRobot};
mod path;
pub use path::{TaskPath, Waypoint};

/// Which task coordinates the layer controls.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TaskCoordinates {
    /// Position and orientation: 6 task rows.
    #[default]
    Pose,
    /// Position only: 3 task rows; the orientation is free.
    Position,
}

/// Where the resolved-rate layer gets the base pose it needs for the frame's measured pose
/// (`[task] base_attitude`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BaseAttitudeSource {
    /// From an attitude sensor on the base: the base attitude the run integrates from the
    /// plant's joint motion (docs/SPEC.md §7.7), exact (an ideal sensor: `[sensor]` does not yet
    /// add noise, quantisation or delay to it), and the base position from the plant's fixed
    /// centre of mass.
    #[default]
    Measured,
    /// Dead reckoning: integrated in the layer from the measured joints with the controller's
    /// own (nominal) model, as the run integrates the true one; it drifts from the truth as far as
    /// the nominal model's masses and inertias are off.
    Estimated,
}

/// What the layer does with the joint motion the task leaves free (`[task] null_space`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum NullSpace {
    /// Joint centring: `qdot_0 = -k_c (q_d - q_centre)` projected into the task's null space.
    #[default]
    Centring,
    /// The reaction null space first: of the joint rates the task leaves free, those that turn
    /// the base least (none at all where there are enough spare joints, least squares where
    /// there are not), then the centring in whatever freedom is left.
    Reaction,
}

/// The target pose of `[task] target` (world).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TargetSpec {
    /// Position of the frame origin (m, world).
    pub position: [f64; 3],
    /// Attitude as a rotation vector (rad, world from frame).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotation_vector: Option<[f64; 3]>,
    /// Attitude as a unit quaternion `(w, x, y, z)` (world from frame).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub quaternion: Option<[f64; 4]>,
    /// A moving target: the velocity of the client's centre (m/s, world).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<[f64; 3]>,
    /// A moving target: the client's angular velocity about its centre (rad/s, world).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angular_velocity: Option<[f64; 3]>,
    /// A moving target: the client's centre at `t = 0` (m, world); the target position if absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub centre: Option<[f64; 3]>,
}

impl TargetSpec {
    /// The target's motion, its keys checked; `position` is the target position (m, world).
    pub fn motion(&self, position: Vec3) -> Result<TargetMotion, InputError> {
        let vector = |value: &Option<[f64; 3]>, key: &str, unit: &str| match value {
            Some(v) => finite_list(v, key, unit).map(|()| Vec3::from_column_slice(v)),
            None => Ok(Vec3::zeros()),
        };
        let velocity = vector(&self.velocity, "task.target.velocity", " (m/s)")?;
        let angular_velocity = vector(
            &self.angular_velocity,
            "task.target.angular_velocity",
            " (rad/s)",
        )?;
        let centre = match self.centre {
            Some(_) => vector(&self.centre, "task.target.centre", " (m)")?,
            None => position,
        };
        Ok(
            if velocity == Vec3::zeros() && angular_velocity == Vec3::zeros() {
                TargetMotion::STILL
            } else {
                TargetMotion {
                    velocity,
                    angular_velocity,
                    centre,
                }
            },
        )
    }
}

/// One of `[task] waypoints`: a pose (world) the frame passes through at `time`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WaypointSpec {
    /// When the frame is there (s, from the run's start).
    pub time: f64,
    /// Position of the frame origin (m, world).
    pub position: [f64; 3],
    /// Attitude as a rotation vector (rad, world from frame).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotation_vector: Option<[f64; 3]>,
    /// Attitude as a unit quaternion `(w, x, y, z)` (world from frame).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub quaternion: Option<[f64; 4]>,
}

/// The damping of the layer's damped least squares (`[task] damping`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DampingSpec {
    /// The smallest singular value of the task Jacobian below which damping starts.
    pub threshold: f64,
    /// The damping `λ_max` at a singularity.
    pub max: f64,
}

impl Default for DampingSpec {
    fn default() -> Self {
        Self {
            threshold: 0.02,
            max: 0.05,
        }
    }
}

fn default_gain() -> f64 {
    5.0
}

fn default_centring() -> f64 {
    0.5
}

fn default_true() -> bool {
    true
}

/// The default fraction of each joint rate limit the layer's reference keeps to: the joints
/// follow the reference with a tracking error, so the reference keeps a margin below the limit.
pub const DEFAULT_RATE_MARGIN: f64 = 0.85;

fn default_rate_margin() -> f64 {
    DEFAULT_RATE_MARGIN
}

/// An end-effector task: bring a frame to a fixed target pose along a minimum-jerk path
/// (`[task]`, spatial free-floating robots only).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskSpec {
    /// The frame: a link of the URDF that moves with a joint.
    pub frame: String,
    /// The target pose (with `duration`), or none when `waypoints` are given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target: Option<TargetSpec>,
    /// Duration of the minimum-jerk path to `target` (s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
    /// Timed waypoints instead of a target: the frame passes through each pose at its time.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub waypoints: Option<Vec<WaypointSpec>>,
    /// Position and orientation, or position only.
    #[serde(default)]
    pub coordinates: TaskCoordinates,
    /// The layer's task-error gain `K` (1/s).
    #[serde(default = "default_gain")]
    pub gain: f64,
    /// The null-space joint centring gain `k_c` (1/s).
    #[serde(default = "default_centring")]
    pub centring: f64,
    /// The damped least squares.
    #[serde(default)]
    pub damping: DampingSpec,
    /// Where the layer's base pose comes from.
    #[serde(default)]
    pub base_attitude: BaseAttitudeSource,
    /// The null-space objective.
    #[serde(default)]
    pub null_space: NullSpace,
    /// Keep the joint reference's rates within the URDF's velocity limits, by slowing the
    /// approach's clock (docs/SPEC.md §7.9); no effect on a robot without rate limits.
    #[serde(default = "default_true")]
    pub keep_rate_limits: bool,
    /// The fraction of each rate limit the reference keeps to, in (0, 1].
    #[serde(default = "default_rate_margin")]
    pub rate_margin: f64,
}

/// A task that passed every rule.
#[derive(Clone, Debug, PartialEq)]
pub struct CheckedTask {
    /// The frame's index in the model (and in the URDF's links).
    pub frame: usize,
    /// The frame's link name.
    pub frame_name: String,
    /// The poses the frame passes through (world) and when, in time order: a single target is
    /// one waypoint at the path's duration (its pose at `t = 0` if it moves).
    pub waypoints: Vec<Waypoint>,
    /// How a single target moves (still for waypoints).
    pub motion: TargetMotion,
    /// Pose or position.
    pub coordinates: TaskCoordinates,
    /// The error gain (1/s).
    pub gain: f64,
    /// The centring gain (1/s).
    pub centring: f64,
    /// The damping.
    pub damping: Damping,
    /// Where the layer's base pose comes from.
    pub base_attitude: BaseAttitudeSource,
    /// The null-space objective.
    pub null_space: NullSpace,
    /// The fraction of each joint rate limit the reference keeps to; `None` when the layer does
    /// not keep to the limits (`keep_rate_limits = false`).
    pub rate_margin: Option<f64>,
}

impl CheckedTask {
    /// The path from the frame's pose at the joint positions `q0` (base at the world origin,
    /// aligned with it: how every free-floating run starts) to the target. For a position-only
    /// task the desired attitude stays the initial one.
    pub fn path(&self, model: &SpatialModel, q0: &[f64]) -> TaskPath {
        let start = start_pose(model, q0, self.frame);
        let waypoints: Vec<Waypoint> = self
            .waypoints
            .iter()
            .map(|w| match self.coordinates {
                TaskCoordinates::Pose => *w,
                TaskCoordinates::Position => Waypoint {
                    time: w.time,
                    pose: Pose::new(start.rotation, w.pose.translation),
                },
            })
            .collect();
        TaskPath::new(start, &waypoints, self.motion)
    }

    /// The final target pose (world; at `t = 0` if it moves).
    pub fn target(&self) -> Option<&Pose> {
        self.waypoints.last().map(|w| &w.pose)
    }
}

impl CheckedTask {
    /// One line for `spacearm check`: the frame, where the path starts (at the joints `q0`) and
    /// ends, how far it moves and turns, in what time, and what the layer keeps to.
    pub fn summary(&self, model: &SpatialModel, q0: &[f64]) -> String {
        let path = self.path(model, q0);
        let (start, target) = (path.start(), path.target());
        let (e_p, e_o) = spacearm_model::spatial::task_error(target, start);
        let moving = if self.motion == TargetMotion::STILL {
            ""
        } else {
            " (at t = 0; the target moves)"
        };
        let turn = match self.coordinates {
            TaskCoordinates::Pose => format!(", turning {:.1} deg", e_o.norm().to_degrees()),
            TaskCoordinates::Position => " (position only)".into(),
        };
        let limits = match self.rate_margin {
            Some(m) => format!("joint rates kept within {m} of the URDF's limits"),
            None => "joint rate limits not kept".into(),
        };
        let end = self.waypoints.last().map_or(0.0, |w| w.time);
        let when = match self.waypoints.len() {
            1 => format!("in {} s", echo_number(end)),
            n => format!("through {n} waypoints by {} s", echo_number(end)),
        };
        format!(
            "task: {:?} from {} to {}{moving} m, {:.4} m away{turn}, {when}; {limits}",
            self.frame_name,
            echo_list(start.translation.as_slice()),
            echo_list(target.translation.as_slice()),
            e_p.norm(),
        )
    }
}

/// The frame's pose with the base at the world origin, aligned with it.
fn start_pose(model: &SpatialModel, q0: &[f64], frame: usize) -> Pose {
    let mut data = Box::new(SpatialData::new());
    kinematics(model, &mut data, q0);
    frame_pose_at(model, &data, &Pose::IDENTITY, frame)
}

/// The system centre of mass (world) with the base at the world origin, at joints `q0`.
fn centre_of_mass(model: &SpatialModel, q0: &[f64]) -> Vec3 {
    let mut data = Box::new(SpatialData::new());
    kinematics(model, &mut data, q0);
    crba(model, &mut data);
    data.system_inertia().com()
}

/// A bound on how far the frame origin and the system centre of mass can be from the base
/// origin, whatever the joint angles: `(r_e, Σ m_i r_i / M)`, with `r_i` the sum of the
/// joint-to-joint distances along body i's chain plus its centre-of-mass offset, `r_e` likewise
/// for the frame. `None` when a prismatic joint lies on a chain (no bound without its range).
pub fn reach_bounds(model: &SpatialModel, frame: usize) -> Option<(f64, f64)> {
    let bodies = model.bodies();
    let chain = |mut b: usize| -> Option<f64> {
        let mut r = 0.0;
        while b != 0 {
            let body = &bodies[b];
            if body.joint.kind == JointKind::Prismatic {
                return None;
            }
            r += body.placement.translation.norm();
            b = body.parent;
        }
        Some(r)
    };
    let f = model.frames()[frame];
    let r_e = chain(f.body)? + f.placement.translation.norm();
    let mut moment = 0.0;
    for (i, body) in bodies.iter().enumerate() {
        moment += body.inertia.mass * (chain(i)? + body.inertia.com().norm());
    }
    Some((r_e, moment / model.total_mass()))
}

fn finite_list(values: &[f64], path: &str, unit: &str) -> Result<(), InputError> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(InputError::invalid(
            path,
            echo_list(values),
            format!("{} finite numbers{unit}", values.len()),
        ))
    }
}

fn positive(value: f64, path: &str, unit: &str) -> Result<f64, InputError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(InputError::invalid(
            path,
            echo_number(value),
            format!("a positive finite number{unit}"),
        ))
    }
}

fn non_negative(value: f64, path: &str, unit: &str) -> Result<f64, InputError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(InputError::invalid(
            path,
            echo_number(value),
            format!("a finite number >= 0{unit}"),
        ))
    }
}

/// The attitude given at `prefix` (`task.target`, `task.waypoints[k]`) by `rotation_vector` or
/// `quaternion`, for the task's coordinates: one for `"pose"`, none for `"position"` (identity).
fn attitude(
    prefix: &str, rotation_vector: &Option<[f64; 3]>, quaternion: &Option<[f64; 4]>,
    coordinates: TaskCoordinates,
) -> Result<Mat3, InputError> {
    match (coordinates, rotation_vector, quaternion) {
        (TaskCoordinates::Position, None, None) => Ok(Mat3::identity()),
        (TaskCoordinates::Position, Some(_), _) | (TaskCoordinates::Position, _, Some(_)) => {
            Err(InputError::invalid(
                if rotation_vector.is_some() {
                    format!("{prefix}.rotation_vector")
                } else {
                    format!("{prefix}.quaternion")
                },
                "given",
                "no target attitude for task.coordinates = \"position\" (give \"pose\" to control \
                 the attitude too)",
            ))
        }
        (TaskCoordinates::Pose, Some(_), Some(_)) => Err(InputError::invalid(
            prefix,
            "both rotation_vector and quaternion",
            "one target attitude: rotation_vector or quaternion",
        )),
        (TaskCoordinates::Pose, None, None) => Err(InputError::invalid(
            prefix,
            "no attitude",
            "a target attitude, rotation_vector (rad) or quaternion (w, x, y, z), for \
             task.coordinates = \"pose\"",
        )),
        (TaskCoordinates::Pose, Some(v), None) => {
            finite_list(v, &format!("{prefix}.rotation_vector"), " (rad)")?;
            Ok(exp_so3(&Vec3::from_column_slice(v)))
        }
        (TaskCoordinates::Pose, None, Some(q)) => {
            let key = format!("{prefix}.quaternion");
            finite_list(q, &key, "")?;
            let norm = q.iter().map(|v| v * v).sum::<f64>().sqrt();
            if (norm - 1.0).abs() > 1e-6 {
                return Err(InputError::invalid(
                    key,
                    echo_list(q),
                    format!("a unit quaternion (w, x, y, z) (this one's norm is {norm})"),
                ));
            }
            Ok(quaternion_to_rotation(q))
        }
    }
}

/// The conservative reach sphere of `frame` (docs/SPEC.md §7.9): its centre, the system centre of
/// mass at joints `q0` with the base at the origin (fixed while free floating), and its radius;
/// `None` when a prismatic joint leaves it unbounded.
fn reach_sphere(model: &SpatialModel, frame: usize, q0: &[f64]) -> Option<(Vec3, f64)> {
    let (r_e, r_c) = reach_bounds(model, frame)?;
    Some((centre_of_mass(model, q0), r_e + r_c))
}

/// Refuses `point` (given at `key` as `given`) outside the reach sphere `sphere`; `when` says
/// where a moving target is (empty for a fixed point).
fn within_reach(
    point: &Vec3, sphere: Option<(Vec3, f64)>, frame: &str, key: &str, given: &[f64], when: &str,
) -> Result<(), InputError> {
    let Some((com, reach)) = sphere else {
        return Ok(());
    };
    let distance = (point - com).norm();
    if distance <= reach {
        return Ok(());
    }
    Err(InputError::invalid(
        key,
        echo_list(given),
        format!(
            "a point that {frame:?} can reach: within {} m of the system centre of mass ({}, \
             fixed while free floating); this one is {} m from it{when}",
            echo_number(reach),
            echo_list(com.as_slice()),
            echo_number(distance)
        ),
    ))
}

impl TaskSpec {
    /// Checks the task for `robot` starting at joints `q0` (the scenario's `[initial] q`) for a
    /// run of `run_duration` seconds (a moving target must stay within reach until its end).
    pub fn check(
        &self, robot: &CheckedRobot, q0: &[f64], run_duration: f64,
    ) -> Result<CheckedTask, InputError> {
        let Some(spatial) = robot.spatial() else {
            return Err(InputError::invalid(
                "task",
                "[task]",
                "a spatial robot ([robot] urdf or shipped): end-effector tasks need one",
            ));
        };
        if spatial.base() != BaseMode::FreeFloating {
            return Err(InputError::invalid(
                "task",
                "[task]",
                format!(
                    "a free-floating robot (robot.base = \"free-floating\"; this one is {:?})",
                    spatial.base().name()
                ),
            ));
        }
        let frame = task_frame(spatial, &self.frame)?;
        let gain = positive(self.gain, "task.gain", " (1/s)")?;
        let centring = non_negative(self.centring, "task.centring", " (1/s)")?;
        let damping = Damping {
            threshold: non_negative(self.damping.threshold, "task.damping.threshold", "")?,
            max: non_negative(self.damping.max, "task.damping.max", "")?,
        };
        let margin = self.rate_margin;
        if !(margin.is_finite() && margin > 0.0 && margin <= 1.0) {
            return Err(InputError::invalid(
                "task.rate_margin",
                echo_number(margin),
                "a fraction of the rate limits in (0, 1]",
            ));
        }
        let sphere = reach_sphere(spatial.model(), frame, q0);
        let (waypoints, motion) = match (&self.target, &self.waypoints) {
            (Some(_), Some(_)) => {
                return Err(InputError::invalid(
                    "task.waypoints",
                    "given with task.target",
                    "either a target (task.target and task.duration, which may move) or timed \
                     waypoints (task.waypoints, fixed poses), not both",
                ));
            }
            (None, None) => {
                return Err(InputError::invalid(
                    "task.target",
                    "missing",
                    "a target (task.target with task.duration) or task.waypoints",
                ));
            }
            (Some(target), None) => {
                let Some(duration) = self.duration else {
                    return Err(InputError::invalid(
                        "task.duration",
                        "missing",
                        "the duration of the path to task.target, a positive finite number (s)",
                    ));
                };
                let duration = positive(duration, "task.duration", " (s)")?;
                let (pose, motion) = self.check_target(target, sphere, run_duration)?;
                (
                    vec![Waypoint {
                        time: duration,
                        pose,
                    }],
                    motion,
                )
            }
            (None, Some(waypoints)) => {
                if let Some(duration) = self.duration {
                    return Err(InputError::invalid(
                        "task.duration",
                        echo_number(duration),
                        "no duration with task.waypoints (each waypoint gives its time)",
                    ));
                }
                (
                    self.check_waypoints(waypoints, sphere)?,
                    TargetMotion::STILL,
                )
            }
        };
        Ok(CheckedTask {
            frame,
            frame_name: self.frame.clone(),
            waypoints,
            motion,
            coordinates: self.coordinates,
            gain,
            centring,
            damping,
            base_attitude: self.base_attitude,
            null_space: self.null_space,
            rate_margin: self.keep_rate_limits.then_some(margin),
        })
    }

    /// The single target's pose at `t = 0` and its motion, within reach over the run (a moving
    /// one at 65 times spread over it).
    fn check_target(
        &self, target: &TargetSpec, sphere: Option<(Vec3, f64)>, run_duration: f64,
    ) -> Result<(Pose, TargetMotion), InputError> {
        finite_list(&target.position, "task.target.position", " (m)")?;
        let rotation = attitude(
            "task.target",
            &target.rotation_vector,
            &target.quaternion,
            self.coordinates,
        )?;
        let position = Vec3::from_column_slice(&target.position);
        let motion = target.motion(position)?;
        let initial = Pose::new(rotation, position);
        let times = if motion == TargetMotion::STILL { 0 } else { 64 };
        for k in 0..=times {
            let t = run_duration * k as f64 / times.max(1) as f64;
            let at = motion.at(&initial, t).0.translation;
            let when = if times == 0 {
                String::new()
            } else {
                format!(
                    " at t = {} s (where the target has moved to {})",
                    echo_number(t),
                    echo_list(at.as_slice())
                )
            };
            let key = "task.target.position";
            within_reach(&at, sphere, &self.frame, key, &target.position, &when)?;
        }
        Ok((initial, motion))
    }

    /// The waypoints, each checked under its key path `task.waypoints[k]`: at least one, times
    /// positive and strictly increasing, positions finite and within reach, attitudes by the
    /// rules of a target's.
    fn check_waypoints(
        &self, waypoints: &[WaypointSpec], sphere: Option<(Vec3, f64)>,
    ) -> Result<Vec<Waypoint>, InputError> {
        if waypoints.is_empty() {
            return Err(InputError::invalid(
                "task.waypoints",
                "[]",
                "at least one waypoint { time, position, rotation_vector | quaternion }",
            ));
        }
        let mut checked: Vec<Waypoint> = Vec::with_capacity(waypoints.len());
        for (k, w) in waypoints.iter().enumerate() {
            let prefix = format!("task.waypoints[{k}]");
            let key = format!("{prefix}.time");
            let time = positive(w.time, &key, " (s, from the run's start)")?;
            if let Some(previous) = checked.last().filter(|p| time <= p.time) {
                return Err(InputError::invalid(
                    key,
                    echo_number(time),
                    format!(
                        "a time after task.waypoints[{}].time ({} s): waypoint times strictly \
                         increasing",
                        k - 1,
                        echo_number(previous.time)
                    ),
                ));
            }
            let key = format!("{prefix}.position");
            finite_list(&w.position, &key, " (m)")?;
            let position = Vec3::from_column_slice(&w.position);
            within_reach(&position, sphere, &self.frame, &key, &w.position, "")?;
            let rotation = attitude(&prefix, &w.rotation_vector, &w.quaternion, self.coordinates)?;
            checked.push(Waypoint {
                time,
                pose: Pose::new(rotation, position),
            });
        }
        Ok(checked)
    }
}

/// The model frame of link `name`, which must move with a joint.
fn task_frame(robot: &SpatialRobot, name: &str) -> Result<usize, InputError> {
    let shown = format!("{name:?}");
    let Some(frame) = robot.robot().frame(name) else {
        return Err(InputError::invalid(
            "task.frame",
            shown,
            format!("a link of the robot ({:?})", robot.robot().links),
        ));
    };
    if robot.model().frames()[frame].body == 0 {
        return Err(InputError::invalid(
            "task.frame",
            shown,
            "a link that moves with a joint (this one is fixed to the base)",
        ));
    }
    Ok(frame)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_reach_bound_holds_at_every_configuration() {
        // The frame's distance from the system centre of mass, base at the origin, at many joint
        // configurations of the 7-joint arm: never beyond the bound, which is not loose by more
        // than a factor of 2 at the farthest one found.
        let robot =
            SpatialRobot::shipped("satellite-7dof", BaseMode::FreeFloating, "robot").unwrap();
        let model = robot.model();
        let tool = robot.robot().frame("tool").unwrap();
        let (r_e, r_c) = reach_bounds(model, tool).unwrap();
        let mut farthest = 0.0f64;
        let mut seed = 12345u64;
        for _ in 0..2000 {
            let q: Vec<f64> = (0..7)
                .map(|_| {
                    seed = seed
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 2.0 * std::f64::consts::PI
                })
                .collect();
            let c = centre_of_mass(model, &q);
            let p = start_pose(model, &q, tool).translation;
            let d = (p - c).norm();
            assert!(d <= r_e + r_c, "{d} > {}", r_e + r_c);
            farthest = farthest.max(d);
        }
        assert!(farthest > 0.5 * (r_e + r_c), "{farthest} vs {}", r_e + r_c);
    }
}
