//! A controller written in Python, behind the simulator's [`Controller`] trait.
//!
//! Every control sample acquires the GIL, calls the object's
//! `update(t, q, qdot, q_d, qdot_d, qddot_d)` with fresh numpy arrays and reads the torques
//! back. An exception (or a reply that is not `n` numbers) stops the run: the error is kept
//! for the caller, and the simulator sees a [`ControlError`], so the run ends like any failed
//! run, with its partial record and metrics.

use numpy::{PyArray1, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use spacearm_control::{ControlError, ControlInput, Controller, Dynamics, Signals, Vector};

/// The controller's kind in result files.
pub const KIND: &str = "python";

/// The error the simulator sees when the Python side failed (the real error is kept in
/// [`PyController::error`]).
const FAILED: ControlError = ControlError::NonFiniteOutput {
    field: "python",
    index: 0,
};

/// A Python object driving the simulator through `update` (and `reset`, if it has one).
pub struct PyController<const N: usize> {
    label: String,
    update: Py<PyAny>,
    reset: Option<Py<PyAny>>,
    /// The first exception the object raised (or the first bad reply), with the time of the
    /// sample (s).
    pub error: Option<(f64, PyErr)>,
}

impl<const N: usize> PyController<N> {
    /// Wraps `object`; fails if it has no callable `update`.
    pub fn new(py: Python<'_>, object: &Py<PyAny>, label: &str) -> PyResult<Self> {
        let object = object.bind(py);
        let update = object.getattr("update")?;
        if !update.is_callable() {
            return Err(PyTypeError::new_err("controller.update is not callable"));
        }
        let reset = match object.getattr("reset") {
            Ok(r) if r.is_callable() => Some(r.unbind()),
            _ => None,
        };
        Ok(Self {
            label: label.to_string(),
            update: update.unbind(),
            reset,
            error: None,
        })
    }

    /// Calls the object's `reset()`, if it has one.
    pub fn reset_object(&mut self) -> PyResult<()> {
        match &self.reset {
            Some(reset) => Python::attach(|py| reset.call0(py).map(drop)),
            None => Ok(()),
        }
    }

    fn torque(&self, reply: &Bound<'_, PyAny>) -> PyResult<Vector<N>> {
        let mut tau = Vector::<N>::zeros();
        // Fast path: a 1-D float64 array (what numpy arithmetic returns).
        if let Ok(array) = reply.cast::<PyArray1<f64>>() {
            if array.len() != N {
                return Err(self.wrong_length(array.len()));
            }
            let view = array.readonly();
            match view.as_slice() {
                Ok(s) => tau.copy_from_slice(s),
                Err(_) => {
                    for (i, v) in view.as_array().iter().enumerate() {
                        tau[i] = *v;
                    }
                }
            }
            return Ok(tau);
        }
        let values: Vec<f64> = reply.extract().map_err(|_| {
            PyTypeError::new_err(format!(
                "controller `{}`: update() returned {}, expected {N} torques (a sequence of numbers)",
                self.label,
                reply
                    .get_type()
                    .name()
                    .map(|n| n.to_string())
                    .unwrap_or_default()
            ))
        })?;
        if values.len() != N {
            return Err(self.wrong_length(values.len()));
        }
        tau.copy_from_slice(&values);
        Ok(tau)
    }

    fn wrong_length(&self, got: usize) -> PyErr {
        PyValueError::new_err(format!(
            "controller `{}`: update() returned {got} torques, expected {N}",
            self.label
        ))
    }
}

impl<const N: usize> Controller<N> for PyController<N> {
    fn update(
        &mut self, input: &ControlInput<N>, _nominal: &mut dyn Dynamics<N>, _period: f64,
        tau: &mut Vector<N>,
    ) -> Result<(), ControlError> {
        if self.error.is_some() {
            return Err(FAILED);
        }
        let result = Python::attach(|py| {
            let array = |v: &Vector<N>| PyArray1::from_slice(py, v.as_slice());
            let args = (
                input.t,
                array(&input.q),
                array(&input.qdot),
                array(&input.q_d),
                array(&input.qdot_d),
                array(&input.qddot_d),
            );
            let reply = self.update.bind(py).call1(args)?;
            self.torque(&reply)
        });
        match result {
            Ok(out) => {
                *tau = out;
                Ok(())
            }
            Err(e) => {
                self.error = Some((input.t, e));
                Err(FAILED)
            }
        }
    }

    fn signals(&self) -> Signals<N> {
        Signals::default()
    }

    fn reset(&mut self) {
        if let Err(e) = self.reset_object() {
            self.error.get_or_insert((0.0, e));
        }
    }
}

/// The stop of a run whose Python controller raised, as `spacearm.Stop` fields (kind
/// `python`, the traceback text in `traceback`).
pub fn stop_from_exception<'py>(
    py: Python<'py>, label: &str, t: f64, error: &PyErr,
) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
    let value = error.value(py);
    let kind = value.get_type().name()?.to_string();
    let text = value.str()?.to_string();
    let traceback = py
        .import("traceback")?
        .call_method1(
            "format_exception",
            (value.get_type(), value, error.traceback(py)),
        )?
        .extract::<Vec<String>>()?
        .concat();
    let d = pyo3::types::PyDict::new(py);
    d.set_item("kind", "python")?;
    d.set_item("time", t)?;
    d.set_item("quantity", py.None())?;
    d.set_item("coordinate", py.None())?;
    d.set_item("value", py.None())?;
    d.set_item("bound", py.None())?;
    d.set_item(
        "message",
        format!("stopped at t = {t} s: controller `{label}` raised {kind}: {text}"),
    )?;
    d.set_item("traceback", traceback)?;
    Ok(d)
}
