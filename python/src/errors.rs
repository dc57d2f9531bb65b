//! The library's [`Error`] as the Python exceptions of `redundant_plan.errors`: each carries the
//! Rust variant's name (`kind`) and its fields, never only a message.

use pyo3::exceptions::PyKeyboardInterrupt;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use redundant_plan::planner::{Binding, Stop};
use redundant_plan::Error;

/// The exception class (in `redundant_plan.errors`) a variant is raised as, and the variant's
/// name (`kind`); a file's error ([`Error::InFile`]) is its cause's, with the file named.
fn class_and_kind(e: &Error) -> (&'static str, &'static str) {
    const MODEL: &str = "ModelError";
    const PATH: &str = "PathError";
    const SETTING: &str = "SettingError";
    const FILE: &str = "FileError";
    const PLANNING: &str = "PlanningError";
    match e {
        Error::InFile { source, .. } => class_and_kind(source),
        Error::Io { .. } => (FILE, "Io"),
        Error::File { .. } => (FILE, "File"),
        Error::Output { .. } => (FILE, "Output"),
        Error::Template { .. } => (FILE, "Template"),
        Error::Json { .. } => ("InputError", "Json"),
        Error::NotAnObject { .. } => ("InputError", "NotAnObject"),
        Error::Plan { .. } => ("PlanFileError", "Plan"),
        Error::ModelLoad { .. } => (MODEL, "ModelLoad"),
        Error::ModelCopy => (MODEL, "ModelCopy"),
        Error::ModelXml { .. } => (MODEL, "ModelXml"),
        Error::NoModelFile { .. } => (MODEL, "NoModelFile"),
        Error::ModelNotFound { .. } => (MODEL, "ModelNotFound"),
        Error::UrdfSidecar { .. } => (MODEL, "UrdfSidecar"),
        Error::Urdf { .. } => (MODEL, "Urdf"),
        Error::ModelField { .. } => (MODEL, "ModelField"),
        Error::ServoGainsMissing { .. } => (MODEL, "ServoGainsMissing"),
        Error::RedundancyDegree { .. } => (MODEL, "RedundancyDegree"),
        Error::ChainJoints { .. } => (MODEL, "ChainJoints"),
        Error::UnsupportedSigma { .. } => (MODEL, "UnsupportedSigma"),
        Error::PathSegment { .. } => (PATH, "PathSegment"),
        Error::Path { .. } => (PATH, "Path"),
        Error::Unreachable { .. } => (PATH, "Unreachable"),
        Error::NoPathForModel { .. } => (PATH, "NoPathForModel"),
        Error::Cad(_) => (PATH, "Cad"),
        Error::Setting { .. } => (SETTING, "Setting"),
        Error::Length { .. } => (SETTING, "Length"),
        Error::ServoRangeSetting { .. } => (SETTING, "ServoRangeSetting"),
        Error::Infeasible { .. } => ("InfeasibleError", "Infeasible"),
        Error::Unvalidated { .. } => ("UnvalidatedError", "Unvalidated"),
        Error::Check { .. } => ("CheckError", "Check"),
        Error::Singular { .. } => (PLANNING, "Singular"),
        Error::SigmaSingular { .. } => (PLANNING, "SigmaSingular"),
        Error::OffBranch { .. } => (PLANNING, "OffBranch"),
        Error::IkNotConverged { .. } => (PLANNING, "IkNotConverged"),
        Error::NonFinite { .. } => (PLANNING, "NonFinite"),
        Error::SimWarning { .. } => ("SimulationError", "SimWarning"),
        Error::Interrupted => ("RedundantPlanError", "Interrupted"),
    }
}

/// What bound where planning stopped: ("torque", joint setting the lower and the upper bound
/// of Ra, from 1), ("velocity", joint), ("workspace"); none where the method names no limit
/// (optimal's empty viable set).
fn binding_of(stop: &Stop) -> (Option<&'static str>, Option<usize>, Option<usize>) {
    let one = |j: &Option<usize>| j.map(|j| j + 1);
    match stop {
        Stop::Limit(Binding::Torque { lower, upper, .. }) => {
            (Some("torque"), one(lower), one(upper))
        }
        Stop::Limit(Binding::Velocity { joint }) => (Some("velocity"), one(joint), None),
        Stop::Limit(Binding::Workspace) => (Some("workspace"), None, None),
        _ => (None, None, None),
    }
}

/// Every field of the variant, as keyword arguments of its exception (files as text, causes
/// as their messages).
fn fields(e: &Error, kw: &Bound<'_, PyDict>) -> PyResult<()> {
    macro_rules! put {
        ($($k:literal => $v:expr),* $(,)?) => {{ $(kw.set_item($k, $v)?;)* }};
    }
    let shown = |p: &std::path::Path| p.display().to_string();
    match e {
        Error::InFile { path, source } => {
            fields(source, kw)?;
            put!("file" => shown(path));
        }
        Error::Io { path, source } => put!("file" => shown(path), "reason" => source.to_string()),
        Error::File { path, reason } => put!("file" => shown(path), "reason" => reason),
        Error::Output { path, why } => put!("file" => shown(path), "reason" => why.to_string()),
        Error::Template { path, source } => {
            put!("file" => shown(path), "reason" => source.to_string())
        }
        Error::Json { what, source } => put!("what" => what, "reason" => source.to_string()),
        Error::NotAnObject { what, at } => put!("what" => what, "at" => at),
        Error::Plan { what, reason } => put!("what" => what, "reason" => reason),
        Error::ModelLoad { path, message } | Error::ModelXml { path, message } => {
            put!("file" => shown(path), "reason" => message)
        }
        Error::ModelCopy | Error::Interrupted => {}
        Error::NoModelFile { path, looked, what } => {
            put!("file" => shown(path), "looked" => shown(looked), "what" => what)
        }
        Error::ModelNotFound { file, looked } => put!(
            "file" => file,
            "looked" => looked.iter().map(|p| shown(p)).collect::<Vec<_>>(),
        ),
        Error::UrdfSidecar {
            urdf,
            sidecar,
            reason,
        } => {
            put!("file" => shown(urdf), "sidecar" => shown(sidecar), "reason" => reason)
        }
        Error::Urdf { urdf, reason } => put!("file" => shown(urdf), "reason" => reason),
        Error::ModelField { field, reason } => put!("field" => field, "reason" => reason),
        Error::ServoGainsMissing { joints } => put!("joints" => joints),
        Error::RedundancyDegree { task_rows, joints } => {
            put!("task_rows" => task_rows, "joint_count" => joints)
        }
        Error::ChainJoints { joints, lo, hi } => {
            put!("joint_count" => joints, "lo" => lo, "hi" => hi)
        }
        Error::UnsupportedSigma { sigma } => put!("sigma" => sigma.to_vec()),
        Error::PathSegment {
            number,
            count,
            reason,
        } => {
            put!("segment" => number, "count" => count, "reason" => reason)
        }
        Error::Path { reason } => put!("reason" => reason),
        Error::Unreachable { s, x, y, reason } => {
            put!("s" => s, "point" => (x, y), "reason" => reason)
        }
        Error::NoPathForModel { model, folder } => {
            put!("file" => shown(model), "folder" => shown(folder))
        }
        Error::Cad(problem) => put!("reason" => problem.to_string()),
        Error::Setting {
            name,
            value,
            reason,
        } => put!("name" => name, "value" => value, "reason" => reason),
        Error::Length {
            what,
            expected,
            got,
        } => {
            put!("name" => what, "expected" => expected, "got" => got)
        }
        Error::ServoRangeSetting { servo, source } => {
            put!("servo" => servo, "reason" => source.to_string())
        }
        Error::Infeasible { speed, s, stop } => {
            let (limit, lower, upper) = binding_of(stop);
            let joints: Vec<usize> = [lower, upper].into_iter().flatten().collect();
            put!("speed" => speed, "s" => s, "stop" => stop.to_string(), "limit" => limit,
                 "joints" => joints, "lower_joint" => lower, "upper_joint" => upper);
        }
        Error::Unvalidated { margin, reason } => put!("margin" => margin, "reason" => reason),
        Error::Check { what, k, t, detail } => {
            put!("what" => what, "sample" => k, "t" => t, "detail" => detail)
        }
        Error::Singular { q, sigma_min } => put!("q" => q, "sigma_min" => sigma_min),
        Error::SigmaSingular { q, sigma_u } => put!("q" => q, "sigma_u" => sigma_u),
        Error::OffBranch { s, rx } => put!("s" => s, "rx" => rx),
        Error::IkNotConverged {
            iterations,
            residual,
        } => {
            put!("iterations" => iterations, "residual" => residual)
        }
        Error::NonFinite { what, value } => put!("what" => what, "value" => value),
        Error::SimWarning { kind, time, info } => {
            put!("warning" => kind, "t" => time, "info" => info)
        }
    }
    Ok(())
}

/// `e` as its Python exception (Ctrl-C as `KeyboardInterrupt`).
pub fn to_py(py: Python<'_>, e: Error) -> PyErr {
    if matches!(e, Error::Interrupted) {
        return PyKeyboardInterrupt::new_err(e.to_string());
    }
    let made = || -> PyResult<Bound<'_, PyAny>> {
        let (class, kind) = class_and_kind(&e);
        let class = py.import("redundant_plan.errors")?.getattr(class)?;
        let kw = PyDict::new(py);
        kw.set_item("kind", kind)?;
        fields(&e, &kw)?;
        class.call((e.to_string(),), Some(&kw))
    };
    match made() {
        Ok(value) => PyErr::from_value(value),
        Err(failed) => failed,
    }
}

/// SettingError for a value the Python API refuses itself: setting `name` = `value`, which
/// must be one of `accepted`.
pub fn setting(py: Python<'_>, name: &str, value: &str, accepted: &str) -> PyErr {
    let message = format!("invalid setting {name} = {value:?}: one of {accepted}");
    let made = || -> PyResult<Bound<'_, PyAny>> {
        let class = py
            .import("redundant_plan.errors")?
            .getattr("SettingError")?;
        let kw = PyDict::new(py);
        kw.set_item("kind", "Setting")?;
        kw.set_item("name", name)?;
        kw.set_item("value", value)?;
        kw.set_item("reason", format!("one of {accepted}"))?;
        class.call((message,), Some(&kw))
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
