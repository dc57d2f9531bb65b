//! Safe owning wrapper around MuJoCo 2.2.2: [`Model`] (an `mjModel` loaded from MJCF) and
//! [`Data`] (an `mjData` bound to its model), freed on `Drop`.
//!
//! This module holds all of the crate's `unsafe` code. Conventions:
//! - MuJoCo's default error handler prints "Press Enter to exit", waits on stdin and exits the
//!   process; [`install_handlers`] (called by [`Model::from_xml`]) replaces it with one that
//!   prints the message and exits with status 3 without waiting; warnings are kept, not
//!   printed: a model MuJoCo warns about while loading is refused with its words.
//! - After every [`Data::step`] the warning counters are read; any warning (a NaN in qpos makes
//!   `mj_step` silently reset the state) becomes [`Error::SimWarning`].

mod ffi;
pub mod files;
mod model;
pub mod urdf;

use model::slice;
pub use model::{Model, ObjType};

use crate::error::{Error, Result};
use nalgebra::DMatrix;
use std::ffi::{c_char, CStr};
use std::path::Path;
use std::sync::Once;

static HANDLERS: Once = Once::new();

/// Text of a message MuJoCo hands to a handler.
fn message(msg: *const c_char) -> String {
    if msg.is_null() {
        return String::from("(no message)");
    }
    // SAFETY: MuJoCo passes a valid NUL-terminated message; null was checked above.
    unsafe { CStr::from_ptr(msg) }
        .to_string_lossy()
        .into_owned()
}

extern "C" fn on_error(msg: *const c_char) {
    eprintln!("error: MuJoCo internal error: {}", message(msg));
    std::process::exit(3);
}

/// The most warnings kept per thread (a long simulation's repeated ones are counted by MuJoCo).
const KEPT_WARNINGS: usize = 16;

thread_local! {
    /// MuJoCo's warnings on this thread since the last [`take_warnings`]: its handler keeps
    /// them and prints nothing (a load's warning refuses the model; a step's is read from
    /// MuJoCo's counters as [`Error::SimWarning`]).
    static WARNINGS: std::cell::RefCell<Vec<String>> = const { std::cell::RefCell::new(Vec::new()) };
}

extern "C" fn on_warning(msg: *const c_char) {
    let text = message(msg);
    WARNINGS.with(|w| {
        if let Ok(mut w) = w.try_borrow_mut() {
            if w.len() < KEPT_WARNINGS {
                w.push(text);
            }
        }
    });
}

/// MuJoCo's warnings on this thread since the last call (oldest first).
fn take_warnings() -> Vec<String> {
    WARNINGS.with(|w| {
        w.try_borrow_mut()
            .map(|mut w| std::mem::take(&mut *w))
            .unwrap_or_default()
    })
}

/// Held while MuJoCo parses a model file: its parser keeps the last model it read in one
/// process-wide place, which a URDF's conversion reads back (`urdf`).
static LOADING: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// Installs MuJoCo's error and warning handlers (once per process).
pub fn install_handlers() {
    HANDLERS.call_once(|| {
        // SAFETY: the handler pointers are process globals that MuJoCo reads before calling them;
        // we write them once, before any model is loaded, from inside a `Once`.
        unsafe {
            ffi::mju_user_error = Some(on_error);
            ffi::mju_user_warning = Some(on_warning);
        }
    });
}

/// MuJoCo's library version, e.g. 222 for 2.2.2.
pub fn version() -> i32 {
    // SAFETY: a pure query without arguments.
    unsafe { ffi::mj_version() }
}

impl Model {
    /// Loads and compiles an MJCF file, or a URDF with its sidecar ([`urdf`]). MuJoCo's own
    /// error text is returned in the `Err`.
    pub fn from_xml(path: &Path) -> Result<Model> {
        let _parsing = LOADING
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        install_handlers();
        take_warnings();
        let loaded = if urdf::is_urdf(path) && path.is_file() {
            urdf::load(path)
        } else {
            Model::load_file(path)
        }?;
        // a model MuJoCo warns about (a NaN in its XML) is refused, with MuJoCo's words
        let warnings = take_warnings();
        if let Some(first) = warnings.first() {
            return Err(Error::ModelLoad {
                path: path.to_path_buf(),
                message: format!("MuJoCo warned: {first}"),
            });
        }
        Ok(loaded)
    }
}

/// Simulation state (`mjData`) bound to its [`Model`], freed on `Drop`.
pub struct Data<'m> {
    model: &'m Model,
    ptr: *mut ffi::mjData,
}

// SAFETY: an mjData is owned exclusively by this value; moving it to another thread is fine
// because the model it borrows is `Sync`.
unsafe impl Send for Data<'_> {}

impl Drop for Data<'_> {
    fn drop(&mut self) {
        // SAFETY: `ptr` came from mj_makeData, is non-null and freed exactly once here.
        unsafe { ffi::mj_deleteData(self.ptr) }
    }
}

const WARNING_NAMES: [&str; 8] = [
    "INERTIA",
    "CONTACTFULL",
    "CNSTRFULL",
    "VGEOMFULL",
    "BADQPOS",
    "BADQVEL",
    "BADQACC",
    "BADCTRL",
];

macro_rules! data_array {
    ($(#[$doc:meta] $name:ident, $name_mut:ident : $count:ident;)*) => {
        impl Data<'_> {
            $(
                #[$doc]
                pub fn $name(&self) -> &[f64] {
                    let n = self.model.raw().$count as usize;
                    // SAFETY: MuJoCo allocates this array with `n` entries for the lifetime of
                    // the mjData, which bounds the borrow of `self`.
                    unsafe { slice((*self.ptr).$name, n) }
                }
                #[$doc]
                pub fn $name_mut(&mut self) -> &mut [f64] {
                    let n = self.model.raw().$count as usize;
                    // SAFETY: as above; `&mut self` makes the borrow exclusive.
                    unsafe {
                        let p = (*self.ptr).$name;
                        if p.is_null() || n == 0 { &mut [] } else { std::slice::from_raw_parts_mut(p, n) }
                    }
                }
            )*
        }
    };
}

data_array! {
    /// Joint positions, rad: nq.
    qpos, qpos_mut: nq;
    /// Joint velocities, rad/s: nv.
    qvel, qvel_mut: nv;
    /// Joint accelerations, rad/s^2: nv (input of `inverse`, output of `forward`).
    qacc, qacc_mut: nv;
    /// Actuator controls (motor torque commands, N m): nu.
    ctrl, ctrl_mut: nu;
    /// Actuator forces after clamping to forcerange, N m: nu.
    actuator_force, actuator_force_mut: nu;
    /// Coriolis, centrifugal and gravity forces C(q, qd), N m: nv.
    qfrc_bias, qfrc_bias_mut: nv;
    /// Passive forces (viscous damping -b qd), N m: nv.
    qfrc_passive, qfrc_passive_mut: nv;
    /// Constraint forces (Coulomb friction rows), N m: nv.
    qfrc_constraint, qfrc_constraint_mut: nv;
    /// Generalised force from `inverse`, N m: nv.
    qfrc_inverse, qfrc_inverse_mut: nv;
    /// Actuator forces in joint space, N m: nv.
    qfrc_actuator, qfrc_actuator_mut: nv;
    /// Applied generalised forces, N m: nv.
    qfrc_applied, qfrc_applied_mut: nv;
}

impl<'m> Data<'m> {
    /// Allocates simulation data for `model`, at the model's reference configuration.
    pub fn new(model: &'m Model) -> Data<'m> {
        // SAFETY: `model.ptr` is valid; mj_makeData either returns valid data or calls the
        // error handler, which exits the process (see `install_handlers`).
        let ptr = unsafe { ffi::mj_makeData(model.ptr) };
        Data { model, ptr }
    }

    /// The model this data belongs to.
    pub fn model(&self) -> &'m Model {
        self.model
    }

    /// Simulation time, s.
    pub fn time(&self) -> f64 {
        // SAFETY: `ptr` is valid for the lifetime of `self`.
        unsafe { (*self.ptr).time }
    }

    /// Resets the state to the model's defaults (time 0, qpos0, zero velocity).
    pub fn reset(&mut self) {
        // SAFETY: model and data are valid and belong together.
        unsafe { ffi::mj_resetData(self.model.ptr, self.ptr) }
    }

    /// Number of active constraint rows (one per joint with frictionloss while it acts).
    pub fn nefc(&self) -> usize {
        // SAFETY: `ptr` is valid.
        unsafe { (*self.ptr).nefc as usize }
    }

    /// Advances the simulation by one timestep; any MuJoCo warning becomes an error.
    pub fn step(&mut self) -> Result<()> {
        // SAFETY: model and data are valid and belong together.
        unsafe { ffi::mj_step(self.model.ptr, self.ptr) };
        self.take_warning()
    }

    /// Forward dynamics without integrating: fills qacc, qfrc_* from qpos, qvel, ctrl.
    pub fn forward(&mut self) -> Result<()> {
        // SAFETY: model and data are valid and belong together.
        unsafe { ffi::mj_forward(self.model.ptr, self.ptr) };
        self.take_warning()
    }

    /// Inverse dynamics: fills qfrc_inverse from qpos, qvel, qacc.
    pub fn inverse(&mut self) -> Result<()> {
        // SAFETY: model and data are valid and belong together.
        unsafe { ffi::mj_inverse(self.model.ptr, self.ptr) };
        self.take_warning()
    }

    /// The rigid-body quantities alone, from qpos and qvel: kinematics, the composite inertia
    /// (qM, read with [`Data::full_mass_matrix`]) and the bias C qd + g into qfrc_bias (no
    /// constraints, no passive forces, no warnings checked).
    pub fn rigid_body(&mut self) {
        let (m, d) = (self.model.ptr, self.ptr);
        // SAFETY: model and data are valid and belong together; these stages read only what
        // the earlier ones wrote (MuJoCo's own order in mj_fwdPosition / mj_fwdVelocity), and
        // qfrc_bias has nv entries as mj_rne's result.
        unsafe {
            let bias = (*d).qfrc_bias;
            ffi::mj_kinematics(m, d);
            ffi::mj_comPos(m, d);
            ffi::mj_crb(m, d);
            ffi::mj_comVel(m, d);
            ffi::mj_rne(m, d, 0, bias);
        }
    }

    /// World position of site `id`, m (3; valid after forward), or `None` for no such site.
    pub fn site_xpos(&self, id: usize) -> Option<[f64; 3]> {
        let n = self.model.raw().nsite as usize;
        if id >= n {
            return None;
        }
        // SAFETY: MuJoCo allocates site_xpos with 3 nsite entries for the lifetime of the
        // mjData, which bounds the borrow of `self`; id < nsite was checked above.
        let all = unsafe { slice((*self.ptr).site_xpos, 3 * n) };
        Some([all[3 * id], all[3 * id + 1], all[3 * id + 2]])
    }

    /// World orientation of site `id` (3x3, row-major; valid after forward), or `None` for no
    /// such site.
    pub fn site_xmat(&self, id: usize) -> Option<[f64; 9]> {
        let n = self.model.raw().nsite as usize;
        if id >= n {
            return None;
        }
        // SAFETY: MuJoCo allocates site_xmat with 9 nsite entries for the lifetime of the
        // mjData; id < nsite was checked above.
        let all = unsafe { slice((*self.ptr).site_xmat, 9 * n) };
        all[9 * id..9 * id + 9].try_into().ok()
    }

    /// The site's translational and rotational Jacobians (each 3 x nv: m/rad and rad/rad, world
    /// frame; valid after forward), or `None` for no such site.
    pub fn site_jacobian(&self, id: usize) -> Option<(DMatrix<f64>, DMatrix<f64>)> {
        if id >= self.model.raw().nsite as usize {
            return None;
        }
        let nv = self.model.nv();
        let (mut jacp, mut jacr) = (vec![0.0; 3 * nv], vec![0.0; 3 * nv]);
        // SAFETY: both buffers hold 3 nv values as mj_jacSite requires; id < nsite was checked
        // above, so it fits a C int.
        unsafe {
            ffi::mj_jacSite(
                self.model.ptr,
                self.ptr,
                jacp.as_mut_ptr(),
                jacr.as_mut_ptr(),
                id as i32,
            )
        };
        Some((
            DMatrix::from_row_slice(3, nv, &jacp),
            DMatrix::from_row_slice(3, nv, &jacr),
        ))
    }

    /// The full joint-space mass matrix M(q), kg m^2: nv x nv (valid after forward/inverse).
    pub fn full_mass_matrix(&self) -> DMatrix<f64> {
        let nv = self.model.nv();
        let mut dense = vec![0.0; nv * nv];
        // SAFETY: `dense` holds nv*nv values as mj_fullM requires; qM belongs to this data.
        unsafe { ffi::mj_fullM(self.model.ptr, dense.as_mut_ptr(), (*self.ptr).qM) };
        DMatrix::from_row_slice(nv, nv, &dense)
    }

    /// Reads and clears MuJoCo's warning counters; the first raised one becomes an error.
    fn take_warning(&mut self) -> Result<()> {
        // SAFETY: `ptr` is valid and `warning` is a fixed array of mjNWARNING entries.
        let warnings = unsafe { &mut (*self.ptr).warning };
        let mut found = None;
        for (i, w) in warnings.iter_mut().enumerate() {
            if w.number > 0 && found.is_none() {
                found = Some((
                    WARNING_NAMES.get(i).copied().unwrap_or("UNKNOWN"),
                    w.lastinfo,
                ));
            }
            w.number = 0;
        }
        match found {
            Some((kind, info)) => Err(Error::SimWarning {
                kind,
                time: self.time(),
                info,
            }),
            None => Ok(()),
        }
    }
}
