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

/// Puts each `key => value` into the keyword arguments `kw` (in a function returning
/// `PyResult`).
macro_rules! put {
    ($kw:expr; $($k:literal => $v:expr),* $(,)?) => {{ $($kw.set_item($k, $v)?;)* }};
}

/// A path as text.
fn shown(p: &std::path::Path) -> String {
    p.display().to_string()
}

/// Every field of the variant, as keyword arguments of its exception (files as text, causes
/// as their messages): the inputs' variants here, the others in [`work_fields`].
/// ([`class_and_kind`] is the exhaustive match that a new variant must be added to.)
fn fields(e: &Error, kw: &Bound<'_, PyDict>) -> PyResult<()> {
    match e {
        Error::InFile { path, source } => {
            fields(source, kw)?;
            put!(kw; "file" => shown(path));
        }
        Error::Io { path, source } => {
            put!(kw; "file" => shown(path), "reason" => source.to_string())
        }
        Error::File { path, reason } => put!(kw; "file" => shown(path), "reason" => reason),
        Error::Output { path, why } => put!(kw; "file" => shown(path), "reason" => why.to_string()),
        Error::Template { path, source } => {
            put!(kw; "file" => shown(path), "reason" => source.to_string())
        }
        Error::Json { what, source } => put!(kw; "what" => what, "reason" => source.to_string()),
        Error::NotAnObject { what, at } => put!(kw; "what" => what, "at" => at),
        Error::Plan { what, reason } => put!(kw; "what" => what, "reason" => reason),
        Error::ModelLoad { path, message } | Error::ModelXml { path, message } => {
            put!(kw; "file" => shown(path), "reason" => message)
        }
        Error::NoModelFile { path, looked, what } => {
            put!(kw; "file" => shown(path), "looked" => shown(looked), "what" => what)
        }
        Error::ModelNotFound { file, looked } => put!(kw;
            "file" => file,
            "looked" => looked.iter().map(|p| shown(p)).collect::<Vec<_>>(),
        ),
        Error::UrdfSidecar {
            urdf,
            sidecar,
            reason,
        } => {
            put!(kw; "file" => shown(urdf), "sidecar" => shown(sidecar), "reason" => reason)
        }
        Error::Urdf { urdf, reason } => put!(kw; "file" => shown(urdf), "reason" => reason),
        Error::ModelField { field, reason } => put!(kw; "field" => field, "reason" => reason),
        Error::PathSegment {
            number,
            count,
            reason,
        } => {
            put!(kw; "segment" => number, "count" => count, "reason" => reason)
        }
        Error::Path { reason } => put!(kw; "reason" => reason),
        Error::Unreachable { s, x, y, reason } => {
            put!(kw; "s" => s, "point" => (x, y), "reason" => reason)
        }
        Error::NoPathForModel { model, folder } => {
            put!(kw; "file" => shown(model), "folder" => shown(folder))
        }
        Error::Cad(problem) => put!(kw; "reason" => problem.to_string()),
        other => work_fields(other, kw)?,
    }
    Ok(())
}

/// [`fields`] of the variants of planning, checking, simulating and settings.
fn work_fields(e: &Error, kw: &Bound<'_, PyDict>) -> PyResult<()> {
    match e {
        Error::ServoGainsMissing { joints } => put!(kw; "joint_count" => joints),
        Error::RedundancyDegree { task_rows, joints } => {
            put!(kw; "task_rows" => task_rows, "joint_count" => joints)
        }
        Error::ChainJoints { joints, lo, hi } => {
            put!(kw; "joint_count" => joints, "lo" => lo, "hi" => hi)
        }
        Error::UnsupportedSigma { sigma } => put!(kw; "sigma" => sigma.to_vec()),
        Error::Setting {
            name,
            value,
            reason,
        } => {
            put!(kw; "name" => name, "value" => value, "reason" => reason)
        }
        Error::Length {
            what,
            expected,
            got,
        } => {
            put!(kw; "name" => what, "expected" => expected, "got" => got)
        }
        Error::ServoRangeSetting { servo, source } => {
            put!(kw; "name" => "servo range", "value" => servo, "reason" => source.to_string())
        }
        Error::Infeasible { speed, s, stop } => {
            let (limit, lower, upper) = binding_of(stop);
            let joints: Vec<usize> = [lower, upper].into_iter().flatten().collect();
            put!(kw; "speed" => speed, "s" => s, "stop" => stop.to_string(), "limit" => limit,
                 "joints" => joints, "lower_joint" => lower, "upper_joint" => upper);
        }
        Error::Unvalidated { margin, reason } => put!(kw; "margin" => margin, "reason" => reason),
        Error::Check { what, k, t, detail } => {
            put!(kw; "what" => what, "sample" => k, "t" => t, "detail" => detail)
        }
        Error::Singular { q, sigma_min } => put!(kw; "q" => q, "sigma_min" => sigma_min),
        Error::SigmaSingular { q, sigma_u } => put!(kw; "q" => q, "sigma_u" => sigma_u),
        Error::OffBranch { s, rx } => put!(kw; "s" => s, "rx" => rx),
        Error::IkNotConverged {
            iterations,
            residual,
        } => {
            put!(kw; "iterations" => iterations, "residual" => residual)
        }
        Error::NonFinite { what, value } => put!(kw; "what" => what, "value" => value),
        Error::SimWarning { kind, time, info } => {
            put!(kw; "warning" => kind, "t" => time, "info" => info)
        }
        // the inputs' variants ([`fields`]) and those without fields
        _ => {}
    }
    Ok(())
}

/// The exception `class` of `redundant_plan.errors` with `message`, `kind` and the keyword
/// arguments `fill` puts (or the error that stopped making it).
fn raised(
    py: Python<'_>,
    (class, kind): (&str, &str),
    message: String,
    fill: impl FnOnce(&Bound<'_, PyDict>) -> PyResult<()>,
) -> PyErr {
    let made = || -> PyResult<Bound<'_, PyAny>> {
        let class = py.import("redundant_plan.errors")?.getattr(class)?;
        let kw = PyDict::new(py);
        kw.set_item("kind", kind)?;
        fill(&kw)?;
        class.call((message,), Some(&kw))
    };
    match made() {
        Ok(value) => PyErr::from_value(value),
        Err(failed) => failed,
    }
}

/// `e` as its Python exception (Ctrl-C as `KeyboardInterrupt`).
pub fn to_py(py: Python<'_>, e: Error) -> PyErr {
    if matches!(e, Error::Interrupted) {
        return PyKeyboardInterrupt::new_err(e.to_string());
    }
    raised(py, class_and_kind(&e), e.to_string(), |kw| fields(&e, kw))
}

/// SettingError for a value the Python API refuses itself: setting `name` = `value`, which
/// must be one of `accepted`.
pub fn setting(py: Python<'_>, name: &str, value: &str, accepted: &str) -> PyErr {
    let message = format!("invalid setting {name} = {value:?}: one of {accepted}");
    raised(py, ("SettingError", "Setting"), message, |kw| {
        put!(kw; "name" => name, "value" => value, "reason" => format!("one of {accepted}"));
        Ok(())
    })
}

/// PathError for piece `index` (from 0) of `Path.from_pieces`, which is not a line or an
/// arc as the API takes them.
pub fn bad_piece(py: Python<'_>, index: usize, message: String) -> PyErr {
    raised(py, ("PathError", "Piece"), message, |kw| {
        put!(kw; "piece" => index);
        Ok(())
    })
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
