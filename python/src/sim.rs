//! `simulate()` and `Run`: a plan in the MuJoCo harness (1 ms speed-mode servos, friction,
//! observers), its measures, the gate's verdict and the recorded ticks as numpy arrays.

use crate::arrays::{column, dict, Cached};
use crate::errors::IntoPy;
use crate::plan::Plan;
use crate::progress::PyProgress;
use numpy::PyArray1;
use pyo3::prelude::*;
use redundant_plan::{HarnessConfig, PlannerConfig, Simulated};
use std::path::PathBuf;

/// One run of a plan in the harness.
#[pyclass(module = "redundant_plan", frozen)]
pub struct Run {
    run: Simulated,
    plan: redundant_plan::Plan,
    arrays: RunArrays,
}

/// A run's recorded arrays, each made on first access.
#[derive(Default)]
struct RunArrays {
    t: Cached,
    q: Cached,
    qd: Cached,
    tau: Cached,
}

impl Run {
    /// The run of `plan`.
    fn of(run: Simulated, plan: redundant_plan::Plan) -> Run {
        Run {
            run,
            plan,
            arrays: Default::default(),
        }
    }
}

#[pymethods]
impl Run {
    /// Whether every joint's simulated torque stayed within tau_lim (the gate).
    #[getter]
    fn passed(&self) -> bool {
        self.run.summary.pass
    }
    /// Peak |tau| / tau_lim per joint (n).
    #[getter]
    fn peaks<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let peaks: Vec<f64> = self
            .run
            .summary
            .joints
            .iter()
            .map(|j| j.peak_torque_ratio)
            .collect();
        column(py, &peaks)
    }
    /// The first joint over its limit as a dict (joint from 1, time_s, torque_nm), or None.
    #[getter]
    fn failure<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.run
            .summary
            .failure
            .as_ref()
            .map(|f| dict(py, f))
            .transpose()
    }
    /// Everything `sim` writes as summary.json, as a dict.
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        dict(py, &self.run.summary)
    }
    /// Tick times (ticks), s.
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.arrays.t.column(py, &self.run.outcome.record.t)
    }
    /// Simulated joint angles (ticks x n), rad.
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.arrays.q.table(py, &self.run.outcome.record.q)
    }
    /// Simulated joint velocities (ticks x n), rad/s.
    #[getter]
    fn qd<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.arrays.qd.table(py, &self.run.outcome.record.qd)
    }
    /// Mean motor torque over each tick (ticks x n), N m.
    #[getter]
    fn tau<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.arrays.tau.table(py, &self.run.outcome.record.tau)
    }
    /// Writes the folder `sim` writes (report.html, fig8.csv/.svg, hand.csv/.svg,
    /// summary.json) at `folder`, whole or not at all; the folder.
    fn report(&self, py: Python<'_>, folder: PathBuf) -> PyResult<PathBuf> {
        py.detach(|| self.run.write_report(&self.plan, &folder))
            .py_err(py)
    }
    fn __repr__(&self) -> String {
        let peak = self
            .run
            .summary
            .joints
            .iter()
            .map(|j| j.peak_torque_ratio)
            .fold(0.0, f64::max);
        let passed = if self.run.summary.pass {
            "True"
        } else {
            "False"
        };
        format!("Run(passed={passed}, peak |tau|/tau_lim {peak:.3})")
    }
}

/// The harness settings of TOML file `config`, else the built-in ones.
fn harness_of(py: Python<'_>, config: Option<&std::path::Path>) -> PyResult<HarnessConfig> {
    config.map_or_else(
        || Ok(HarnessConfig::default()),
        |f| HarnessConfig::from_file(f).py_err(py),
    )
}

/// Runs `plan` in the MuJoCo harness, as `sim` does: on `model` (default: the model the plan
/// was made for) with the harness settings in TOML file `config` (default: the built-in ones
/// and the arm's own servo gains). A plan inconsistent with the model is refused (CheckError);
/// a torque over its limit is not an error: see `Run.passed`. Runs without the GIL.
#[pyfunction]
#[pyo3(signature = (plan, *, model=None, config=None))]
pub fn simulate(
    py: Python<'_>,
    plan: &Plan,
    model: Option<PathBuf>,
    config: Option<PathBuf>,
) -> PyResult<Run> {
    let file = plan.model_file(py, model.as_deref())?;
    let settings = harness_of(py, config.as_deref())?;
    let run = py
        .detach(|| redundant_plan::simulate(&plan.inner, &file, &settings))
        .py_err(py)?;
    Ok(Run::of(run, plan.inner.clone()))
}

/// The fastest plan the harness's servo holds, and the margin search that found it.
#[pyclass(module = "redundant_plan", frozen)]
pub struct Validated {
    plan: Py<Plan>,
    run: Py<Run>,
    trials: Vec<redundant_plan::validate::Trial>,
}

#[pymethods]
impl Validated {
    /// The fastest plan that passed the gate.
    #[getter]
    fn plan(&self, py: Python<'_>) -> Py<Plan> {
        self.plan.clone_ref(py)
    }
    /// Its run in the harness.
    #[getter]
    fn run(&self, py: Python<'_>) -> Py<Run> {
        self.run.clone_ref(py)
    }
    /// Every trial in the order tried: dicts of margin, speed (m/s, None where nothing was
    /// feasible), peak_torque_ratio (per joint) and pass.
    #[getter]
    fn trials<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        dict(py, &self.trials)
    }
    /// The margin curve, by margin: margins and speeds (m/s, NaN where nothing was feasible)
    /// as arrays, and whether each passed the gate (a list).
    #[allow(clippy::type_complexity)]
    fn curve<'py>(
        &self,
        py: Python<'py>,
    ) -> (
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<f64>>,
        Vec<bool>,
    ) {
        let sorted = redundant_plan::validate::by_margin(&self.trials);
        let margins: Vec<f64> = sorted.iter().map(|t| t.margin).collect();
        let speeds: Vec<f64> = sorted.iter().map(|t| t.speed.unwrap_or(f64::NAN)).collect();
        let passed = sorted.iter().map(|t| t.pass).collect();
        (column(py, &margins), column(py, &speeds), passed)
    }
}

/// The fastest speed the simulated servo holds, as `validate` finds it: plans `path` with
/// `method` at margins in [margins[0], margins[1]] bisected to `resolution`, simulating each
/// plan (harness settings in TOML file `config`, default the built-in ones), for the smallest
/// margin whose plan passes the gate; every plan with ramps at `ramp_acceleration`
/// (m/s^2). Runs without the GIL; `progress(event, value)` gets the
/// planner's events (speed m/s) and ("trial", margin) after each trial; Ctrl-C or a raise in it
/// stops the search.
#[pyfunction]
#[pyo3(signature = (
    path, robot=None, *, method="optimal", margins=(0.0, 0.3), resolution=0.005,
    ramp_acceleration=2.0, config=None, progress=None
))]
#[allow(clippy::too_many_arguments)]
pub fn validate(
    py: Python<'_>,
    path: &crate::plan::Path,
    robot: Option<&crate::plan::Robot>,
    method: &str,
    margins: (f64, f64),
    resolution: f64,
    ramp_acceleration: f64,
    config: Option<PathBuf>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Validated> {
    let mut base = PlannerConfig {
        method: crate::plan::method_of(py, method)?,
        ..PlannerConfig::default()
    };
    base.search.ramp.acceleration = ramp_acceleration;
    let harness = harness_of(py, config.as_deref())?;
    let model = robot.map(|r| r.file.clone());
    let watch = PyProgress::new(progress);
    let on_trial = |t: &redundant_plan::validate::Trial| watch.trial(t.margin);
    let found = py.detach(|| {
        redundant_plan::validate_path(
            &path.inner,
            model.as_deref(),
            (&base, &harness),
            ([margins.0, margins.1], resolution),
            (&watch, &on_trial),
        )
    });
    if let Some(raised) = watch.raised() {
        return Err(raised);
    }
    let v = found.py_err(py)?;
    let plan = Plan::planned(v.plan.clone(), None);
    Ok(Validated {
        plan: Py::new(py, plan)?,
        run: Py::new(py, Run::of(v.run, v.plan))?,
        trials: v.trials,
    })
}
