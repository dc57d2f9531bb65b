//! The robot as every command sees it, whatever its joints and task: one trait, [`Robot`], with
//! what `plan`, `--check`, `--bound`, `--sets`, `--info`, `--table2` and `validate` need from an
//! arm, and [`load`], which reads it from a model. Two implementations: the Table I arm by its
//! closed forms (`table1`, the fast path whose outputs the regression keeps byte-identical) and
//! any serial chain with one redundant DOF by its model's chain (`chain`: the iiwa, the UR5e,
//! an arm of 3 to 7 joints with a planar, pose or axis task). Commands and the planner reach an
//! arm only through this module (the files that still name one are listed in
//! `tests/suite/structure.rs`).

pub mod chain;
pub mod interface;
pub mod summary;
pub mod table1;

pub use crate::plan::check::CheckReport;
pub use interface::Robot;

use crate::arm::Arm;
use crate::error::Result;
use crate::mujoco::Model;
use std::path::Path;

/// The arm a model declares: the Table I arm where its closed forms read it,
/// else a chain arm with one redundant DOF; a 3-joint model that is neither gets the closed
/// form's reason, any other model the chain's.
pub fn load(model: &Model) -> Result<Box<dyn Robot>> {
    match Arm::from_model(model) {
        Ok(arm) => Ok(Box::new(table1::Table1(arm))),
        Err(planar) => {
            let robot = crate::multibody::robot::robot_for_planning(model, planar)?;
            Ok(Box::new(chain::ChainArm(robot)))
        }
    }
}

/// [`load`] from a model file.
pub fn load_file(file: &Path) -> Result<Box<dyn Robot>> {
    load(&Model::from_xml(file)?)
}
