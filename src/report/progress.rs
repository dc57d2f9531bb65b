//! Progress of a speed search on stderr, for the command-line tools: on a terminal an
//! indicatif spinner with the speed being tried and how many were tried; in a log (stderr not
//! a terminal) a plain line per speed and outcome.

use crate::planner::{Failure, Progress};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::time::Instant;

/// Progress on stderr: on a terminal an indicatif spinner with the speed being tried and the
/// speeds tried so far; otherwise (a log, CI) a plain line per speed and outcome.
pub struct SpeedProgress {
    start: Instant,
    /// The spinner, on a terminal and unless --quiet.
    bar: Option<ProgressBar>,
    quiet: bool,
}

impl SpeedProgress {
    /// Progress on stderr, or none with `quiet`.
    pub fn new(quiet: bool) -> SpeedProgress {
        let bar = (!quiet && std::io::stderr().is_terminal()).then(|| {
            let bar = ProgressBar::new_spinner();
            let style = ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {pos} speeds tried: {msg}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_spinner());
            bar.set_style(style);
            bar.enable_steady_tick(std::time::Duration::from_millis(120));
            bar
        });
        SpeedProgress {
            start: Instant::now(),
            bar,
            quiet,
        }
    }

    /// Clears the spinner (planning is over).
    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

impl Progress for SpeedProgress {
    fn speed(&self, sd: f64, edges: usize) {
        if self.quiet {
            return;
        }
        // the optimal method has no edge states (it reports 0)
        let with = if edges > 0 {
            format!(" with {edges} edge states")
        } else {
            String::new()
        };
        match &self.bar {
            Some(bar) => {
                bar.inc(1);
                bar.set_message(format!("trying {sd:.4} m/s{with}"));
            }
            None => eprintln!(
                "[{:6.2} s] trying {sd:.4} m/s{with}",
                self.start.elapsed().as_secs_f64()
            ),
        }
    }
    fn section(&self, sd: f64, done: usize, total: usize, alive: usize) {
        if let Some(bar) = &self.bar {
            bar.set_message(format!(
                "{sd:.4} m/s: difficult section {done}/{total} done, {alive} edge states joined"
            ));
        }
    }
    fn outcome(&self, sd: f64, found: bool, failure: Option<&Failure>) {
        if self.quiet || self.bar.is_some() {
            return;
        }
        match (found, failure) {
            (true, _) => eprintln!("           {sd:.4} m/s: motion found"),
            (false, Some(f)) => eprintln!(
                "           {sd:.4} m/s: none (stopped at s = {:.4} m: {})",
                f.s, f.stop
            ),
            (false, None) => eprintln!("           {sd:.4} m/s: none"),
        }
    }
}
