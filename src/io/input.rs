//! Reading an input file (a scene, a sweep file, a rule-variants plan, a packing): opened
//! once, read once, bounded before it is read. Only a regular file is read: a FIFO, a
//! socket or a device has no size to check and may never end (a FIFO named as a packing
//! blocked `crumble check` forever, and `/dev/zero` would fill the memory), so it is
//! refused naming the path. The file is opened without blocking (a FIFO with no writer
//! would block the open itself) and judged by what the open descriptor is, not by a
//! second look at the path.

use std::io::Read;
use std::path::Path;

/// A file read whole is held in memory while it is parsed, and what it describes (discs,
/// scenes) takes more room than its text: an input is refused above this share of the
/// machine's memory (1/4), before a byte is read.
pub const INPUT_MEMORY_SHARE: u64 = 4;

/// The largest input crumble reads, in bytes: [`INPUT_MEMORY_SHARE`] of the machine's
/// memory.
pub fn max_input_bytes() -> u64 {
    // Once per process: the limits do not change during a run, and under `ulimit -v` a
    // bound recomputed later (less the address space mapped since) would refuse an input
    // that an earlier read of the same process accepted.
    static MAX: std::sync::OnceLock<u64> = std::sync::OnceLock::new();
    *MAX.get_or_init(|| crate::core::memory::machine_memory().bytes / INPUT_MEMORY_SHARE)
}

/// What a file that is not regular is, in words.
fn kind(t: &std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if t.is_dir() {
        return "a directory";
    }
    "not a regular file"
}

/// Read the input `path` (`what` names it in messages: "scene file", "packing file")
/// whole as UTF-8 text: refused, naming the path, when it is not a regular file, when it
/// is larger than [`max_input_bytes`], or when it is not UTF-8.
pub fn read_text(path: &Path, what: &str) -> Result<String, String> {
    let bytes = read_bytes(path, what, max_input_bytes())?;
    String::from_utf8(bytes).map_err(|e| {
        format!(
            "{}: {what} is not UTF-8 text (invalid byte at offset {}): save it as UTF-8",
            path.display(),
            e.utf8_error().valid_up_to()
        )
    })
}

/// [`read_text`]'s bytes, with the bound `max` given.
pub fn read_bytes(path: &Path, what: &str, max: u64) -> Result<Vec<u8>, String> {
    bounded(path, max).map_err(|e| match e.kind() {
        std::io::ErrorKind::InvalidInput => format!("{}: {what} {e}", path.display()),
        _ => format!("cannot read {what} {}: {e}", path.display()),
    })
}

/// A file of a directory crumble reads back (a run's `scene.ron`, `summary.json`,
/// `checkpoint.bin`, tables; a sweep's or an analysis' JSON), bounded as every input is,
/// as a drop-in for `std::fs::read`: a missing file is still `NotFound`, so "absent" keeps
/// its meaning to the caller; a file that is not regular or is too large is
/// `InvalidInput` naming why. As `std::fs::read`'s, the error does not repeat the path:
/// the caller names it. The directory is the user's to point at, so its files are
/// inputs like any other (a `summary.json` replaced by a FIFO or a huge file must not
/// hang or exhaust the reader).
pub fn read(path: impl AsRef<Path>) -> std::io::Result<Vec<u8>> {
    bounded(path.as_ref(), max_input_bytes())
}

/// [`read`] as UTF-8 text (`InvalidData` when it is not).
pub fn read_to_string(path: impl AsRef<Path>) -> std::io::Result<String> {
    String::from_utf8(read(path)?).map_err(|e| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "not UTF-8 text (invalid byte at offset {})",
                e.utf8_error().valid_up_to()
            ),
        )
    })
}

/// Open without blocking, check the open descriptor is a regular file of at most `max`
/// bytes, read it whole; refusals are `InvalidInput` ("is a FIFO …", "is N bytes …").
fn bounded(path: &Path, max: u64) -> std::io::Result<Vec<u8>> {
    let refuse = |m: String| std::io::Error::new(std::io::ErrorKind::InvalidInput, m);
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(target_os = "linux")]
    {
        use std::os::unix::fs::OpenOptionsExt;
        // Opening a FIFO for reading blocks until a writer comes; without blocking it
        // opens at once and is refused below. A regular file ignores the flag.
        options.custom_flags(libc::O_NONBLOCK);
    }
    let file = options.open(path)?;
    let meta = file.metadata()?;
    if !meta.is_file() {
        return Err(refuse(format!(
            "is {}: crumble reads inputs only from regular files (a pipe or device has no size to check and may never end); copy it to a file first",
            kind(&meta.file_type())
        )));
    }
    if meta.len() > max {
        return Err(refuse(format!(
            "is {} bytes; allowed at most {max} bytes (1/{INPUT_MEMORY_SHARE} of the machine's memory: it is read whole)",
            meta.len()
        )));
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    // Bounded again while reading: a file that grows after the check stops at the bound.
    file.take(max + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max {
        return Err(refuse(format!(
            "grew past {max} bytes while it was read (1/{INPUT_MEMORY_SHARE} of the machine's memory)"
        )));
    }
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_above_the_bound_is_refused_before_it_is_read() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("big.csv");
        std::fs::write(&p, "0123456789").unwrap();
        let e = read_bytes(&p, "packing file", 9).unwrap_err();
        assert!(
            e.contains("big.csv: packing file is 10 bytes; allowed at most 9 bytes"),
            "{e}"
        );
        assert_eq!(read_bytes(&p, "packing file", 10).unwrap(), b"0123456789");
    }

    #[test]
    fn a_directory_is_refused_naming_what_it_is() {
        let d = tempfile::tempdir().unwrap();
        let e = read_text(d.path(), "scene file").unwrap_err();
        assert!(e.contains("scene file is a directory"), "{e}");
    }
}
