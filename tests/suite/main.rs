//! The integration tests, one binary (one link, and one pool of test threads for `cargo test`):
//! one module per subject.

mod auto_sections;
mod cad;
mod catalogue;
mod cli;
mod common;
mod diagnostics;
mod dxf;
mod dynamics;
mod fuzz;
mod kinematics;
mod model_files;
mod model_table1;
mod multibody;
mod optimal;
mod optimal_reference;
mod output_policy;
mod output_safety;
mod path;
mod planner;
mod planner_connections;
mod planner_parts;
mod redundancy;
mod report;
mod robot;
mod robots;
mod servo_range;
mod sim;
mod spatial;
mod spatial_sim;
mod speed_schedule;
mod structure;
mod validate;
