//! The compiled model, [`Model`] (an `mjModel` loaded from MJCF), and what it says: its
//! sizes, names and arrays.

use super::ffi;
use crate::error::{Error, Result};
use std::ffi::{c_char, CStr, CString};
use std::path::Path;

/// A compiled MuJoCo model (`mjModel`): read-only once shared; changed only through `&mut self`
/// (`disable_frictionloss`, `scale_friction`) while no `Data` borrows it.
pub struct Model {
    pub(super) ptr: *mut ffi::mjModel,
}

// SAFETY: an mjModel is mutated only through `&mut self` (exclusive access), and MuJoCo reads it
// concurrently from several mjData without synchronisation by design.
unsafe impl Send for Model {}
// SAFETY: see `Send`: shared access (`&self`) is read-only.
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
        // SAFETY: `ptr` came from mj_loadXML or mj_copyModel, is non-null and is freed exactly
        // once here.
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
pub(super) unsafe fn slice<'a, T>(ptr: *const T, len: usize) -> &'a [T] {
    if ptr.is_null() || len == 0 {
        &[]
    } else {
        // SAFETY: guaranteed by the caller.
        unsafe { std::slice::from_raw_parts(ptr, len) }
    }
}

macro_rules! model_array {
    ($(#[$doc:meta] $name:ident : $ty:ty, $count:ident, $width:expr;)*) => {
        /// MuJoCo's error message in `buf` (zeroed before MuJoCo wrote into it), on one line: its
/// message may span several.
pub(super) fn message_in(buf: &[c_char]) -> String {
    if buf.last() != Some(&0) {
        return String::from("(unterminated message)");
    }
    // SAFETY: `buf` ends with a NUL (checked above), so the message is NUL-terminated inside it.
    let msg = unsafe { CStr::from_ptr(buf.as_ptr()) }.to_string_lossy();
    let lines: Vec<&str> = msg
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect();
    lines.join("; ").replace(":; ", ": ")
}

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
    /// The model file at `path` as MuJoCo reads it (MJCF, or a URDF as its own reader takes
    /// it, without what [`super::urdf`] adds); the caller holds the parser's lock (`LOADING`,
    /// in [`Model::from_xml`]).
    pub(super) fn load_file(path: &Path) -> Result<Model> {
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
            return Err(load_err(message_in(&buf)));
        }
        Ok(Model { ptr })
    }

    pub(super) fn raw(&self) -> &ffi::mjModel {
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

    /// A copy of the model (MuJoCo's `mj_copyModel`): its own arrays, to change apart from this
    /// one; `None` when MuJoCo cannot allocate it.
    pub fn copied(&self) -> Option<Model> {
        // SAFETY: `ptr` is valid; a null destination makes MuJoCo allocate the copy, which the
        // new `Model` owns and frees once (its Drop).
        let ptr = unsafe { ffi::mj_copyModel(std::ptr::null_mut(), self.ptr) };
        (!ptr.is_null()).then_some(Model { ptr })
    }

    /// Every joint's friction scaled by `factor`: Coulomb (`dof_frictionloss`, N m) and viscous
    /// (`dof_damping`, N m s/rad), nv entries each.
    pub fn scale_friction(&mut self, factor: f64) {
        let nv = self.nv();
        // SAFETY: `ptr` is valid, `&mut self` gives exclusive access (no Data borrows the model
        // meanwhile), and MuJoCo allocates both arrays with nv entries.
        unsafe {
            let m = &mut *self.ptr;
            for a in [m.dof_frictionloss, m.dof_damping] {
                for x in std::slice::from_raw_parts_mut(a, nv) {
                    *x *= factor;
                }
            }
        }
    }

    /// Id of a named object, or `None` when there is none of that kind and name.
    pub fn name2id(&self, kind: ObjType, name: &str) -> Option<usize> {
        let cname = CString::new(name).ok()?;
        // SAFETY: the model is valid and `cname` NUL-terminated.
        let id = unsafe { ffi::mj_name2id(self.ptr, kind.raw(), cname.as_ptr()) };
        usize::try_from(id).ok()
    }

    /// Name of object `id` of `kind`, or `None` when it has none (or there is no such object).
    pub fn id2name(&self, kind: ObjType, id: usize) -> Option<String> {
        let id = i32::try_from(id).ok()?;
        // SAFETY: the model is valid; MuJoCo returns null (also for an id out of range) or a
        // NUL-terminated name it owns for the model's lifetime.
        let ptr = unsafe { ffi::mj_id2name(self.ptr, kind.raw(), id) };
        // SAFETY: non-null, NUL-terminated (above), read before the model can be dropped.
        (!ptr.is_null()).then(|| {
            unsafe { CStr::from_ptr(ptr) }
                .to_string_lossy()
                .into_owned()
        })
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
