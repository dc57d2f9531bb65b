//! Safe owning wrapper around MuJoCo 2.2.2: [`Model`] (an `mjModel` loaded from MJCF) and
//! [`Data`] (an `mjData` bound to its model), freed on `Drop`.
//!
//! This module holds all of the crate's `unsafe` code. Conventions:
//! - MuJoCo's default error handler prints "Press Enter to exit", waits on stdin and exits the
//!   process; [`install_handlers`] (called by [`Model::from_xml`]) replaces it with one that
//!   prints the message and exits with status 3 without waiting, and routes warnings to stderr.
//! - After every [`Data::step`] the warning counters are read; any warning (a NaN in qpos makes
//!   `mj_step` silently reset the state) becomes [`Error::SimWarning`].

mod ffi;
pub mod urdf;

use crate::error::{Error, Result};
use nalgebra::DMatrix;
use std::ffi::{c_char, CStr, CString};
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

extern "C" fn on_warning(msg: *const c_char) {
    eprintln!("warning: MuJoCo: {}", message(msg));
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

/// A compiled MuJoCo model (`mjModel`), read-only after loading.
pub struct Model {
    ptr: *mut ffi::mjModel,
}

// SAFETY: an mjModel is never mutated after loading through this wrapper, and MuJoCo reads it
// concurrently from several mjData without synchronisation by design.
unsafe impl Send for Model {}
// SAFETY: see `Send`: shared access is read-only.
unsafe impl Sync for Model {}

impl std::fmt::Debug for Model {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Model")
            .field("nq", &self.nq())
            .field("nu", &self.nu())
            .field("timestep", &self.timestep())
            .finish()
    }
}

impl Drop for Model {
    fn drop(&mut self) {
        // SAFETY: `ptr` came from mj_loadXML, is non-null and is freed exactly once here.
        unsafe { ffi::mj_deleteModel(self.ptr) }
    }
}

/// Object kinds that [`Model::name2id`] looks up.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ObjType {
    /// A body.
    Body,
    /// A joint.
    Joint,
    /// A site.
    Site,
    /// An actuator.
    Actuator,
    /// A custom numeric field.
    Numeric,
    /// A keyframe.
    Key,
    /// A custom text field.
    Text,
}

impl ObjType {
    fn raw(self) -> i32 {
        let t = match self {
            ObjType::Body => ffi::mjOBJ_BODY,
            ObjType::Joint => ffi::mjOBJ_JOINT,
            ObjType::Site => ffi::mjOBJ_SITE,
            ObjType::Actuator => ffi::mjOBJ_ACTUATOR,
            ObjType::Numeric => ffi::mjOBJ_NUMERIC,
            ObjType::Key => ffi::mjOBJ_KEY,
            ObjType::Text => ffi::mjOBJ_TEXT,
        };
        t as i32
    }
}

/// Builds a slice over a model/data array of `len` values, empty when the pointer is null.
///
/// # Safety
/// `ptr` must be null or point to `len` initialised values that live as long as `'a`.
unsafe fn slice<'a, T>(ptr: *const T, len: usize) -> &'a [T] {
    if ptr.is_null() || len == 0 {
        &[]
    } else {
        // SAFETY: guaranteed by the caller.
        unsafe { std::slice::from_raw_parts(ptr, len) }
    }
}

macro_rules! model_array {
    ($(#[$doc:meta] $name:ident : $ty:ty, $count:ident, $width:expr;)*) => {
        impl Model {
            $(
                #[$doc]
                pub fn $name(&self) -> &[$ty] {
                    let m = self.raw();
                    // SAFETY: MuJoCo allocates `$name` with `$count * $width` entries for the
                    // model's lifetime, which bounds the returned borrow.
                    unsafe { slice(m.$name, m.$count as usize * $width) }
                }
            )*
        }
    };
}

model_array! {
    /// Body position relative to its parent, m: nbody x 3, row-major.
    body_pos: f64, nbody, 3;
    /// Body orientation relative to its parent (w, x, y, z): nbody x 4.
    body_quat: f64, nbody, 4;
    /// Reference joint positions (the angle at which a hinge's body has its `quat`), rad: nq.
    qpos0: f64, nq, 1;
    /// Body centre of mass in the body frame, m: nbody x 3.
    body_ipos: f64, nbody, 3;
    /// Orientation of the inertia frame (w, x, y, z): nbody x 4.
    body_iquat: f64, nbody, 4;
    /// Body mass, kg: nbody.
    body_mass: f64, nbody, 1;
    /// Principal inertia about the centre of mass in the iquat frame, kg m^2: nbody x 3.
    body_inertia: f64, nbody, 3;
    /// Parent body id: nbody.
    body_parentid: i32, nbody, 1;
    /// Joint type (mjtJoint; 3 = hinge): njnt.
    jnt_type: i32, njnt, 1;
    /// Body id of each joint: njnt.
    jnt_bodyid: i32, njnt, 1;
    /// Joint axis in the body frame: njnt x 3.
    jnt_axis: f64, njnt, 3;
    /// Joint position in the body frame, m: njnt x 3.
    jnt_pos: f64, njnt, 3;
    /// Whether each joint's range applies (1) or not (0): njnt.
    jnt_limited: u8, njnt, 1;
    /// Joint range (lo, hi), rad for hinges: njnt x 2.
    jnt_range: f64, njnt, 2;
    /// Coulomb friction (frictionloss) per dof, N m: nv.
    dof_frictionloss: f64, nv, 1;
    /// Viscous damping per dof, N m s/rad: nv.
    dof_damping: f64, nv, 1;
    /// Armature (rotor) inertia per dof, kg m^2: nv.
    dof_armature: f64, nv, 1;
    /// Site position in its body frame, m: nsite x 3.
    site_pos: f64, nsite, 3;
    /// Site orientation in its body frame (w, x, y, z): nsite x 4.
    site_quat: f64, nsite, 4;
    /// Body id of each site: nsite.
    site_bodyid: i32, nsite, 1;
    /// Actuator force range (lo, hi), N m: nu x 2.
    actuator_forcerange: f64, nu, 2;
    /// Actuator gear (first entry is the joint gear): nu x 6.
    actuator_gear: f64, nu, 6;
}

impl Model {
    /// Loads and compiles an MJCF file, or a URDF with its sidecar ([`urdf`]). MuJoCo's own
    /// error text is returned in the `Err`.
    pub fn from_xml(path: &Path) -> Result<Model> {
        let _parsing = LOADING
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        if urdf::is_urdf(path) && path.is_file() {
            return urdf::load(path);
        }
        Model::load_file(path)
    }

    /// The model file at `path` as MuJoCo reads it (MJCF, or a URDF as its own reader takes
    /// it, without what [`urdf`] adds); the caller holds [`LOADING`].
    fn load_file(path: &Path) -> Result<Model> {
        install_handlers();
        let load_err = |message: String| Error::ModelLoad {
            path: path.to_path_buf(),
            message,
        };
        if !path.is_file() {
            let looked = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
            let what = if path.is_dir() {
                "a folder, not an MJCF file"
            } else {
                "no such model file"
            };
            return Err(Error::NoModelFile {
                path: path.to_path_buf(),
                looked,
                what,
            });
        }
        let cpath = CString::new(path.to_string_lossy().as_bytes())
            .map_err(|_| load_err("path contains a NUL byte".into()))?;
        let mut buf = vec![0 as c_char; 1000];
        // SAFETY: `cpath` is NUL-terminated, `buf` has the length we pass, the VFS is null.
        let ptr = unsafe {
            ffi::mj_loadXML(
                cpath.as_ptr(),
                std::ptr::null(),
                buf.as_mut_ptr(),
                buf.len() as i32,
            )
        };
        if ptr.is_null() {
            // SAFETY: MuJoCo writes a NUL-terminated message into `buf` (zeroed beforehand).
            let msg = unsafe { CStr::from_ptr(buf.as_ptr()) }.to_string_lossy();
            // one line: MuJoCo's message may span several
            let one_line: Vec<&str> = msg
                .lines()
                .map(str::trim)
                .filter(|l| !l.is_empty())
                .collect();
            let joined = one_line.join("; ").replace(":; ", ": ");
            return Err(load_err(joined));
        }
        Ok(Model { ptr })
    }

    fn raw(&self) -> &ffi::mjModel {
        // SAFETY: `ptr` is non-null and valid for the lifetime of `self`.
        unsafe { &*self.ptr }
    }

    /// Number of generalised coordinates.
    pub fn nq(&self) -> usize {
        self.raw().nq as usize
    }
    /// Number of degrees of freedom.
    pub fn nv(&self) -> usize {
        self.raw().nv as usize
    }
    /// Number of actuators.
    pub fn nu(&self) -> usize {
        self.raw().nu as usize
    }
    /// Number of bodies, including the world body 0.
    pub fn nbody(&self) -> usize {
        self.raw().nbody as usize
    }
    /// Number of joints.
    pub fn njnt(&self) -> usize {
        self.raw().njnt as usize
    }
    /// Physics timestep, s.
    pub fn timestep(&self) -> f64 {
        self.raw().opt.timestep
    }
    /// Gravity vector, m/s^2.
    pub fn gravity(&self) -> [f64; 3] {
        self.raw().opt.gravity
    }
    /// Whether contacts are disabled by `<flag contact="disable"/>`.
    pub fn contacts_disabled(&self) -> bool {
        self.raw().opt.disableflags & (ffi::mjDSBL_CONTACT as i32) != 0
    }

    /// Turns the frictionloss (Coulomb) constraint rows off, so `inverse` gives
    /// M qacc + C(q, qd) + b qd alone (the caller adds c sign(qd) as the planner's model does).
    pub fn disable_frictionloss(&mut self) {
        // SAFETY: `ptr` is valid and `&mut self` gives exclusive access; no Data borrows the
        // model while it is mutably borrowed.
        unsafe { (*self.ptr).opt.disableflags |= ffi::mjDSBL_FRICTIONLOSS as i32 }
    }

    /// Id of a named object, or `None` when there is none of that kind and name.
    pub fn name2id(&self, kind: ObjType, name: &str) -> Option<usize> {
        let cname = CString::new(name).ok()?;
        // SAFETY: the model is valid and `cname` NUL-terminated.
        let id = unsafe { ffi::mj_name2id(self.ptr, kind.raw(), cname.as_ptr()) };
        usize::try_from(id).ok()
    }

    /// The custom `<text name=... data=...>` field's data, or `None` when it is absent or not
    /// UTF-8.
    pub fn text(&self, name: &str) -> Option<&str> {
        let id = self.name2id(ObjType::Text, name)?;
        let m = self.raw();
        // SAFETY: text_adr/size have ntext entries and text_data ntextdata bytes, allocated for
        // the model's lifetime; id < ntext because mj_name2id found it.
        let (adr, data) = unsafe {
            (
                slice(m.text_adr, m.ntext as usize),
                slice(m.text_data.cast::<u8>(), m.ntextdata as usize),
            )
        };
        let start = usize::try_from(*adr.get(id)?).ok()?;
        // the entry is NUL-terminated (text_size counts the NUL)
        let rest = data.get(start..)?;
        let end = rest.iter().position(|&b| b == 0)?;
        std::str::from_utf8(&rest[..end]).ok()
    }

    /// Joint positions of the keyframe `name` (nq, rad), or `None` when there is no such key.
    pub fn key_qpos(&self, name: &str) -> Option<&[f64]> {
        let id = self.name2id(ObjType::Key, name)?;
        let m = self.raw();
        let nq = m.nq as usize;
        // SAFETY: key_qpos has nkey x nq entries allocated for the model's lifetime.
        let all = unsafe { slice(m.key_qpos, m.nkey as usize * nq) };
        all.get(id * nq..(id + 1) * nq)
    }

    /// Values of the custom `<numeric name=...>` field, or `None` when it is absent.
    pub fn numeric(&self, name: &str) -> Option<&[f64]> {
        let id = self.name2id(ObjType::Numeric, name)?;
        let m = self.raw();
        // SAFETY: numeric_adr/size have nnumeric entries and numeric_data nnumericdata entries,
        // allocated for the model's lifetime; `id < nnumeric` because mj_name2id found it.
        let (adr, size, data) = unsafe {
            (
                slice(m.numeric_adr, m.nnumeric as usize),
                slice(m.numeric_size, m.nnumeric as usize),
                slice(m.numeric_data, m.nnumericdata as usize),
            )
        };
        let start = usize::try_from(*adr.get(id)?).ok()?;
        let len = usize::try_from(*size.get(id)?).ok()?;
        data.get(start..start + len)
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
