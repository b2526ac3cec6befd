//! Python values to and from TOML trees and `--set` overrides.

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use spacearm_sim::overrides::{Override, parse_override, parse_value};
use toml::{Table, Value};

use crate::errors::scenario_error;

/// A TOML value as a Python object: tables become dicts, arrays lists, dates strings.
pub fn toml_to_py<'py>(py: Python<'py>, value: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match value {
        Value::String(s) => PyString::new(py, s).into_any(),
        Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        Value::Float(f) => PyFloat::new(py, *f).into_any(),
        Value::Boolean(b) => PyBool::new(py, *b).to_owned().into_any(),
        Value::Datetime(d) => PyString::new(py, &d.to_string()).into_any(),
        Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(toml_to_py(py, item)?)?;
            }
            list.into_any()
        }
        Value::Table(table) => table_to_py(py, table)?.into_any(),
    })
}

/// A TOML table as a Python dict (keys in the table's order).
pub fn table_to_py<'py>(py: Python<'py>, table: &Table) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    for (k, v) in table {
        dict.set_item(k, toml_to_py(py, v)?)?;
    }
    Ok(dict)
}

/// A Python object as a TOML value. `path` names it in errors (`sim.duration`, `[set] key`).
///
/// bool, int, float, str, dicts with str keys, lists and tuples map to their TOML kinds; numpy
/// arrays and numpy scalars go through their `tolist()`. `None` has no TOML form.
pub fn py_to_toml(value: &Bound<'_, PyAny>, path: &str) -> PyResult<Value> {
    if value.is_instance_of::<PyBool>() {
        return Ok(Value::Boolean(value.extract()?));
    }
    if value.is_instance_of::<PyInt>() {
        return value.extract::<i64>().map(Value::Integer).map_err(|_| {
            scenario_error(format!(
                "{path}: the integer {value} does not fit in 64 bits"
            ))
        });
    }
    if value.is_instance_of::<PyFloat>() {
        return Ok(Value::Float(value.extract()?));
    }
    if let Ok(s) = value.cast::<PyString>() {
        return Ok(Value::String(s.to_cow()?.into_owned()));
    }
    if let Ok(dict) = value.cast::<PyDict>() {
        return dict_to_table(dict, path).map(Value::Table);
    }
    if value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>() {
        let mut items = Vec::new();
        for (i, item) in value.try_iter()?.enumerate() {
            items.push(py_to_toml(&item?, &format!("{path}[{i}]"))?);
        }
        return Ok(Value::Array(items));
    }
    if value.hasattr("tolist")? && !value.is_none() {
        // numpy arrays and scalars (numpy.int64 is no int subclass).
        return py_to_toml(&value.call_method0("tolist")?, path);
    }
    let kind = value.get_type().name()?;
    Err(PyTypeError::new_err(format!(
        "{}: a {kind} has no scenario-file form (expected a number, bool, str, list or dict)",
        if path.is_empty() { "value" } else { path }
    )))
}

/// A Python dict with str keys as a TOML table.
pub fn dict_to_table(dict: &Bound<'_, PyDict>, path: &str) -> PyResult<Table> {
    let mut table = Table::new();
    for (k, v) in dict.iter() {
        let key: String = k.extract().map_err(|_| {
            PyTypeError::new_err(format!(
                "{}: keys must be str, not {}",
                if path.is_empty() { "scenario" } else { path },
                k.get_type()
                    .name()
                    .map(|n| n.to_string())
                    .unwrap_or_default()
            ))
        })?;
        let child = if path.is_empty() {
            key.clone()
        } else {
            format!("{path}.{key}")
        };
        table.insert(key, py_to_toml(&v, &child)?);
    }
    Ok(table)
}

/// `set=` as overrides, in order: a mapping `{key path: value}` or an iterable of `"KEY=VALUE"`
/// strings. A str value is read as `--set` reads its VALUE (TOML, else a plain string), so
/// `{"sim.integrator": "dopri5"}` and `["sim.integrator=dopri5"]` mean the same; other values
/// are taken as themselves.
pub fn overrides(set: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<Override>> {
    let Some(set) = set.filter(|s| !s.is_none()) else {
        return Ok(Vec::new());
    };
    if let Ok(dict) = set.cast::<PyDict>() {
        let mut out = Vec::new();
        for (k, v) in dict.iter() {
            let key: String = k
                .extract()
                .map_err(|_| PyTypeError::new_err("set: keys must be str key paths"))?;
            let value = match v.cast::<PyString>() {
                Ok(s) => parse_value(s.to_cow()?.trim()),
                Err(_) => py_to_toml(&v, &key)?,
            };
            out.push(Override {
                key: key.trim().to_string(),
                value,
            });
        }
        return Ok(out);
    }
    if set.is_instance_of::<PyString>() {
        return Err(PyTypeError::new_err(
            "set: expected a dict {key path: value} or a list of \"KEY=VALUE\" strings, not a str",
        ));
    }
    let mut out = Vec::new();
    for item in set.try_iter()? {
        let item = item?;
        let text: String = item.extract().map_err(|_| {
            PyTypeError::new_err("set: expected a dict {key path: value} or \"KEY=VALUE\" strings")
        })?;
        out.push(parse_override(&text).map_err(|e| scenario_error(e.to_string()))?);
    }
    Ok(out)
}
