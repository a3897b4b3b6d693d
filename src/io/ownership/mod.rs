//! Ownership of outputs: crumble replaces or removes only what it wrote.
//!
//! # The manifest
//! Every folder crumble writes into holds [`MANIFEST`], the names of the entries crumble
//! wrote there (files, and folders as `name/`) with the command that wrote each. A name is
//! recorded *before* its file is written (a killed command leaves at most a name whose
//! file is missing, never a file of crumble's that the next command takes for a foreign
//! one). The manifest is written atomically (temporary file, rename) under an advisory
//! lock on the folder itself, read back and merged first, so that processes sharing a
//! folder (the shards of a sweep) never lose each other's names; it is opened without
//! following symbolic links.
//!
//! # The rules ([`before_write`], [`claim`], [`remove_own_file`])
//! - A file is replaced only when its folder's manifest lists it, and never when it is a
//!   symbolic link (crumble writes regular files only, so a link is never crumble's).
//! - A folder a command owns (a run directory, a sweep or analysis output: [`claim`]) is
//!   refused when it holds an entry its manifest does not list, unless the command was
//!   given `--force`; even then a foreign entry is never replaced, removed or followed:
//!   `--force` only lets the command write *beside* it.
//! - A single file named by the user (`--out x.md`, [`Kind::FileOut`]) never replaces a
//!   file that is part of an output folder (listed as [`Kind::Output`]); it replaces a file
//!   crumble did not write only with `--force`, or when that file is a Markdown report
//!   carrying crumble's stamp ([`crate::io::output::Stamp`], the results of earlier
//!   versions, written before manifests existed).
//! - No file this process read as an input ([`register_input`]: a packing, a sweep file, a
//!   plan, a resumed run's scene) is replaced or removed, whatever the flags; compared by
//!   device and inode, so no path spelling or link hides it.
//! - Crumble's own lock, temporary and staging entries ([`is_own_name`]) are crumble's by
//!   their reserved names.

mod manifest;
use manifest::*;
use std::collections::BTreeMap;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, OnceLock};

/// The manifest of a folder crumble wrote into.
pub const MANIFEST: &str = ".crumble-manifest.json";

/// The lock file of a directory ([`crate::io::lock`]; its name ends `.lock`: the
/// golden-output check and the run directory's own files leave it out).
pub const LOCK_FILE: &str = ".crumble.lock";

/// The temporary folder of a [`crate::io::lock::StagedSet`] inside its output directory.
pub const STAGED_SET_DIR: &str = ".crumble-outputs.new";

/// Prefix and suffix of crumble's temporary files (removed by a run that finds them).
pub const TMP_PREFIX: &str = ".crumble-";
pub const TMP_SUFFIX: &str = ".tmp";

/// Is `name` one of crumble's temporary files, `.crumble-<pid>-<n>.tmp` (digits only, so
/// that no other name is taken for one)?
pub fn is_tmp_name(name: &str) -> bool {
    name.strip_prefix(TMP_PREFIX)
        .and_then(|r| r.strip_suffix(TMP_SUFFIX))
        .and_then(|r| r.split_once('-'))
        .is_some_and(|(pid, n)| {
            !pid.is_empty()
                && !n.is_empty()
                && pid.bytes().all(|b| b.is_ascii_digit())
                && n.bytes().all(|b| b.is_ascii_digit())
        })
}

/// An I/O error that names its path (the OS's message alone, "File exists (os error 17)",
/// does not say which file).
pub fn with_path(path: &Path, e: std::io::Error) -> std::io::Error {
    std::io::Error::new(e.kind(), format!("{}: {e}", path.display()))
}

/// A line on stderr; a closed stderr is no error (as `crate::io::output::say`).
fn say(line: &str) {
    let mut e = std::io::stderr().lock();
    let _ = e
        .write_all(line.as_bytes())
        .and_then(|_| e.write_all(b"\n"));
}

/// The format number written in every manifest.
const MANIFEST_FORMAT: u64 = 1;

/// Bytes read from the start of a Markdown file to find crumble's stamp line.
const STAMP_PROBE_BYTES: u64 = 64 * 1024;

/// How crumble's stamp line starts ([`crate::io::output::Stamp::line`]).
const STAMP_MARK: &str = "Stamp: crumble commit `";

/// What a written file is: part of an output folder, or a single file the user named.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A file of an output folder (a run directory, a sweep, an analysis, a structure
    /// report, a comparison): never replaced by a single-file `--out`.
    Output,
    /// A single file named by `--out` (a report, a figure, a benchmark's table).
    FileOut,
}

impl Kind {
    fn name(self) -> &'static str {
        match self {
            Kind::Output => "output",
            Kind::FileOut => "file",
        }
    }
}

#[derive(Clone, Debug, PartialEq, Eq)]
struct Entry {
    by: String,
    kind: Kind,
}

type Entries = BTreeMap<String, Entry>;

/// What identifies one version of a manifest file: device, inode, length, modification
/// time (a manifest is replaced by a rename, never changed in place); None: no file.
type FileId = Option<(u64, u64, u64, i128)>;

fn file_id(m: &std::fs::Metadata) -> FileId {
    let (d, i) = dev_ino(m);
    let t = m
        .modified()
        .ok()
        .and_then(|t| t.duration_since(std::time::UNIX_EPOCH).ok())
        .map_or(0, |d| d.as_nanos() as i128);
    Some((d, i, m.len(), t))
}

/// The identity of `dir`'s manifest as it is now.
fn manifest_id(dir: &Path) -> FileId {
    std::fs::symlink_metadata(dir.join(MANIFEST))
        .ok()
        .filter(|m| m.is_file())
        .and_then(|m| file_id(&m))
}

#[derive(Default)]
struct State {
    command: Option<String>,
    force: bool,
    /// Canonical folders this process owns ([`claim`]).
    claimed: Vec<PathBuf>,
    /// (device, inode, path) of the files this process read as inputs.
    inputs: Vec<(u64, u64, PathBuf)>,
    /// The manifests read or written so far, by canonical folder, with the identity of the
    /// file they were read from: a cached manifest is used only while that file is the one
    /// there (a folder removed and made again, as a staging folder is, has a new one).
    known: std::collections::HashMap<PathBuf, (FileId, Entries)>,
}

fn state() -> std::sync::MutexGuard<'static, State> {
    static S: OnceLock<Mutex<State>> = OnceLock::new();
    S.get_or_init(|| Mutex::new(State::default()))
        .lock()
        .unwrap_or_else(|p| p.into_inner())
}

/// The command recorded in the manifests (the CLI sets its subcommand's name).
pub fn set_command(name: &str) {
    state().command = Some(name.to_string());
}

/// `--force`: a folder holding entries crumble did not write may be written into (they
/// are kept), and a single `--out` file crumble did not write may be replaced.
pub fn set_force(force: bool) {
    state().force = force;
}

fn command() -> String {
    state()
        .command
        .clone()
        .unwrap_or_else(|| "crumble".to_string())
}

/// Was `--force` given ([`set_force`])?
pub fn force() -> bool {
    state().force
}

fn err(kind: std::io::ErrorKind, msg: String) -> std::io::Error {
    std::io::Error::new(kind, msg)
}

fn refused(msg: String) -> std::io::Error {
    err(std::io::ErrorKind::PermissionDenied, msg)
}

#[cfg(unix)]
fn dev_ino(m: &std::fs::Metadata) -> (u64, u64) {
    use std::os::unix::fs::MetadataExt;
    (m.dev(), m.ino())
}

#[cfg(not(unix))]
fn dev_ino(_m: &std::fs::Metadata) -> (u64, u64) {
    (0, 0)
}

/// Record `path` as an input of this process: it is never replaced or removed by it.
/// A path that does not exist (yet) is not recorded.
pub fn register_input(path: &Path) {
    if let Ok(m) = std::fs::metadata(path) {
        let (d, i) = dev_ino(&m);
        let p = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
        let mut s = state();
        if !s.inputs.iter().any(|(a, b, _)| (*a, *b) == (d, i)) {
            s.inputs.push((d, i, p));
        }
    }
}

/// Is `path` (not followed) an input of this process?
pub fn is_input(path: &Path) -> bool {
    std::fs::symlink_metadata(path).is_ok_and(|m| input_of(&m).is_some())
}

/// The input of this process that `m` (a file's metadata, not followed) is, if any.
fn input_of(m: &std::fs::Metadata) -> Option<PathBuf> {
    if m.file_type().is_symlink() {
        return None;
    }
    let key = dev_ino(m);
    if cfg!(not(unix)) {
        return None;
    }
    let p = state()
        .inputs
        .iter()
        .find(|(d, i, _)| (*d, *i) == key)
        .map(|(_, _, p)| p.clone())?;
    // An inode number is reused once its file is deleted: the entry names the input only
    // while the recorded path still leads to that very file (an input removed since, as a
    // temporary folder's is, protects nothing any more, and its number may now be a
    // folder crumble writes).
    still_there(&p, key).then_some(p)
}

/// Does `path` (followed, as it was when registered) still lead to the file `key`?
fn still_there(path: &Path, key: (u64, u64)) -> bool {
    std::fs::metadata(path).is_ok_and(|m| dev_ino(&m) == key)
}

/// Is `name` one of crumble's own lock, temporary or staging entries, crumble's by its
/// reserved name: the manifest, `.crumble.lock` and `.crumble-*.lock`, the temporary
/// files `.crumble-<pid>-<n>.tmp`, and the staging folders `.crumble-outputs.new`,
/// `.NAME.crumble-new`, `.NAME.crumble-old`?
pub fn is_own_name(name: &str) -> bool {
    name == MANIFEST
        || is_manifest_tmp(name)
        || name == LOCK_FILE
        || (name.starts_with(".crumble-") && name.ends_with(".lock"))
        || is_tmp_name(name)
        || name == STAGED_SET_DIR
        || (name.starts_with('.')
            && (name.ends_with(".crumble-new") || name.ends_with(".crumble-old")))
}

/// Open `path` for reading without following a symbolic link: a link is an error that
/// says so.
pub fn open_nofollow(path: &Path) -> std::io::Result<std::fs::File> {
    let mut o = std::fs::OpenOptions::new();
    o.read(true);
    nofollow(&mut o);
    open_checked(&o, path)
}

/// Add "do not follow a final symbolic link" to `o` (Linux: `O_NOFOLLOW`; elsewhere
/// [`open_checked`] looks first).
pub fn nofollow(o: &mut std::fs::OpenOptions) {
    #[cfg(target_os = "linux")]
    {
        use std::os::unix::fs::OpenOptionsExt;
        o.custom_flags(libc::O_NOFOLLOW);
    }
    #[cfg(not(target_os = "linux"))]
    let _ = o;
}

/// `o.open(path)`, a symbolic link at `path` refused with a message naming it.
pub fn open_checked(o: &std::fs::OpenOptions, path: &Path) -> std::io::Result<std::fs::File> {
    let link = || {
        refused(format!(
            "{} is a symbolic link, which crumble did not create; crumble does not follow it: remove it or choose another directory",
            path.display()
        ))
    };
    if cfg!(not(target_os = "linux"))
        && std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink())
    {
        return Err(link());
    }
    match o.open(path) {
        #[cfg(target_os = "linux")]
        Err(e) if e.raw_os_error() == Some(libc::ELOOP) => Err(link()),
        r => r.map_err(|e| with_path(path, e)),
    }
}

/// Record `names` (folders ending in `/`) in `dir`'s manifest as written by this command.
pub fn record(dir: &Path, names: &[String], kind: Kind) -> std::io::Result<()> {
    let new = |k: &Entries| {
        names.iter().any(|n| {
            k.get(n)
                .is_none_or(|e| e.kind != kind && kind == Kind::Output)
        })
    };
    if with_cached(dir, |k| !new(k)) == Some(true) {
        return Ok(());
    }
    let by = command();
    update(dir, |e| {
        for n in names {
            match e.get_mut(n) {
                // A file once part of an output folder stays one.
                Some(old) if old.kind == Kind::FileOut && kind == Kind::Output => {
                    old.kind = kind;
                    old.by = by.clone();
                }
                Some(_) => {}
                None => {
                    e.insert(
                        n.clone(),
                        Entry {
                            by: by.clone(),
                            kind,
                        },
                    );
                }
            }
        }
    })
}

/// Is `dir` inside a folder this process owns ([`claim`])?
fn in_claimed(dir: &Path) -> bool {
    let c = canonical_dir(dir);
    state().claimed.iter().any(|d| c.starts_with(d))
}

fn is_stamped_markdown(path: &Path) -> bool {
    if path.extension().and_then(|e| e.to_str()) != Some("md") {
        return false;
    }
    let Ok(f) = open_nofollow(path) else {
        return false;
    };
    let mut text = String::new();
    let _ = f.take(STAMP_PROBE_BYTES).read_to_string(&mut text);
    text.lines().any(|l| l.starts_with(STAMP_MARK))
}

/// Check that crumble may (re)place the file `path`, and record its name in its folder's
/// manifest first (the rules: this module's doc). Every write of crumble's goes through
/// this ([`crate::io::output::write_atomic`]).
pub fn before_write(path: &Path, kind: Kind) -> std::io::Result<()> {
    let dir = parent_of(path);
    let name = name_of(path)?;
    if let Ok(m) = std::fs::symlink_metadata(path) {
        if let Some(input) = input_of(&m) {
            return Err(refused(format!(
                "{} is an input of this command ({}); crumble never replaces its own input: choose another --out, or copy the input elsewhere first",
                path.display(),
                input.display()
            )));
        }
        if m.file_type().is_symlink() {
            return Err(refused(format!(
                "{} is a symbolic link, which crumble did not create; crumble neither replaces nor follows it: remove it, or choose another --out",
                path.display()
            )));
        }
        if m.is_dir() {
            return Err(refused(format!(
                "{} is a folder; crumble writes a file there only where there is none",
                path.display()
            )));
        }
        match entry(dir, &name)? {
            Some(e) if kind == Kind::FileOut && e.kind == Kind::Output => {
                return Err(refused(format!(
                    "{} is part of the outputs `crumble {}` wrote in {}; a single-file --out never replaces it: choose another --out",
                    path.display(),
                    e.by,
                    dir.display()
                )));
            }
            Some(_) => {}
            None if in_claimed(dir) => {
                return Err(refused(format!(
                    "{} was not written by crumble (it is not in {}); crumble never replaces or removes a file it did not write, even with --force: move it away, or choose another --out",
                    path.display(),
                    dir.join(MANIFEST).display()
                )));
            }
            None if force() || is_stamped_markdown(path) => {}
            None => {
                return Err(refused(format!(
                    "{} exists and was not written by crumble (it is not in {}); choose another --out, or give --force to replace it",
                    path.display(),
                    dir.join(MANIFEST).display()
                )));
            }
        }
    }
    record(dir, &[name], kind)
}

/// Remove the file `path` if crumble wrote it (its folder's manifest lists it, and it is
/// a regular file, not an input of this process); `Ok(false)` when it is not there. A
/// file crumble did not write is an error naming it, and stays.
pub fn remove_own_file(path: &Path) -> std::io::Result<bool> {
    let m = match std::fs::symlink_metadata(path) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(false),
        Err(e) => return Err(with_path(path, e)),
    };
    if let Some(input) = input_of(&m) {
        return Err(refused(format!(
            "crumble would remove {}, an input of this command ({}); copy it elsewhere first",
            path.display(),
            input.display()
        )));
    }
    let dir = parent_of(path);
    let name = name_of(path)?;
    let own = m.is_file() && (is_own_name(&name) || entry(dir, &name)?.is_some());
    if !own {
        return Err(refused(format!(
            "{} was not written by crumble; crumble does not remove it",
            path.display()
        )));
    }
    match std::fs::remove_file(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(false),
        r => r.map(|()| true).map_err(|e| with_path(path, e)),
    }
}

/// The regular files `dir`'s manifest lists that are there (sorted): what `--force`
/// may remove.
pub fn own_files(dir: &Path) -> std::io::Result<Vec<String>> {
    let e = entries_fresh(dir)?;
    Ok(e.keys()
        .filter(|n| !n.ends_with('/'))
        .filter(|n| {
            std::fs::symlink_metadata(dir.join(n.as_str())).is_ok_and(|m| m.file_type().is_file())
        })
        .cloned()
        .collect())
}

/// The entries under `dir` crumble did not write: every entry not in its folder's
/// manifest (or not of the kind listed: a listed file now a link), looked into through the
/// folders crumble wrote; `only` limits the top level to those names. Sorted.
pub fn foreign_entries(dir: &Path, only: Option<&[String]>) -> std::io::Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    walk(dir, only, &mut out)?;
    out.sort();
    Ok(out)
}

fn walk(dir: &Path, only: Option<&[String]>, out: &mut Vec<PathBuf>) -> std::io::Result<()> {
    let rd = match std::fs::read_dir(dir) {
        Ok(r) => r,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(with_path(dir, e)),
    };
    let found = rd
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| with_path(dir, e))?;
    // Read after the listing: a name is recorded before its entry is made, so every entry
    // listed above that crumble made (another process, live) is in the manifest by now.
    // An unreadable manifest (a link, not crumble's): nothing in the folder is known.
    let listed = read_manifest(dir).unwrap_or_default();
    if listed.is_empty() && std::fs::symlink_metadata(dir).is_err() {
        // The folder is gone since the listing (a live sweep renamed its finished
        // `.seed_N.partial` into place): its entries went with it, none is left here to be
        // foreign. Read as "no manifest", they were taken for the user's files.
        return Ok(());
    }
    for e in found {
        let name = e.file_name().to_string_lossy().into_owned();
        if let Some(only) = only {
            if !only.iter().any(|n| n.trim_end_matches('/') == name) {
                continue;
            }
        }
        let t = e.file_type().map_err(|er| with_path(&e.path(), er))?;
        if t.is_symlink() {
            // crumble creates no links: a link is never its own, whatever its name.
            out.push(e.path());
            continue;
        }
        if is_own_name(&name) {
            continue;
        }
        if t.is_dir() {
            if listed.contains_key(&format!("{name}/")) {
                walk(&e.path(), None, out)?;
            } else {
                out.push(e.path());
            }
        } else if !listed.contains_key(&name) {
            out.push(e.path());
        }
    }
    Ok(())
}

/// Take the folder `dir` as this command's output: refused (exit 1, naming the first
/// entry crumble did not write and how to go on) when it holds an entry its manifest does
/// not list, unless `force` (the foreign entries are then kept, and said); refused in any
/// case when one of `writes` (the names the command will write; folders ending in `/`)
/// is taken by a foreign entry or an input of this process. With `scope` given, only
/// those names of `dir` are looked at (a command writing one folder of a directory it
/// does not own, as `structure` writes `RUNDIR/structure/`). `writes` are recorded in the
/// manifest before anything is written, and every later write into `dir` is held to the
/// rules of a folder crumble owns.
pub fn claim(
    dir: &Path,
    writes: &[String],
    scope: Option<&[String]>,
    force: bool,
) -> Result<(), String> {
    let s = |e: std::io::Error| e.to_string();
    if std::fs::symlink_metadata(dir).is_err() {
        create_dir_all(dir).map_err(s)?;
    }
    if !dir.is_dir() {
        return Err(format!("{} exists and is not a directory", dir.display()));
    }
    let foreign = foreign_entries(dir, scope).map_err(s)?;
    let in_the_way = |p: &PathBuf| {
        p.parent() == Some(dir)
            && p.file_name().is_some_and(|n| {
                writes
                    .iter()
                    .any(|w| w.trim_end_matches('/') == n.to_string_lossy())
            })
    };
    // A name this command writes, taken by a file crumble did not write: never replaced.
    if let Some(p) = foreign.iter().find(|p| in_the_way(p)) {
        return Err(format!(
            "{} was not written by crumble, and this command writes {}: crumble never replaces or removes a file it did not write, even with --force; move it away, or choose another --out",
            p.display(),
            p.file_name().unwrap_or_default().to_string_lossy()
        ));
    }
    for w in writes {
        if let Ok(m) = std::fs::symlink_metadata(dir.join(w.trim_end_matches('/'))) {
            if let Some(input) = input_of(&m) {
                return Err(format!(
                    "{} is an input of this command ({}) and the command writes {w}: crumble never overwrites its input; choose another --out, or copy the input elsewhere first",
                    dir.join(w.trim_end_matches('/')).display(),
                    input.display()
                ));
            }
        }
    }
    if let Some(first) = foreign.first() {
        if !force {
            let more = match foreign.len() {
                1 => String::new(),
                n => format!(" (and {} more)", n - 1),
            };
            return Err(format!(
                "{} holds {}{more}, which was not written by crumble (it is not in {}); crumble never deletes or replaces files it did not write: choose another --out, or give --force to write beside them (they are kept)",
                dir.display(),
                first.display(),
                parent_of(first).join(MANIFEST).display()
            ));
        }
        say(&format!(
            "note: {} holds {} entr{} crumble did not write ({} ...); --force: they are kept, untouched",
            dir.display(),
            foreign.len(),
            if foreign.len() == 1 { "y" } else { "ies" },
            first.display()
        ));
    }
    if !writes.is_empty() {
        record(dir, writes, Kind::Output).map_err(s)?;
    }
    let c = canonical_dir(dir);
    let mut st = state();
    if !st.claimed.contains(&c) {
        st.claimed.push(c);
    }
    Ok(())
}

/// `std::fs::create_dir_all`, each folder it creates inside a folder this process owns
/// recorded in that folder's manifest first; a symbolic link met inside a folder this
/// process owns is refused, never followed.
pub fn create_dir_all(path: &Path) -> std::io::Result<()> {
    let mut missing = Vec::new();
    let mut p = path;
    loop {
        match std::fs::symlink_metadata(p) {
            Ok(m) => {
                if m.file_type().is_symlink() && in_claimed(parent_of(p)) {
                    return Err(refused(format!(
                        "{} is a symbolic link, which crumble did not create; crumble does not follow it",
                        p.display()
                    )));
                }
                break;
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                missing.push(p.to_path_buf());
                match p.parent() {
                    Some(q) if !q.as_os_str().is_empty() => p = q,
                    _ => break,
                }
            }
            Err(e) => return Err(with_path(p, e)),
        }
    }
    for m in missing.iter().rev() {
        let parent = parent_of(m);
        if in_claimed(parent) {
            record(parent, &[format!("{}/", name_of(m)?)], Kind::Output)?;
        }
        match std::fs::create_dir(m) {
            Err(e) if e.kind() != std::io::ErrorKind::AlreadyExists => return Err(with_path(m, e)),
            _ => {}
        }
    }
    if !path.is_dir() {
        return Err(with_path(
            path,
            err(std::io::ErrorKind::NotADirectory, "not a directory".into()),
        ));
    }
    Ok(())
}

/// Record the folder `dest` (about to be put in place) in its parent's manifest, after
/// checking that what is there now is crumble's: a folder its parent's manifest lists, or
/// nothing.
pub fn before_folder(dest: &Path) -> std::io::Result<()> {
    let dir = parent_of(dest);
    let name = format!("{}/", name_of(dest)?);
    if let Ok(m) = std::fs::symlink_metadata(dest) {
        let listed = entry(dir, &name)?.is_some();
        if m.file_type().is_symlink() || !m.is_dir() || !listed {
            return Err(refused(format!(
                "{} was not written by crumble (it is not in {}); crumble never replaces or removes it, even with --force: move it away, or choose another --out",
                dest.display(),
                dir.join(MANIFEST).display()
            )));
        }
    }
    record(dir, &[name], Kind::Output)
}

/// Does the folder `dest` (crumble's) hold anything crumble did not write, or an input of
/// this process? Then it cannot be replaced whole (see [`crate::io::lock::replace_dir`]).
pub fn holds_what_is_not_crumbles(dest: &Path) -> std::io::Result<bool> {
    if !foreign_entries(dest, None)?.is_empty() {
        return Ok(true);
    }
    let inputs: Vec<(u64, u64, PathBuf)> = state().inputs.clone();
    let c = canonical_dir(dest);
    Ok(inputs
        .iter()
        .any(|(d, i, p)| p.starts_with(&c) && still_there(p, (*d, *i))))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn own_names_are_only_the_reserved_ones() {
        for n in [
            MANIFEST,
            ".crumble.lock",
            ".crumble-sweep-OffLattice-shard-0-of-2.lock",
            ".crumble-12-3.tmp",
            ".crumble-manifest-12-3.tmp",
            ".crumble-outputs.new",
            ".tables.crumble-new",
        ] {
            assert!(is_own_name(n), "{n}");
        }
        for n in [
            "notes.txt",
            ".crumble-mine.tmp",
            "crumble.lock.txt",
            "tables",
        ] {
            assert!(!is_own_name(n), "{n}");
        }
        // A manifest's temporary file is not one that a clearing of temporaries takes.
        assert!(!is_tmp_name(".crumble-manifest-12-3.tmp"));
    }

    #[test]
    fn manifest_round_trips() {
        let d = tempfile::tempdir().unwrap();
        record(d.path(), &["a.csv".into(), "t/".into()], Kind::Output).unwrap();
        record(d.path(), &["b.md".into()], Kind::FileOut).unwrap();
        let e = read_manifest(d.path()).unwrap();
        assert_eq!(e.len(), 3);
        assert_eq!(e["b.md"].kind, Kind::FileOut);
        std::fs::write(d.path().join("a.csv"), "x").unwrap();
        std::fs::write(d.path().join("mine.csv"), "x").unwrap();
        let f = foreign_entries(d.path(), None).unwrap();
        assert_eq!(f, vec![d.path().join("mine.csv")]);
    }

    #[test]
    #[cfg(unix)]
    fn a_deleted_input_does_not_protect_the_file_that_reuses_its_inode() {
        // Inode reuse cannot be forced, so the entry a deleted input leaves is written by
        // hand: the identity of a live folder under the path of a file since removed.
        let d = tempfile::tempdir().unwrap();
        let gone = d.path().join("pairs.csv");
        let seed = d.path().join("seed_1");
        std::fs::create_dir(&seed).unwrap();
        record(d.path(), &["seed_1/".into()], Kind::Output).unwrap();
        let (dv, ino) = dev_ino(&std::fs::symlink_metadata(&seed).unwrap());
        state().inputs.push((dv, ino, gone.clone()));
        assert!(!is_input(&seed));
        assert!(!holds_what_is_not_crumbles(d.path()).unwrap());
        // While the recorded path leads to that file, it is protected.
        let live = d.path().join("live.csv");
        std::fs::write(&live, "x").unwrap();
        register_input(&live);
        assert!(is_input(&live));
        state().inputs.retain(|(_, _, p)| p != &gone);
    }
}
