//! An end-effector task in a run (docs/SPEC.md §7.9): the resolved-rate layer that turns the
//! task into the joint reference of any joint-space controller ([`TaskLayer`]), and the monitor
//! that records the frame's true pose, its target and the task error and computes the task's
//! metrics ([`TaskMonitor`]).

use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};
use spacearm_model::Vector;
use spacearm_model::spatial::chart::log_so3;
use spacearm_model::spatial::{
    ClockedReference, Damping, FreeFloating, Mat3, Pose, ReducedData, SpatialData, SpatialModel,
    TaskReference, Vec3, composite_inertias, damped_inverse, drift_frame_twist,
    frame_bias_acceleration, frame_pose_at, kinematics, smallest_singular_value_below,
    task_command, task_error,
};
use std::cell::Cell;
use std::rc::Rc;

use crate::floating_attitude::SharedAttitude;
use crate::hardware::{AttitudeSensor, AttitudeSensorParams};
use crate::metrics::{CoordinateAccumulator, MetricSettings};
use crate::record::{Column, is_recorded};
use crate::simulation::{Monitor, MonitorError, ReferenceLayer, Sample};
use crate::spatial::{SpatialRobot, centred_base};
use crate::task::{BaseAttitudeSource, CheckedTask, NullSpace, TaskCoordinates, TaskPath};

/// The frame's pose (world) for joints `q` and base attitude `orientation`, with the system
/// centre of mass held at `com` (fixed by the first call): kinematics and the composite inertias
/// into `data`.
fn frame_pose(
    model: &SpatialModel, data: &mut SpatialData, q: &[f64], orientation: &[f64; 4],
    com: &mut Option<Vec3>, frame: usize,
) -> Pose {
    kinematics(model, data, q);
    composite_inertias(model, data);
    let base = centred_base(data, orientation, com);
    frame_pose_at(model, data, &base, frame)
}

/// The drift term of the frame's twist, `J_b H_b⁻¹ h_b` (docs/SPEC.md §7.9; world axes, linear
/// then angular), for the system momentum `h0` (world axes) and base rotation `rotation`, after
/// the kinematics at the joints in `data`.
pub(crate) fn drift_twist(
    model: &SpatialModel, data: &SpatialData, rotation: &Mat3, h0: &Vec3, frame: usize,
) -> Result<SVector<f64, 6>, String> {
    let (v, w) = drift_frame_twist(model, data, rotation, h0, frame)
        .map_err(|e| format!("the drift term failed ({e})"))?;
    Ok(six(&v, &w))
}

/// A linear and an angular 3-vector as one task 6-vector.
pub(crate) fn six(linear: &Vec3, angular: &Vec3) -> SVector<f64, 6> {
    SVector::<f64, 6>::new(
        linear.x, linear.y, linear.z, angular.x, angular.y, angular.z,
    )
}

/// The damping of the reaction null space's least squares (docs/SPEC.md §7.9). `J_w P` has no
/// units; on the shipped 7-joint arm its smallest singular value is 3e-4 to 6e-3 on a position
/// task (the base turns about one axis that the four spare joints can hardly reach) and zero on a
/// full-pose task (one spare joint), so that direction is damped, bounding the joint rates spent
/// on it to `1 / (2 λ_max) = 50` times the base rate they would cancel.
const REACTION_DAMPING: Damping = Damping {
    threshold: 1e-2,
    max: 1e-2,
};

/// What the layer's law gives at one sample: the joint reference rates and accelerations and
/// how far the approach's clock was slowed to keep the rate limits.
struct Rates<const N: usize> {
    qdot_d: Vector<N>,
    qddot_d: Vector<N>,
    /// `u = 1 - r`, the clock's slowdown at this sample (0: the clock runs at full rate).
    slowdown: f64,
    /// Whether the rates were scaled down uniformly, slowing alone not being enough.
    saturated: bool,
}

/// `qdot_d = J# (xi_c - xi_drift) + (I - J# J) z` on the first `M` rows of the generalized
/// Jacobian `j6` (`xi_drift` the drift term of a drifting base, [`drift_twist`]), and
/// `qddot_d = J# (xidot_c - Jdot qdot_d) + (I - J# J) zdot` by the same law, `xidot_c - Jdot
/// qdot_d` being what `acceleration` gives for `qdot_d` and the clock's rate (docs/SPEC.md §7.9)
/// and `zdot` the null-space term's rate, `-k_c qdot_d`. Fails when a damped inverse does, or
/// `acceleration`. Without a reaction Jacobian `z = qdot_0`; with the base's reaction Jacobian
/// `J_w` (the reaction null space) `z = qdot_0 + (J_w P)# (-J_w J# xi_c - J_w P qdot_0)`,
/// `P = I - J# J`: of the null-space motions, the one closest to `qdot_0` among those that turn
/// the base least.
///
/// With rate limits `limit` (rad/s, infinite where none) the approach's clock is slowed just
/// enough to keep every `|qdot_d_i|` within its limit ([`slowdown`]): `qdot_d` is linear in
/// `xi_c`, so the clock rate `r` scales the progress part of the twist, `xi_s`, and
/// `qdot_d(r) = qdot_d(1) - (1 - r) L(xi_s)` with `L` the law's linear part.
#[allow(clippy::too_many_arguments)]
fn resolved_rates<const M: usize, const N: usize>(
    j6: &SMatrix<f64, 6, N>, reaction: Option<&SMatrix<f64, 3, N>>, task: &CheckedTask,
    reference: &ClockedReference, pose: &Pose, qdot_0: &Vector<N>, limit: Option<&Vector<N>>,
    drift: Option<&SVector<f64, 6>>,
    acceleration: impl FnOnce(&Vector<N>, f64) -> Result<SVector<f64, 6>, String>,
) -> Result<Rates<N>, String> {
    const SINGULAR: &str = "the damped least squares failed (no damping at a singularity)";
    let j: SMatrix<f64, M, N> = j6.fixed_rows::<M>(0).into_owned();
    let mut xi = task_command::<M>(&reference.reference, pose, task.gain, task.gain);
    if let Some(drift) = drift {
        xi -= drift.fixed_rows::<M>(0);
    }
    let dls = damped_inverse(&j, &task.damping).ok_or(SINGULAR)?;
    let reaction = match reaction {
        None => None,
        Some(j_w) => {
            let a = j_w - (j_w * dls.inverse) * j;
            let a_inv = damped_inverse(&a, &REACTION_DAMPING).ok_or(SINGULAR)?;
            Some((j_w, a, a_inv.inverse))
        }
    };
    let law = |xi: &SVector<f64, M>, qdot_0: &Vector<N>| {
        let primary = dls.inverse * xi;
        let z = match &reaction {
            None => *qdot_0,
            Some((j_w, a, a_inv)) => qdot_0 + a_inv * (-(*j_w * primary) - a * qdot_0),
        };
        primary + (z - dls.inverse * (j * z))
    };
    let full = law(&xi, qdot_0);
    let (mut qdot_d, mut slowdown, mut saturated) = (full, 0.0, false);
    if let Some(limit) = limit {
        let (v, w) = (reference.progress_linear, reference.progress_angular);
        let six = [v.x, v.y, v.z, w.x, w.y, w.z];
        let progress = SVector::<f64, M>::from_fn(|i, _| six.get(i).copied().unwrap_or(0.0));
        let along = law(&progress, &Vector::<N>::zeros());
        (qdot_d, slowdown, saturated) = self::slowdown(&full, &along, limit);
    }
    let target = acceleration(&qdot_d, 1.0 - slowdown)?;
    let qddot_d = law(
        &target.fixed_rows::<M>(0).into_owned(),
        &(qdot_d * -task.centring),
    );
    Ok(Rates {
        qdot_d,
        qddot_d,
        slowdown,
        saturated,
    })
}

/// How far below 1 the uniform scale of the rates must be to count as a saturation.
const SATURATION_TOLERANCE: f64 = 1e-12;

/// The least slowdown `u` in `[0, 1]` of the approach's clock that keeps `|full_i - u along_i|`
/// within `limit_i` for every joint (`full` the rates at the full clock rate, `along` the
/// progress part), the rates it gives, and whether they then had to be scaled down uniformly to
/// fit (when no slowdown is enough: the target's own motion, the error feedback or the null
/// space alone asks for more). `u = 0`, and `full` unchanged, when `full` is within the limits.
fn slowdown<const N: usize>(
    full: &Vector<N>, along: &Vector<N>, limit: &Vector<N>,
) -> (Vector<N>, f64, bool) {
    if (0..N).all(|i| full[i].abs() <= limit[i]) {
        return (*full, 0.0, false);
    }
    // Joint i keeps to its limit for u in an interval: the least u is the largest lower end.
    // Where the intervals do not meet, some joint is over its limit at that u, which the scale
    // below takes back.
    let mut low = 0.0f64;
    for i in 0..N {
        let (f, d, l) = (full[i], along[i], limit[i]);
        if d == 0.0 {
            continue;
        }
        low = low.max(((f - l) / d).min((f + l) / d));
    }
    let u = low.min(1.0);
    let mut qdot = full - along * u;
    let scale = (0..N)
        .map(|i| limit[i] / qdot[i].abs())
        .fold(1.0f64, f64::min);
    if scale < 1.0 {
        // Scaled, then clamped: the product can round an ulp past the limit it aims at.
        for i in 0..N {
            qdot[i] = (qdot[i] * scale).clamp(-limit[i], limit[i]);
        }
    }
    // Round-off puts the joint the slowdown pins at its limit a few ulp over it, which the scale
    // takes back: that is not a saturation.
    (qdot, u, scale < 1.0 - SATURATION_TOLERANCE)
}

/// The clock of a task's approach, shared by the layer that runs it and the monitor that checks
/// the run against it: at the layer's latest sample `at`, the path time is `at - delay` and runs
/// at `rate`; from the next sample on, the path is `next_delay` behind.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathClock {
    at: f64,
    delay: f64,
    rate: f64,
    next_delay: f64,
    /// Control samples at which the clock was slowed, and at which the rates were scaled down.
    slowed: u64,
    saturated: u64,
    period: f64,
}

impl Default for PathClock {
    fn default() -> Self {
        Self {
            at: f64::NEG_INFINITY,
            delay: 0.0,
            rate: 1.0,
            next_delay: 0.0,
            slowed: 0,
            saturated: 0,
            period: 0.0,
        }
    }
}

impl PathClock {
    /// The path time and the clock rate at the sample time `t`: the layer's own at its latest
    /// sample, else (the run's final sample, one period on) where the clock has run to since.
    pub fn at(&self, t: f64) -> (f64, f64) {
        if t == self.at {
            (t - self.delay, self.rate)
        } else {
            (t - self.next_delay, self.rate)
        }
    }
}

/// A handle on a [`PathClock`] that the layer advances and the monitor reads (one run, one
/// thread).
pub type SharedClock = Rc<Cell<PathClock>>;

/// What the layer read and referenced at its latest control sample, for a controller that
/// follows the task in task space (docs/SPEC.md §7.9): it tracks the same clocked reference
/// from the same base pose, so the path's timing and the recorded task columns mean the same
/// for both ways.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskSample {
    /// The sample time (s).
    pub t: f64,
    /// The frame's measured pose (world): forward kinematics of the base pose and the measured
    /// joints.
    pub pose: Pose,
    /// The base attitude the layer read (base to world).
    pub base_rotation: Mat3,
    /// The reference on the approach's clock, the twist at the clock's rate for this sample.
    pub reference: TaskReference,
}

/// A handle on the layer's latest [`TaskSample`] (one run, one thread).
pub type SharedTaskSample = Rc<Cell<Option<TaskSample>>>;

/// The resolved-rate layer (docs/SPEC.md §7.9): at each control sample it takes the base pose
/// ([`BaseAttitudeSource`]: from the base's attitude sensor, or dead-reckoned from the measured
/// joints with the controller's own model), the frame's pose from it and the measured joints,
/// forms `xi_c = xi_d - K e`, and gives the joint controller
/// `qdot_d = J#(q_d) xi_c + (I - J# J) qdot_0` with `qdot_0 = -k_c (q_d - q_centre)`, its own
/// `q_d` (integrated by Euler at the control period from the measured joints at the first
/// sample) and `qddot_d`, the backward difference of `qdot_d` over one control period.
pub struct TaskLayer<const N: usize> {
    task: CheckedTask,
    path: TaskPath,
    /// The controller's own model: the generalized Jacobian.
    robot: SpatialRobot,
    /// The model the base pose comes from: the plant's (a sensor) or the nominal one.
    base_model: SpatialRobot,
    workspace: Box<ReducedData>,
    data: Box<SpatialData>,
    /// The base attitude: the plant's (shared with the run's recorder) or the nominal model's.
    attitude: SharedAttitude<N>,
    /// The base's attitude sensor between the plant's attitude and the layer, if not ideal.
    attitude_sensor: Option<AttitudeSensor>,
    com: Option<Vec3>,
    centre: Vector<N>,
    q_d: Option<Vector<N>>,
    qdot_d: Option<Vector<N>>,
    qddot_d: Vector<N>,
    /// The rate limits the reference keeps to (the URDF's times the margin; infinite where a
    /// joint has none), if the layer keeps to them.
    rate_limit: Option<Vector<N>>,
    clock: SharedClock,
    /// The system's angular momentum of a drifting base (kg·m²/s, world axes), known to the
    /// layer as the scenario's `[initial] h0`.
    drift: Option<Vec3>,
    /// Where the layer publishes each sample's pose and reference, if a task-space controller
    /// reads them.
    published: Option<SharedTaskSample>,
}

impl<const N: usize> TaskLayer<N> {
    /// A layer for `task` along `path` on the nominal robot `nominal` (the plant being `plant`),
    /// centring the joints on `centre`. With `rate_limits` (the coordinates' velocity limits,
    /// rad/s) and a task that keeps to them, the approach's clock slows where the reference's
    /// rates would pass `task.rate_margin` of them. With `attitude_sensor` (and a task that reads
    /// the base's attitude sensor) the layer reads the attitude through it.
    pub fn new(
        task: &CheckedTask, path: TaskPath, nominal: &SpatialRobot, plant: &SpatialRobot,
        centre: Vector<N>, rate_limits: Option<&[Option<f64>]>,
        attitude_sensor: Option<&AttitudeSensorParams>,
    ) -> Self {
        let rate_limit = match (task.rate_margin, rate_limits) {
            (Some(margin), Some(limits)) if limits.iter().any(Option::is_some) => {
                Some(Vector::<N>::from_fn(|i, _| {
                    limits
                        .get(i)
                        .copied()
                        .flatten()
                        .map_or(f64::INFINITY, |v| v * margin)
                }))
            }
            _ => None,
        };
        let base_model = match task.base_attitude {
            BaseAttitudeSource::Measured => plant,
            BaseAttitudeSource::Estimated => nominal,
        };
        Self {
            task: task.clone(),
            path,
            robot: nominal.clone(),
            base_model: base_model.clone(),
            workspace: Box::new(ReducedData::new()),
            data: Box::new(SpatialData::new()),
            attitude: SharedAttitude::new(base_model.model()),
            attitude_sensor: attitude_sensor
                .filter(|s| task.base_attitude == BaseAttitudeSource::Measured && !s.is_ideal())
                .map(AttitudeSensor::new),
            com: None,
            centre,
            q_d: None,
            qdot_d: None,
            qddot_d: Vector::<N>::zeros(),
            rate_limit,
            clock: SharedClock::default(),
            drift: None,
            published: None,
        }
    }

    /// The layer for a drifting base whose system angular momentum is `h0` (kg·m²/s, world
    /// axes): it subtracts the drift term from the commanded twist (docs/SPEC.md §7.9).
    pub fn set_drift(&mut self, h0: Vec3) {
        self.drift = Some(h0);
    }

    /// Publishes each sample's measured pose and clocked reference to `handle`, for a
    /// controller that follows the task in task space.
    pub fn publish_to(&mut self, handle: SharedTaskSample) {
        self.published = Some(handle);
    }

    /// The approach's clock, for the run's [`TaskMonitor`].
    pub fn clock(&self) -> SharedClock {
        Rc::clone(&self.clock)
    }

    /// Reads the base's attitude sensor from `plant`, the run's integration of the plant's base
    /// attitude, instead of integrating it again (a layer that dead-reckons keeps its own).
    pub(crate) fn share_plant_attitude(&mut self, plant: &SharedAttitude<N>) {
        if self.task.base_attitude == BaseAttitudeSource::Measured {
            self.attitude = plant.share();
        }
    }
}

impl<const N: usize> ReferenceLayer<N> for TaskLayer<N> {
    fn update(
        &mut self, t: f64, period: f64, measured: (&Vector<N>, &Vector<N>),
        plant: (&Vector<N>, &Vector<N>, &[f64; 4]), q_d: &mut Vector<N>, qdot_d: &mut Vector<N>,
        qddot_d: &mut Vector<N>,
    ) -> Result<(), String> {
        let q = measured.0;
        // The base: the attitude sensor reads the plant's attitude, which moves with the plant's
        // joints; dead reckoning integrates the measured ones.
        let (base_q, base_qdot) = match self.task.base_attitude {
            BaseAttitudeSource::Measured => (plant.0, plant.1),
            BaseAttitudeSource::Estimated => measured,
        };
        let base_model = self.base_model.model();
        let (mut orientation, _) = self
            .attitude
            .advance(t, base_q, base_qdot, plant.2)
            .map_err(|e| e.0)?;
        let frame = self.task.frame;
        // The base attitude's integration left the kinematics at `base_q` in its workspace:
        // where the measured joints are those (an ideal joint sensor, or dead reckoning) and the
        // attitude is the integrated one (an ideal attitude sensor), the frame's pose is read
        // from there.
        let shortcut = match &mut self.attitude_sensor {
            Some(sensor) => {
                // The centre of mass is fixed where the run starts, with the base at the world
                // origin and aligned with it (docs/SPEC.md §7.7), not where the first noisy
                // reading would put it.
                if self.com.is_none() {
                    frame_pose(
                        base_model,
                        &mut self.data,
                        q.as_slice(),
                        &orientation,
                        &mut self.com,
                        frame,
                    );
                }
                orientation = sensor.measure(t, &orientation);
                None
            }
            None => self.attitude.frame_pose(q, frame, &mut self.com),
        };
        let pose = match shortcut {
            Some(pose) => pose,
            None => frame_pose(
                base_model,
                &mut self.data,
                q.as_slice(),
                &orientation,
                &mut self.com,
                frame,
            ),
        };
        let model = self.robot.model();
        let desired = *self.q_d.get_or_insert(*q);
        let clock = self.clock.get();
        let delay = clock.next_delay;
        let reference = self.path.at_clock(t, t - delay);
        let rotation = spacearm_model::spatial::quaternion_to_rotation(&orientation);
        let (j6, j_w) = FreeFloating::<N, _>::with_workspace(model, &mut *self.workspace)
            .map_err(|e| e.to_string())?
            .task_jacobians(&desired, &rotation, frame)
            .map_err(|e| format!("the generalized Jacobian failed ({e})"))?;
        let qdot_0 = (desired - self.centre) * (-self.task.centring);
        let reaction = (self.task.null_space == NullSpace::Reaction).then_some(&j_w);
        // The drift term from the kinematics at `q_d` that the Jacobians left in the workspace.
        let spatial = self.workspace.spatial();
        let drift = match &self.drift {
            Some(h0) => Some(drift_twist(model, spatial, &rotation, h0, frame)?),
            None => None,
        };
        let momentum = self.drift.unwrap_or_else(Vec3::zeros);
        let (path, gain) = (&self.path, self.task.gain);
        // xidot_c - Jdot qdot_d (docs/SPEC.md §7.9): the path's acceleration at the clock's rate,
        // less the gain times the measured task error's rate (the measured joint rates through
        // the layer's `J*`), less the frame's acceleration at zero joint acceleration.
        let measured_rate = measured.1;
        let acceleration = |qdot_d: &Vector<N>, rate: f64| {
            let (bias_v, bias_w) = frame_bias_acceleration(
                model,
                spatial,
                qdot_d.as_slice(),
                &rotation,
                &momentum,
                frame,
            )
            .map_err(|e| format!("the frame's acceleration failed ({e})"))?;
            let (path_v, path_w) = path.acceleration_at_clock(t, t - delay, rate);
            let desired = reference.at_rate(rate);
            let twist = j6 * measured_rate + drift.unwrap_or_else(SVector::<f64, 6>::zeros);
            let error_rate = twist - six(&desired.linear_velocity, &desired.angular_velocity);
            Ok(six(&path_v, &path_w) - error_rate * gain - six(&bias_v, &bias_w))
        };
        let (task, limit) = (&self.task, self.rate_limit.as_ref());
        let rates = match self.task.coordinates {
            TaskCoordinates::Pose => resolved_rates::<6, N>(
                &j6,
                reaction,
                task,
                &reference,
                &pose,
                &qdot_0,
                limit,
                drift.as_ref(),
                acceleration,
            ),
            TaskCoordinates::Position => resolved_rates::<3, N>(
                &j6,
                reaction,
                task,
                &reference,
                &pose,
                &qdot_0,
                limit,
                drift.as_ref(),
                acceleration,
            ),
        }?;
        let rate = rates.qdot_d;
        let slowed = rates.slowdown > 0.0;
        self.clock.set(PathClock {
            at: t,
            delay,
            rate: 1.0 - rates.slowdown,
            next_delay: if slowed {
                delay + rates.slowdown * period
            } else {
                delay
            },
            slowed: clock.slowed + u64::from(slowed),
            saturated: clock.saturated + u64::from(rates.saturated),
            period,
        });
        if let Some(i) = rate.iter().position(|v| !v.is_finite()) {
            return Err(format!("qdot_d[{i}] = {} is not finite", rate[i]));
        }
        if let Some(i) = rates.qddot_d.iter().position(|v| !v.is_finite()) {
            return Err(format!("qddot_d[{i}] = {} is not finite", rates.qddot_d[i]));
        }
        self.qddot_d = rates.qddot_d;
        *q_d = desired;
        *qdot_d = rate;
        *qddot_d = self.qddot_d;
        self.qdot_d = Some(rate);
        self.q_d = Some(desired + rate * period);
        if let Some(published) = &self.published {
            published.set(Some(TaskSample {
                t,
                pose,
                base_rotation: rotation,
                reference: reference.at_rate(1.0 - rates.slowdown),
            }));
        }
        Ok(())
    }

    fn last(&self, q_d: &mut Vector<N>, qdot_d: &mut Vector<N>, qddot_d: &mut Vector<N>) {
        if let (Some(q), Some(qdot)) = (self.q_d, self.qdot_d) {
            *q_d = q;
            *qdot_d = qdot;
            *qddot_d = self.qddot_d;
        }
    }
}

/// The task metrics of one run (docs/SPEC.md §7.9), from the true state at every control sample
/// (the smallest singular value at the recorded ones).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TaskMetrics {
    /// `|e_p|` at the last sample (m).
    pub final_position_error: f64,
    /// `|e_o|` at the last sample (rad); `None` for a position-only task.
    pub final_orientation_error: Option<f64>,
    /// The time after which `|e_p|` stays within 1 mm (s), by the convergence rule of
    /// docs/SPEC.md §5; `None` if outside at the end.
    pub position_convergence_time: Option<f64>,
    /// The same for `|e_o|` within 1 mrad; `None` if outside at the end or position-only.
    pub orientation_convergence_time: Option<f64>,
    /// The largest angle the base turned from its initial attitude (rad).
    pub base_attitude_excursion: f64,
    /// The base's largest angular rate (rad/s).
    pub base_peak_rate: f64,
    /// The root mean square of `|v - v_d|`, the frame's linear velocity relative to the
    /// reference's, over the last second of the run ([`RELATIVE_TWIST_SPAN`]; m/s): against a
    /// moving target, how well the frame matches its motion at the end, control-rate ripple
    /// included. `None` if the run stopped before its last second began.
    pub final_relative_speed: Option<f64>,
    /// The same for `|w - w_d|` (rad/s); also `None` for a position-only task.
    pub final_relative_angular_speed: Option<f64>,
    /// The smallest singular value of the task rows of the true `J*` over the run's recorded
    /// samples: the least of the recorded `task_sigma_min`.
    pub sigma_min: f64,
    /// How far the approach's clock fell behind the run's to keep the joint rate limits, at the
    /// end (s): the approach took this much longer than `task.duration`.
    pub path_delay: f64,
    /// The time the clock ran slow (s).
    pub slowed_time: f64,
    /// The time the joint reference's rates were scaled down, no slowing being enough (s).
    pub rate_saturation_time: f64,
}

/// The span at the end of a run over which the relative twist is averaged (s).
pub const RELATIVE_TWIST_SPAN: f64 = 1.0;

/// The task's thresholds: 1 mm and 1 mrad.
pub const TASK_POSITION_TOLERANCE: f64 = 1e-3;
/// See [`TASK_POSITION_TOLERANCE`].
pub const TASK_ORIENTATION_TOLERANCE: f64 = 1e-3;

/// The names of the task columns, in order: the frame's true position and rotation vector
/// (world), the target's, the position error and the orientation error `log(R_dᵀ R)`, the
/// smallest singular value of the true `J*`'s task rows, and the approach's clock (s).
pub fn task_columns() -> Vec<String> {
    let mut names = Vec::new();
    for prefix in ["task", "task_d"] {
        names.extend(["x", "y", "z", "rx", "ry", "rz"].map(|a| format!("{prefix}_{a}")));
    }
    names.extend(
        [
            "task_ex", "task_ey", "task_ez", "task_erx", "task_ery", "task_erz",
        ]
        .map(String::from),
    );
    names.push("task_sigma_min".into());
    names.push("task_clock".into());
    names
}

/// Watches a task run: records [`task_columns`] at the recorded samples and computes
/// [`TaskMetrics`] at every control sample, from the true state and the plant's model (the base
/// attitude integrated as the base-motion recorder integrates it); `J*` only at the recorded
/// samples (the smallest singular value) and in the run's last second (the relative twist).
pub struct TaskMonitor<const N: usize> {
    task: CheckedTask,
    path: TaskPath,
    robot: SpatialRobot,
    every: u64,
    workspace: Box<ReducedData>,
    /// The plant's base attitude (shared with the run's recorder).
    attitude: SharedAttitude<N>,
    com: Option<Vec3>,
    position: CoordinateAccumulator,
    orientation: CoordinateAccumulator,
    /// `(|e_p|, |e_o|)` at the latest sample.
    last: Option<(f64, f64)>,
    /// The run's end time (s).
    end: f64,
    /// Sums of `|v - v_d|²` and `|w - w_d|²` and their count over [`RELATIVE_TWIST_SPAN`].
    relative: (f64, f64, u64),
    excursion: f64,
    peak_rate: f64,
    sigma_min: f64,
    clock: SharedClock,
    columns: Vec<Column>,
    /// A drifting base's system angular momentum (kg·m²/s, world axes), for the frame twist's
    /// drift term.
    drift: Option<Vec3>,
}

impl<const N: usize> TaskMonitor<N> {
    /// A monitor of `task` along `path` on the plant `robot`, recording every `every`-th sample,
    /// with the approach on the layer's `clock`.
    pub fn new(
        task: &CheckedTask, path: TaskPath, robot: &SpatialRobot, every: u64, end: f64,
        clock: SharedClock,
    ) -> Self {
        let settings = |delta| MetricSettings {
            delta,
            window_start: 0.0,
            window_end: end,
        };
        Self {
            task: task.clone(),
            path,
            robot: robot.clone(),
            every: every.max(1),
            workspace: Box::new(ReducedData::new()),
            attitude: SharedAttitude::new(robot.model()),
            com: None,
            position: CoordinateAccumulator::new(settings(TASK_POSITION_TOLERANCE)),
            orientation: CoordinateAccumulator::new(settings(TASK_ORIENTATION_TOLERANCE)),
            last: None,
            end,
            relative: (0.0, 0.0, 0),
            excursion: 0.0,
            peak_rate: 0.0,
            sigma_min: f64::INFINITY,
            clock,
            columns: task_columns()
                .into_iter()
                .map(|name| Column {
                    name,
                    values: Vec::new(),
                })
                .collect(),
            drift: None,
        }
    }

    /// The monitor of a drifting base whose system angular momentum is `h0` (kg·m²/s, world
    /// axes): the frame's true twist is `J* qdot` plus the drift term.
    pub fn set_drift(&mut self, h0: Vec3) {
        self.drift = Some(h0);
    }

    /// The metrics; `None` before the first sample.
    pub fn metrics(&self) -> Option<TaskMetrics> {
        let (p, o) = self.last?;
        let (v2, w2, count) = self.relative;
        let rms = |sum: f64| (count > 0).then(|| (sum / count as f64).sqrt());
        let (v, w) = (rms(v2), rms(w2));
        let pose = self.task.coordinates == TaskCoordinates::Pose;
        let clock = self.clock.get();
        let samples = |n: u64| n as f64 * clock.period;
        Some(TaskMetrics {
            final_position_error: p,
            final_orientation_error: pose.then_some(o),
            position_convergence_time: self.position.finish(0).convergence_time,
            orientation_convergence_time: if pose {
                self.orientation.finish(0).convergence_time
            } else {
                None
            },
            base_attitude_excursion: self.excursion,
            base_peak_rate: self.peak_rate,
            final_relative_speed: v,
            final_relative_angular_speed: w.filter(|_| pose),
            sigma_min: self.sigma_min,
            path_delay: clock.next_delay,
            slowed_time: samples(clock.slowed),
            rate_saturation_time: samples(clock.saturated),
        })
    }

    /// Reads the plant's base attitude from `plant`, the run's integration of it, instead of
    /// integrating it again.
    pub(crate) fn share_plant_attitude(&mut self, plant: &SharedAttitude<N>) {
        self.attitude = plant.share();
    }

    /// The recorded columns.
    pub fn into_columns(self) -> Vec<Column> {
        self.columns
    }
}

impl<const N: usize> Monitor<N> for TaskMonitor<N> {
    fn needs_signals(&self, _index: u64, _is_final: bool) -> bool {
        false
    }

    fn watch(&mut self, sample: &Sample<N>) -> Result<(), MonitorError> {
        let model = self.robot.model();
        let (orientation, omega) =
            self.attitude
                .advance(sample.t, &sample.q, &sample.qdot, &sample.attitude)?;
        let frame = self.task.frame;
        let rotation = spacearm_model::spatial::quaternion_to_rotation(&orientation);
        // The base attitude's integration left the kinematics at the true joints in its
        // workspace: the frame's pose is read from there.
        let pose = self
            .attitude
            .frame_pose(&sample.q, frame, &mut self.com)
            .ok_or_else(|| MonitorError("task: the base attitude is not at this sample".into()))?;
        let (path_time, rate) = self.clock.get().at(sample.t);
        let reference = self.path.at_clock(sample.t, path_time).at_rate(rate);
        let (e_p, e_o) = task_error(&pose, &reference.pose);
        self.excursion = self.excursion.max(log_so3(&rotation).norm());
        // The base's rate (the one its attitude was integrated with; a drifting base's, the true
        // one the momentum gives at the plant's attitude).
        self.peak_rate = self.peak_rate.max(omega.norm());
        // `J*` only where a result needs it: the recorded samples (the smallest singular value)
        // and the last second (the relative twist).
        let recorded = is_recorded(sample, self.every);
        let relative = sample.t >= self.end - RELATIVE_TWIST_SPAN;
        let sigma = if recorded || relative {
            let (j6, _) = FreeFloating::<N, _>::with_workspace(model, &mut *self.workspace)
                .map(|mut f| f.task_jacobians(&sample.q, &rotation, frame))
                .map_err(|e| MonitorError(format!("task: {e}")))?
                .map_err(|e| {
                    MonitorError(format!("task: the generalized Jacobian failed ({e})"))
                })?;
            if relative {
                // The frame's twist is `J* qdot`, plus the drift term of a drifting base.
                let mut twist = j6 * sample.qdot;
                if let Some(h0) = &self.drift {
                    twist += drift_twist(model, self.workspace.spatial(), &rotation, h0, frame)
                        .map_err(|e| MonitorError(format!("task: {e}")))?;
                }
                let v = (twist.fixed_rows::<3>(0) - reference.linear_velocity).norm();
                let w = (twist.fixed_rows::<3>(3) - reference.angular_velocity).norm();
                self.relative.0 += v * v;
                self.relative.1 += w * w;
                self.relative.2 += 1;
            }
            recorded.then(|| match self.task.coordinates {
                TaskCoordinates::Pose => smallest_singular_value_below(&j6, f64::INFINITY),
                TaskCoordinates::Position => smallest_singular_value_below(
                    &j6.fixed_rows::<3>(0).into_owned(),
                    f64::INFINITY,
                ),
            })
        } else {
            None
        };
        let applied = !sample.is_final;
        self.position.push(sample.t, e_p.norm(), 0.0, 0.0, applied);
        self.orientation
            .push(sample.t, e_o.norm(), 0.0, 0.0, applied);
        self.last = Some((e_p.norm(), e_o.norm()));
        if recorded {
            let sigma = sigma.flatten().unwrap_or(f64::NAN);
            self.sigma_min = self.sigma_min.min(sigma);
            let (r, r_d) = (log_so3(&pose.rotation), log_so3(&reference.pose.rotation));
            let values = [
                &pose.translation,
                &r,
                &reference.pose.translation,
                &r_d,
                &e_p,
                &e_o,
            ]
            .into_iter()
            .flat_map(|v| v.iter().copied())
            .chain([sigma, path_time]);
            for (column, v) in self.columns.iter_mut().zip(values) {
                column.values.push(v);
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FREE: f64 = f64::INFINITY;

    #[test]
    fn rates_within_their_limits_are_left_as_they_are() {
        let full = Vector::<3>::new(0.1, -0.2, 0.05);
        let along = Vector::<3>::new(0.3, 0.3, 0.3);
        let limit = Vector::<3>::new(0.2, 0.2, FREE);
        assert_eq!(slowdown(&full, &along, &limit), (full, 0.0, false));
    }

    #[test]
    fn the_least_slowdown_puts_the_fastest_joint_on_its_limit() {
        // Joint 0 at 0.3 of 0.2 with a progress part of 0.25: u = (0.3 - 0.2) / 0.25 = 0.4.
        // Joint 1 (-0.3 of 0.25, progress -0.2) needs u = 0.25; the larger wins.
        let full = Vector::<3>::new(0.3, -0.3, 0.1);
        let along = Vector::<3>::new(0.25, -0.2, 0.5);
        let limit = Vector::<3>::new(0.2, 0.25, 0.5);
        let (qdot, u, saturated) = slowdown(&full, &along, &limit);
        assert!((u - 0.4).abs() < 1e-15, "{u}");
        assert!(!saturated);
        assert!((qdot[0] - 0.2).abs() < 1e-15);
        assert!((qdot[1] - (-0.3 + 0.2 * 0.4)).abs() < 1e-15);
        assert!((qdot[2] - (0.1 - 0.5 * 0.4)).abs() < 1e-15);
        for i in 0..3 {
            assert!(qdot[i].abs() <= limit[i], "{i}: {}", qdot[i]);
        }
        // Every joint over its limit: the same least slowdown.
        let (full, along) = (
            full.fixed_rows::<2>(0).into_owned(),
            along.fixed_rows::<2>(0),
        );
        let limit = limit.fixed_rows::<2>(0).into_owned();
        let (qdot, u, saturated) = slowdown(&full, &along.into_owned(), &limit);
        assert!((u - 0.4).abs() < 1e-15 && !saturated, "{u}");
        assert!((qdot[0] - 0.2).abs() < 1e-15, "{qdot}");
    }

    #[test]
    fn rates_no_slowdown_can_bring_within_are_scaled_down_and_said_to_be() {
        // Joint 0's excess is not the approach's (no progress part): the clock cannot help, the
        // rates are scaled down together to put it on its limit.
        let full = Vector::<2>::new(0.4, 0.1);
        let along = Vector::<2>::new(0.0, 0.1);
        let limit = Vector::<2>::new(0.2, 0.2);
        let (qdot, u, saturated) = slowdown(&full, &along, &limit);
        assert_eq!(u, 0.0);
        assert!(saturated);
        assert!((qdot[0] - 0.2).abs() < 1e-15 && (qdot[1] - 0.05).abs() < 1e-15);
        // Slowing one joint would push another past its limit (the intervals do not meet):
        // the clock slows for the first and the rates are then scaled to fit.
        // Joint 0 needs u in [0.5, 2.5], joint 1 keeps within for u in [-0.05, 0.35].
        let full = Vector::<2>::new(0.3, 0.15);
        let along = Vector::<2>::new(0.2, 1.0);
        let (qdot, u, saturated) = slowdown(&full, &along, &limit);
        assert!((u - 0.5).abs() < 1e-15 && saturated, "{u}");
        assert!((qdot[1] + 0.2).abs() < 1e-15, "{qdot}");
        assert!(qdot.iter().zip(limit.iter()).all(|(q, l)| q.abs() <= *l));
        // Stopping the clock is the most it can do.
        let full = Vector::<2>::new(0.5, 0.0);
        let along = Vector::<2>::new(0.1, 0.0);
        let (qdot, u, saturated) = slowdown(&full, &along, &limit);
        assert_eq!(u, 1.0);
        assert!(saturated && (qdot[0] - 0.2).abs() < 1e-15);
    }

    #[test]
    fn the_clock_gives_the_layers_path_time_and_then_runs_on() {
        let clock = PathClock {
            at: 2.0,
            delay: 0.25,
            rate: 0.5,
            next_delay: 0.2505,
            slowed: 3,
            saturated: 0,
            period: 1e-3,
        };
        assert_eq!(clock.at(2.0), (1.75, 0.5));
        // The final sample, one period on: the clock ran at 0.5 for that period.
        let (path, rate) = clock.at(2.001);
        assert!((path - 1.7505).abs() < 1e-12 && rate == 0.5, "{path}");
        assert_eq!(PathClock::default().at(3.0), (3.0, 1.0));
    }

    /// The task error gain of the `qddot_d` test (1/s).
    const GAIN: f64 = 0.01;

    /// With the joints on their reference (the measured joints are the layer's own `q_d`, one
    /// Euler step on) and the nominal model the plant's, the layer's `qddot_d` is the rate of
    /// its `qdot_d` where the task sees it: `J qddot_d` is `J` times the central difference of
    /// `qdot_d` over the samples on either side, along the preset reach (docs/SPEC.md §7.9;
    /// the rates of `J#`, the damping and the null-space projection are not part of `qddot_d`,
    /// so the joint-space difference is not compared). The error gain is small
    /// ([`GAIN`]): the error rate `qddot_d` uses is the continuous-time one, and the Euler-stepped
    /// loop's own differs from it by `K Tc / 2` relative (2.5e-3 at the preset's `K = 5`).
    #[test]
    fn on_its_own_path_the_layers_qddot_d_is_the_rate_of_its_qdot_d_in_task_space() {
        let scenario = crate::presets::spatial_reach().validate().unwrap();
        let mut task = scenario.task().unwrap().clone();
        task.gain = GAIN;
        let robot = scenario.robot().spatial().unwrap();
        let q0 = Vector::<7>::from_column_slice(scenario.initial().0);
        let path = task.path(robot.model(), q0.as_slice());
        let mut layer = TaskLayer::<7>::new(&task, path, robot, robot, q0, None, None);
        let published = SharedTaskSample::default();
        layer.publish_to(Rc::clone(&published));
        let period = 1e-3;
        let (mut q, mut qdot) = (q0, Vector::<7>::zeros());
        let mut samples = Vec::new();
        for k in 0..4000 {
            let t = k as f64 * period;
            let mut out = [Vector::<7>::zeros(); 3];
            let [q_d, qdot_d, qddot_d] = &mut out;
            let plant = (&q, &qdot, &[1.0, 0.0, 0.0, 0.0]);
            layer
                .update(t, period, (&q, &qdot), plant, q_d, qdot_d, qddot_d)
                .unwrap();
            let rotation = published.get().unwrap().base_rotation;
            samples.push((out, rotation));
            (q, qdot) = (out[0] + out[1] * period, out[1]);
        }
        let mut worst = 0.0f64;
        for k in (100..3900).step_by(50) {
            let ([q_d, _, qddot_d], rotation) = samples[k];
            let difference = (samples[k + 1].0[1] - samples[k - 1].0[1]) / (2.0 * period);
            let j = FreeFloating::<7>::new(robot.model())
                .unwrap()
                .generalized_jacobian(&q_d, &rotation, task.frame)
                .unwrap();
            let (analytic, numeric) = (j * qddot_d, j * difference);
            assert!(
                numeric.norm() > 1e-4,
                "t = {} s: the path accelerates",
                k as f64 * period
            );
            worst = worst.max((analytic - numeric).norm() / numeric.norm());
        }
        // Measured: 1.6e-4 (the harness's joint rates lag the attitude by one sample); 0.98
        // without `Jdot qdot_d`, 4.8e-3 with the backward difference of `qdot_d`.
        println!("largest relative gap in task space: {worst:e}");
        assert!(worst < 1e-3, "{worst:e}");
    }
}
