//! The crate's one error type. Every variant carries the fields needed to diagnose it.

pub mod cad;
mod shown;
pub mod stop;

pub use cad::CadProblem;
use shown::shown;

use std::path::PathBuf;

/// Everything that can go wrong, from a malformed file to an infeasible state.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// A JSON document did not parse or did not match its schema.
    #[error("{}: {}", one_line(what), one_line(&source.to_string()))]
    Json {
        /// What was being read (usually a file name).
        what: String,
        /// serde_json's reason, with line and column.
        source: serde_json::Error,
    },
    /// A JSON file holds an array where an object with named fields stands.
    #[error(
        "{}: {} must be an object with named fields, not an array",
        one_line(what),
        at
    )]
    NotAnObject {
        /// The file.
        what: String,
        /// Where (dotted field names and indices).
        at: String,
    },
    /// MuJoCo refused the model file; `message` is MuJoCo's own text.
    #[error("MuJoCo could not load {path}: {message}")]
    ModelLoad {
        /// The MJCF file.
        path: PathBuf,
        /// MuJoCo's error text.
        message: String,
    },
    /// A harness setting leaves its range at a servo of the servo range (a gain scaled past its
    /// largest value).
    #[error("at the servo range's {servo}: {source}")]
    ServoRangeSetting {
        /// The servo of the range.
        servo: String,
        /// The setting refused there.
        source: Box<Error>,
    },
    /// MuJoCo could not copy a loaded model (out of memory).
    #[error("MuJoCo could not copy the model (out of memory)")]
    ModelCopy,
    /// A model file whose XML could not be read for the files it includes.
    #[error("model {}: its XML could not be read for the files it includes: {message}", path.display())]
    ModelXml {
        /// The MJCF file (the main one or an included one).
        path: PathBuf,
        /// The XML reader's words.
        message: String,
    },
    /// The model file named does not exist, or is not a file.
    #[error("model {}: {what} (looked for {})", path.display(), looked.display())]
    NoModelFile {
        /// The file as given.
        path: PathBuf,
        /// Where it was looked for (absolute).
        looked: PathBuf,
        /// What was found there: "no such model file" or "a folder, not an MJCF file".
        what: &'static str,
    },
    /// A plan's model was not found (with its recorded hash) where it was looked for.
    #[error("the plan's model {file} (with the plan's SHA-256) was not found; looked for {}; name it with --model", looked.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", "))]
    ModelNotFound {
        /// The model file recorded in the plan.
        file: String,
        /// Where it was looked for, in order.
        looked: Vec<PathBuf>,
    },
    /// A URDF without its sidecar file (what a URDF cannot say: task, Sigma, hand, start).
    #[error("{}: a URDF needs its sidecar {} (task, sigma, start and the hand's link and place; docs/arms.md): {reason}", urdf.display(), sidecar.display())]
    UrdfSidecar {
        /// The URDF file.
        urdf: PathBuf,
        /// The sidecar looked for.
        sidecar: PathBuf,
        /// Why it was not read (missing, malformed, a field out of place).
        reason: String,
    },
    /// The URDF itself could not be read by the URDF parser (its `<limit>` tags).
    #[error("{}: {reason}", urdf.display())]
    Urdf {
        /// The URDF file.
        urdf: PathBuf,
        /// The parser's message, or the joint whose limit is missing.
        reason: String,
    },
    /// The model loaded but does not describe the arm this tool plans for.
    #[error("model field {field}: {reason}")]
    ModelField {
        /// The MJCF/mjModel field, e.g. `jnt_axis[1]` or `numeric torque_limit`.
        field: String,
        /// What is wrong with it.
        reason: String,
    },
    /// MuJoCo raised a warning during a step (e.g. a NaN in qpos, which silently resets the state).
    #[error("MuJoCo warning {kind} at t = {time:.6} s (info {info})")]
    SimWarning {
        /// The warning's name, e.g. `BADQPOS`.
        kind: &'static str,
        /// Simulation time at which it was seen, s.
        time: f64,
        /// MuJoCo's `lastinfo` for the warning (usually the offending index).
        info: i32,
    },
    /// A slice handed to MuJoCo has the wrong length.
    #[error("{what}: expected {expected} values, got {got}")]
    Length {
        /// Which array.
        what: &'static str,
        /// Length the model needs.
        expected: usize,
        /// Length given.
        got: usize,
    },
    /// One segment of a hand path is malformed.
    #[error("path segment {number} of {count} (counted from 1): {reason}")]
    PathSegment {
        /// Its number in `segments`, counted from 1.
        number: usize,
        /// How many segments the path has.
        count: usize,
        /// What is wrong with it.
        reason: String,
    },
    /// A hand path is malformed as a whole.
    #[error("invalid path: {reason}")]
    Path {
        /// What is wrong with it.
        reason: String,
    },
    /// A hand point lies outside the arm's workspace.
    #[error("hand point ({x:.4}, {y:.4}) m{} is out of reach: {reason}", at_s(*s))]
    Unreachable {
        /// Arc length along the path, m.
        s: f64,
        /// Hand x, m.
        x: f64,
        /// Hand y, m.
        y: f64,
        /// Why (distance from the base against the reachable annulus).
        reason: String,
    },
    /// The Jacobian lost rank: the hand cannot move in some direction.
    #[error(
        "singular configuration q = {q:?} rad: smallest singular value of J is {sigma_min:.3e} m"
    )]
    Singular {
        /// Joint angles (n), rad.
        q: Vec<f64>,
        /// Smallest singular value of J (m x n), m (rad for orientation rows).
        sigma_min: f64,
    },
    /// [J; Sigma] is not regular at this configuration, so Rx does not parameterise self-motion.
    #[error("[J; Sigma] is singular at q = {q:?} rad (Sigma·U = {sigma_u:.3e})")]
    SigmaSingular {
        /// Joint angles (n), rad.
        q: Vec<f64>,
        /// Sigma·U, which must stay away from zero.
        sigma_u: f64,
    },
    /// `sim` without a plan file, or `validate --methods`, for an arm no path in paths/ is made
    /// for.
    #[error("no JSON path in {}/ is made for {} (a path's \"model\" field names its arm): add one there, or give `sim` the path with --path", folder.display(), model.display())]
    NoPathForModel {
        /// The model file.
        model: std::path::PathBuf,
        /// The folder searched.
        folder: std::path::PathBuf,
    },
    /// A harness for an arm with no velocity-loop gains: neither its settings nor its model
    /// give them (only the Table I arm has defaults).
    #[error("no velocity-loop gains for this {joints}-joint arm: declare <numeric name=\"servo_kp\"> and <numeric name=\"servo_ki\"> in its model, or velocity_kp and velocity_ki in the harness settings (--config)")]
    ServoGainsMissing {
        /// Joints n.
        joints: usize,
    },
    /// The task and the arm do not leave exactly one redundant degree of freedom.
    #[error("the task has {task_rows} coordinates and the arm {joints} joints: exactly one redundant degree of freedom is needed (joints = coordinates + 1, and Sigma with one value per joint)")]
    RedundancyDegree {
        /// Task coordinates m.
        task_rows: usize,
        /// Joints n.
        joints: usize,
    },
    /// A chain arm whose joint count the planner is not built for (3 to 7: a task of 2 to 6 of
    /// the hand's coordinates, one joint more).
    #[error("the planner is built for chain arms of {lo} to {hi} joints (a task of {} to {} hand coordinates and one redundant joint); this arm has {joints}", lo - 1, hi - 1)]
    ChainJoints {
        /// Joints n.
        joints: usize,
        /// The joint counts built, lo..=hi.
        lo: usize,
        /// See `lo`.
        hi: usize,
    },
    /// No configuration of the start key's branch near this point and Rx (the arm follows one
    /// branch, by continuity).
    #[error("no configuration of the start key's branch near s = {s:.4} m, Rx = {rx:.4} rad")]
    OffBranch {
        /// Arc length, m.
        s: f64,
        /// Rx, rad.
        rx: f64,
    },
    /// Newton's inverse kinematics did not reach the hand target and Rx.
    #[error("inverse kinematics did not converge (stopped after {iterations} iterations at residual {residual:.3e}): the point may be out of reach or the start too far from it")]
    IkNotConverged {
        /// Newton iterations taken.
        iterations: usize,
        /// The norm of the last [task error; Rx error] (m and rad mixed).
        residual: f64,
    },
    /// Closed-form inverse kinematics (4) needs Sigma = [1, 1, 1].
    #[error(
        "unsupported Sigma {sigma:?}: the closed-form inverse kinematics needs Sigma = [1, 1, 1]"
    )]
    UnsupportedSigma {
        /// The Sigma given.
        sigma: [f64; 3],
    },
    /// A number that must be finite is NaN or infinite.
    #[error("{what} is not finite ({value})")]
    NonFinite {
        /// Which quantity.
        what: String,
        /// Its value.
        value: f64,
    },
    /// No motion at any speed down to `speed` keeps the limits; `s` is where the deepest attempt
    /// stopped and `cause` what bound there.
    #[error("no feasible motion at {speed:.4} m/s or faster: the best attempt stopped at s = {s:.4} m ({stop})")]
    Infeasible {
        /// The lowest speed tried, m/s.
        speed: f64,
        /// Arc length where the deepest attempt stopped, m.
        s: f64,
        /// Why it stopped there (which limit of which joint, or what was missing).
        stop: stop::Stop,
    },
    /// A path from CAD/CAM (G-code or DXF) that cannot be planned as drawn.
    #[error("{0}")]
    Cad(CadProblem),
    /// A results page could not be rendered from its template.
    #[error("{}: the page's template failed: {source}", path.display())]
    Template {
        /// The page.
        path: PathBuf,
        /// askama's reason.
        source: askama::Error,
    },
    /// A plan file is malformed.
    #[error("plan {what}: {reason}")]
    Plan {
        /// The field.
        what: String,
        /// What is wrong.
        reason: String,
    },
    /// An error about the content of a file, with the file named.
    #[error("{}: {source}", path.display())]
    InFile {
        /// The file.
        path: PathBuf,
        /// What is wrong in it.
        source: Box<Error>,
    },
    /// A plan fails the independent check.
    #[error("plan check failed: {what} at sample {k} (t = {t:.3} s): {detail}")]
    Check {
        /// Which check.
        what: &'static str,
        /// Sample index.
        k: usize,
        /// Its time, s.
        t: f64,
        /// The numbers.
        detail: String,
    },
    /// No plan passes the harness's torque gate within the margins searched.
    #[error("no plan passes the harness's torque gate at margins up to {margin}: {reason}")]
    Unvalidated {
        /// The largest margin searched.
        margin: f64,
        /// What happened at that margin.
        reason: String,
    },
    /// A file or folder could not be read or written as asked (malformed settings, an output
    /// folder holding other files, a CSV writer).
    #[error("{path}: {reason}")]
    File {
        /// The file or folder.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// An output destination is refused before anything is planned or written.
    #[error("{}: {why}", path.display())]
    Output {
        /// The destination as given.
        path: PathBuf,
        /// Why.
        why: Refusal,
    },
    /// The caller asked planning to stop ([`crate::planner::Progress::cancelled`]).
    #[error("interrupted: planning stopped at the caller's request")]
    Interrupted,
    /// A planner or plan setting is out of range.
    #[error("invalid setting {name} = {}: {reason}", shown(*value))]
    Setting {
        /// The option.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The accepted range.
        reason: &'static str,
    },
}

/// Why an output destination is refused (see [`crate::output`]).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum Refusal {
    /// A file is to be written where something else is.
    #[error("refusing to write a file here: it is {kind}")]
    NotARegularFile {
        /// What is there ("a folder", "a FIFO", "a device", "a socket").
        kind: &'static str,
    },
    /// A results folder is to be written where something else is.
    #[error("refusing to replace this with a results folder: it is {kind}")]
    NotAFolder {
        /// What is there.
        kind: &'static str,
    },
    /// A results folder holds something a run does not write.
    #[error("refusing to replace this folder: it holds {}, which a run does not write (choose another --out)", entry.display())]
    ForeignEntry {
        /// The first such entry.
        entry: PathBuf,
    },
    /// Part of the destination's folder path is not a folder.
    #[error("cannot create a folder here: it is {kind}")]
    NotAFolderOnTheWay {
        /// What is there.
        kind: &'static str,
    },
    /// The destination's folder may not be written.
    #[error("folder not writable ({reason})")]
    FolderNotWritable {
        /// The operating system's reason.
        reason: String,
    },
    /// `.`, `..`, `/` (or, for a file, a name ending in `/`): nothing of its own to write.
    #[error("names no file or folder of its own (., .., /, or a file name ending in /)")]
    NoName,
    /// Symbolic links that lead to each other.
    #[error("a loop of symbolic links")]
    LinkLoop,
    /// The destination is one of the run's own inputs (the same file, by any name).
    #[error("refusing to write over {}, an input of this run", input.display())]
    IsAnInput {
        /// The input as given.
        input: PathBuf,
    },
    /// The destination was replaced by other processes on every try.
    #[error("the folder kept changing while it was being replaced (other runs?); try again")]
    KeptChanging,
    /// An output name without the extension it needs.
    #[error("must end in {expected} ({why})")]
    Extension {
        /// The extension, e.g. ".json".
        expected: &'static str,
        /// What depends on it.
        why: &'static str,
    },
}

/// `text` with its control characters (a newline quoted from a malformed file) escaped, so an
/// error stays on one line.
pub fn one_line(text: &str) -> String {
    text.chars()
        .map(|c| {
            if c.is_control() {
                c.escape_default().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

/// " at s = ... m" when the arc length is known (finite), else nothing.
fn at_s(s: f64) -> String {
    if s.is_finite() {
        format!(" at s = {s:.4} m")
    } else {
        String::new()
    }
}

/// The first setting whose range check failed, as an [`Error::Setting`]; each check is
/// (name, value, within its range, the range in words).
pub fn check_settings(checks: &[(&'static str, f64, bool, &'static str)]) -> Result<()> {
    match checks.iter().find(|c| !c.2) {
        Some(&(name, value, _, reason)) => Err(Error::Setting {
            name,
            value,
            reason,
        }),
        None => Ok(()),
    }
}

/// The [`Error::Io`] of a failed operation on `path`, for `map_err`.
pub fn io(path: &std::path::Path) -> impl FnOnce(std::io::Error) -> Error + '_ {
    move |source| Error::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Result with the crate's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

/// The process exit of a command: its own exit code, or the error on one `error:` line of
/// stderr and exit code 2.
pub fn exit_code(result: Result<std::process::ExitCode>) -> std::process::ExitCode {
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {}", one_line(&e.to_string()));
            std::process::ExitCode::from(2)
        }
    }
}
