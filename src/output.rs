//! Where the commands write, and how: the output policy (docs/output-safety.md).
//!
//! - Every destination is checked when a command starts, before any planning or simulation:
//!   [`OutFile::new`] and [`OutDir::new`] refuse what they would not replace (a device, FIFO,
//!   socket or folder where a file goes; a file, or a folder holding files a run does not write,
//!   where a results folder goes; a name that is no file of its own: `.`, `..`, `/`, or one
//!   ending in `/`; a folder that cannot be written; a loop of symbolic links).
//! - A symbolic link is written through: its target is written (created when missing, or
//!   replaced), the link stays.
//! - A file is written to a uniquely named temporary file created exclusively in the
//!   destination's folder, flushed to disk, then renamed over the destination; the temporary
//!   file is removed on every error path. A reader sees the old file or the new one, whole.
//! - A results folder is written into a unique staging folder beside it, then swapped in by one
//!   atomic exchange (Linux `renameat2`), so concurrent runs into one folder leave exactly one
//!   run's complete output (the last to finish), never a mix.

use crate::error::{Error, Refusal, Result};
use std::fs::{self, Permissions};
use std::io::Write;
use std::os::unix::fs::{FileTypeExt, PermissionsExt};
use std::path::{Path, PathBuf};

/// Mode of a new output file before the umask (rw-rw-rw-, as any program creates files).
const NEW_FILE_MODE: u32 = 0o666;
/// Mode of a new results folder before the umask.
const NEW_FOLDER_MODE: u32 = 0o777;

fn refuse(path: &Path, why: Refusal) -> Error {
    Error::Output {
        path: path.to_path_buf(),
        why,
    }
}

use crate::error::io;

/// `path` names a file (`folder` false: not ending in `/`) or folder of its own: not `.`, `..`
/// or `/`.
fn check_named(path: &Path, folder: bool) -> Result<()> {
    let bytes = path.as_os_str().as_encoded_bytes();
    let dot = bytes == b"." || bytes.ends_with(b"/.") || bytes.ends_with(b"/./");
    let slash = !folder && bytes.ends_with(b"/");
    if dot || slash || path.file_name().is_none() {
        return Err(refuse(path, Refusal::NoName));
    }
    Ok(())
}

/// What kind of thing `meta` describes, for a refusal ("a folder", "a FIFO", ...).
fn kind_of(meta: &fs::Metadata) -> &'static str {
    let t = meta.file_type();
    if t.is_dir() {
        "a folder"
    } else if t.is_fifo() {
        "a FIFO"
    } else if t.is_socket() {
        "a socket"
    } else if t.is_char_device() || t.is_block_device() {
        "a device"
    } else if t.is_file() {
        "a regular file"
    } else {
        "not a regular file"
    }
}

/// The path writes go to: `path` itself, or the final target of a chain of symbolic links at
/// `path` (each relative target taken from its link's folder; the target need not exist yet).
fn through_links(path: &Path) -> Result<PathBuf> {
    let mut at = path.to_path_buf();
    // Linux's own limit on links followed in one lookup
    for _ in 0..40 {
        match fs::symlink_metadata(&at) {
            Ok(meta) if meta.file_type().is_symlink() => {
                let to = fs::read_link(&at).map_err(io(&at))?;
                at = if to.is_absolute() {
                    to
                } else {
                    folder_of(&at).join(to)
                };
            }
            _ => return Ok(at),
        }
    }
    Err(refuse(path, Refusal::LinkLoop))
}

/// The folder a destination's temporary goes into ("." for a bare file name).
fn folder_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// The folder `dir` can be created and written: its nearest existing ancestor is a folder
/// the process may write into (checked with access(2), nothing created).
fn check_writable_folder(dir: &Path) -> Result<()> {
    let mut at = dir.to_path_buf();
    loop {
        match fs::metadata(&at) {
            Ok(meta) if meta.is_dir() => break,
            Ok(meta) => {
                let kind = kind_of(&meta);
                return Err(refuse(&at, Refusal::NotAFolderOnTheWay { kind }));
            }
            Err(_) => match at.parent() {
                Some(p) if !p.as_os_str().is_empty() => at = p.to_path_buf(),
                _ => {
                    at = PathBuf::from(".");
                    break;
                }
            },
        }
    }
    let mode = rustix::fs::Access::WRITE_OK | rustix::fs::Access::EXEC_OK;
    rustix::fs::access(&at, mode).map_err(|e| {
        refuse(
            &at,
            Refusal::FolderNotWritable {
                reason: std::io::Error::from(e).to_string(),
            },
        )
    })
}

/// Refuses `path` when it is one of `inputs`: the same file by any name (a link, a relative
/// path), by device and inode.
pub fn not_an_input(path: &Path, inputs: &[&Path]) -> Result<()> {
    use std::os::unix::fs::MetadataExt;
    let id = |p: &Path| fs::metadata(p).ok().map(|m| (m.dev(), m.ino()));
    match (
        id(path),
        inputs.iter().find(|i| id(i).is_some() && id(i) == id(path)),
    ) {
        (Some(_), Some(input)) => {
            let input = input.to_path_buf();
            Err(refuse(path, Refusal::IsAnInput { input }))
        }
        _ => Ok(()),
    }
}

/// One output file, checked when made, written atomically by [`OutFile::write`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutFile {
    /// The path as the user gave it (for messages).
    pub path: PathBuf,
    /// Where the bytes go (the link's target for a symbolic link).
    target: PathBuf,
}

impl OutFile {
    /// [`OutFile::new`] for a `path` that is none of `inputs` ([`not_an_input`]).
    pub fn apart_from(path: &Path, inputs: &[&Path]) -> Result<OutFile> {
        not_an_input(path, inputs)?;
        OutFile::new(path)
    }

    /// Checks that `path` may be written: absent or a regular file (through a symbolic link),
    /// in a folder that exists or can be created, and that the process may write.
    pub fn new(path: &Path) -> Result<OutFile> {
        check_named(path, false)?;
        let target = through_links(path)?;
        if let Ok(meta) = fs::metadata(&target) {
            if !meta.is_file() {
                let kind = kind_of(&meta);
                return Err(refuse(path, Refusal::NotARegularFile { kind }));
            }
        }
        check_writable_folder(&folder_of(&target))?;
        Ok(OutFile {
            path: path.to_path_buf(),
            target,
        })
    }

    /// A file `name` in folder `dir`, checked as [`OutFile::new`].
    pub fn in_folder(dir: &Path, name: &str) -> Result<OutFile> {
        OutFile::new(&dir.join(name))
    }

    /// Writes `bytes`: a temporary file in the destination's folder, flushed, renamed over it.
    pub fn write(&self, bytes: &[u8]) -> Result<()> {
        self.stage(bytes)?.commit()
    }

    /// Writes `bytes` into a flushed temporary file beside the destination, for
    /// [`Staged::commit`] to rename over it later (a command with two outputs stages the one,
    /// writes the other, then commits: a failure in between leaves neither).
    pub fn stage(&self, bytes: &[u8]) -> Result<Staged> {
        // checked again: the destination may have changed since the command started
        let now = OutFile::new(&self.path)?;
        staged_file(&now.target, &self.path, bytes)
    }
}

/// A complete, flushed temporary file waiting to be renamed over its destination; removed
/// when dropped uncommitted.
pub struct Staged {
    tmp: tempfile::NamedTempFile,
    /// Registered for removal on an interrupt while it waits.
    _live: crate::staging::Live,
    target: PathBuf,
    path: PathBuf,
}

impl Staged {
    /// Renames the temporary file over the destination (on failure it is removed).
    pub fn commit(self) -> Result<()> {
        self.tmp
            .persist(&self.target)
            .map(|_| ())
            .map_err(|e| io(&self.path)(e.error))
    }
}

/// The staged temporary of `bytes` for `target` (`path`: the name given, for messages), with
/// the mode of the file it replaces, or the usual one for a new file.
fn staged_file(target: &Path, path: &Path, bytes: &[u8]) -> Result<Staged> {
    let dir = folder_of(target);
    fs::create_dir_all(&dir).map_err(io(&dir))?;
    let existing = fs::metadata(target).ok().map(|m| m.permissions());
    // made and registered as one step: an interrupt never finds it unregistered
    let (mut tmp, live) = crate::staging::uninterrupted(|| {
        let tmp = tempfile::Builder::new()
            .prefix(&hidden_prefix(target))
            .suffix(".tmp")
            .permissions(Permissions::from_mode(NEW_FILE_MODE))
            .tempfile_in(&dir)
            .map_err(io(&dir))?;
        let live = crate::staging::Live::new(tmp.path());
        Ok::<_, Error>((tmp, live))
    })?;
    // from here on an error drops `tmp`, which removes it
    if let Some(mode) = existing {
        tmp.as_file()
            .set_permissions(mode)
            .map_err(io(tmp.path()))?;
    }
    tmp.write_all(bytes).map_err(io(tmp.path()))?;
    tmp.as_file().sync_all().map_err(io(path))?;
    Ok(Staged {
        tmp,
        _live: live,
        target: target.to_path_buf(),
        path: path.to_path_buf(),
    })
}

/// ".<name>." : temporary files and staging folders are hidden and name what they are for.
fn hidden_prefix(target: &Path) -> String {
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    format!(".{name}.")
}

/// A staging folder registered for removal on an interrupt: removed, then unregistered.
struct LiveDir {
    dir: tempfile::TempDir,
    _live: crate::staging::Live,
}

/// One results folder, checked when made, replaced atomically by [`OutDir::write`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutDir {
    /// The path as the user gave it (for messages).
    pub path: PathBuf,
    /// The folder replaced (the link's target for a symbolic link).
    target: PathBuf,
    /// The file names a run writes: a folder holding anything else is not replaced.
    ours: Vec<&'static str>,
}

impl OutDir {
    /// Checks that `path` may be replaced by a run's output: absent, or a folder holding
    /// nothing but files named in `ours`, in a folder the process may write.
    pub fn new(path: &Path, ours: &[&'static str]) -> Result<OutDir> {
        check_named(path, true)?;
        let target = through_links(path)?;
        let dir = OutDir {
            path: path.to_path_buf(),
            target,
            ours: ours.to_vec(),
        };
        if let Ok(meta) = fs::metadata(&dir.target) {
            if !meta.is_dir() {
                let kind = kind_of(&meta);
                return Err(refuse(path, Refusal::NotAFolder { kind }));
            }
            dir.only_ours(&dir.target)?;
        }
        check_writable_folder(&folder_of(&dir.target))?;
        Ok(dir)
    }

    /// The folder `dir` holds nothing but regular files named in `ours`.
    fn only_ours(&self, dir: &Path) -> Result<()> {
        for entry in fs::read_dir(dir).map_err(io(dir))? {
            let entry = entry.map_err(io(dir))?;
            let name = entry.file_name();
            let is_file = entry.file_type().is_ok_and(|t| t.is_file());
            let known = name.to_str().is_some_and(|n| self.ours.contains(&n));
            if !(is_file && known) {
                let entry = PathBuf::from(name);
                return Err(refuse(&self.path, Refusal::ForeignEntry { entry }));
            }
        }
        Ok(())
    }

    /// Runs `write` into a fresh staging folder beside the destination, flushes what it wrote,
    /// and swaps it in; the staging folder (then holding the old output) is removed.
    pub fn write(&self, write: impl FnOnce(&Path) -> Result<()>) -> Result<PathBuf> {
        self.write_then(write, || Ok(()))
    }

    /// [`OutDir::write`], then `then` (renaming a staged file that belongs with the folder)
    /// in the same step as the folder's exchange: an interrupt comes before both or after both.
    pub fn write_then(
        &self,
        write: impl FnOnce(&Path) -> Result<()>,
        then: impl FnOnce() -> Result<()>,
    ) -> Result<PathBuf> {
        let now = OutDir::new(&self.path, &self.ours)?;
        let parent = folder_of(&now.target);
        fs::create_dir_all(&parent).map_err(io(&parent))?;
        // made and registered as one step; removed before it is unregistered (fields drop in
        // order)
        let staging = crate::staging::uninterrupted(|| {
            let dir = tempfile::Builder::new()
                .prefix(&hidden_prefix(&now.target))
                .permissions(Permissions::from_mode(NEW_FOLDER_MODE))
                .tempdir_in(&parent)
                .map_err(io(&parent))?;
            let live = crate::staging::Live::new(dir.path());
            Ok::<_, Error>(LiveDir { dir, _live: live })
        })?;
        write(staging.dir.path())?;
        sync_files(staging.dir.path())?;
        // the exchange, its check and `then` as one step: an interrupt never removes the staging
        // folder while it holds the user's old folder unchecked, nor splits the pair
        crate::staging::uninterrupted(|| {
            now.swap_in(staging.dir.path())?;
            then()
        })?;
        Ok(self.path.clone())
    }

    /// Moves `staging` to the destination: a rename when there is none, else an atomic
    /// exchange, after which `staging` holds the old output (refused and swapped back when
    /// it holds files a run does not write). Public for its tests; [`OutDir::write`] is the
    /// way in.
    #[doc(hidden)]
    pub fn swap_in(&self, staging: &Path) -> Result<()> {
        use rustix::fs::{renameat_with, RenameFlags, CWD};
        for _ in 0..16 {
            match renameat_with(CWD, staging, CWD, &self.target, RenameFlags::NOREPLACE) {
                Ok(()) => return Ok(()),
                Err(rustix::io::Errno::EXIST | rustix::io::Errno::NOTEMPTY) => {}
                Err(rustix::io::Errno::INVAL | rustix::io::Errno::NOSYS) => {
                    return self.swap_in_by_renames(staging)
                }
                Err(e) => return Err(io(&self.path)(e.into())),
            }
            match renameat_with(CWD, staging, CWD, &self.target, RenameFlags::EXCHANGE) {
                Ok(()) => {
                    if let Err(e) = self.only_ours(staging) {
                        // someone put their own file there meanwhile: give it back
                        let back = RenameFlags::EXCHANGE;
                        let _ = renameat_with(CWD, staging, CWD, &self.target, back);
                        return Err(e);
                    }
                    return Ok(());
                }
                // the destination went away between the two calls: rename again
                Err(rustix::io::Errno::NOENT) => continue,
                Err(rustix::io::Errno::INVAL | rustix::io::Errno::NOSYS) => {
                    return self.swap_in_by_renames(staging)
                }
                Err(e) => return Err(io(&self.path)(e.into())),
            }
        }
        Err(refuse(&self.path, Refusal::KeptChanging))
    }

    /// The fallback where the file system has no renameat2 flags: the old folder (checked to
    /// hold only a run's files) renamed aside, the new one renamed into place, the old one
    /// removed; when the second rename fails the old one is put back. The destination is absent
    /// for a moment in between. Public for its tests (no file system here lacks the flags).
    #[doc(hidden)]
    pub fn swap_in_by_renames(&self, staging: &Path) -> Result<()> {
        let parent = folder_of(&self.target);
        let aside = tempfile::Builder::new()
            .prefix(&hidden_prefix(&self.target))
            .tempdir_in(&parent)
            .map_err(io(&parent))?;
        let old = aside.path().join("old");
        let had_old = self.target.exists();
        if had_old {
            self.only_ours(&self.target)?;
            fs::rename(&self.target, &old).map_err(io(&self.path))?;
        }
        if let Err(e) = fs::rename(staging, &self.target) {
            if had_old {
                let _ = fs::rename(&old, &self.target);
            }
            return Err(io(&self.path)(e));
        }
        Ok(())
    }
}

/// fsync every file in folder `dir`, then the folder.
fn sync_files(dir: &Path) -> Result<()> {
    for entry in fs::read_dir(dir).map_err(io(dir))? {
        let path = entry.map_err(io(dir))?.path();
        if path.is_file() {
            fs::File::open(&path)
                .and_then(|f| f.sync_all())
                .map_err(io(&path))?;
        }
    }
    fs::File::open(dir)
        .and_then(|f| f.sync_all())
        .map_err(io(dir))
}
