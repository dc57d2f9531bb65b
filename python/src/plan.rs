//! `Robot`, `Path`, `Plan` and `plan()`: the arm of a model file, a hand path, planning with
//! the independent check, and the plan's samples as numpy arrays.

use crate::arrays::{column, dict, table};
use crate::errors::IntoPy;
use crate::progress::PyProgress;
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use redundant_plan::output::OutFile;
use redundant_plan::robot::CheckReport;
use redundant_plan::{HandPath, Method, PlannerConfig};
use std::path::{Path as FsPath, PathBuf};

/// An arm with one redundant DOF, read from its model (MJCF, or URDF with its sidecar).
#[pyclass(module = "redundant_plan", frozen)]
pub struct Robot {
    pub(crate) file: PathBuf,
    joints: usize,
    task: String,
}

#[pymethods]
impl Robot {
    /// The arm of model file `file` (refused with ModelError when it is not an arm with one
    /// redundant DOF).
    #[staticmethod]
    fn from_file(py: Python<'_>, file: PathBuf) -> PyResult<Robot> {
        let robot = redundant_plan::robot::load_file(&file).py_err(py)?;
        Ok(Robot {
            joints: robot.joints(),
            task: robot.task().name().to_string(),
            file,
        })
    }
    /// The model file.
    #[getter]
    fn file(&self) -> PathBuf {
        self.file.clone()
    }
    /// Joints n.
    #[getter]
    fn joints(&self) -> usize {
        self.joints
    }
    /// The task the hand follows: "planar" (m = 2), "axis" (5), "pose" (6).
    #[getter]
    fn task(&self) -> &str {
        &self.task
    }
    /// What the model declares and how the arm meets `path` (the text of `plan --info`).
    fn info(&self, py: Python<'_>, path: &Path) -> PyResult<String> {
        let robot = redundant_plan::robot::load_file(&self.file).py_err(py)?;
        robot
            .summary(&self.file.display().to_string(), &path.inner)
            .py_err(py)
    }
    fn __repr__(&self) -> String {
        format!(
            "Robot({:?}, joints={}, task={:?})",
            self.file.display().to_string(),
            self.joints,
            self.task
        )
    }
}

/// A hand path: lines and arcs in the path plane, m.
#[pyclass(module = "redundant_plan", frozen)]
pub struct Path {
    pub(crate) inner: HandPath,
}

#[pymethods]
impl Path {
    /// The path in `file`: a JSON spec, G-code (.nc, .gcode, .ngc) or DXF; `fillet` (m) rounds
    /// a drawing's square corners by arcs of that radius.
    #[staticmethod]
    #[pyo3(signature = (file, fillet=None))]
    fn from_file(py: Python<'_>, file: PathBuf, fillet: Option<f64>) -> PyResult<Path> {
        let inner = redundant_plan::read_path(&file, fillet).py_err(py)?;
        Ok(Path { inner })
    }
    /// The path of a JSON spec given as text (the format of paths/*.json).
    #[staticmethod]
    fn from_json(py: Python<'_>, text: &str) -> PyResult<Path> {
        let inner = HandPath::from_json(text, "the path").py_err(py)?;
        Ok(Path { inner })
    }
    /// The path's name (None when its file gives none).
    #[getter]
    fn name(&self) -> Option<String> {
        self.inner.spec.name.clone()
    }
    /// Length L, m.
    #[getter]
    fn length(&self) -> f64 {
        self.inner.length
    }
    /// The model file it is made for (its `model`, else models/arm3.xml).
    #[getter]
    fn model(&self) -> PathBuf {
        self.inner.model_file(None)
    }
    fn __repr__(&self) -> String {
        let name = self.inner.spec.name.as_deref().unwrap_or("");
        format!("Path({name:?}, length={:.4} m)", self.inner.length)
    }
}

/// The method of a name ("optimal", "proposed", "previous", "ra0").
pub(crate) fn method_of(name: &str) -> PyResult<Method> {
    let all = [
        Method::Optimal,
        Method::Proposed,
        Method::Previous,
        Method::Ra0,
    ];
    all.into_iter().find(|m| m.name() == name).ok_or_else(|| {
        PyValueError::new_err(format!(
            "method {name:?}: expected one of optimal, proposed, previous, ra0"
        ))
    })
}

/// A planned motion: every sample's state, and the check made when it was planned.
#[pyclass(module = "redundant_plan", frozen)]
pub struct Plan {
    pub(crate) inner: redundant_plan::Plan,
    /// Where it was read from or saved to (its model is looked for from there).
    pub(crate) file: Option<PathBuf>,
    report: Option<CheckReport>,
}

impl Plan {
    /// A plan just made (its check's report, when one was made).
    pub(crate) fn planned(inner: redundant_plan::Plan, report: Option<CheckReport>) -> Plan {
        Plan {
            inner,
            file: None,
            report,
        }
    }

    /// The model file the plan was made for (`given`, else found from its file, else from the
    /// working folder).
    pub(crate) fn model_file(&self, py: Python<'_>, given: Option<&FsPath>) -> PyResult<PathBuf> {
        let from = self
            .file
            .clone()
            .unwrap_or_else(|| PathBuf::from("plan.json"));
        self.inner.locate_model(&from, given).py_err(py)
    }
}

#[pymethods]
impl Plan {
    /// The plan in file `file` (as `plan` writes it; refused with PlanFileError when edited).
    #[staticmethod]
    fn load(py: Python<'_>, file: PathBuf) -> PyResult<Plan> {
        let inner = redundant_plan::Plan::read(&file).py_err(py)?;
        Ok(Plan {
            inner,
            file: Some(file),
            report: None,
        })
    }
    /// Writes the plan to `file` as `plan` writes it (byte for byte), whole or not at all.
    fn save(&self, py: Python<'_>, file: PathBuf) -> PyResult<()> {
        let out = OutFile::new(&file).py_err(py)?;
        self.inner.write_to(&out).py_err(py)
    }
    /// The plan as the JSON text `save` writes.
    fn to_json(&self, py: Python<'_>) -> PyResult<String> {
        self.inner.to_json().py_err(py)
    }
    /// The independent check by MuJoCo (`plan --check`): its report as a dict; CheckError
    /// when the plan fails it. `model`: the model file (default: the one it was made for).
    #[pyo3(signature = (model=None))]
    fn check<'py>(&self, py: Python<'py>, model: Option<PathBuf>) -> PyResult<Bound<'py, PyAny>> {
        let file = self.model_file(py, model.as_deref())?;
        let report = py
            .detach(|| redundant_plan::robot::load_file(&file)?.check(&self.inner, &file))
            .py_err(py)?;
        dict(py, &report)
    }
    /// The check made when planning (a dict; None for a plan read from a file).
    #[getter]
    fn planned_check<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.report.as_ref().map(|r| dict(py, r)).transpose()
    }
    /// Constant hand speed of the path phase, m/s.
    #[getter]
    fn hand_speed(&self) -> f64 {
        self.inner.hand_speed
    }
    /// The method that made it.
    #[getter]
    fn method(&self) -> String {
        self.inner.method.clone()
    }
    /// Fraction of tau_lim held back while planning.
    #[getter]
    fn margin(&self) -> f64 {
        self.inner.torque_margin
    }
    /// Sample period, s.
    #[getter]
    fn dt(&self) -> f64 {
        self.inner.dt
    }
    /// Joints n.
    #[getter]
    fn joints(&self) -> usize {
        self.inner.joints()
    }
    /// Time of each sample (samples), s.
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        column(py, &self.inner.t)
    }
    /// Arc length of each sample (samples), m (below 0 and past L on the ramps).
    #[getter]
    fn s<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        column(py, &self.inner.s)
    }
    /// Phase of each sample: "ramp_in", "path" or "ramp_out".
    #[getter]
    fn phase(&self) -> Vec<&'static str> {
        use redundant_plan::plan::Phase;
        let name = |p: &Phase| match p {
            Phase::RampIn => "ramp_in",
            Phase::Path => "path",
            Phase::RampOut => "ramp_out",
        };
        self.inner.phase.iter().map(name).collect()
    }
    /// Joint angles (samples x n), rad.
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        table(py, &self.inner.q)
    }
    /// Joint velocities (samples x n), rad/s.
    #[getter]
    fn qd<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        table(py, &self.inner.qd)
    }
    /// Joint accelerations (samples x n), rad/s^2.
    #[getter]
    fn qdd<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        table(py, &self.inner.qdd)
    }
    /// Planned joint torques (samples x n), N m.
    #[getter]
    fn tau<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        table(py, &self.inner.tau)
    }
    /// Redundant pose Rx (samples), rad.
    #[getter]
    fn rx<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        column(py, &self.inner.rx)
    }
    /// Redundant velocity Rv (samples), rad/s.
    #[getter]
    fn rv<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        column(py, &self.inner.rv)
    }
    /// Redundant acceleration Ra held over each interval (samples), rad/s^2.
    #[getter]
    fn ra<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        column(py, &self.inner.ra)
    }
    fn __len__(&self) -> usize {
        self.inner.len()
    }
    fn __repr__(&self) -> String {
        format!(
            "Plan(method={:?}, hand_speed={:.4} m/s, margin={}, samples={})",
            self.inner.method,
            self.inner.hand_speed,
            self.inner.torque_margin,
            self.inner.len()
        )
    }
}

/// Plans the fastest constant-hand-speed motion along `path` and checks it independently (as
/// `plan` does): on `robot` (default: the path's own model), with `method` at `margin`
/// (fraction of tau_lim held back), `bins` Rx bins (optimal) and ramps at `ramp_acceleration`
/// (m/s^2). Runs without the GIL; `progress(event, speed)` is called at each speed tried
/// (event "trying", "found", "failed"; speed m/s), and Ctrl-C or a raise in it stops
/// planning at the next speed. InfeasibleError when no speed is feasible.
#[pyfunction]
#[pyo3(signature = (path, robot=None, *, method="optimal", margin=0.1, bins=64, ramp_acceleration=2.0, progress=None))]
#[allow(clippy::too_many_arguments)]
pub fn plan(
    py: Python<'_>,
    path: &Path,
    robot: Option<&Robot>,
    method: &str,
    margin: f64,
    bins: usize,
    ramp_acceleration: f64,
    progress: Option<Py<PyAny>>,
) -> PyResult<Plan> {
    let mut config = PlannerConfig {
        method: method_of(method)?,
        bins,
        ..PlannerConfig::default()
    };
    config.search.margin = margin;
    config.search.ramp.acceleration = ramp_acceleration;
    let model = robot.map(|r| r.file.clone());
    let watch = PyProgress::new(progress);
    let planned =
        py.detach(|| redundant_plan::checked_plan(&path.inner, model.as_deref(), &config, &watch));
    if let Some(raised) = watch.raised() {
        return Err(raised);
    }
    let (inner, report) = planned.py_err(py)?;
    Ok(Plan::planned(inner, Some(report)))
}
