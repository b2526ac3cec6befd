//! Spatial robots in a scenario (docs/SPEC.md §7.7): a URDF robot and its base mode, the model the
//! plant and the controllers see, and the base motion recorded beside the controlled coordinates.
//!
//! The plant integrates the controlled coordinates with the exact reduced model of the mode
//! (the joints of a free-floating robot at zero momentum; the attitude chart and the joints of an
//! attitude-controlled one), so the runner, the integrators and every controller work unchanged.
//! [`BaseMotion`] watches the run and records the base pose and twist, each end effector's
//! position and the system momentum: in the attitude-controlled mode these are functions of the
//! state; a free-floating base's attitude is not (the constraint is non-holonomic), so it is
//! integrated from the joint motion between control samples (docs/SPEC.md §7.7).

use std::path::Path;
use std::sync::Arc;

use serde::{Deserialize, Serialize};
use spacearm_model::spatial::chart::{attitude_from_error, right_jacobian};
use spacearm_model::spatial::{
    AttitudeControlled, FreeFloating, Motion, Pose, ReducedData, SpatialData, SpatialInertia,
    SpatialModel, Vec3, crba, frame_pose_at, kinematics, momentum_at, quaternion_to_rotation,
    zero_linear_momentum_velocity,
};
use spacearm_model::{Dynamics, Matrix, ModelError, Vector};
use spacearm_urdf::{ReadLimits, Robot};

use crate::error::InputError;
use crate::floating_attitude::SharedAttitude;
use crate::record::{Column, is_recorded};
use crate::simulation::{Monitor, MonitorError, Sample};

/// How the base of a spatial robot moves (`[robot] base = ...`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BaseMode {
    /// Only the joints are actuated; the base moves by reaction at zero momentum. The controlled
    /// coordinates are the joints.
    #[default]
    FreeFloating,
    /// A body torque on the base (reaction wheels) and the joint torques; the controlled
    /// coordinates are the base attitude's rotation vector (3) followed by the joints.
    AttitudeControlled,
}

impl BaseMode {
    /// The name used in scenario files.
    pub fn name(self) -> &'static str {
        match self {
            BaseMode::FreeFloating => "free-floating",
            BaseMode::AttitudeControlled => "attitude-controlled",
        }
    }
}

/// The robots of `examples/robots`, built into the program: `[robot] shipped = "NAME"`.
pub const SHIPPED_ROBOTS: &[(&str, &str)] = &[
    (
        "paper-2link",
        include_str!("../../../examples/robots/paper-2link.urdf"),
    ),
    (
        "satellite-7dof",
        include_str!("../../../examples/robots/satellite-7dof.urdf"),
    ),
    (
        "satellite-dual-arm",
        include_str!("../../../examples/robots/satellite-dual-arm.urdf"),
    ),
];

/// The names of [`SHIPPED_ROBOTS`].
pub fn shipped_names() -> Vec<&'static str> {
    SHIPPED_ROBOTS.iter().map(|(name, _)| *name).collect()
}

/// The most controlled coordinates a spatial scenario may have (the controllers' capacity).
pub const MAX_SPATIAL_COORDINATES: usize = spacearm_control::MAX_COORDINATES;

/// A spatial robot loaded and checked for a scenario: the URDF robot, its base mode and where it
/// came from.
#[derive(Clone, Debug)]
pub struct SpatialRobot {
    robot: Arc<Robot>,
    base: BaseMode,
    origin: String,
    end_effectors: Vec<usize>,
}

impl PartialEq for SpatialRobot {
    fn eq(&self, other: &Self) -> bool {
        self.base == other.base && self.origin == other.origin && self.model() == other.model()
    }
}

impl SpatialRobot {
    /// Loads a URDF file (`key` names the scenario key in errors, e.g. `robot.urdf`).
    pub fn from_file(path: &Path, base: BaseMode, key: &str) -> Result<Self, InputError> {
        let shown = format!("{:?}", path.display().to_string());
        // A file pinned by a sweep or a tune (crate::pinned) reads as it was pinned.
        let robot = match crate::pinned::pinned(path) {
            Some(bytes) => ReadLimits::from_env().and_then(|limits| {
                Robot::read_bytes(bytes.to_vec(), &path.display().to_string(), &limits)
            }),
            None => Robot::from_file(path),
        }
        .map_err(|e| InputError::invalid(key, &shown, format!("a loadable URDF file ({e})")))?;
        Self::new(robot, base, path.display().to_string(), key, &shown)
    }

    /// Loads one of the [`SHIPPED_ROBOTS`].
    pub fn shipped(name: &str, base: BaseMode, key: &str) -> Result<Self, InputError> {
        let shown = format!("{name:?}");
        let Some((_, text)) = SHIPPED_ROBOTS.iter().find(|(n, _)| *n == name) else {
            return Err(InputError::invalid(
                key,
                shown,
                format!("one of the shipped robots {:?}", shipped_names()),
            ));
        };
        let robot = Robot::from_urdf_str(text)
            .map_err(|e| InputError::invalid(key, &shown, format!("a loadable URDF ({e})")))?;
        Self::new(robot, base, format!("shipped:{name}"), key, &shown)
    }

    fn new(
        robot: Robot, base: BaseMode, origin: String, key: &str, shown: &str,
    ) -> Result<Self, InputError> {
        let joints = robot.model.joint_count();
        if joints == 0 {
            return Err(InputError::invalid(
                key,
                shown,
                "a robot with at least one movable joint",
            ));
        }
        let n = controlled_count(joints, base);
        if n > MAX_SPATIAL_COORDINATES {
            return Err(InputError::invalid(
                key,
                shown,
                format!(
                    "a robot of at most {MAX_SPATIAL_COORDINATES} controlled coordinates (this one \
                     has {joints} joints, so {n} in the {} mode)",
                    base.name()
                ),
            ));
        }
        // End effectors: leaf links that move with a joint (not those fixed to the base, such
        // as an antenna).
        let end_effectors = robot
            .leaf_links()
            .iter()
            .filter_map(|link| robot.frame(link))
            .filter(|&frame| robot.model.frames()[frame].body != 0)
            .collect();
        Ok(Self {
            robot: Arc::new(robot),
            base,
            origin,
            end_effectors,
        })
    }

    /// The loaded robot (names, bodies, joints).
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The rigid-body model.
    pub fn model(&self) -> &SpatialModel {
        &self.robot.model
    }

    /// The base mode.
    pub fn base(&self) -> BaseMode {
        self.base
    }

    /// Where the robot came from: the file's path, or `shipped:NAME`.
    pub fn origin(&self) -> &str {
        &self.origin
    }

    /// Number of controlled coordinates: the joints, plus 3 for an attitude-controlled base.
    pub fn n(&self) -> usize {
        controlled_count(self.model().joint_count(), self.base)
    }

    /// Names of the controlled coordinates in order: `base_rx, base_ry, base_rz` (the attitude
    /// chart, attitude-controlled mode only), then the joints in file order.
    pub fn coordinate_names(&self) -> Vec<String> {
        let mut names = Vec::with_capacity(self.n());
        if self.base == BaseMode::AttitudeControlled {
            names.extend(["base_rx", "base_ry", "base_rz"].map(String::from));
        }
        names.extend(self.robot.coordinates.iter().cloned());
        names
    }

    /// The end effectors (links without a child joint that move with a joint), in file order:
    /// `ee{k}` in the record.
    pub fn end_effector_links(&self) -> Vec<&str> {
        self.end_effectors
            .iter()
            .map(|&f| self.robot.links[f].as_str())
            .collect()
    }

    /// The exact model of the mode, for the plant and an exact nominal model.
    pub fn dynamics(&self) -> SpatialDynamics {
        SpatialDynamics {
            robot: Arc::clone(&self.robot),
            base: self.base,
            workspace: Box::new(ReducedData::new()),
        }
    }

    /// The same robot with every body's mass scaled by `1 + mass_error[i]` and its rotational
    /// inertia about its centre of mass by `1 + inertia_error[i]` (bodies in model order, base
    /// first; centres of mass, joints and frames unchanged): a perturbed nominal model.
    pub fn perturbed(
        &self, mass_error: &[f64], inertia_error: &[f64],
    ) -> Result<SpatialRobot, InputError> {
        let scale = |i: usize, b: &SpatialInertia| {
            SpatialInertia::from_mass_com_inertia(
                b.mass * (1.0 + mass_error[i]),
                b.com(),
                b.inertia_about_com() * (1.0 + inertia_error[i]),
            )
        };
        let source = self.model();
        let bodies = source.bodies();
        let mut model = SpatialModel::new(scale(0, &bodies[0].inertia));
        let built: Result<(), _> = bodies.iter().enumerate().skip(1).try_for_each(|(i, b)| {
            model
                .add_body(
                    b.parent,
                    b.placement,
                    b.joint.kind,
                    b.joint.axis,
                    b.coordinate,
                    scale(i, &b.inertia),
                )
                .map(|_| ())
        });
        let built = built.and_then(|()| {
            source
                .frames()
                .iter()
                .try_for_each(|f| model.add_frame(f.body, f.placement).map(|_| ()))
        });
        let model = built.and_then(|()| model.finish()).map_err(|e| {
            InputError::invalid(
                "nominal",
                "perturbed",
                format!("errors that leave a valid model ({e})"),
            )
        })?;
        let mut robot = (*self.robot).clone();
        robot.model = model;
        Ok(SpatialRobot {
            robot: Arc::new(robot),
            base: self.base,
            origin: format!("{} (perturbed)", self.origin),
            end_effectors: self.end_effectors.clone(),
        })
    }
}

fn controlled_count(joints: usize, base: BaseMode) -> usize {
    match base {
        BaseMode::FreeFloating => joints,
        BaseMode::AttitudeControlled => joints + 3,
    }
}

/// A spatial robot's model as the plant and the controllers see it (docs/SPEC.md §7.3–7.4): the
/// free-floating joint-space model at zero momentum, or the attitude-controlled model in the
/// rotation-vector chart centred on the world frame. Shares its rigid-body model and owns the
/// workspace it evaluates on, built once with the value (a clone gets its own copy) and reused by
/// every evaluation.
#[derive(Clone)]
pub struct SpatialDynamics {
    robot: Arc<Robot>,
    base: BaseMode,
    workspace: Box<ReducedData>,
}

impl std::fmt::Debug for SpatialDynamics {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SpatialDynamics")
            .field("robot", &self.robot)
            .field("base", &self.base)
            .finish_non_exhaustive()
    }
}

impl PartialEq for SpatialDynamics {
    fn eq(&self, other: &Self) -> bool {
        self.base == other.base && self.model() == other.model()
    }
}

/// The chart's reference attitude: the world frame.
pub(crate) const IDENTITY: [f64; 4] = [1.0, 0.0, 0.0, 0.0];

impl SpatialDynamics {
    /// The rigid-body model.
    pub fn model(&self) -> &SpatialModel {
        &self.robot.model
    }

    /// The base mode.
    pub fn base(&self) -> BaseMode {
        self.base
    }

    /// Runs `f` on the reduced model of the mode for `N` coordinates, on this value's workspace;
    /// `None` when `N` does not fit the robot (which a checked scenario rules out).
    #[inline]
    fn with<const N: usize, R>(&mut self, f: impl FnOnce(&mut dyn Dynamics<N>) -> R) -> Option<R> {
        let (model, workspace) = (&self.robot.model, &mut *self.workspace);
        match self.base {
            BaseMode::FreeFloating => FreeFloating::<N, _>::with_workspace(model, workspace)
                .ok()
                .map(|mut m| f(&mut m)),
            BaseMode::AttitudeControlled => {
                AttitudeControlled::<N, _>::with_workspace(model, IDENTITY, workspace)
                    .ok()
                    .map(|mut m| f(&mut m))
            }
        }
    }
}

impl<const N: usize> Dynamics<N> for SpatialDynamics {
    // A size that does not fit the robot (ruled out by a checked scenario) gives NaN, which the
    // runner stops on, rather than stale values.
    fn mass_matrix(&mut self, q: &Vector<N>, d: &mut Matrix<N>) {
        if self.with::<N, _>(|m| m.mass_matrix(q, d)).is_none() {
            d.fill(f64::NAN);
        }
    }
    fn coriolis_matrix(&mut self, q: &Vector<N>, qdot: &Vector<N>, h: &mut Matrix<N>) {
        if self
            .with::<N, _>(|m| m.coriolis_matrix(q, qdot, h))
            .is_none()
        {
            h.fill(f64::NAN);
        }
    }
    fn mass_and_coriolis(
        &mut self, q: &Vector<N>, qdot: &Vector<N>, d: &mut Matrix<N>, h: &mut Matrix<N>,
    ) {
        if self
            .with::<N, _>(|m| m.mass_and_coriolis(q, qdot, d, h))
            .is_none()
        {
            d.fill(f64::NAN);
            h.fill(f64::NAN);
        }
    }
    fn mass_and_bias(
        &mut self, q: &Vector<N>, qdot: &Vector<N>, d: &mut Matrix<N>, b: &mut Vector<N>,
    ) {
        if self
            .with::<N, _>(|m| m.mass_and_bias(q, qdot, d, b))
            .is_none()
        {
            d.fill(f64::NAN);
            b.fill(f64::NAN);
        }
    }
    /// Both reduced models compute their bias by Newton–Euler.
    fn direct_bias(&self) -> bool {
        true
    }
    fn acceleration(
        &mut self, q: &Vector<N>, qdot: &Vector<N>, tau: &Vector<N>, qddot: &mut Vector<N>,
    ) -> Result<(), ModelError> {
        self.with::<N, _>(|m| m.acceleration(q, qdot, tau, qddot))
            .unwrap_or(Err(ModelError::NotPositiveDefinite))
    }
}

/// The names of the columns [`BaseMotion`] records for `robot`, in order: the base position
/// (m, world), attitude quaternion (world from base, scalar first) and angular velocity (rad/s,
/// base frame), each end effector's position (m, world), and the system's linear momentum
/// (kg·m/s, world) and angular momentum about its centre of mass (kg·m²/s, world).
pub fn base_motion_columns(robot: &SpatialRobot) -> Vec<String> {
    let mut names: Vec<String> = [
        "base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz", "base_wx",
        "base_wy", "base_wz",
    ]
    .map(String::from)
    .to_vec();
    for k in 0..robot.end_effectors.len() {
        names.extend(["x", "y", "z"].map(|a| format!("ee{k}_{a}")));
    }
    names.extend(["p_x", "p_y", "p_z", "L_x", "L_y", "L_z"].map(String::from));
    names
}

/// The base pose with attitude `orientation` (world from base) that keeps the system centre of
/// mass at `com` (world), after [`kinematics`] and [`crba`] (or its first pass,
/// [`composite_inertias`](spacearm_model::spatial::composite_inertias)) at the joint positions; the first call
/// fixes `com` with the base at the world origin (a zero linear momentum keeps it there).
pub(crate) fn centred_base(
    data: &SpatialData, orientation: &[f64; 4], com: &mut Option<Vec3>,
) -> Pose {
    let c_local = data.system_inertia().com();
    let rotation = quaternion_to_rotation(orientation);
    let com = *com.get_or_insert(rotation * c_local);
    Pose::new(rotation, com - rotation * c_local)
}

/// Watches a spatial robot's run and records its base motion, end effectors and momentum at the
/// recorded samples ([`base_motion_columns`]), from the true state.
///
/// The base starts at the world origin. In the attitude-controlled mode its attitude is the
/// chart's (`exp([θ]×)`); in the free-floating mode it starts aligned with the world and is
/// integrated over each control period by RK4 on `Q̇ = ½ Q ⊗ (0, ω(t))`, with `ω` the zero-momentum
/// base rate at the joint state interpolated between the samples by cubic Hermite interpolation
/// (docs/SPEC.md §7.7). The base position follows from the fixed system centre of mass.
#[derive(Clone)]
pub struct BaseMotion<const N: usize> {
    robot: SpatialRobot,
    every: u64,
    data: Box<SpatialData>,
    orientation: [f64; 4],
    attitude: SharedAttitude<N>,
    /// The system centre of mass (world), fixed by the zero linear momentum.
    com: Option<Vec3>,
    columns: Vec<Column>,
}

impl<const N: usize> BaseMotion<N> {
    /// A recorder for `robot` keeping every `every`-th sample (and the final one), like the
    /// run's [`Recorder`](crate::Recorder), with room for `periods` control periods.
    pub fn new(robot: &SpatialRobot, every: u64, periods: u64) -> Self {
        let every = every.max(1);
        let capacity = (periods / every) as usize + 2;
        let columns = base_motion_columns(robot)
            .into_iter()
            .map(|name| Column {
                name,
                values: Vec::with_capacity(capacity),
            })
            .collect();
        Self {
            robot: robot.clone(),
            every,
            data: Box::new(SpatialData::new()),
            orientation: IDENTITY,
            attitude: SharedAttitude::new(&robot.robot.model),
            com: None,
            columns,
        }
    }

    /// The same recorder for a drifting free-floating base whose system angular momentum is `h0`
    /// (kg·m²/s, world axes): its attitude is the plant's ([`Sample::attitude`]), its rate the
    /// one the momentum implies there (docs/SPEC.md §7.7).
    pub fn drifting(mut self, h0: Vec3) -> Self {
        self.attitude = SharedAttitude::drifting(&self.robot.robot.model, h0);
        self
    }

    /// The recorded columns (without the time column, which the run's record has).
    pub fn into_columns(self) -> Vec<Column> {
        self.columns
    }

    /// The last recorded row, in [`base_motion_columns`] order, taken out of the columns (NaN
    /// where nothing was recorded): for a caller that watches sample by sample and keeps no
    /// history, such as the plant FMU.
    pub fn take_last_row(&mut self) -> Vec<f64> {
        self.columns
            .iter_mut()
            .map(|column| column.values.pop().unwrap_or(f64::NAN))
            .collect()
    }

    /// The joint part of controlled coordinates or rates `x`.
    fn joints(base: BaseMode, x: &Vector<N>) -> &[f64] {
        match base {
            BaseMode::FreeFloating => x.as_slice(),
            BaseMode::AttitudeControlled => &x.as_slice()[3..],
        }
    }

    /// The free-floating base's attitude this recorder integrates, for the run's other watchers
    /// of the plant's base (a task's monitor and layer), so that it is integrated once.
    pub(crate) fn attitude(&self) -> SharedAttitude<N> {
        self.attitude.share()
    }

    /// Advances the free-floating base attitude from the previous sample to `sample`.
    fn integrate_attitude(&mut self, sample: &Sample<N>) -> Result<Vec3, MonitorError> {
        let (orientation, omega) =
            self.attitude
                .advance(sample.t, &sample.q, &sample.qdot, &sample.attitude)?;
        self.orientation = orientation;
        Ok(omega)
    }

    /// Appends one row for `sample`, whose base attitude is `self.orientation` and base angular
    /// velocity `omega` (base frame).
    fn record(&mut self, sample: &Sample<N>, omega: Vec3) -> Result<(), MonitorError> {
        let model = &self.robot.robot.model;
        let joints = Self::joints(self.robot.base, &sample.q);
        let joint_rates = Self::joints(self.robot.base, &sample.qdot);
        kinematics(model, &mut self.data, joints);
        crba(model, &mut self.data);
        // The base's linear velocity makes the linear momentum zero (for a free-floating base the
        // angular momentum is zero too, which `omega` already ensures).
        let linear = zero_linear_momentum_velocity(model, &self.data, &omega, joint_rates)
            .map_err(|_| MonitorError("base motion: the system mass block is singular".into()))?;
        let base = centred_base(&self.data, &self.orientation, &mut self.com);
        let twist = Motion::new(omega, linear);
        let momentum = momentum_at(model, &self.data, &base, &twist, joint_rates);
        let mut values: Vec<f64> = Vec::with_capacity(self.columns.len());
        values.extend(base.translation.iter());
        values.extend(self.orientation.iter());
        values.extend(omega.iter());
        for &frame in &self.robot.end_effectors {
            let pose = frame_pose_at(model, &self.data, &base, frame);
            values.extend(pose.translation.iter());
        }
        values.extend(momentum.linear.iter());
        values.extend(momentum.angular_about_com.iter());
        for (column, v) in self.columns.iter_mut().zip(values) {
            column.values.push(v);
        }
        Ok(())
    }
}

impl<const N: usize> Monitor<N> for BaseMotion<N> {
    fn needs_signals(&self, _index: u64, _is_final: bool) -> bool {
        false
    }

    fn watch(&mut self, sample: &Sample<N>) -> Result<(), MonitorError> {
        let omega = match self.robot.base {
            BaseMode::FreeFloating => self.integrate_attitude(sample)?,
            BaseMode::AttitudeControlled => {
                let theta = Vec3::new(sample.q[0], sample.q[1], sample.q[2]);
                let theta_dot = Vec3::new(sample.qdot[0], sample.qdot[1], sample.qdot[2]);
                self.orientation = attitude_from_error(&IDENTITY, &theta);
                right_jacobian(&theta) * theta_dot
            }
        };
        if is_recorded(sample, self.every) {
            self.record(sample, omega)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::SVector;
    use spacearm_model::spatial::{normalize_quaternion, quaternion_rate};
    use spacearm_test_support::rk4;

    #[test]
    fn a_size_that_does_not_fit_gives_nan_not_stale_values() {
        let robot =
            SpatialRobot::shipped("satellite-7dof", BaseMode::FreeFloating, "robot").unwrap();
        let mut model = robot.dynamics();
        // 7 joints: 5 coordinates fit neither mode.
        let (mut d, mut h) = (Matrix::<5>::identity(), Matrix::<5>::identity());
        let (q, mut qddot) = (Vector::<5>::zeros(), Vector::<5>::zeros());
        model.mass_and_coriolis(&q, &q, &mut d, &mut h);
        assert!(d.iter().chain(h.iter()).all(|v| v.is_nan()));
        assert!(model.acceleration(&q, &q, &q, &mut qddot).is_err());
        // The fitting size gives the free-floating model's matrices, each on its own.
        let q = Vector::<7>::from_fn(|i, _| 0.1 * (i as f64 + 1.0));
        let qdot = Vector::<7>::from_fn(|i, _| 0.3 - 0.05 * i as f64);
        let mut exact = FreeFloating::<7>::new(robot.model()).unwrap();
        let (mut d7, mut h7) = (Matrix::<7>::zeros(), Matrix::<7>::zeros());
        let (mut d_ref, mut h_ref) = (Matrix::<7>::zeros(), Matrix::<7>::zeros());
        model.mass_matrix(&q, &mut d7);
        model.coriolis_matrix(&q, &qdot, &mut h7);
        exact.mass_matrix(&q, &mut d_ref);
        exact.coriolis_matrix(&q, &qdot, &mut h_ref);
        assert_eq!(d7, d_ref);
        assert_eq!(h7, h_ref);
        assert!(h_ref.norm() > 0.0);
        // The controllers' route: the model's own Newton–Euler bias, bit for bit, and NaN for a
        // size that does not fit.
        assert!(Dynamics::<7>::direct_bias(&model));
        let (mut b7, mut b_ref) = (Vector::<7>::zeros(), Vector::<7>::zeros());
        model.mass_and_bias(&q, &qdot, &mut d7, &mut b7);
        exact.mass_and_bias(&q, &qdot, &mut d_ref, &mut b_ref);
        assert_eq!((d7, b7), (d_ref, b_ref));
        assert_eq!(b_ref, exact.bias(&q, &qdot));
        let (mut d5, mut b5) = (Matrix::<5>::identity(), Vector::<5>::zeros());
        let q5 = Vector::<5>::zeros();
        model.mass_and_bias(&q5, &q5, &mut d5, &mut b5);
        assert!(d5.iter().chain(b5.iter()).all(|v| v.is_nan()));
    }

    #[test]
    fn a_spatial_robot_keeps_its_base_and_origin_and_compares_all_three() {
        let load = |name, base| SpatialRobot::shipped(name, base, "robot").unwrap();
        let arm = load("satellite-7dof", BaseMode::FreeFloating);
        let held = load("satellite-7dof", BaseMode::AttitudeControlled);
        assert_eq!(arm.base(), BaseMode::FreeFloating);
        assert_eq!(held.base(), BaseMode::AttitudeControlled);
        assert_eq!(held.dynamics().base(), BaseMode::AttitudeControlled);
        assert_eq!(arm.origin(), "shipped:satellite-7dof");
        assert_eq!(arm, load("satellite-7dof", BaseMode::FreeFloating));
        assert_ne!(arm, held);
        assert_ne!(arm, load("satellite-dual-arm", BaseMode::FreeFloating));
        // The moving joints of examples/robots/satellite-7dof.urdf in file order (its two fixed
        // joints control nothing), after the base chart's three in attitude-controlled mode.
        let joints = [
            "shoulder_roll",
            "shoulder_pitch",
            "upper_roll",
            "elbow_pitch",
            "forearm_roll",
            "wrist_pitch",
            "wrist_roll",
        ];
        assert_eq!(arm.coordinate_names(), joints);
        let held_names: Vec<&str> = ["base_rx", "base_ry", "base_rz"]
            .into_iter()
            .chain(joints)
            .collect();
        assert_eq!(held.coordinate_names(), held_names);
        assert_eq!((arm.n(), held.n()), (7, 10));

        // The same file loaded from disk: the same model under another origin.
        let path =
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/robots/satellite-7dof.urdf");
        let from_file =
            SpatialRobot::from_file(&path, BaseMode::FreeFloating, "robot.urdf").unwrap();
        assert_eq!(from_file.origin(), path.display().to_string());
        assert_eq!(from_file.model(), arm.model());
        assert_ne!(from_file, arm);

        // Two perturbed copies share their origin; a mass error tells them apart.
        let bodies = arm.model().bodies().len();
        let zeros = vec![0.0; bodies];
        let unchanged = arm.perturbed(&zeros, &zeros).unwrap();
        assert_eq!(unchanged.origin(), "shipped:satellite-7dof (perturbed)");
        assert_eq!(unchanged, arm.perturbed(&zeros, &zeros).unwrap());
        let mut mass_error = zeros.clone();
        mass_error[1] = 0.1;
        let heavier = arm.perturbed(&mass_error, &zeros).unwrap();
        assert_eq!(heavier.origin(), unchanged.origin());
        assert_eq!(heavier.base(), BaseMode::FreeFloating);
        assert_ne!(heavier, unchanged);
        // Body 2 with 10 % more mass and 20 % more inertia about its centre of mass, which
        // stays where it was; every other body as it was.
        let (mut mass_error, mut inertia_error) = (zeros.clone(), zeros.clone());
        mass_error[2] = 0.1;
        inertia_error[2] = 0.2;
        let scaled = arm.perturbed(&mass_error, &inertia_error).unwrap();
        for (i, (a, b)) in arm
            .model()
            .bodies()
            .iter()
            .zip(scaled.model().bodies())
            .enumerate()
        {
            let (a, b) = (&a.inertia, &b.inertia);
            let (mass, inertia) = if i == 2 { (1.1, 1.2) } else { (1.0, 1.0) };
            assert!((b.mass - mass * a.mass).abs() <= 1e-15 * a.mass, "body {i}");
            assert!(
                (b.com() - a.com()).norm() <= 1e-15 * (1.0 + a.com().norm()),
                "body {i}"
            );
            let expected = a.inertia_about_com() * inertia;
            assert!(
                (b.inertia_about_com() - expected).norm() <= 1e-12 * expected.norm(),
                "body {i}"
            );
        }

        // The dynamics compare base and model, not the origin.
        assert_eq!(from_file.dynamics(), arm.dynamics());
        assert_ne!(heavier.dynamics(), unchanged.dynamics());
        assert_ne!(arm.dynamics(), held.dynamics());
    }

    /// A sample of the joint path `q(t) = q0 + v t + c t²` (free-floating: joints only).
    fn on_path(t: f64) -> Sample<7> {
        let q0 = Vector::<7>::from_fn(|i, _| 0.2 * i as f64 - 0.5);
        let v = Vector::<7>::from_fn(|i, _| if i % 2 == 0 { 1.5 } else { -1.2 });
        let c = Vector::<7>::from_fn(|i, _| 0.8 - 0.3 * i as f64);
        Sample {
            t,
            q: q0 + v * t + c * (t * t),
            qdot: v + c * (2.0 * t),
            ..Sample::default()
        }
    }

    #[test]
    fn the_free_floating_attitude_step_is_fourth_order() {
        // One step of the recorded attitude over [0, h], against Q' = Q (0, w(t)) / 2 integrated
        // by the tests' reference RK4 on 2000 substeps, with w(t) the zero-momentum base rate
        // along the same path. The joint path is quadratic, so the step's cubic Hermite midpoint is exact
        // and what is left is the step's own error: O(h^5), 32 times smaller at half the step.
        // A slip in one stage weight leaves an O(h^4) error or worse, which halves the ratio.
        let robot =
            SpatialRobot::shipped("satellite-7dof", BaseMode::FreeFloating, "robot").unwrap();
        let mut rates = crate::floating_attitude::FloatingAttitude::<7>::new();
        let mut rate_at = |t: f64| {
            let s = on_path(t);
            rates.rate(robot.model(), &s.q, &s.qdot).unwrap()
        };
        let mut error = |h: f64| {
            let substeps = 2000;
            let dt = h / substeps as f64;
            let mut rate = |t: f64, q: &SVector<f64, 4>| {
                SVector::from(quaternion_rate(&(*q).into(), &rate_at(t)))
            };
            let mut exact = SVector::from(IDENTITY);
            for k in 0..substeps {
                exact = rk4(&mut rate, k as f64 * dt, dt, &exact);
            }
            let exact = normalize_quaternion(&exact.into());
            let mut motion = BaseMotion::<7>::new(&robot, 1, 1);
            motion.integrate_attitude(&on_path(0.0)).unwrap();
            motion.integrate_attitude(&on_path(h)).unwrap();
            let turned = 2.0 * exact[0].acos();
            let gap = (0..4).fold(0.0f64, |m, i| {
                m.max((motion.orientation[i] - exact[i]).abs())
            });
            (gap, turned)
        };
        let (coarse, turned) = error(0.1);
        let (fine, _) = error(0.05);
        println!("turned {turned:.3} rad; step error {coarse:e} at 0.1 s, {fine:e} at 0.05 s");
        assert!(turned > 0.05, "the base turns: {turned} rad");
        // Measured: 3.9e-7 and 1.35e-8, a ratio of 29 (the base turns 0.077 rad); with the third
        // stage's `0.5 * h` made `0.5 + h` or `0.5 / h`, 21.6 and 9.2.
        assert!(coarse / fine > 24.0, "error ratio {}", coarse / fine);
    }
}
