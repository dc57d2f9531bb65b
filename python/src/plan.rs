//! `Robot`, `Path`, `Plan` and `plan()`: the arm of a model file, a hand path, planning with
//! the independent check, and the plan's samples as numpy arrays.

use crate::arrays::{dict, Cached};
use crate::errors::IntoPy;
use crate::progress::PyProgress;
use pyo3::prelude::*;
use redundant_plan::arm::Vec2;
use redundant_plan::cad::Piece;
use redundant_plan::output::OutFile;
use redundant_plan::path::{PathSpec, WorkFrame};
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
    /// The path through `pieces`, given in the path plane (m) in order (each may run either
    /// way; loose ends are refused): ("line", (x0, y0), (x1, y1)) or ("arc", (x0, y0), (x1, y1),
    /// (cx, cy), ccw) with ccw True for counter-clockwise. As a drawing: `fillet` (m) rounds
    /// square corners; `model` (a model file) and `frame` ((origin x, y, z m), (roll, pitch,
    /// yaw degrees)) say which arm and where, as a JSON spec's fields do.
    #[staticmethod]
    #[pyo3(signature = (pieces, *, name="path", fillet=None, model=None, frame=None))]
    fn from_pieces(
        py: Python<'_>,
        pieces: Vec<Bound<'_, PyAny>>,
        name: &str,
        fillet: Option<f64>,
        model: Option<PathBuf>,
        frame: Option<([f64; 3], [f64; 3])>,
    ) -> PyResult<Path> {
        let pieces = pieces
            .iter()
            .enumerate()
            .map(|(i, p)| piece_of(py, i, p))
            .collect::<PyResult<Vec<Piece>>>()?;
        let joined = redundant_plan::cad::join::join(pieces).py_err(py)?;
        let what = "pieces given in Python";
        let (path, _) =
            redundant_plan::cad::path_of_pieces(joined, name, what, fillet).py_err(py)?;
        let spec = PathSpec {
            model: model.map(|m| m.display().to_string()),
            frame: frame.map(|(origin, rpy_deg)| WorkFrame { origin, rpy_deg }),
            ..path.spec
        };
        let inner = HandPath::from_spec(spec).py_err(py)?;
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

/// A point in the path plane as Python gives it, (x, y) m.
type XY = (f64, f64);
/// An arc as Python gives it: ("arc", start, end, centre, counter-clockwise).
type ArcTuple = (String, XY, XY, XY, bool);

/// Piece `i` (from 0) of `Path.from_pieces`: a line or an arc tuple (m).
fn piece_of(py: Python<'_>, i: usize, p: &Bound<'_, PyAny>) -> PyResult<Piece> {
    let v = |x: XY| Vec2::new(x.0, x.1);
    let bad = || {
        crate::errors::bad_piece(
            py,
            i,
            format!(
            "piece {i} (from 0): expected (\"line\", (x0, y0), (x1, y1)) or (\"arc\", (x0, y0), \
             (x1, y1), (cx, cy), ccw), got {p}"
        ),
        )
    };
    let kind: String = p.get_item(0).and_then(|k| k.extract()).map_err(|_| bad())?;
    match kind.as_str() {
        "line" => {
            let (_, a, b): (String, XY, XY) = p.extract().map_err(|_| bad())?;
            Ok(Piece::Line { a: v(a), b: v(b) })
        }
        "arc" => {
            let (_, a, b, c, ccw): ArcTuple = p.extract().map_err(|_| bad())?;
            Ok(Piece::arc(v(a), v(b), v(c), ccw))
        }
        _ => Err(bad()),
    }
}

/// The method of a name ("optimal", "proposed", "previous", "ra0", as `plan --method`), else
/// SettingError naming the accepted ones.
pub(crate) fn method_of(py: Python<'_>, name: &str) -> PyResult<Method> {
    use clap::ValueEnum;
    let all = Method::value_variants();
    all.iter()
        .copied()
        .find(|m| m.name() == name)
        .ok_or_else(|| {
            let names: Vec<&str> = all.iter().map(|m| m.name()).collect();
            crate::errors::setting(py, "method", name, &names.join(", "))
        })
}

/// A planned motion: every sample's state, and the check made when it was planned.
#[pyclass(module = "redundant_plan", frozen)]
pub struct Plan {
    pub(crate) inner: redundant_plan::Plan,
    /// Where it was read from (its model is looked for from there; else from the working
    /// folder).
    pub(crate) file: Option<PathBuf>,
    report: Option<CheckReport>,
    arrays: PlanArrays,
}

/// A plan's arrays, each made on first access.
#[derive(Default)]
struct PlanArrays {
    t: Cached,
    s: Cached,
    q: Cached,
    qd: Cached,
    qdd: Cached,
    tau: Cached,
    rx: Cached,
    rv: Cached,
    ra: Cached,
}

impl Plan {
    /// A plan just made (its check's report, when one was made).
    pub(crate) fn planned(inner: redundant_plan::Plan, report: Option<CheckReport>) -> Plan {
        Plan {
            inner,
            file: None,
            report,
            arrays: PlanArrays::default(),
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
            arrays: PlanArrays::default(),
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
    /// The check made when planning (a dict; None for a plan read from a file or found by
    /// `validate`).
    #[getter]
    fn planned_check<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.report.as_ref().map(|r| dict(py, r)).transpose()
    }
    /// What binds the plan, from the check made when planning: (limit "torque" or
    /// "velocity", joint from 1, peak |tau|/(tau_lim (1 - margin)) or |qd|/qd_lim over the
    /// samples and intervals); None for a plan read from a file or found by `validate`.
    #[getter]
    fn binding(&self) -> Option<(&'static str, usize, f64)> {
        let r = self.report.as_ref()?;
        let peak = |ratios: &[f64]| {
            ratios
                .iter()
                .enumerate()
                .fold((0, f64::MIN), |b, (j, &x)| if x > b.1 { (j, x) } else { b })
        };
        let torque = peak(&r.interval_torque_ratio);
        let velocity = peak(&r.velocity_ratio);
        let (limit, (j, ratio)) = if velocity.1 > torque.1 {
            ("velocity", velocity)
        } else {
            ("torque", torque)
        };
        Some((limit, j + 1, ratio))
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
    fn t<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.arrays.t.column(py, &self.inner.t)
    }
    /// Arc length of each sample (samples), m (below 0 and past L on the ramps).
    #[getter]
    fn s<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.arrays.s.column(py, &self.inner.s)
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
    fn q<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.arrays.q.table(py, &self.inner.q)
    }
    /// Joint velocities (samples x n), rad/s.
    #[getter]
    fn qd<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.arrays.qd.table(py, &self.inner.qd)
    }
    /// Joint accelerations (samples x n), rad/s^2.
    #[getter]
    fn qdd<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.arrays.qdd.table(py, &self.inner.qdd)
    }
    /// Planned joint torques (samples x n), N m.
    #[getter]
    fn tau<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.arrays.tau.table(py, &self.inner.tau)
    }
    /// Redundant pose Rx (samples), rad.
    #[getter]
    fn rx<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.arrays.rx.column(py, &self.inner.rx)
    }
    /// Redundant velocity Rv (samples), rad/s.
    #[getter]
    fn rv<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.arrays.rv.column(py, &self.inner.rv)
    }
    /// Redundant acceleration Ra held over each interval (samples), rad/s^2.
    #[getter]
    fn ra<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.arrays.ra.column(py, &self.inner.ra)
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
#[pyo3(signature = (
    path, robot=None, *, method="optimal", margin=0.1, bins=64, ramp_acceleration=2.0,
    progress=None
))]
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
        method: method_of(py, method)?,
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
