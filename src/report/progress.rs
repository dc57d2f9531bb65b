//! Progress of a speed search on stderr, for the command-line tools: on a terminal an
//! indicatif spinner with the speed being tried and how many were tried; in a log (stderr not
//! a terminal) a plain line per speed and outcome.

use crate::planner::progress::Stage;
use crate::planner::{Failure, Progress};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::Instant;

/// The least time between two lines of where the work on one speed is, in a log, s.
const ALONG_LINE_EVERY: f64 = 2.0;

/// Progress on stderr: on a terminal an indicatif spinner with the speed being tried and the
/// speeds tried so far; otherwise (a log, CI) a plain line per speed and outcome.
pub struct SpeedProgress {
    start: Instant,
    /// When the last line was printed (a log gets a line of where the work is at most every
    /// [`ALONG_LINE_EVERY`]).
    last_line: Mutex<Instant>,
    /// The spinner, on a terminal and unless --quiet.
    bar: Option<ProgressBar>,
    quiet: bool,
    /// The path's length, m, when known: a failure past it is said to be on a ramp.
    length: Option<f64>,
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
            last_line: Mutex::new(Instant::now()),
            bar,
            quiet,
            length: None,
        }
    }

    /// The same, saying where on the motion a failure is for a path of `length` m (on the
    /// ramp-in before s = 0, on the ramp-out past s = length).
    pub fn along_path(self, length: f64) -> SpeedProgress {
        SpeedProgress {
            length: Some(length),
            ..self
        }
    }

    /// Where s (m) lies: on the path, or how far before or past it on a ramp.
    fn place(&self, s: f64) -> String {
        match self.length {
            Some(_) if s < 0.0 => format!("on the ramp-in, {:.4} m before the path", -s),
            Some(l) if s > l => format!("on the ramp-out, {:.4} m past the path's end", s - l),
            _ => format!("at s = {s:.4} m"),
        }
    }

    /// Prints a line to stderr (a log) and notes when.
    fn line(&self, text: &str) {
        eprintln!("{text}");
        if let Ok(mut last) = self.last_line.lock() {
            *last = Instant::now();
        }
    }

    /// Seconds since the last line printed.
    fn since_last_line(&self) -> f64 {
        self.last_line
            .lock()
            .map(|last| last.elapsed().as_secs_f64())
            .unwrap_or(f64::INFINITY)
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
            None => self.line(&format!(
                "[{:6.2} s] trying {sd:.4} m/s{with}",
                self.start.elapsed().as_secs_f64()
            )),
        }
    }
    fn along(&self, sd: f64, stage: Stage, s: f64) {
        let text = || format!("{sd:.4} m/s: {stage} {}", self.place(s));
        match &self.bar {
            Some(bar) => bar.set_message(text()),
            None if !self.quiet && self.since_last_line() >= ALONG_LINE_EVERY => {
                self.line(&format!(
                    "[{:6.2} s]   {}",
                    self.start.elapsed().as_secs_f64(),
                    text()
                ))
            }
            None => {}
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
            (true, _) => self.line(&format!("           {sd:.4} m/s: motion found")),
            (false, Some(f)) => self.line(&format!(
                "           {sd:.4} m/s: none (stopped {}: {})",
                self.place(f.s),
                f.stop
            )),
            (false, None) => self.line(&format!("           {sd:.4} m/s: none")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::SpeedProgress;

    #[test]
    fn a_failure_is_placed_on_the_path_or_on_a_ramp() {
        let p = SpeedProgress::new(true).along_path(0.045);
        assert_eq!(p.place(0.02), "at s = 0.0200 m");
        assert_eq!(p.place(-0.01), "on the ramp-in, 0.0100 m before the path");
        assert_eq!(
            p.place(18.4984),
            "on the ramp-out, 18.4534 m past the path's end"
        );
        // without the path's length, s alone
        assert_eq!(SpeedProgress::new(true).place(18.4984), "at s = 18.4984 m");
    }
}
