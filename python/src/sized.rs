//! Work on a scenario's parts built for its size (`CheckedScenario::visit`): a Python
//! controller's run and the model's evaluations.

use std::time::Instant;

use pyo3::prelude::*;
use spacearm_model::spatial::{
    FreeFloating, Pose, ReducedData, SpatialData, frame_pose_at, kinematics, rotation_to_quaternion,
};
use spacearm_model::{Dynamics, Matrix, Vector, forward_dynamics};
use spacearm_sim::run::{RunIdentity, RunOutcome, run_with};
use spacearm_sim::scenario::{Built, CheckedScenario, SizeVisitor};
use spacearm_sim::spatial::SpatialRobot;

use crate::controller::{KIND, PyController};

/// Runs a Python controller on the scenario's plant, nominal model, reference, disturbance,
/// settings and monitors, from the scenario's `[initial]` state, as the scenario's own
/// controllers run. Gives back the run and the exception that stopped it, if one did (with the
/// time of its sample, s).
pub struct RunPython<'a> {
    /// The run's label.
    pub label: &'a str,
    /// The run's result folder.
    pub folder: &'a str,
    /// The object with `update` (and `reset`).
    pub object: &'a Py<PyAny>,
}

/// A Python controller's run, or the exception that kept it from starting.
pub type PythonRun = Result<(RunOutcome, Option<(f64, PyErr)>), PyErr>;

impl SizeVisitor for RunPython<'_> {
    type Output = PythonRun;
    fn visit<const N: usize, M: Dynamics<N> + Clone + Sync>(
        self, scenario: &CheckedScenario, built: &Built<N, M>,
    ) -> PythonRun {
        let start = Instant::now();
        let mut controller =
            Python::attach(|py| PyController::<N>::new(py, self.object, self.label))?;
        controller.reset_object()?;
        // The scenario's `[initial]`, resolved when it was checked (the entries' own `initial`
        // tables are theirs alone).
        let initial = built.initial;
        let identity = RunIdentity {
            label: self.label,
            folder: self.folder,
            kind: KIND,
        };
        // This thread keeps one Python thread state for the whole run: attached once here, then
        // detached while Rust runs, every sample re-attaches cheaply (without it each sample
        // would create and destroy a thread state).
        let mut outcome = Python::attach(|py| {
            py.detach(|| run_with(scenario, built, identity, &mut controller, initial))
        });
        outcome.wall_time = start.elapsed();
        Ok((outcome, controller.error.take()))
    }
}

/// What to evaluate on a model; vectors have the scenario's length (checked by the caller).
#[derive(Clone, Copy, Debug)]
pub enum Op<'a> {
    /// `D(q)`.
    Mass(&'a [f64]),
    /// `H(q, qdot)`.
    Coriolis(&'a [f64], &'a [f64]),
    /// `D(q)` and `H(q, qdot)` in one call.
    Both(&'a [f64], &'a [f64]),
    /// `qddot = D^-1 (tau - H qdot)`.
    Forward(&'a [f64], &'a [f64], &'a [f64]),
    /// A free-floating spatial robot's frame at joints `q` for the base pose `base`: its pose
    /// (position, then the unit quaternion `w, x, y, z`, world) and its generalized Jacobian
    /// `J*` (6 × n, row-major; world axes).
    Frame {
        /// Joint positions (rad or m).
        q: &'a [f64],
        /// The frame's index in the model.
        frame: usize,
        /// The base pose (world).
        base: Pose,
    },
}

/// Evaluates [`Op`] on the plant's model or the nominal model. Matrices come back row-major;
/// the second vector is empty unless the op gives two results.
pub struct Evaluate<'a> {
    /// The operation.
    pub op: Op<'a>,
    /// The nominal model (true) or the plant (false).
    pub nominal: bool,
}

/// One or two results of an [`Op`], or the model's error.
pub type Evaluated = Result<(Vec<f64>, Vec<f64>), String>;

impl SizeVisitor for Evaluate<'_> {
    type Output = Evaluated;
    fn visit<const N: usize, M: Dynamics<N> + Clone + Sync>(
        self, scenario: &CheckedScenario, built: &Built<N, M>,
    ) -> Evaluated {
        if let Op::Frame { q, frame, base } = self.op {
            let robot = if self.nominal {
                scenario.nominal().robot.spatial()
            } else {
                scenario.robot().spatial()
            };
            return frame_at::<N>(robot.ok_or("not a spatial robot")?, q, frame, &base);
        }
        // A copy of the scenario's model for this call (the scenario is shared).
        if self.nominal {
            evaluate::<N, _>(&mut built.nominal.clone(), self.op)
        } else {
            evaluate::<N, _>(&mut built.plant.model.clone(), self.op)
        }
    }
}

/// [`Op::Frame`] on `robot`.
fn frame_at<const N: usize>(
    robot: &SpatialRobot, q: &[f64], frame: usize, base: &Pose,
) -> Evaluated {
    let model = robot.model();
    let mut data = Box::new(SpatialData::new());
    kinematics(model, &mut data, q);
    let pose = frame_pose_at(model, &data, base, frame);
    let mut workspace = Box::new(ReducedData::new());
    let j = FreeFloating::<N, _>::with_workspace(model, &mut *workspace)
        .map_err(|e| e.to_string())?
        .generalized_jacobian(&Vector::<N>::from_column_slice(q), &base.rotation, frame)
        .map_err(|e| e.to_string())?;
    let mut out: Vec<f64> = pose.translation.iter().copied().collect();
    out.extend(rotation_to_quaternion(&pose.rotation));
    let jacobian = (0..6)
        .flat_map(|r| (0..N).map(move |c| (r, c)))
        .map(|(r, c)| j[(r, c)])
        .collect();
    Ok((out, jacobian))
}

fn rows<const N: usize>(m: &Matrix<N>) -> Vec<f64> {
    let mut out = Vec::with_capacity(N * N);
    for i in 0..N {
        for j in 0..N {
            out.push(m[(i, j)]);
        }
    }
    out
}

fn evaluate<const N: usize, D: Dynamics<N>>(model: &mut D, op: Op<'_>) -> Evaluated {
    let v = |x: &[f64]| Vector::<N>::from_column_slice(x);
    let (mut d, mut h) = (Matrix::<N>::zeros(), Matrix::<N>::zeros());
    Ok(match op {
        Op::Mass(q) => {
            model.mass_matrix(&v(q), &mut d);
            (rows(&d), Vec::new())
        }
        Op::Coriolis(q, qdot) => {
            model.coriolis_matrix(&v(q), &v(qdot), &mut h);
            (rows(&h), Vec::new())
        }
        Op::Both(q, qdot) => {
            model.mass_and_coriolis(&v(q), &v(qdot), &mut d, &mut h);
            (rows(&d), rows(&h))
        }
        Op::Forward(q, qdot, tau) => {
            let mut qddot = Vector::<N>::zeros();
            forward_dynamics(model, &v(q), &v(qdot), &v(tau), &mut qddot)
                .map_err(|e| e.to_string())?;
            (qddot.as_slice().to_vec(), Vec::new())
        }
        Op::Frame { .. } => unreachable!("evaluated on the spatial robot"),
    })
}
