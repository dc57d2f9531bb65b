//! The simulation-in-the-loop harness: the plan run on the MuJoCo model through a 1 ms host
//! controller and speed-mode servos, and the paper's Fig. 6 and Fig. 8 reproduced from it.
//! The simulator reads plans, not planner internals.

pub mod arm;
pub mod config;
pub mod harness;
pub mod observer;
pub mod scenario;
pub mod self_motion;
pub mod servo_range;
