//! The manifest file itself: its path and name rules, reading it (cached per folder by
//! file identity), merging and writing it atomically under an advisory lock on the folder,
//! and the temporary files of writers that died.

use super::*;

pub(super) fn canonical_dir(dir: &Path) -> PathBuf {
    let d = if dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        dir
    };
    std::fs::canonicalize(d).unwrap_or_else(|_| d.to_path_buf())
}

pub(super) fn parent_of(path: &Path) -> &Path {
    path.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
}

pub(super) fn name_of(path: &Path) -> std::io::Result<String> {
    path.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .ok_or_else(|| {
            err(
                std::io::ErrorKind::InvalidInput,
                format!("{}: not a file name", path.display()),
            )
        })
}

/// The manifest of `dir` as on disk (empty when there is none).
pub(super) fn read_manifest(dir: &Path) -> std::io::Result<Entries> {
    read_manifest_id(dir).map(|(_, e)| e)
}

/// [`read_manifest`], with the identity of the file read.
pub(super) fn read_manifest_id(dir: &Path) -> std::io::Result<(FileId, Entries)> {
    let path = dir.join(MANIFEST);
    let mut f = match open_nofollow(&path) {
        Ok(f) => f,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok((None, Entries::new())),
        Err(e) => return Err(e),
    };
    let meta = f.metadata()?;
    let id = file_id(&meta);
    if !meta.is_file() {
        return Err(refused(format!(
            "{} is not a regular file; crumble does not read it",
            path.display()
        )));
    }
    let mut text = String::new();
    f.read_to_string(&mut text)
        .map_err(|e| with_path(&path, e))?;
    let bad = |why: &str| {
        err(
            std::io::ErrorKind::InvalidData,
            format!(
                "{}: {why}; crumble treats every file of {} as not its own",
                path.display(),
                dir.display()
            ),
        )
    };
    let v: serde_json::Value =
        serde_json::from_str(&text).map_err(|_| bad("not a manifest crumble wrote"))?;
    let mut out = Entries::new();
    let entries = v["entries"]
        .as_object()
        .ok_or_else(|| bad("no \"entries\" object"))?;
    for (name, e) in entries {
        let kind = match e["as"].as_str() {
            Some("file") => Kind::FileOut,
            _ => Kind::Output,
        };
        let by = e["by"].as_str().unwrap_or("crumble").to_string();
        out.insert(name.clone(), Entry { by, kind });
    }
    Ok((id, out))
}

pub(super) fn manifest_text(entries: &Entries) -> String {
    let mut map = serde_json::Map::new();
    for (n, e) in entries {
        map.insert(
            n.clone(),
            serde_json::json!({ "by": e.by, "as": e.kind.name() }),
        );
    }
    let v = serde_json::json!({
        "crumble_manifest": MANIFEST_FORMAT,
        "about": "The files (and folders, ending in /) crumble wrote in this folder; crumble replaces or removes only these.",
        "entries": map,
    });
    serde_json::to_string_pretty(&v).expect("json") + "\n"
}

/// How long a process waits for another's lock on a folder whose manifest it changes,
/// before it goes on without it (s): a holder frozen by SIGSTOP or `scontrol suspend`
/// must not hold the others.
pub(super) const FOLDER_LOCK_WAIT_S: f64 = 2.0;

/// The pause between two tries of a folder's lock (ms).
pub(super) const FOLDER_LOCK_POLL_MS: u64 = 5;

/// An advisory lock on the folder itself, held while its manifest is read and rewritten.
/// It only orders the processes sharing a folder; the names they write there are
/// recorded in batches that every one of them writes whole ([`claim`] of a sweep's
/// folders), so that a rewrite from a stale reading (a holder that did not wait, or one
/// thawed after the wait) loses no name.
pub(super) struct FolderLock(#[allow(dead_code)] Option<std::fs::File>);

pub(super) fn lock_folder(dir: &Path) -> FolderLock {
    // A folder that cannot be opened or locked (no flock on the file system) is written
    // without it.
    let Ok(f) = std::fs::File::open(dir) else {
        return FolderLock(None);
    };
    let start = std::time::Instant::now();
    loop {
        match f.try_lock() {
            Ok(()) => return FolderLock(Some(f)),
            Err(std::fs::TryLockError::WouldBlock)
                if start.elapsed().as_secs_f64() < FOLDER_LOCK_WAIT_S =>
            {
                std::thread::sleep(std::time::Duration::from_millis(FOLDER_LOCK_POLL_MS));
            }
            Err(_) => return FolderLock(None),
        }
    }
}

/// The entries of `dir`'s manifest, read from disk (and cached).
pub(super) fn entries_fresh(dir: &Path) -> std::io::Result<Entries> {
    let (id, e) = read_manifest_id(dir)?;
    state().known.insert(canonical_dir(dir), (id, e.clone()));
    Ok(e)
}

/// `f` of `dir`'s cached manifest, if the cache holds the manifest that is there now.
pub(super) fn with_cached<T>(dir: &Path, f: impl FnOnce(&Entries) -> T) -> Option<T> {
    let key = canonical_dir(dir);
    let id = manifest_id(dir);
    let s = state();
    match s.known.get(&key) {
        Some((cid, e)) if *cid == id && id.is_some() => Some(f(e)),
        _ => None,
    }
}

/// The entry `name` of `dir`'s manifest, read from disk when the cache does not list it
/// (another process may have added it).
pub(super) fn entry(dir: &Path, name: &str) -> std::io::Result<Option<Entry>> {
    if let Some(Some(e)) = with_cached(dir, |k| k.get(name).cloned()) {
        return Ok(Some(e));
    }
    Ok(entries_fresh(dir)?.get(name).cloned())
}

/// Change `dir`'s manifest by `edit` (read from disk under the folder's lock, so that
/// names other processes added stay), and write it if it changed.
pub(super) fn update(dir: &Path, edit: impl Fn(&mut Entries)) -> std::io::Result<()> {
    let lock = lock_folder(dir);
    let mut attempt = 0;
    loop {
        attempt += 1;
        let mut e = read_manifest(dir)?;
        let before = e.clone();
        edit(&mut e);
        if e != before {
            match write_manifest(dir, &manifest_text(&e), lock.0.is_some()) {
                // Its temporary file taken by a process that had waited for the lock in
                // vain (this one was frozen holding it): read and write again.
                Err(err)
                    if err.kind() == std::io::ErrorKind::NotFound
                        && attempt < MANIFEST_WRITE_ATTEMPTS =>
                {
                    continue
                }
                r => r?,
            }
        }
        let id = manifest_id(dir);
        state().known.insert(canonical_dir(dir), (id, e));
        return Ok(());
    }
}

/// How many times a manifest is read and written again when its temporary file was taken
/// before the rename.
pub(super) const MANIFEST_WRITE_ATTEMPTS: usize = 100;

/// How a manifest's temporary file starts: not a name [`crate::io::output::is_tmp_name`]
/// takes, so that another process clearing a folder's temporary files (the shards of a
/// sweep sharing `MODEL/`) never takes it while it is written.
pub(super) const MANIFEST_TMP_PREFIX: &str = ".crumble-manifest-";

/// Is `name` a manifest's temporary file (`.crumble-manifest-<pid>-<n>.tmp`)?
pub(super) fn is_manifest_tmp(name: &str) -> bool {
    manifest_tmp_pid(name).is_some()
}

/// The pid in the name of a manifest's temporary file.
pub(super) fn manifest_tmp_pid(name: &str) -> Option<u32> {
    name.strip_prefix(MANIFEST_TMP_PREFIX)
        .and_then(|r| r.strip_suffix(TMP_SUFFIX))
        .and_then(|r| r.split_once('-'))
        .filter(|(pid, n)| {
            !pid.is_empty()
                && !n.is_empty()
                && pid.bytes().all(|b| b.is_ascii_digit())
                && n.bytes().all(|b| b.is_ascii_digit())
        })
        .and_then(|(pid, _)| pid.parse().ok())
}

/// Is process `pid` running (Linux: `/proc/PID` exists; elsewhere assumed, so that nothing
/// is removed)?
pub(super) fn process_alive(pid: u32) -> bool {
    if pid == std::process::id() {
        return true;
    }
    if cfg!(target_os = "linux") {
        Path::new(&format!("/proc/{pid}")).exists()
    } else {
        true
    }
}

/// Write `dir`'s manifest. Holding the folder's lock (`locked`), it first removes the
/// temporary files of manifests that processes no longer running left.
pub(super) fn write_manifest(dir: &Path, text: &str, locked: bool) -> std::io::Result<()> {
    if locked {
        if let Ok(rd) = std::fs::read_dir(dir) {
            for e in rd.flatten() {
                let name = e.file_name().to_string_lossy().into_owned();
                let dead = manifest_tmp_pid(&name).is_some_and(|pid| !process_alive(pid));
                if dead && e.file_type().is_ok_and(|t| t.is_file()) {
                    let _ = std::fs::remove_file(e.path());
                }
            }
        }
    }
    static COUNTER: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let n = COUNTER.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let tmp = dir.join(format!(
        "{MANIFEST_TMP_PREFIX}{}-{n}{TMP_SUFFIX}",
        std::process::id()
    ));
    let path = dir.join(MANIFEST);
    let result = (|| {
        let mut f = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)?;
        f.write_all(text.as_bytes())?;
        f.sync_data()?;
        drop(f);
        std::fs::rename(&tmp, &path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(|e| with_path(&path, e))
}
