//! `spacearm.Model`: a robot's dynamics on numpy arrays, for any size.

use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use spacearm_model::spatial::{Pose, Vec3, quaternion_to_rotation};
use spacearm_sim::scenario::{BaseMode, CheckedScenario};

use crate::sized::{Evaluate, Op};

/// `(D, H)` as numpy arrays.
type MatrixPair<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>);

/// A frame's position and unit quaternion as numpy arrays.
type PoseArrays<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

/// A robot's dynamics ``D(q) qddot + H(q, qdot) qdot = tau`` on numpy arrays: the plant of a
/// scenario, or the controllers' nominal model (``spacearm.model(scenario, nominal=True)``).
///
/// Coordinates are the base angle then the joint angles (rad); matrices are (n, n) float64
/// arrays, vectors (n,). Inputs may be numpy arrays or sequences of numbers.
#[pyclass(module = "spacearm", name = "Model", frozen)]
pub struct Model {
    scenario: CheckedScenario,
    nominal: bool,
}

impl Model {
    /// The plant (or the nominal model) of a checked scenario.
    pub fn new(scenario: CheckedScenario, nominal: bool) -> Self {
        Self { scenario, nominal }
    }

    fn n_(&self) -> usize {
        self.scenario.n()
    }

    fn evaluate(&self, op: Op<'_>) -> PyResult<(Vec<f64>, Vec<f64>)> {
        self.scenario
            .visit(Evaluate {
                op,
                nominal: self.nominal,
            })
            .map_err(PyValueError::new_err)
    }

    fn input(&self, value: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<f64>> {
        let n = self.n_();
        let values: Vec<f64> = match value.extract::<PyReadonlyArray1<'_, f64>>() {
            Ok(a) => a.as_array().iter().copied().collect(),
            Err(_) => value.extract().map_err(|_| {
                PyValueError::new_err(format!("{name}: expected {n} values (rad, rad/s or N·m)"))
            })?,
        };
        if values.len() != n {
            return Err(PyValueError::new_err(format!(
                "{name}: expected {n} values, got {}",
                values.len()
            )));
        }
        Ok(values)
    }

    /// The frame of link `link` and the base pose from the optional arguments, for a
    /// free-floating spatial robot.
    fn frame_and_base(
        &self, link: &str, base_orientation: Option<Vec<f64>>, base_position: Option<Vec<f64>>,
    ) -> PyResult<(usize, Pose)> {
        let robot = self
            .scenario
            .robot()
            .spatial()
            .filter(|r| r.base() == BaseMode::FreeFloating);
        let Some(robot) = robot else {
            return Err(PyValueError::new_err(
                "frames: expected a spatial free-floating robot ([robot] urdf or shipped, \
                 base = \"free-floating\")",
            ));
        };
        let Some(frame) = robot.robot().frame(link) else {
            return Err(PyValueError::new_err(format!(
                "link {link:?}: expected a link of the robot ({:?})",
                robot.robot().links
            )));
        };
        let q = base_orientation.unwrap_or_else(|| vec![1.0, 0.0, 0.0, 0.0]);
        let norm = q.iter().map(|v| v * v).sum::<f64>().sqrt();
        if q.len() != 4 || !q.iter().all(|v| v.is_finite()) || (norm - 1.0).abs() > 1e-6 {
            return Err(PyValueError::new_err(format!(
                "base_orientation = {q:?}: expected a unit quaternion (w, x, y, z), norm within 1e-6 of 1"
            )));
        }
        let p = base_position.unwrap_or_else(|| vec![0.0; 3]);
        if p.len() != 3 || !p.iter().all(|v| v.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "base_position = {p:?}: expected 3 finite numbers (m, world)"
            )));
        }
        let unit = [q[0] / norm, q[1] / norm, q[2] / norm, q[3] / norm];
        Ok((
            frame,
            Pose::new(quaternion_to_rotation(&unit), Vec3::new(p[0], p[1], p[2])),
        ))
    }

    fn matrix<'py>(
        &self, py: Python<'py>, values: Vec<f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = self.n_();
        PyArray1::from_vec(py, values).reshape([n, n])
    }
}

#[pymethods]
impl Model {
    /// The number of coordinates (base first).
    #[getter]
    fn n(&self) -> usize {
        self.n_()
    }

    /// True for the controllers' nominal model, False for the plant.
    #[getter]
    fn nominal(&self) -> bool {
        self.nominal
    }

    /// The nominal model's scale: ``D0 = kappa D``, ``H0 = kappa H`` (1 for the plant and for a
    /// nominal model with its own parameters).
    #[getter]
    fn kappa(&self) -> f64 {
        if self.nominal {
            self.scenario.nominal().kappa
        } else {
            1.0
        }
    }

    /// The inertia matrix ``D(q)`` (kg·m²), shape (n, n).
    fn mass_matrix<'py>(
        &self, py: Python<'py>, q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = self.input(q, "q")?;
        self.matrix(py, self.evaluate(Op::Mass(&q))?.0)
    }

    /// The Coriolis/centrifugal matrix ``H(q, qdot)`` (kg·m²/s), shape (n, n).
    fn coriolis_matrix<'py>(
        &self, py: Python<'py>, q: &Bound<'py, PyAny>, qdot: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (q, qdot) = (self.input(q, "q")?, self.input(qdot, "qdot")?);
        self.matrix(py, self.evaluate(Op::Coriolis(&q, &qdot))?.0)
    }

    /// ``(D(q), H(q, qdot))`` in one call, computed as the built-in controllers compute them.
    fn mass_and_coriolis<'py>(
        &self, py: Python<'py>, q: &Bound<'py, PyAny>, qdot: &Bound<'py, PyAny>,
    ) -> PyResult<MatrixPair<'py>> {
        let (q, qdot) = (self.input(q, "q")?, self.input(qdot, "qdot")?);
        let (d, h) = self.evaluate(Op::Both(&q, &qdot))?;
        Ok((self.matrix(py, d)?, self.matrix(py, h)?))
    }

    /// The accelerations ``qddot = D^-1 (tau - H qdot)`` (rad/s²), shape (n,), for the total
    /// torque ``tau`` (N·m). Raises ValueError on non-finite inputs or a singular ``D``.
    fn forward_dynamics<'py>(
        &self, py: Python<'py>, q: &Bound<'py, PyAny>, qdot: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (q, qdot, tau) = (
            self.input(q, "q")?,
            self.input(qdot, "qdot")?,
            self.input(tau, "tau")?,
        );
        let qddot = self.evaluate(Op::Forward(&q, &qdot, &tau))?.0;
        Ok(PyArray1::from_vec(py, qddot))
    }

    /// The pose of link ``link``'s frame (world) at the joints ``q`` for a base at
    /// ``base_position`` (m, default the origin) with attitude ``base_orientation`` (a unit
    /// quaternion ``w, x, y, z``, world from base; default aligned with the world): the position
    /// (m), shape (3,), and the attitude as a unit quaternion ``w, x, y, z``, shape (4,). A
    /// spatial free-floating robot's only.
    #[pyo3(signature = (q, link, base_orientation=None, base_position=None))]
    fn frame_pose<'py>(
        &self, py: Python<'py>, q: &Bound<'py, PyAny>, link: &str,
        base_orientation: Option<Vec<f64>>, base_position: Option<Vec<f64>>,
    ) -> PyResult<PoseArrays<'py>> {
        let q = self.input(q, "q")?;
        let (frame, base) = self.frame_and_base(link, base_orientation, base_position)?;
        let (pose, _) = self.evaluate(Op::Frame { q: &q, frame, base })?;
        Ok((
            PyArray1::from_slice(py, &pose[..3]),
            PyArray1::from_slice(py, &pose[3..]),
        ))
    }

    /// The generalized Jacobian ``J* = J_m - J_b H_b^-1 H_bm`` of link ``link``'s frame at the
    /// joints ``q`` for the base attitude ``base_orientation`` (a unit quaternion ``w, x, y, z``,
    /// default aligned with the world), shape (6, n): rows 0-2 the linear velocity of the frame
    /// origin, rows 3-5 its angular velocity, world axes. At zero momentum the frame's twist is
    /// ``J* @ qdot``. A spatial free-floating robot's only.
    #[pyo3(signature = (q, link, base_orientation=None))]
    fn generalized_jacobian<'py>(
        &self, py: Python<'py>, q: &Bound<'py, PyAny>, link: &str,
        base_orientation: Option<Vec<f64>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = self.input(q, "q")?;
        let (frame, base) = self.frame_and_base(link, base_orientation, None)?;
        let (_, j) = self.evaluate(Op::Frame { q: &q, frame, base })?;
        PyArray1::from_vec(py, j).reshape([6, self.n_()])
    }

    fn __repr__(&self) -> String {
        format!(
            "Model(n={}, {})",
            self.n_(),
            if self.nominal {
                format!("nominal, kappa={}", self.kappa())
            } else {
                "plant".to_string()
            }
        )
    }
}
