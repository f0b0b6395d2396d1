//! Values across the boundary: Python keyword values into the TOML tables the study engine
//! reads (so that a script and a parameter file are checked alike), and the engine's JSON
//! values back into Python objects.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyBytes, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use serde_json::Value as Json;
use tipoff::Phase;

/// A Python value as TOML: bool, int, float, str, a mapping (a table) or a sequence (an
/// array); `key` names it in the error.
fn toml_value(v: &Bound<'_, PyAny>, key: &str) -> PyResult<toml::Value> {
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        return match v.extract::<i64>() {
            Ok(i) => Ok(toml::Value::Integer(i)),
            Err(_) => Err(PyValueError::new_err(format!(
                "`{key}`: the integer {v} does not fit in 64 bits"
            ))),
        };
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(v.extract()?));
    }
    if v.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(v.extract()?));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        return Ok(toml::Value::Table(table(d, key)?));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() || v.hasattr("__array__")? {
        let items = v.try_iter()?;
        let mut out = Vec::new();
        for (i, x) in items.enumerate() {
            out.push(toml_value(&x?, &format!("{key}[{i}]"))?);
        }
        return Ok(toml::Value::Array(out));
    }
    // numpy scalars and other numbers: through float.
    if let Ok(x) = v.extract::<f64>() {
        return Ok(toml::Value::Float(x));
    }
    Err(PyValueError::new_err(format!(
        "`{key}`: expected a number, a flag, a word, a table or a list, not {}",
        v.get_type().name()?
    )))
}

/// Insert `value` at the dotted `key` of `t` (`solver.rtol` goes into the table `solver`).
fn insert_dotted(t: &mut toml::Table, key: &str, value: toml::Value) -> PyResult<()> {
    match key.split_once('.') {
        None => {
            t.insert(key.to_string(), value);
            Ok(())
        }
        Some((head, rest)) => {
            let slot = t
                .entry(head.to_string())
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            match slot {
                toml::Value::Table(inner) => insert_dotted(inner, rest, value),
                _ => Err(PyValueError::new_err(format!(
                    "`{head}` is given both as a value and as a table"
                ))),
            }
        }
    }
}

/// A Python mapping as a TOML table: keys are strings (dotted keys nest), `None` values are
/// left out (the parameter keeps its default). `prefix` is the table's dotted location.
pub fn table(d: &Bound<'_, PyDict>, prefix: &str) -> PyResult<toml::Table> {
    let mut t = toml::Table::new();
    for (k, v) in d.iter() {
        let k: String = k
            .extract()
            .map_err(|_| PyValueError::new_err(format!("parameter names are strings, not {k}")))?;
        if v.is_none() {
            continue;
        }
        let full = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        insert_dotted(&mut t, &k, toml_value(&v, &full)?)?;
    }
    Ok(t)
}

/// A JSON value as a Python object: numbers as int or float, `null` as `None`, objects as
/// dicts (in their order), arrays as lists.
pub fn to_py<'py>(py: Python<'py>, v: &Json) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Json::Null => py.None().into_bound(py),
        Json::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        Json::Number(n) => match (n.as_i64(), n.as_u64()) {
            (Some(i), _) if !n.is_f64() => i.into_pyobject(py)?.into_any(),
            (_, Some(u)) if !n.is_f64() => u.into_pyobject(py)?.into_any(),
            _ => PyFloat::new(py, n.as_f64().unwrap_or(f64::NAN)).into_any(),
        },
        Json::String(s) => PyString::new(py, s).into_any(),
        Json::Array(a) => {
            let items = a
                .iter()
                .map(|x| to_py(py, x))
                .collect::<PyResult<Vec<_>>>()?;
            PyList::new(py, items)?.into_any()
        }
        Json::Object(o) => {
            let d = PyDict::new(py);
            for (k, x) in o {
                d.set_item(k, to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// A number a column array holds: its numpy type and its little-endian bytes.
pub trait Element: Copy {
    /// The numpy type string (`<f8`, `<i8`, `|b1`).
    const DTYPE: &'static str;
    /// The bytes of one value.
    fn put(self, out: &mut Vec<u8>);
}

impl Element for f64 {
    const DTYPE: &'static str = "<f8";
    fn put(self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.to_le_bytes());
    }
}

impl Element for i64 {
    const DTYPE: &'static str = "<i8";
    fn put(self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.to_le_bytes());
    }
}

impl Element for bool {
    const DTYPE: &'static str = "|b1";
    fn put(self, out: &mut Vec<u8>) {
        out.push(u8::from(self));
    }
}

/// A column as `(dtype, bytes)`, which the Python layer turns into a numpy array with
/// `numpy.frombuffer` (so the extension needs no numpy headers).
pub fn array<'py, T: Element>(py: Python<'py>, v: &[T]) -> PyResult<Bound<'py, PyAny>> {
    let mut bytes = Vec::with_capacity(v.len() * 8);
    for x in v {
        x.put(&mut bytes);
    }
    Ok((T::DTYPE, PyBytes::new(py, &bytes))
        .into_pyobject(py)?
        .into_any())
}

/// `two_shoe` or `tip_off`, as the history files write the phase.
pub fn phase_name(p: Phase) -> &'static str {
    match p {
        Phase::TwoShoe => "two_shoe",
        Phase::TipOff => "tip_off",
    }
}
