//! Fastest constant-hand-speed motion of a redundant arm along a hand path (Okabe & Aiyama),
//! validated in a MuJoCo simulation-in-the-loop harness.
//!
//! Conventions (see `DESIGN.md`): SI units; relative joint angles. The Table I arm moves in a
//! horizontal plane (no gravity torque): n = 3 joints, m = 2 task coordinates (the tip of
//! link 3), Sigma = [1, 1, 1] so the redundant pose Rx = q1 + q2 + q3 is the hand's
//! orientation. Other arms with one redundant DOF declare their task, Sigma and start
//! configuration in their model (`multibody::robot`; docs/arms.md).

pub mod api;
pub mod arm;
pub mod cad;
pub mod error;
pub mod json;
pub mod mujoco;
pub mod multibody;
pub mod output;
pub mod path;
pub mod plan;
pub mod planner;
pub mod redundancy;
pub mod report;
pub mod robot;
pub mod sim;
pub mod staging;
pub mod validate;

pub use api::{checked_plan, read_path, simulate, validate_path, Simulated, ValidatedPlan};
pub use error::{exit_code, Error, Refusal, Result};
pub use path::HandPath;
pub use plan::Plan;
pub use planner::{Method, PlannerConfig, Progress, Quiet};
pub use robot::Robot;
pub use sim::config::HarnessConfig;

/// `println!` for the commands' report on stdout, where a closed stdout (a pager quit early,
/// `| head`) is not an error: the line is dropped and the command goes on to its own exit code
/// (its verdict), where `println!` would panic with exit 101. `say!(part: ...)` is `print!`.
#[macro_export]
macro_rules! say {
    (part: $($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = write!(std::io::stdout(), $($arg)*);
    }};
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        // a closed stdout loses the report, not the verdict
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}
