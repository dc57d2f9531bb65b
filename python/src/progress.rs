//! The planner's progress reported to a Python callable, and Ctrl-C: long calls run without the
//! GIL and take it back for a moment at each speed tried, to call the callback and look for a
//! pending signal; either raising stops planning at the next speed.

use pyo3::prelude::*;
use redundant_plan::planner::Failure;
use redundant_plan::Progress;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

/// Progress to `callback(event, speed)` (event "trying", "found" or "failed"; speed m/s).
pub struct PyProgress {
    callback: Option<Py<PyAny>>,
    stopped: AtomicBool,
    raised: Mutex<Option<PyErr>>,
}

impl PyProgress {
    /// Progress to `callback` (none: signals only).
    pub fn new(callback: Option<Py<PyAny>>) -> PyProgress {
        PyProgress {
            callback,
            stopped: AtomicBool::new(false),
            raised: Mutex::new(None),
        }
    }

    /// The exception that stopped planning (the callback's, or `KeyboardInterrupt`), if any.
    pub fn raised(&self) -> Option<PyErr> {
        self.raised
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .take()
    }

    /// Reports a finished margin trial (event "trial", its margin).
    pub fn trial(&self, margin: f64) {
        self.event("trial", margin);
    }

    /// Calls the callback with the GIL held, after looking for a signal; a raise stops.
    fn event(&self, event: &str, sd: f64) {
        self.attached(|py| match &self.callback {
            Some(cb) => cb.call1(py, (event, sd)).map(drop),
            None => Ok(()),
        });
    }

    /// Looks for a signal alone (a pending Ctrl-C stops).
    fn event_signals_only(&self) {
        self.attached(|_| Ok(()));
    }

    /// Runs `then` with the GIL held after looking for a signal, unless stopped already; the
    /// first raise (the signal's or `then`'s) stops.
    fn attached(&self, then: impl FnOnce(Python<'_>) -> PyResult<()>) {
        if self.stopped.load(Ordering::Relaxed) {
            return;
        }
        let outcome = Python::attach(|py| -> PyResult<()> {
            py.check_signals()?;
            then(py)
        });
        if let Err(e) = outcome {
            *self
                .raised
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner) = Some(e);
            self.stopped.store(true, Ordering::Relaxed);
        }
    }
}

impl Progress for PyProgress {
    fn speed(&self, sd: f64, _edge_states: usize) {
        self.event("trying", sd);
    }
    fn outcome(&self, sd: f64, found: bool, _failure: Option<&Failure>) {
        self.event(if found { "found" } else { "failed" }, sd);
    }
    fn cancelled(&self) -> bool {
        // a Ctrl-C since the last event stops before the next speed, not after it
        self.event_signals_only();
        self.stopped.load(Ordering::Relaxed)
    }
}
