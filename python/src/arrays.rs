//! Conversions to Python: per-sample tables as numpy float64 arrays (one row per sample), made
//! once per object and read-only ([`Cached`]: a loop over `plan.q[k]` copies nothing), and the
//! library's reports (serde) as plain dicts.

use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;

/// Rows (samples x n) as a 2-D float64 array.
pub fn table<'py>(py: Python<'py>, rows: &[Vec<f64>]) -> PyResult<Bound<'py, PyArray2<f64>>> {
    PyArray2::from_vec2(py, rows).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// A column (samples) as a 1-D float64 array.
pub fn column<'py>(py: Python<'py>, values: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, values)
}

/// Anything the library serialises (a check's report, a run's summary) as the dict `json`
/// reads from its JSON.
pub fn dict<'py>(py: Python<'py>, value: &impl serde::Serialize) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(value).map_err(|e| PyValueError::new_err(e.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// An array made on first access and handed out as the same read-only array at every access
/// after (the object it belongs to is immutable).
pub struct Cached(PyOnceLock<Py<PyAny>>);

impl Default for Cached {
    fn default() -> Cached {
        Cached(PyOnceLock::new())
    }
}

/// `array` made read-only.
fn frozen<T>(array: Bound<'_, T>) -> PyResult<Py<PyAny>> {
    let any = array.into_any();
    any.getattr("flags")?.setattr("writeable", false)?;
    Ok(any.unbind())
}

impl Cached {
    /// The array `make` makes, made read-only on first access and the same after.
    fn get<'py, T>(
        &self,
        py: Python<'py>,
        make: impl FnOnce() -> PyResult<Bound<'py, T>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let made = self.0.get_or_try_init(py, || frozen(make()?))?;
        Ok(made.bind(py).clone())
    }
    /// The 2-D array of `rows` (samples x n), made once.
    pub fn table<'py>(&self, py: Python<'py>, rows: &[Vec<f64>]) -> PyResult<Bound<'py, PyAny>> {
        self.get(py, || table(py, rows))
    }
    /// The 1-D array of `values` (samples), made once.
    pub fn column<'py>(&self, py: Python<'py>, values: &[f64]) -> PyResult<Bound<'py, PyAny>> {
        self.get(py, || Ok(column(py, values)))
    }
}
