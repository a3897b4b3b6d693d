//! Who owns a directory, and outputs replaced whole.
//!
//! # Ownership ([`DirLock`])
//! A command that writes a directory (`run`, `sweep`, `structure`, `analyse`) first takes
//! an exclusive OS lock ([`std::fs::File::try_lock`]) on [`LOCK_FILE`] inside it, and holds
//! it until it ends. The kernel releases the lock when the process dies however it dies,
//! so there is no stale lock to clean: ownership is decided by the lock alone, never by the
//! file's content. The content (the owner's pid and command) is only for the message that
//! refuses a second process. A refused process changes nothing on disk (it opens the lock
//! file without truncating it, and writes only once it holds the lock).
//!
//! # Whole outputs ([`Staged`])
//! A folder of results (`structure/`, `tables/`, `plots/`) is written into a temporary
//! sibling and put in place at the end by one atomic exchange of the two names
//! (`renameat2(RENAME_EXCHANGE)` on Linux; elsewhere two renames), the old folder then
//! removed: a command killed at any point leaves the old folder whole or the new one whole.
//! A temporary sibling left by a killed command is removed by the next one, which owns the
//! directory by then.

use std::fs::{File, OpenOptions};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

pub use crate::io::ownership::{LOCK_FILE, STAGED_SET_DIR};

/// An exclusive lock on a directory, held until dropped (or the process ends).
#[derive(Debug)]
pub struct DirLock {
    _file: File,
    pub dir: PathBuf,
}

/// Why a directory could not be locked.
#[derive(Debug)]
pub enum LockError {
    /// Another process holds it: its recorded pid and command, if it wrote them yet.
    Busy {
        dir: PathBuf,
        holder: String,
    },
    Io(std::io::Error),
}

impl std::fmt::Display for LockError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LockError::Busy { dir, holder } => write!(
                f,
                "{} is in use by another crumble process ({holder}); nothing was changed: wait for it to end or choose another directory",
                dir.display()
            ),
            LockError::Io(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for LockError {}

impl From<LockError> for String {
    fn from(e: LockError) -> String {
        e.to_string()
    }
}

/// The command line of this process, for the lock file.
fn this_command() -> String {
    // Lossy: the lock file's words are for a message only, and an argument that is not
    // UTF-8 (a Python host's argv, say) must not panic here.
    let mut args = std::env::args_os().map(|a| a.to_string_lossy().into_owned());
    let prog = args
        .next()
        .map(|p| {
            Path::new(&p)
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or(p)
        })
        .unwrap_or_default();
    std::iter::once(prog)
        .chain(args)
        .collect::<Vec<_>>()
        .join(" ")
}

/// How long a lock recorded by this process itself may stay taken after it released it:
/// a child being started by another thread holds a copy of the lock's descriptor from its
/// fork to its exec. Milliseconds on a loaded machine; half a second leaves a wide margin
/// and delays only a refusal of this process by itself.
const OWN_FORK_WINDOW: std::time::Duration = std::time::Duration::from_millis(500);

/// Lock `dir` (created if missing) for this process alone, or say who holds it.
pub fn lock_dir(dir: &Path) -> Result<DirLock, LockError> {
    lock_file(dir, LOCK_FILE, false)
}

/// Lock `dir` shared with other processes that take it shared (the shards of one sweep),
/// excluding any that take it alone ([`lock_dir`]).
pub fn lock_dir_shared(dir: &Path) -> Result<DirLock, LockError> {
    lock_file(dir, LOCK_FILE, true)
}

/// Lock the file `name` (its name ends `.lock`) in `dir`, alone or shared.
pub fn lock_file(dir: &Path, name: &str, shared: bool) -> Result<DirLock, LockError> {
    let io = |p: &Path, e: std::io::Error| LockError::Io(crate::io::output::with_path(p, e));
    crate::io::ownership::create_dir_all(dir).map_err(LockError::Io)?;
    let path = dir.join(name);
    // No truncation: a refused process must not erase the holder's record. Not through a
    // symbolic link: the record would be written into whatever file it points to.
    let mut o = OpenOptions::new();
    o.read(true).write(true).create(true).truncate(false);
    crate::io::ownership::nofollow(&mut o);
    let mut file = crate::io::ownership::open_checked(&o, &path).map_err(LockError::Io)?;
    if !file.metadata().map_err(|e| io(&path, e))?.is_file() {
        return Err(LockError::Io(std::io::Error::other(format!(
            "{} is not a regular file; crumble does not use it as its lock",
            path.display()
        ))));
    }
    let try_lock = |file: &File| {
        if shared {
            file.try_lock_shared()
        } else {
            file.try_lock()
        }
    };
    let waited = std::time::Instant::now();
    loop {
        match try_lock(&file) {
            Ok(()) => break,
            Err(std::fs::TryLockError::WouldBlock) => {
                let mut text = String::new();
                let _ = file.seek(SeekFrom::Start(0));
                let _ = file.read_to_string(&mut text);
                // Recorded by this very process and released by it: a child another
                // thread is starting still has the lock's descriptor between its fork and
                // its exec (which closes it); that lasts milliseconds, so wait that long.
                // Anyone else, or this process still holding it, is refused at once or
                // after the window.
                let ours = text
                    .lines()
                    .find_map(|l| l.strip_prefix("pid "))
                    .and_then(|p| p.trim().parse::<u32>().ok())
                    == Some(std::process::id());
                if ours && waited.elapsed() < OWN_FORK_WINDOW {
                    std::thread::sleep(std::time::Duration::from_millis(2));
                    continue;
                }
                return Err(LockError::Busy {
                    dir: dir.to_path_buf(),
                    holder: holder_of(&text),
                });
            }
            Err(std::fs::TryLockError::Error(e)) => return Err(io(&path, e)),
        }
    }
    // The record, for the message of a refused process (of shared holders, the last one's).
    let record = format!("pid {}\ncommand {}\n", std::process::id(), this_command());
    (|| -> std::io::Result<()> {
        file.set_len(0)?;
        file.seek(SeekFrom::Start(0))?;
        file.write_all(record.as_bytes())?;
        file.flush()
    })()
    .map_err(|e| io(&path, e))?;
    Ok(DirLock {
        _file: file,
        dir: dir.to_path_buf(),
    })
}

/// "pid N, crumble …" from a lock file's text.
fn holder_of(text: &str) -> String {
    let field = |k: &str| {
        text.lines()
            .find_map(|l| l.strip_prefix(k).map(|v| v.trim().to_string()))
    };
    match (field("pid "), field("command ")) {
        (Some(p), Some(c)) => format!("pid {p}: {c}"),
        (Some(p), None) => format!("pid {p}"),
        _ => "pid not yet recorded".to_string(),
    }
}

/// The pid recorded in `dir`'s lock file, if any (for messages and tests; ownership is the
/// lock, not this).
pub fn recorded_pid(dir: &Path) -> Option<u32> {
    let text = crate::io::input::read_to_string(&dir.join(LOCK_FILE)).ok()?;
    text.lines()
        .find_map(|l| l.strip_prefix("pid "))
        .and_then(|p| p.trim().parse().ok())
}

/// A folder being written in a temporary sibling, to replace `dest` whole at
/// [`Staged::commit`]; dropped without commit, the sibling is removed and `dest` is left.
#[derive(Debug)]
pub struct Staged {
    pub dest: PathBuf,
    /// Where to write the new folder's files.
    pub tmp: PathBuf,
    committed: bool,
}

/// The temporary siblings of `dest`: `.NAME.crumble-new` (being written) and
/// `.NAME.crumble-old` (the replaced folder, before its removal).
fn siblings(dest: &Path) -> (PathBuf, PathBuf) {
    let name = dest
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let parent = dest.parent().unwrap_or(Path::new("."));
    (
        parent.join(format!(".{name}.crumble-new")),
        parent.join(format!(".{name}.crumble-old")),
    )
}

fn remove_dir_if_any(p: &Path) -> std::io::Result<()> {
    match std::fs::remove_dir_all(p) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            Err(crate::io::output::with_path(p, e))
        }
        _ => Ok(()),
    }
}

/// Put back a folder `dest` whose replacement was killed between the two renames of the
/// portable path (the old one is whole), and remove the temporary siblings of `dest` a
/// killed command left. The caller owns the parent directory through its lock.
pub fn recover(dest: &Path) -> std::io::Result<()> {
    let (new, old) = siblings(dest);
    if !dest.exists() && old.is_dir() {
        std::fs::rename(&old, dest).map_err(|e| crate::io::output::with_path(dest, e))?;
    }
    remove_dir_if_any(&new)?;
    remove_dir_if_any(&old)
}

/// Replace the folder `dest` by the folder `new` (atomically where the system can: one
/// exchange of the two names), then remove the old one. `dest` must be crumble's (listed in
/// its parent's manifest, [`crate::io::ownership`]); when it holds entries crumble did not
/// write (kept under `--force`) or an input of this process, it is not replaced whole:
/// `new`'s entries are moved into it one by one, crumble's files it holds that `new` has
/// not are removed, and the others stay.
pub fn replace_dir(new: &Path, dest: &Path) -> std::io::Result<()> {
    let w = |p: &Path, e: std::io::Error| crate::io::output::with_path(p, e);
    crate::io::ownership::before_folder(dest)?;
    if std::fs::symlink_metadata(dest).is_err() {
        return std::fs::rename(new, dest).map_err(|e| w(dest, e));
    }
    if crate::io::ownership::holds_what_is_not_crumbles(dest)? {
        return merge_dir(new, dest);
    }
    let (_, old) = siblings(dest);
    remove_dir_if_any(&old)?;
    if exchange(new, dest).is_ok() {
        // `new` now holds the old folder: out of the way under the name `recover` cleans.
        std::fs::rename(new, &old).map_err(|e| w(&old, e))?;
    } else {
        std::fs::rename(dest, &old).map_err(|e| w(dest, e))?;
        std::fs::rename(new, dest).map_err(|e| w(dest, e))?;
    }
    remove_dir_if_any(&old)
}

/// Move the entries of `new` into `dest` one by one (each file by one rename, each folder
/// by [`replace_dir`]), remove crumble's files of `dest` that `new` has not, then `new`:
/// what `dest` holds that crumble did not write stays as it is.
fn merge_dir(new: &Path, dest: &Path) -> std::io::Result<()> {
    let w = |p: &Path, e: std::io::Error| crate::io::output::with_path(p, e);
    let mut names = Vec::new();
    for e in std::fs::read_dir(new).map_err(|e| w(new, e))? {
        let e = e.map_err(|e| w(new, e))?;
        let name = e.file_name().to_string_lossy().into_owned();
        if name == crate::io::ownership::MANIFEST {
            continue;
        }
        let (src, to) = (e.path(), dest.join(&name));
        if e.file_type().map_err(|er| w(&src, er))?.is_dir() {
            replace_dir(&src, &to)?;
        } else {
            crate::io::ownership::before_write(&to, crate::io::ownership::Kind::Output)?;
            std::fs::rename(&src, &to).map_err(|e| w(&to, e))?;
        }
        names.push(name);
    }
    for f in crate::io::ownership::own_files(dest)? {
        if !names.contains(&f) && !crate::io::ownership::is_own_name(&f) {
            crate::io::ownership::remove_own_file(&dest.join(&f))?;
        }
    }
    remove_dir_if_any(new)
}

impl Staged {
    /// Start replacing `dest`: a fresh, empty temporary sibling (what a killed command
    /// left is cleaned first, [`recover`]).
    pub fn begin(dest: &Path) -> std::io::Result<Staged> {
        recover(dest)?;
        let (new, _) = siblings(dest);
        std::fs::create_dir_all(&new).map_err(|e| crate::io::output::with_path(&new, e))?;
        Ok(Staged {
            dest: dest.to_path_buf(),
            tmp: new,
            committed: false,
        })
    }

    /// Put the new folder in place of `dest`, then remove the old one.
    pub fn commit(mut self) -> std::io::Result<()> {
        self.committed = true;
        replace_dir(&self.tmp, &self.dest)
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.tmp);
        }
    }
}

/// Outputs of a directory `out` (named files and folders, e.g. `analysis.json`, `tables/`)
/// written in a temporary folder inside it and moved into place at [`StagedSet::commit`]:
/// each folder replaced whole by [`replace_dir`], each file by one rename. The last name
/// is the set's completion marker: removed first and put in place last, so that whenever
/// the marker is there the others beside it are of the same set (a command killed during
/// the commit leaves no marker, and the next one writes the set again). Dropped without
/// commit, the temporary folder is removed and `out` is left as it was.
#[derive(Debug)]
pub struct StagedSet {
    pub out: PathBuf,
    /// Where to write the outputs (as if it were `out`).
    pub tmp: PathBuf,
    names: Vec<String>,
    committed: bool,
}

impl StagedSet {
    pub fn begin(out: &Path, names: &[&str]) -> std::io::Result<StagedSet> {
        for n in names {
            recover(&out.join(n))?;
        }
        let tmp = out.join(STAGED_SET_DIR);
        remove_dir_if_any(&tmp)?;
        std::fs::create_dir_all(&tmp).map_err(|e| crate::io::output::with_path(&tmp, e))?;
        Ok(StagedSet {
            out: out.to_path_buf(),
            tmp,
            names: names.iter().map(|n| n.to_string()).collect(),
            committed: false,
        })
    }

    pub fn commit(mut self) -> std::io::Result<()> {
        self.committed = true;
        if let Some(marker) = self.names.last() {
            crate::io::ownership::remove_own_file(&self.out.join(marker))?;
        }
        for n in &self.names {
            let src = self.tmp.join(n);
            let dest = self.out.join(n);
            if src.is_dir() {
                replace_dir(&src, &dest)?;
            } else if src.exists() {
                crate::io::ownership::before_write(&dest, crate::io::ownership::Kind::Output)?;
                std::fs::rename(&src, &dest).map_err(|e| crate::io::output::with_path(&dest, e))?;
            }
        }
        remove_dir_if_any(&self.tmp)
    }
}

impl Drop for StagedSet {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.tmp);
        }
    }
}

/// Swap the names `a` and `b` in one step.
#[cfg(target_os = "linux")]
fn exchange(a: &Path, b: &Path) -> std::io::Result<()> {
    use std::os::unix::ffi::OsStrExt;
    let ca = std::ffi::CString::new(a.as_os_str().as_bytes())?;
    let cb = std::ffi::CString::new(b.as_os_str().as_bytes())?;
    // SAFETY: two valid NUL-terminated paths, relative to the working directory.
    let r = unsafe {
        libc::syscall(
            libc::SYS_renameat2,
            libc::AT_FDCWD,
            ca.as_ptr(),
            libc::AT_FDCWD,
            cb.as_ptr(),
            libc::RENAME_EXCHANGE,
        )
    };
    if r == 0 {
        Ok(())
    } else {
        Err(std::io::Error::last_os_error())
    }
}

#[cfg(not(target_os = "linux"))]
fn exchange(_a: &Path, _b: &Path) -> std::io::Result<()> {
    Err(std::io::Error::from(std::io::ErrorKind::Unsupported))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_lock_this_process_released_but_a_starting_child_still_holds_is_waited_for() {
        let d = tempfile::tempdir().unwrap();
        let first = lock_dir(d.path()).unwrap();
        // A second descriptor of the same open lock file, as a child between fork and exec
        // holds one: the lock stays taken after `first` is dropped.
        let child_copy = first._file.try_clone().unwrap();
        drop(first);
        let released = std::thread::spawn(move || {
            std::thread::sleep(std::time::Duration::from_millis(100));
            drop(child_copy);
        });
        let again = lock_dir(d.path());
        released.join().unwrap();
        assert!(again.is_ok(), "{:?}", again.err());
        drop(again);
        // Held by this process itself past the window: refused, naming the holder.
        let held = lock_dir(d.path()).unwrap();
        let t = std::time::Instant::now();
        let e = lock_dir(d.path()).unwrap_err().to_string();
        assert!(t.elapsed() >= OWN_FORK_WINDOW, "refused before the window");
        assert!(e.contains(&format!("pid {}", std::process::id())), "{e}");
        drop(held);
    }

    #[test]
    fn a_second_lock_is_refused_and_the_record_kept() {
        let d = tempfile::tempdir().unwrap();
        let a = lock_dir(d.path()).unwrap();
        let before = std::fs::read_to_string(d.path().join(LOCK_FILE)).unwrap();
        let e = lock_dir(d.path()).unwrap_err();
        assert!(matches!(e, LockError::Busy { .. }), "{e}");
        assert!(e.to_string().contains(&std::process::id().to_string()));
        assert_eq!(
            std::fs::read_to_string(d.path().join(LOCK_FILE)).unwrap(),
            before
        );
        drop(a);
        lock_dir(d.path()).unwrap();
    }

    #[test]
    fn staged_folder_replaces_the_old_whole() {
        let d = tempfile::tempdir().unwrap();
        let dest = d.path().join("out");
        crate::io::ownership::claim(d.path(), &["out/".into()], None, false).unwrap();
        std::fs::create_dir(&dest).unwrap();
        crate::io::output::write_atomic(&dest.join("old.txt"), b"old").unwrap();
        let s = Staged::begin(&dest).unwrap();
        std::fs::write(s.tmp.join("new.txt"), "new").unwrap();
        drop(s); // not committed: the old folder stays
        assert!(dest.join("old.txt").exists());
        let s = Staged::begin(&dest).unwrap();
        std::fs::write(s.tmp.join("new.txt"), "new").unwrap();
        s.commit().unwrap();
        assert!(dest.join("new.txt").exists() && !dest.join("old.txt").exists());
        let names: Vec<_> = std::fs::read_dir(d.path())
            .unwrap()
            .filter(|e| e.as_ref().unwrap().file_name() != crate::io::ownership::MANIFEST)
            .collect();
        assert_eq!(names.len(), 1);
    }
}
