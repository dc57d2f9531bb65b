//! `simulate()` and `Run`: a plan in the MuJoCo harness (1 ms speed-mode servos, friction,
//! observers), its measures, the gate's verdict and the recorded ticks as numpy arrays.

use crate::arrays::{column, dict, table};
use crate::errors::IntoPy;
use crate::plan::Plan;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use redundant_plan::{HarnessConfig, Simulated};
use std::path::PathBuf;

/// One run of a plan in the harness.
#[pyclass(module = "redundant_plan", frozen)]
pub struct Run {
    run: Simulated,
    plan: redundant_plan::Plan,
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
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        column(py, &self.run.outcome.record.t)
    }
    /// Simulated joint angles (ticks x n), rad.
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        table(py, &self.run.outcome.record.q)
    }
    /// Simulated joint velocities (ticks x n), rad/s.
    #[getter]
    fn qd<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        table(py, &self.run.outcome.record.qd)
    }
    /// Mean motor torque over each tick (ticks x n), N m.
    #[getter]
    fn tau<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        table(py, &self.run.outcome.record.tau)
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
    let settings = match &config {
        Some(f) => HarnessConfig::from_file(f).py_err(py)?,
        None => HarnessConfig::default(),
    };
    let run = py
        .detach(|| redundant_plan::simulate(&plan.inner, &file, &settings))
        .py_err(py)?;
    Ok(Run {
        run,
        plan: plan.inner.clone(),
    })
}
