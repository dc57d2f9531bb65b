//! A URDF as a model: MuJoCo's own URDF reader takes the links, joints, masses, inertias,
//! damping, friction and ranges, and MuJoCo writes them back as MJCF (`mj_saveLastXML`);
//! what a URDF cannot say comes from its sidecar, `NAME.urdf.toml` beside it (the task, Sigma,
//! the start pose, the hand's link and place on it, servo gains, armature, motor peaks), and
//! the torque and velocity limits from the URDF's own `<limit effort velocity>` tags (read by
//! the `urdf-rs` crate; MuJoCo drops them). The MJCF made of these is what the tool loads.
//! Geoms and meshes are left out (contact is off and the masses are the URDF's inertials).

use super::{
    ffi,
    model::{Model, ObjType},
};
use crate::error::{Error, Result};
use serde::Deserialize;
use std::ffi::CString;
use std::fmt::Write;
use std::os::raw::c_char;
use std::path::{Path, PathBuf};

/// The hand site: on `link`, at `pos` (3, m) in its frame, its z axis along `zaxis` (3).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct Hand {
    link: String,
    pos: [f64; 3],
    zaxis: [f64; 3],
}

/// What a URDF cannot say (`NAME.urdf.toml`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct Sidecar {
    /// planar, pose or axis.
    task: String,
    /// Sigma (n).
    sigma: Vec<f64>,
    /// The start configuration (n, rad): the inverse kinematics' branch.
    start: Vec<f64>,
    /// The hand site.
    hand: Hand,
    /// Velocity-loop gains (n each), N m s/rad and N m/rad.
    servo_kp: Option<Vec<f64>>,
    servo_ki: Option<Vec<f64>>,
    /// Rotor inertia per joint (n), kg m^2 (URDF has no field for it; 0 when absent).
    armature: Option<Vec<f64>>,
    /// The motors' peak torque per joint (n), N m; 1.5x the URDF's effort when absent.
    motor_peak: Option<Vec<f64>>,
    /// The physics step, s (0.1 ms when absent, as the shipped models').
    timestep: Option<f64>,
}

/// The sidecar of `urdf`: `NAME.urdf.toml` beside it.
pub fn sidecar_of(urdf: &Path) -> PathBuf {
    let mut name = urdf.file_name().unwrap_or_default().to_os_string();
    name.push(".toml");
    urdf.with_file_name(name)
}

/// Whether `path` names a URDF (by its extension, any case).
pub fn is_urdf(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("urdf"))
}

/// Loads the URDF at `path` with its sidecar as one model (see the module's documentation);
/// the caller holds the parser's lock (`LOADING`: [`Model::from_xml`]).
pub(super) fn load(path: &Path) -> Result<Model> {
    let sidecar_path = sidecar_of(path);
    let refuse = |reason: String| Error::UrdfSidecar {
        urdf: path.to_path_buf(),
        sidecar: sidecar_path.clone(),
        reason,
    };
    let text = std::fs::read_to_string(&sidecar_path).map_err(|e| refuse(e.to_string()))?;
    let sidecar: Sidecar = toml::from_str(&text).map_err(|e| refuse(e.message().to_string()))?;
    // one word (the arm's loader names the tasks it knows), so it cannot break the MJCF
    if sidecar.task.is_empty()
        || !sidecar
            .task
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_')
    {
        return Err(refuse(format!(
            "task must be one word such as axis, got {:?}",
            sidecar.task
        )));
    }
    let raw = Model::load_file(path)?;
    let mjcf = last_xml(path)?;
    let names = joint_names(&raw)?;
    let limits = limits(path, &names)?;
    let n = names.len();
    for (what, len) in [
        ("sigma", sidecar.sigma.len()),
        ("start", sidecar.start.len()),
    ] {
        if len != n {
            return Err(refuse(format!("{what} has {len} values for {n} joints")));
        }
    }
    let edited = assemble(&mjcf, &sidecar, &limits, &names).map_err(refuse)?;
    let file = temp_xml()?;
    std::fs::write(file.path(), edited).map_err(|source| Error::Io {
        path: file.path().to_path_buf(),
        source,
    })?;
    Model::load_file(file.path())
}

/// The joints' names in the model's order (n).
fn joint_names(model: &Model) -> Result<Vec<String>> {
    (0..model.njnt())
        .map(|j| {
            model
                .id2name(ObjType::Joint, j)
                .ok_or_else(|| Error::ModelField {
                    field: format!("joint {}", j + 1),
                    reason: "has no name: a URDF joint always has one".into(),
                })
        })
        .collect()
}

/// A new temporary `.xml` file (removed when dropped).
fn temp_xml() -> Result<tempfile::NamedTempFile> {
    tempfile::Builder::new()
        .suffix(".xml")
        .tempfile()
        .map_err(|source| Error::Io {
            path: std::env::temp_dir(),
            source,
        })
}

/// The MJCF MuJoCo keeps of the model it loaded last (the URDF just read), as text.
fn last_xml(urdf: &Path) -> Result<String> {
    let out = temp_xml()?;
    let load_err = |message: String| Error::ModelLoad {
        path: urdf.to_path_buf(),
        message,
    };
    let cpath = CString::new(out.path().to_string_lossy().as_bytes())
        .map_err(|_| load_err("temporary path contains a NUL byte".into()))?;
    let mut buf = vec![0 as c_char; 1000];
    // SAFETY: `cpath` is NUL-terminated, `buf` has the length we pass; a null model makes
    // MuJoCo write the last model it parsed, process-wide: the URDF loaded just before, since
    // the caller holds `LOADING` across both.
    let ok = unsafe {
        ffi::mj_saveLastXML(
            cpath.as_ptr(),
            std::ptr::null(),
            buf.as_mut_ptr(),
            buf.len() as i32,
        )
    };
    if ok == 0 {
        let msg = super::model::message_in(&buf);
        return Err(load_err(format!("could not write it as MJCF: {msg}")));
    }
    std::fs::read_to_string(out.path()).map_err(|source| Error::Io {
        path: out.path().to_path_buf(),
        source,
    })
}

/// Each joint's (effort N m, velocity rad/s) from the URDF's `<limit>` tags, in `names`' order.
fn limits(urdf: &Path, names: &[String]) -> Result<Vec<(f64, f64)>> {
    let refuse = |reason: String| Error::Urdf {
        urdf: urdf.to_path_buf(),
        reason,
    };
    let robot = urdf_rs::read_file(urdf).map_err(|e| refuse(e.to_string()))?;
    names
        .iter()
        .map(|name| {
            let j = robot
                .joints
                .iter()
                .find(|j| &j.name == name)
                .ok_or_else(|| refuse(format!("joint {name:?} not found by the URDF parser")))?;
            let (e, v) = (j.limit.effort, j.limit.velocity);
            if !(e.is_finite() && e > 0.0 && v.is_finite() && v > 0.0) {
                let why = format!(
                    "joint {name:?}: <limit effort velocity> must be positive, got {e} and {v}"
                );
                return Err(refuse(why));
            }
            Ok((e, v))
        })
        .collect()
}

/// Numbers as MJCF writes them, separated by spaces.
fn data(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x}")).collect();
    items.join(" ")
}

/// The MJCF of the URDF with the sidecar's and the limits' parts: no geoms or assets, contact
/// off, the step and the Coulomb friction's stiffness as the shipped models', the hand site,
/// the custom fields, motors and the start key. The reason when the sidecar does not fit.
fn assemble(
    mjcf: &str,
    sidecar: &Sidecar,
    limits: &[(f64, f64)],
    names: &[String],
) -> std::result::Result<String, String> {
    let n = names.len();
    let per_joint = |what: &str, v: &Option<Vec<f64>>| match v {
        Some(v) if v.len() != n => Err(format!("{what} has {} values for {n} joints", v.len())),
        _ => Ok(()),
    };
    per_joint("servo_kp", &sidecar.servo_kp)?;
    per_joint("servo_ki", &sidecar.servo_ki)?;
    per_joint("armature", &sidecar.armature)?;
    per_joint("motor_peak", &sidecar.motor_peak)?;
    let body = kept_lines(mjcf);
    let with_site = place_hand(&body, &sidecar.hand)?;
    let with_joints = joint_defaults(&with_site, sidecar.armature.as_deref(), names);
    let mut tail = String::new();
    let effort: Vec<f64> = limits.iter().map(|l| l.0).collect();
    let velocity: Vec<f64> = limits.iter().map(|l| l.1).collect();
    let _ = writeln!(tail, "  <custom>");
    let _ = writeln!(
        tail,
        "    <numeric name=\"torque_limit\" data=\"{}\"/>",
        data(&effort)
    );
    let _ = writeln!(
        tail,
        "    <numeric name=\"velocity_limit\" data=\"{}\"/>",
        data(&velocity)
    );
    let _ = writeln!(
        tail,
        "    <numeric name=\"sigma\" data=\"{}\"/>",
        data(&sidecar.sigma)
    );
    for (name, gains) in [
        ("servo_kp", &sidecar.servo_kp),
        ("servo_ki", &sidecar.servo_ki),
    ] {
        if let Some(g) = gains {
            let _ = writeln!(tail, "    <numeric name=\"{name}\" data=\"{}\"/>", data(g));
        }
    }
    let _ = writeln!(tail, "    <text name=\"task\" data=\"{}\"/>", sidecar.task);
    let _ = writeln!(tail, "  </custom>");
    let _ = writeln!(tail, "  <actuator>");
    for (i, name) in names.iter().enumerate() {
        let peak = sidecar
            .motor_peak
            .as_ref()
            .map_or(1.5 * effort[i], |p| p[i]);
        let _ = writeln!(tail, "    <motor joint=\"{name}\" gear=\"1\" ctrllimited=\"true\" ctrlrange=\"{} {peak}\" forcelimited=\"true\" forcerange=\"{} {peak}\"/>", -peak, -peak);
    }
    let _ = writeln!(tail, "  </actuator>");
    let _ = writeln!(
        tail,
        "  <keyframe><key name=\"start\" qpos=\"{}\"/></keyframe>",
        data(&sidecar.start)
    );
    let step = sidecar.timestep.unwrap_or(1e-4);
    let option = format!("  <option timestep=\"{step}\"><flag contact=\"disable\"/></option>\n");
    let end = with_joints
        .rfind("</mujoco>")
        .ok_or("MuJoCo's MJCF has no </mujoco>")?;
    let open = with_joints
        .find('>')
        .ok_or("MuJoCo's MJCF has no <mujoco>")?
        + 1;
    Ok(format!(
        "{}\n{option}{}{tail}</mujoco>\n",
        &with_joints[..open],
        &with_joints[open..end]
    ))
}

/// MuJoCo's MJCF without its geoms, assets, options and sizes (one element a line, as
/// `mj_saveLastXML` writes them; the compiler settings kept: angles, limits).
fn kept_lines(mjcf: &str) -> String {
    let mut out = String::new();
    let mut skipping: Option<&str> = None;
    for line in mjcf.lines() {
        let t = line.trim_start();
        if let Some(end) = skipping {
            if t.starts_with(end) {
                skipping = None;
            }
            continue;
        }
        let element = ["<asset>", "<option", "<size"]
            .iter()
            .find(|e| t.starts_with(**e));
        if t.starts_with("<geom") {
            continue;
        }
        if let Some(e) = element {
            // a block, unless it closes on its own line
            if !t.ends_with("/>") && !t.contains(&format!("</{}", &e[1..].trim_end_matches('>'))) {
                skipping = Some(match *e {
                    "<asset>" => "</asset>",
                    "<option" => "</option>",
                    _ => "</size>",
                });
            }
            continue;
        }
        out.push_str(line);
        out.push('\n');
    }
    out
}

/// The hand site added to the body named `hand.link` (refused when no body has that name).
fn place_hand(mjcf: &str, hand: &Hand) -> std::result::Result<String, String> {
    let tag = format!("<body name=\"{}\"", hand.link);
    let at = mjcf
        .find(&tag)
        .ok_or_else(|| format!("hand.link {:?}: no such link in the model (fixed links are merged into their parent by MuJoCo's URDF reader: name the moving link)", hand.link))?;
    let close = at + mjcf[at..].find('>').ok_or("a body tag without its end")? + 1;
    let [x, y, z] = hand.pos;
    let [a, b, c] = hand.zaxis;
    let site = format!(
        "\n      <site name=\"hand\" pos=\"{x} {y} {z}\" zaxis=\"{a} {b} {c}\" size=\"0.003\"/>"
    );
    Ok(format!("{}{site}{}", &mjcf[..close], &mjcf[close..]))
}

/// Every joint given the shipped models' stiff Coulomb friction (solreffriction,
/// solimpfriction) and its armature from the sidecar.
fn joint_defaults(mjcf: &str, armature: Option<&[f64]>, names: &[String]) -> String {
    let mut out = mjcf.to_string();
    for (i, name) in names.iter().enumerate() {
        let tag = format!("<joint name=\"{name}\"");
        let a = armature.map_or(0.0, |a| a[i]);
        let with = format!("{tag} armature=\"{a}\" solreffriction=\"0.0002 1\" solimpfriction=\"0.99 0.999 0.001\"");
        out = out.replacen(&tag, &with, 1);
    }
    out
}
