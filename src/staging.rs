//! The temporary files and staging folders of outputs being written, and their removal when
//! a command is interrupted (Ctrl-C's SIGINT, SIGTERM, SIGHUP): each registers while it lives
//! ([`Live`]), and a command's binary calls [`remove_on_interrupt`] once, so an interrupted
//! run leaves the folder as it was (a SIGKILL, which no program can catch, still leaves them).
//! A leaf module: `output` depends on it.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The staging paths alive now.
static LIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
/// Held by a step an interrupt must not split (making a staging path and registering it, an
/// exchange and its check, the renames of two outputs that belong together): the interrupt
/// handler waits for it.
static UNSPLIT: Mutex<()> = Mutex::new(());

/// Exit status of an interrupted command (128 + SIGINT, as a shell reports Ctrl-C).
pub const INTERRUPTED: i32 = 130;

/// A temporary file or staging folder, registered while this value lives.
#[derive(Debug)]
pub struct Live(PathBuf);

impl Live {
    /// Registers `path` until the value is dropped.
    pub fn new(path: &Path) -> Live {
        if let Ok(mut live) = LIVE.lock() {
            live.push(path.to_path_buf());
        }
        Live(path.to_path_buf())
    }
}

impl Drop for Live {
    fn drop(&mut self) {
        if let Ok(mut live) = LIVE.lock() {
            if let Some(i) = live.iter().rposition(|p| *p == self.0) {
                live.swap_remove(i);
            }
        }
    }
}

/// Runs `f` whole: an interrupt meanwhile is handled after it.
pub fn uninterrupted<T>(f: impl FnOnce() -> T) -> T {
    let _whole = UNSPLIT.lock();
    f()
}

/// Installs the interrupt handler of a command: every live staging path is removed, then the
/// process exits with [`INTERRUPTED`]. Where no handler can be installed (one is already),
/// an interrupt ends the command as before.
pub fn remove_on_interrupt() {
    let _ = ctrlc::set_handler(|| {
        // after any step that must not be split, and to the exit: no new staging path is
        // made meanwhile
        let _whole = UNSPLIT.lock();
        let live = LIVE.lock();
        if let Ok(live) = &live {
            live.iter().for_each(|p| remove(p));
        }
        eprintln!("interrupted: the outputs being written were removed");
        std::process::exit(INTERRUPTED);
    });
}

/// Removes a file or a folder with what is in it (a few tries: the command's own thread may be
/// writing a file into it meanwhile).
fn remove(path: &Path) {
    for _ in 0..5 {
        let gone = match std::fs::symlink_metadata(path) {
            Err(_) => true,
            Ok(m) if m.is_dir() => std::fs::remove_dir_all(path).is_ok(),
            Ok(_) => std::fs::remove_file(path).is_ok(),
        };
        if gone {
            return;
        }
    }
}
