//! The run directory: every file written atomically (temporary file in the same folder,
//! then rename), so a crash never leaves a half-written file behind, but the tables,
//! which are appended to a generation at a time ([`CsvTable`]); progress reporting.

use std::fmt::Write as _;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

pub use crate::io::ownership::{is_tmp_name, with_path, TMP_PREFIX, TMP_SUFFIX};

/// Write `bytes` to `path` atomically: a temporary file in the same folder, flushed, then
/// renamed over `path`. Readers see the old file or the new one, never a part. The file
/// gets the permissions of the umask (as `File::create` gives them), and an error names
/// the path.
///
/// Only a file crumble may replace is replaced, and its name is recorded in its folder's
/// manifest first ([`crate::io::ownership::before_write`]): this writes a file of an output
/// folder; a single file the user named is [`write_file_out`].
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    write_atomic_as(path, bytes, crate::io::ownership::Kind::Output)
}

/// [`write_atomic`] of a single file named by `--out` (a report, a figure): it never
/// replaces a file of an output folder, nor one crumble did not write without `--force`.
pub fn write_file_out(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    write_atomic_as(path, bytes, crate::io::ownership::Kind::FileOut)
}

/// [`write_atomic`] of a file of the given kind.
pub fn write_atomic_as(
    path: &Path,
    bytes: &[u8],
    kind: crate::io::ownership::Kind,
) -> std::io::Result<()> {
    crate::io::ownership::before_write(path, kind)?;
    write_atomic_inner(path, &mut |f| f.write_all(bytes)).map_err(|e| with_path(path, e))
}

/// [`write_atomic`] of a file written in pieces by `write` (to the temporary file, renamed
/// over `path` only once `write` and the sync succeeded): for an output too large to hold
/// whole in memory beside the run (a packing of 10^6 discs is about 50 MB of text).
pub fn write_atomic_streamed(
    path: &Path,
    write: &mut dyn FnMut(&mut dyn Write) -> std::io::Result<()>,
) -> std::io::Result<()> {
    crate::io::ownership::before_write(path, crate::io::ownership::Kind::Output)?;
    write_atomic_inner(path, &mut |f| write(f)).map_err(|e| with_path(path, e))
}

/// Temporary files of this process get distinct names: `.crumble-<pid>-<n>.tmp`.
static TMP_COUNTER: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

fn write_atomic_inner(
    path: &Path,
    write: &mut dyn FnMut(&mut std::fs::File) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let n = TMP_COUNTER.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let tmp = dir.join(format!(
        "{TMP_PREFIX}{}-{n}{TMP_SUFFIX}",
        std::process::id()
    ));
    // create_new: 0666 minus the umask, as any file the user creates (tempfile's 0600
    // would make results unreadable to the user's group).
    let result = (|| {
        let mut f = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)?;
        write(&mut f)?;
        f.sync_data()?;
        drop(f);
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Write a line to stderr; a closed stderr (EPIPE: `crumble run 2>&1 | head -1`) or any
/// other write error is ignored, so that reporting never stops or panics a run.
pub fn say(line: &str) {
    let mut e = std::io::stderr().lock();
    let _ = e
        .write_all(line.as_bytes())
        .and_then(|_| e.write_all(b"\n"));
}

/// Write text to stdout, ignoring a closed pipe (`crumble check X | head -1`).
pub fn print_out(text: &str) {
    let mut o = std::io::stdout().lock();
    let _ = o.write_all(text.as_bytes()).and_then(|_| o.flush());
}

/// A table written as CSV, one row at a time: the first write creates the file whole
/// (atomically: header and the rows so far), every later one appends only the new rows
/// in one write and syncs them (`fdatasync`) before the run goes on, so a generation
/// costs its own rows, not the table's length. A run killed after a row may
/// leave rows beyond its checkpoint (or, killed inside the write itself, the start of
/// one): a resume restores the file to the checkpoint's copy ([`CsvTable::resume`]).
pub struct CsvTable {
    path: PathBuf,
    /// The whole table, header and rows (a checkpoint copies it).
    text: String,
    /// How much of `text` is on disk.
    written: usize,
    /// The file, open for appending, once it has been created.
    file: Option<std::fs::File>,
    /// Bytes written to the file by this table, every write counted.
    bytes_written: u64,
}

impl CsvTable {
    pub fn new(path: PathBuf, columns: &[&str]) -> Self {
        CsvTable {
            path,
            text: columns.join(",") + "\n",
            written: 0,
            file: None,
            bytes_written: 0,
        }
    }

    /// Append one row (already formatted cells) and write it.
    pub fn push(&mut self, cells: &[String]) -> std::io::Result<()> {
        self.push_no_flush(cells);
        self.flush()
    }

    pub fn push_no_flush(&mut self, cells: &[String]) {
        self.text.push_str(&cells.join(","));
        self.text.push('\n');
    }

    /// Put the rows pushed since the last flush on disk: the whole table, atomically, the
    /// first time; then only the new rows, appended in one write and synced.
    pub fn flush(&mut self) -> std::io::Result<()> {
        match &mut self.file {
            None => {
                write_atomic(&self.path, self.text.as_bytes())?;
                // Not through a link put in place of the file just written.
                let mut o = std::fs::OpenOptions::new();
                o.append(true);
                crate::io::ownership::nofollow(&mut o);
                self.file = Some(crate::io::ownership::open_checked(&o, &self.path)?);
                self.bytes_written += self.text.len() as u64;
            }
            Some(f) => {
                let new = &self.text.as_bytes()[self.written..];
                if new.is_empty() {
                    return Ok(());
                }
                f.write_all(new)
                    .and_then(|_| f.sync_data())
                    .map_err(|e| with_path(&self.path, e))?;
                self.bytes_written += new.len() as u64;
            }
        }
        self.written = self.text.len();
        Ok(())
    }

    /// The table as written so far (header and rows).
    pub fn text(&self) -> &str {
        &self.text
    }

    /// Bytes this table has written to its file so far (each row once: the file's length,
    /// unless it was created from a checkpoint's copy, which counts whole).
    pub fn bytes_written(&self) -> u64 {
        self.bytes_written
    }

    /// A table that continues `text` (a checkpoint's copy of the file): the file is put
    /// back to that copy at once (atomically; rows a killed run wrote after its checkpoint
    /// go), then appended to.
    pub fn resume(path: PathBuf, text: String) -> std::io::Result<Self> {
        let mut t = CsvTable {
            path,
            text,
            written: 0,
            file: None,
            bytes_written: 0,
        };
        t.flush()?;
        Ok(t)
    }
}

/// A number as written in result files: shortest round-trip form of the f64, so that
/// files are byte-identical whenever the values are.
pub fn num(x: f64) -> String {
    let mut s = String::new();
    write!(s, "{x}").unwrap();
    s
}

/// An 8-bit greyscale or RGB picture, written as PNG.
pub struct Picture {
    pub width: u32,
    pub height: u32,
    /// RGB, row-major from the top row.
    pub rgb: Vec<u8>,
}

impl Picture {
    pub fn new(width: u32, height: u32, background: [u8; 3]) -> Self {
        let mut rgb = Vec::with_capacity(width as usize * height as usize * 3);
        for _ in 0..(width as usize * height as usize) {
            rgb.extend_from_slice(&background);
        }
        Picture { width, height, rgb }
    }

    pub fn put(&mut self, x: u32, y_from_top: u32, c: [u8; 3]) {
        if x < self.width && y_from_top < self.height {
            let i = 3 * (y_from_top as usize * self.width as usize + x as usize);
            self.rgb[i..i + 3].copy_from_slice(&c);
        }
    }

    /// The colour at (x, y from the top); None outside the picture.
    pub fn get(&self, x: u32, y_from_top: u32) -> Option<[u8; 3]> {
        (x < self.width && y_from_top < self.height).then(|| {
            let i = 3 * (y_from_top as usize * self.width as usize + x as usize);
            [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
        })
    }

    /// Read a PNG back (8-bit RGB, RGBA, grey or grey-alpha; alpha is dropped, as crumble
    /// writes none).
    pub fn read_png(path: &Path) -> std::io::Result<Picture> {
        let bad = |m: String| std::io::Error::new(std::io::ErrorKind::InvalidData, m);
        let file = std::fs::File::open(path)?;
        let mut dec = png::Decoder::new(std::io::BufReader::new(file));
        dec.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
        let mut reader = dec.read_info().map_err(|e| bad(e.to_string()))?;
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader
            .next_frame(&mut buf)
            .map_err(|e| bad(e.to_string()))?;
        let px = (info.width * info.height) as usize;
        let chans = match info.color_type {
            png::ColorType::Rgb => 3,
            png::ColorType::Rgba => 4,
            png::ColorType::Grayscale => 1,
            png::ColorType::GrayscaleAlpha => 2,
            c => return Err(bad(format!("PNG colour type {c:?} not read"))),
        };
        let line = info.line_size;
        let mut rgb = Vec::with_capacity(px * 3);
        for y in 0..info.height as usize {
            let row = &buf[y * line..y * line + info.width as usize * chans];
            for p in row.chunks_exact(chans) {
                match chans {
                    1 | 2 => rgb.extend_from_slice(&[p[0]; 3]),
                    _ => rgb.extend_from_slice(&p[..3]),
                }
            }
        }
        Ok(Picture {
            width: info.width,
            height: info.height,
            rgb,
        })
    }

    pub fn write_png(&self, path: &Path) -> std::io::Result<()> {
        write_atomic(path, &self.png_bytes()?)
    }

    /// The picture encoded as PNG.
    pub fn png_bytes(&self) -> std::io::Result<Vec<u8>> {
        let mut bytes = Vec::new();
        {
            let mut enc = png::Encoder::new(&mut bytes, self.width, self.height);
            enc.set_color(png::ColorType::Rgb);
            enc.set_depth(png::BitDepth::Eight);
            let mut w = enc.write_header().map_err(std::io::Error::other)?;
            w.write_image_data(&self.rgb)
                .map_err(std::io::Error::other)?;
        }
        Ok(bytes)
    }
}

/// The grey of the mesh lines in the pictures of both models: light, yet still seen once
/// a picture is scaled down by a few times (`crumble figure`).
pub const MESH_GREY: [u8; 3] = [190, 190, 190];

/// The colour of fragment `k` in the pictures of both models: well spread hues (golden-ratio
/// steps), dark enough to show on white.
pub fn fragment_colour(k: u32) -> [u8; 3] {
    let h = (k as f64 * 0.618_033_988_749_895).fract();
    let (r, g, b) = hsv(h, 0.65, 0.85);
    [(r * 255.0) as u8, (g * 255.0) as u8, (b * 255.0) as u8]
}

fn hsv(h: f64, s: f64, v: f64) -> (f64, f64, f64) {
    let i = (h * 6.0).floor();
    let f = h * 6.0 - i;
    let (p, q, t) = (v * (1.0 - s), v * (1.0 - f * s), v * (1.0 - (1.0 - f) * s));
    match i as i32 % 6 {
        0 => (v, t, p),
        1 => (q, v, p),
        2 => (p, v, t),
        3 => (p, q, v),
        4 => (t, p, v),
        _ => (v, p, q),
    }
}

/// Peak resident memory of this process (VmHWM), in bytes; None where /proc is missing.
pub fn peak_rss_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// Progress of a long phase: a bar with a rate on a terminal, plain lines otherwise
/// (at most one every few seconds, and one at the end).
pub struct Progress {
    bar: Option<indicatif::ProgressBar>,
    label: String,
    unit: &'static str,
    total: u64,
    done: u64,
    start: Instant,
    last_line: Instant,
    quiet: bool,
}

/// Seconds between plain progress lines when stderr is not a terminal.
const PLAIN_PROGRESS_INTERVAL_S: f64 = 5.0;

impl Progress {
    pub fn new(label: &str, total: u64, unit: &'static str, quiet: bool) -> Self {
        let bar = if !quiet && std::io::stderr().is_terminal() {
            let b = indicatif::ProgressBar::new(total);
            b.set_style(
                indicatif::ProgressStyle::with_template(&format!(
                    "{{prefix}} [{{bar:30}}] {{pos}}/{{len}} {unit} {{per_sec}} eta {{eta}}"
                ))
                .unwrap(),
            );
            b.set_prefix(label.to_string());
            Some(b)
        } else {
            None
        };
        Progress {
            bar,
            label: label.to_string(),
            unit,
            total,
            done: 0,
            start: Instant::now(),
            last_line: Instant::now(),
            quiet,
        }
    }

    pub fn inc(&mut self, n: u64) {
        self.done += n;
        if let Some(b) = &self.bar {
            b.inc(n);
        } else if !self.quiet && self.last_line.elapsed().as_secs_f64() > PLAIN_PROGRESS_INTERVAL_S
        {
            self.last_line = Instant::now();
            self.line();
        }
    }

    fn line(&self) {
        let s = self.start.elapsed().as_secs_f64();
        say(&format!(
            "{}: {}/{} {} ({:.0} {}/s, {:.1} s)",
            self.label,
            self.done,
            self.total,
            self.unit,
            self.done as f64 / s.max(1e-9),
            self.unit,
            s
        ));
    }

    pub fn finish(self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
        if !self.quiet {
            self.line();
        }
    }
}

/// `packing_NNNN.csv|png|vtp`, `lattice_NNNN.bin|png|vtp`, `boxcount_NNNN.csv`: the
/// snapshot files.
pub fn is_snapshot_name(name: &str) -> bool {
    let kinds: [(&str, &[&str]); 3] = [
        ("packing_", &["csv", "png", "vtp"]),
        ("lattice_", &["bin", "png", "vtp"]),
        ("boxcount_", &["csv"]),
    ];
    kinds.iter().any(|(prefix, exts)| {
        name.strip_prefix(prefix)
            .and_then(|rest| rest.split_once('.'))
            .is_some_and(|(digits, ext)| {
                digits.len() == 4
                    && digits.bytes().all(|b| b.is_ascii_digit())
                    && exts.contains(&ext)
            })
    })
}

/// Where a results file comes from: the commit crumble was built from and the machine's
/// load while the command ran, read at its start and its end. Every command that writes a
/// results file prints [`Stamp::line`] under its title, so that a timing is never
/// read without the load it was taken under.
pub struct Stamp {
    load_at_start: Option<f64>,
}

/// The 1-minute load average of /proc/loadavg (None where the machine has none).
pub fn load_average() -> Option<f64> {
    std::fs::read_to_string("/proc/loadavg")
        .ok()?
        .split_whitespace()
        .next()?
        .parse()
        .ok()
}

impl Stamp {
    /// Read the load now, at the start of the command.
    pub fn start() -> Stamp {
        Stamp {
            load_at_start: load_average(),
        }
    }

    /// The commit crumble was built from (`+uncommitted` when the tree had changes).
    pub fn commit() -> &'static str {
        env!("CRUMBLE_COMMIT")
    }

    /// `md` with [`Stamp::line`] as the paragraph under its title (the first `# ` line;
    /// at the top when it has none).
    pub fn stamp(&self, md: &str) -> String {
        let line = self.line();
        let at = md.lines().position(|l| l.starts_with("# ")).map(|i| {
            md.lines()
                .take(i + 1)
                .map(|l| l.len() + 1)
                .sum::<usize>()
                .min(md.len())
        });
        match at {
            Some(i) => format!("{}\n{line}\n{}", &md[..i], &md[i..]),
            None => format!("{line}\n\n{md}"),
        }
    }

    /// One Markdown line: commit, cores, and the load at the start and now.
    pub fn line(&self) -> String {
        let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
        let load = |l: Option<f64>| l.map_or("unknown".to_string(), |l| format!("{l:.2}"));
        format!(
            "Stamp: crumble commit `{}`, written on a machine with {cores} cores at load average (1 min) {} at the start of the command and {} at its end; any timing it took was taken under that load.",
            Self::commit(),
            load(self.load_at_start),
            load(load_average()),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_write_replaces_whole_file_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.csv");
        write_atomic(&p, b"first version, long\n").unwrap();
        write_atomic(&p, b"second\n").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"second\n");
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .filter(|n| n != crate::io::ownership::MANIFEST)
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("a.csv")]);
    }

    #[test]
    fn provenance_names_the_commit_and_the_load() {
        let line = Stamp::start().line();
        assert!(line.contains(Stamp::commit()), "{line}");
        assert!(!Stamp::commit().is_empty());
        // On Linux the load is read (a number, not "unknown"), at the start and the end.
        if std::path::Path::new("/proc/loadavg").exists() {
            assert!(!line.contains("unknown"), "{line}");
            assert!(load_average().is_some_and(|l| l >= 0.0));
        }
    }

    #[test]
    fn numbers_round_trip() {
        for x in [0.1, 1.0 / 3.0, 1e-300, 12345.678] {
            assert_eq!(num(x).parse::<f64>().unwrap(), x);
        }
    }
}

/// This process's CPU time (s), every thread's: the cost of a parallel computation without
/// the time its threads waited for a core on a loaded machine (CLOCK_PROCESS_CPUTIME_ID;
/// wall time since the first call where the OS has no process clock).
pub fn process_cpu_seconds() -> f64 {
    if let Some(t) = clock_seconds(ClockOf::Process) {
        return t;
    }
    static T0: std::sync::OnceLock<std::time::Instant> = std::sync::OnceLock::new();
    T0.get_or_init(std::time::Instant::now)
        .elapsed()
        .as_secs_f64()
}

/// Whose CPU clock [`clock_seconds`] reads.
enum ClockOf {
    Process,
    Thread,
}

/// The OS's CPU clock of this process or thread (s); None where there is none.
fn clock_seconds(of: ClockOf) -> Option<f64> {
    #[cfg(target_os = "linux")]
    {
        let id = match of {
            ClockOf::Process => libc::CLOCK_PROCESS_CPUTIME_ID,
            ClockOf::Thread => libc::CLOCK_THREAD_CPUTIME_ID,
        };
        let mut t = libc::timespec {
            tv_sec: 0,
            tv_nsec: 0,
        };
        // SAFETY: clock_gettime only writes the timespec it is given.
        if unsafe { libc::clock_gettime(id, &mut t) } == 0 {
            return Some(t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9);
        }
    }
    #[cfg(not(target_os = "linux"))]
    let _ = of;
    None
}

/// This thread's CPU time (s): the cost of a call without the time the thread waited for a
/// core on a loaded machine (CLOCK_THREAD_CPUTIME_ID; wall time since the thread's first
/// call where the OS has no thread clock). Benchmarks and the speed–accuracy chart time
/// settlings with it.
pub fn thread_cpu_seconds() -> f64 {
    if let Some(t) = clock_seconds(ClockOf::Thread) {
        return t;
    }
    thread_local!(static T0: std::time::Instant = std::time::Instant::now());
    T0.with(|t0| t0.elapsed().as_secs_f64())
}
