//! The library's [`Error`] as the Python exceptions of `redundant_plan.errors`: each carries the
//! Rust variant's name (`kind`) and its fields, never only a message.

use pyo3::exceptions::PyKeyboardInterrupt;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use redundant_plan::planner::{Binding, Stop};
use redundant_plan::Error;

/// The exception class (in `redundant_plan.errors`) a variant is raised as.
fn class_of(e: &Error) -> &'static str {
    match e {
        Error::InFile { source, .. } => class_of(source),
        Error::Infeasible { .. } => "InfeasibleError",
        Error::Check { .. } => "CheckError",
        Error::ModelLoad { .. }
        | Error::ModelCopy
        | Error::ModelXml { .. }
        | Error::NoModelFile { .. }
        | Error::ModelNotFound { .. }
        | Error::UrdfSidecar { .. }
        | Error::Urdf { .. }
        | Error::ModelField { .. }
        | Error::ServoGainsMissing { .. }
        | Error::RedundancyDegree { .. }
        | Error::ChainJoints { .. }
        | Error::UnsupportedSigma { .. } => "ModelError",
        Error::PathSegment { .. }
        | Error::Path { .. }
        | Error::Unreachable { .. }
        | Error::NoPathForModel { .. }
        | Error::Cad(_) => "PathError",
        Error::Plan { .. } => "PlanFileError",
        Error::Setting { .. } | Error::Length { .. } => "SettingError",
        Error::Json { .. } | Error::NotAnObject { .. } => "InputError",
        Error::Io { .. } | Error::Output { .. } | Error::File { .. } => "OutputError",
        _ => "RedundantPlanError",
    }
}

/// The variant's name: the first word of its `Debug` form ("Infeasible { speed: .. }").
fn kind_of(e: &Error) -> String {
    let e = match e {
        Error::InFile { source, .. } => source.as_ref(),
        e => e,
    };
    format!("{e:?}")
        .split(|c: char| !c.is_alphanumeric() && c != '_')
        .next()
        .unwrap_or_default()
        .to_string()
}

/// What bound where planning stopped: ("torque", joints from 1), ("velocity", joint), ...
fn binding_of(stop: &Stop) -> (Option<&'static str>, Vec<usize>) {
    match stop {
        Stop::Limit(Binding::Torque { lower, upper, .. }) => (
            Some("torque"),
            [lower, upper]
                .into_iter()
                .flatten()
                .map(|j| j + 1)
                .collect(),
        ),
        Stop::Limit(Binding::Velocity { joint }) => {
            (Some("velocity"), joint.iter().map(|j| j + 1).collect())
        }
        Stop::Limit(Binding::Workspace) => (Some("workspace"), Vec::new()),
        _ => (None, Vec::new()),
    }
}

/// The variant's own fields, as keyword arguments of its exception.
fn fields(e: &Error, kw: &Bound<'_, PyDict>) -> PyResult<()> {
    match e {
        Error::InFile { path, source } => {
            kw.set_item("file", path.display().to_string())?;
            fields(source, kw)?;
        }
        Error::Infeasible { speed, s, stop } => {
            let (limit, joints) = binding_of(stop);
            kw.set_item("speed", speed)?;
            kw.set_item("s", s)?;
            kw.set_item("stop", stop.to_string())?;
            kw.set_item("limit", limit)?;
            kw.set_item("joints", joints)?;
        }
        Error::Check { what, k, t, detail } => {
            kw.set_item("what", what)?;
            kw.set_item("sample", k)?;
            kw.set_item("t", t)?;
            kw.set_item("detail", detail)?;
        }
        Error::Unreachable { s, x, y, .. } => {
            kw.set_item("s", s)?;
            kw.set_item("point", (x, y))?;
        }
        Error::PathSegment { number, .. } => kw.set_item("segment", number)?,
        Error::Setting { name, value, .. } => {
            kw.set_item("name", name)?;
            kw.set_item("value", value)?;
        }
        Error::Io { path, .. } | Error::File { path, .. } | Error::Output { path, .. } => {
            kw.set_item("file", path.display().to_string())?;
        }
        _ => {}
    }
    Ok(())
}

/// `e` as its Python exception (Ctrl-C as `KeyboardInterrupt`).
pub fn to_py(py: Python<'_>, e: Error) -> PyErr {
    if matches!(e, Error::Interrupted) {
        return PyKeyboardInterrupt::new_err(e.to_string());
    }
    let made = || -> PyResult<Bound<'_, PyAny>> {
        let class = py.import("redundant_plan.errors")?.getattr(class_of(&e))?;
        let kw = PyDict::new(py);
        kw.set_item("kind", kind_of(&e))?;
        fields(&e, &kw)?;
        class.call((e.to_string(),), Some(&kw))
    };
    match made() {
        Ok(value) => PyErr::from_value(value),
        Err(failed) => failed,
    }
}

/// `Result<T, Error>` into `PyResult<T>`.
pub trait IntoPy<T> {
    /// The value, or the error as its Python exception.
    fn py_err(self, py: Python<'_>) -> PyResult<T>;
}

impl<T> IntoPy<T> for redundant_plan::Result<T> {
    fn py_err(self, py: Python<'_>) -> PyResult<T> {
        self.map_err(|e| to_py(py, e))
    }
}
