//! The Python package `redundant_plan` (its native part, `redundant_plan._native`): the
//! library's front door (`redundant_plan::api`) with numpy arrays, typed exceptions, progress
//! callbacks and Ctrl-C. The pure-Python part (python/redundant_plan/) re-exports it and
//! defines the exceptions.

mod arrays;
mod errors;
mod plan;
mod progress;
mod sim;

use pyo3::prelude::*;

/// Plan the fastest constant-hand-speed motion of a redundant arm, check it and simulate it.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<plan::Robot>()?;
    m.add_class::<plan::Path>()?;
    m.add_class::<plan::Plan>()?;
    m.add_class::<sim::Run>()?;
    m.add_class::<sim::Validated>()?;
    m.add_function(wrap_pyfunction!(plan::plan, m)?)?;
    m.add_function(wrap_pyfunction!(sim::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(sim::validate, m)?)?;
    Ok(())
}
