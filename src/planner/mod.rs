//! The planner: the paper's partitioned state-space path finding (Fig. 2) and its baselines.
//! It never depends on the simulator.

pub mod attempt;
pub mod difficult;
pub mod easy;
pub mod search;
pub mod sections;
pub mod step;
pub mod track;
