//! Resource bounds: the memory a scene needs, estimated before anything is allocated, so
//! that a scene too big for the machine is refused with a named error (by `crumble check`
//! as by `crumble run`) instead of aborting on allocation or panicking on a capacity
//! overflow (`width: 1e300`, `width: 1e12`, `radius: Fixed(1e-300)`, a packing-file
//! disc at y = 1e11, a lattice 2^30 wide).
//!
//! The estimate is an upper bound of the structures that grow with the scene, each in
//! f64 (no overflow whatever the input):
//! - off-lattice: the deposit's grid columns (two containers: the packing and the next
//!   one), the surface-height columns of the analysis, the discs (two containers, the cut's
//!   fragments and its sort keys), the cut's portion index (rows of the mesh up to the
//!   height a packing can reach, times the cells of a row), the picture, the VTK file;
//! - lattice: the two lattices (1 bit per site up to the height a packing can reach), the
//!   column heights, the fragment runs of a cell row, the mass histogram, the picture,
//!   the VTK file;
//! - both: a working set per rayon thread.
//!
//! The height a packing can reach is bounded by the given discs' top and by the height of
//! its discs (sites) spread over the width at the solid fraction [`MIN_SOLID_FRACTION`];
//! never more than all of them stacked in one column.
//!
//! This file holds what both models share: the machine's memory, the estimate's type and
//! its common parts, and the refusal; each model estimates its own structures
//! (`offlattice/model/memory.rs`, `lattice/memory.rs`).

use crate::core::error::SceneError;

/// Lowest solid fraction (area fraction; lattice: site density) assumed for the height a
/// packing can reach. The loosest packings crumble makes are well above it (the fractal
/// steady states of the README's benchmarks); 0.05 leaves a margin of several times.
pub const MIN_SOLID_FRACTION: f64 = 0.05;

/// Memory assumed when the machine's cannot be read (no /proc/meminfo): 16 GiB.
pub const FALLBACK_MEMORY_BYTES: u64 = 16 << 30;

/// Working set per rayon thread: its stack and scratch buffers.
pub const BYTES_PER_THREAD: f64 = 8.0 * 1024.0 * 1024.0;

/// The program itself: code, libraries, allocator arenas.
pub const BYTES_BASELINE: f64 = 32.0 * 1024.0 * 1024.0;

/// Where the memory figure comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MachineMemory {
    pub bytes: u64,
    /// The limit that is lowest: `/proc/meminfo` MemTotal, the cgroup's memory limit,
    /// RLIMIT_AS or RLIMIT_DATA, or the fixed fallback.
    pub source: &'static str,
}

/// A cgroup v1 limit at or above this is the kernel's "no limit" (it writes
/// 2^63 − 1 rounded down to a page, 9223372036854771712, not a fixed sentinel).
const CGROUP_V1_UNLIMITED: u64 = 1 << 62;

/// The memory this process may use: the lowest of the machine's memory (MemTotal), the
/// memory limit of its cgroup (v2 `memory.max` of its cgroup and every ancestor, v1
/// `memory.limit_in_bytes`) and its address-space and data rlimits, so that a scene is
/// refused under `ulimit -v` or in a container as on the bare machine, instead of
/// aborting on allocation. Falls back to [`FALLBACK_MEMORY_BYTES`] when none can be read.
pub fn machine_memory() -> MachineMemory {
    let total = std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|t| mem_total(&t));
    let mut best = match total {
        Some(bytes) => MachineMemory {
            bytes,
            source: "MemTotal of /proc/meminfo",
        },
        None => MachineMemory {
            bytes: FALLBACK_MEMORY_BYTES,
            source: "fixed cap (no /proc/meminfo)",
        },
    };
    let mut lower = |bytes: Option<u64>, source: &'static str| {
        if let Some(b) = bytes {
            if b < best.bytes {
                best = MachineMemory { bytes: b, source };
            }
        }
    };
    lower(cgroup_v2_limit(), "memory.max of the process's cgroup (v2)");
    lower(
        cgroup_v1_limit(),
        "memory.limit_in_bytes of the process's cgroup (v1)",
    );
    let (address_space, data) = rlimits();
    // The address space already holds the program's mappings; the estimate counts the
    // program as BYTES_BASELINE, so the headroom is the limit less what is mapped beyond it.
    let status = read_small(std::path::Path::new("/proc/self/status")).unwrap_or_default();
    let mapped = vm_field(&status, "VmSize:").unwrap_or(0);
    // RLIMIT_DATA counts the private writable mappings (heap, stacks, arenas) since Linux
    // 4.7: its headroom is the limit less what they hold already (VmData).
    let data_used = vm_field(&status, "VmData:").unwrap_or(0);
    lower(
        address_space.map(|b| b.saturating_sub(mapped.saturating_sub(BYTES_BASELINE as u64))),
        "RLIMIT_AS (ulimit -v) of the process, less its mapped address space",
    );
    lower(
        data.map(|b| b.saturating_sub(data_used.saturating_sub(BYTES_BASELINE as u64))),
        "RLIMIT_DATA (ulimit -d) of the process, less its data already mapped",
    );
    best
}

/// MemTotal of a `/proc/meminfo` text, in bytes.
fn mem_total(meminfo: &str) -> Option<u64> {
    let line = meminfo.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    kb.checked_mul(1024)
}

/// A `kB` field (`VmSize:`, `VmData:`) of a `/proc/self/status` text, in bytes.
fn vm_field(status: &str, field: &str) -> Option<u64> {
    let line = status.lines().find(|l| l.starts_with(field))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    kb.checked_mul(1024)
}

/// A cgroup v2 `memory.max` text: bytes, or `max` (no limit).
fn parse_v2_max(text: &str) -> Option<u64> {
    text.trim().parse().ok()
}

/// A cgroup v1 `memory.limit_in_bytes` text: bytes, or no limit at the kernel's sentinel.
fn parse_v1_limit(text: &str) -> Option<u64> {
    text.trim()
        .parse()
        .ok()
        .filter(|&b: &u64| b < CGROUP_V1_UNLIMITED)
}

/// The cgroup path of a controller in a `/proc/self/cgroup` text: the v2 line
/// (`0::/path`) for `None`, the v1 line listing the controller otherwise.
fn cgroup_path<'a>(proc_cgroup: &'a str, controller: Option<&str>) -> Option<&'a str> {
    proc_cgroup.lines().find_map(|l| {
        let mut parts = l.splitn(3, ':');
        let (id, ctrls, path) = (parts.next()?, parts.next()?, parts.next()?);
        let hit = match controller {
            None => id == "0" && ctrls.is_empty(),
            Some(c) => ctrls.split(',').any(|x| x == c),
        };
        hit.then_some(path)
    })
}

/// Small kernel files only: a limit is one line.
fn read_small(path: &std::path::Path) -> Option<String> {
    use std::io::Read;
    let mut s = String::new();
    std::fs::File::open(path)
        .ok()?
        .take(4096)
        .read_to_string(&mut s)
        .ok()?;
    Some(s)
}

/// The lowest `memory.max` of the process's v2 cgroup and its ancestors. A container's
/// cgroup namespace may mount its own cgroup at the root, so the root file counts too.
fn cgroup_v2_limit() -> Option<u64> {
    let proc_cgroup = read_small(std::path::Path::new("/proc/self/cgroup"))?;
    let path = cgroup_path(&proc_cgroup, None).unwrap_or("/");
    let mut lowest = None::<u64>;
    for mount in ["/sys/fs/cgroup", "/sys/fs/cgroup/unified"] {
        let mut dir = std::path::PathBuf::from(mount).join(path.trim_start_matches('/'));
        loop {
            if let Some(b) = read_small(&dir.join("memory.max")).and_then(|t| parse_v2_max(&t)) {
                lowest = Some(lowest.map_or(b, |l| l.min(b)));
            }
            if dir == std::path::Path::new(mount) || !dir.pop() {
                break;
            }
        }
    }
    lowest
}

/// The lowest v1 memory-controller limit of the process's cgroup and its ancestors (a
/// batch system may set it on the job's cgroup above the step's), at its path under the
/// mount or, when the namespace mounts the cgroup itself there, at the mount's root.
fn cgroup_v1_limit() -> Option<u64> {
    let proc_cgroup = read_small(std::path::Path::new("/proc/self/cgroup"))?;
    let root = std::path::Path::new("/sys/fs/cgroup/memory");
    let path = cgroup_path(&proc_cgroup, Some("memory")).unwrap_or("/");
    let mut lowest = None::<u64>;
    let mut dir = root.join(path.trim_start_matches('/'));
    loop {
        let limit = read_small(&dir.join("memory.limit_in_bytes")).and_then(|t| parse_v1_limit(&t));
        if let Some(b) = limit {
            lowest = Some(lowest.map_or(b, |l| l.min(b)));
        }
        if dir == root || !dir.pop() {
            break;
        }
    }
    lowest
}

/// The soft RLIMIT_AS and RLIMIT_DATA (None: unlimited or unreadable).
#[cfg(target_os = "linux")]
fn rlimits() -> (Option<u64>, Option<u64>) {
    let get = |resource| {
        let mut lim = libc::rlimit {
            rlim_cur: 0,
            rlim_max: 0,
        };
        // SAFETY: getrlimit writes one rlimit into the struct it is given.
        let ok = unsafe { libc::getrlimit(resource, &mut lim) } == 0;
        (ok && lim.rlim_cur != libc::RLIM_INFINITY).then_some(lim.rlim_cur as u64)
    };
    (get(libc::RLIMIT_AS), get(libc::RLIMIT_DATA))
}

#[cfg(not(target_os = "linux"))]
fn rlimits() -> (Option<u64>, Option<u64>) {
    (None, None)
}

/// An estimate of a scene's memory, by part (bytes, as f64: never overflows).
#[derive(Clone, Debug, PartialEq)]
pub struct Estimate {
    pub parts: Vec<(&'static str, f64)>,
}

impl Estimate {
    pub fn bytes(&self) -> f64 {
        self.parts.iter().map(|p| p.1).sum()
    }

    /// The largest part, for the error message.
    fn largest(&self) -> (&'static str, f64) {
        self.parts
            .iter()
            .copied()
            .fold(("", 0.0), |a, b| if b.1 > a.1 { b } else { a })
    }
}

/// Human form of a byte count.
pub fn human(bytes: f64) -> String {
    const UNITS: [&str; 6] = ["B", "KiB", "MiB", "GiB", "TiB", "PiB"];
    let mut v = bytes;
    for u in UNITS {
        if v < 1024.0 {
            return format!("{v:.1} {u}");
        }
        v /= 1024.0;
    }
    format!("{bytes:.3e} B")
}

/// The parts every scene's estimate ends with: VTK snapshots of `points` points (when
/// `vtk`), the worker threads, the program.
pub fn common_parts(vtk: bool, points: f64, threads: usize) -> [(&'static str, f64); 3] {
    [
        (
            "VTK snapshots",
            if vtk {
                VTK_BYTES_PER_POINT * points
            } else {
                0.0
            },
        ),
        ("threads", BYTES_PER_THREAD * threads as f64),
        ("program", BYTES_BASELINE),
    ]
}

/// A point of a VTK snapshot in memory while it is written: its coordinates and arrays
/// (36 B), their base64 text (4/3 of that) and the XML document holding it.
pub const VTK_BYTES_PER_POINT: f64 = 160.0;

/// The estimate, or the named error when it exceeds the machine's memory. Scene
/// validation calls it before its own allocations (the overlap check of given discs
/// builds a deposit grid).
pub fn refuse_if_too_big(est: Estimate) -> Result<Estimate, SceneError> {
    let mem = machine_memory();
    let bytes = est.bytes();
    if !(bytes.is_finite() && bytes <= mem.bytes as f64) {
        let (part, b) = est.largest();
        return Err(SceneError::Resources(format!(
            "the scene needs an estimated {} (largest part: {part}, {}), more than the machine's memory, {} ({}); make the container narrower or lower, or use fewer discs or particles",
            human(bytes),
            human(b),
            human(mem.bytes as f64),
            mem.source
        )));
    }
    Ok(est)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cgroup_texts_are_read_as_the_kernel_writes_them() {
        assert_eq!(parse_v2_max("max\n"), None);
        assert_eq!(parse_v2_max("1073741824\n"), Some(1 << 30));
        assert_eq!(parse_v1_limit("9223372036854771712\n"), None);
        assert_eq!(parse_v1_limit("536870912\n"), Some(1 << 29));
        let proc_cgroup =
            "9:name=systemd:/\n4:memory:/box/job\n3:cpu,cpuacct:/\n0::/user.slice/x\n";
        assert_eq!(cgroup_path(proc_cgroup, None), Some("/user.slice/x"));
        assert_eq!(cgroup_path(proc_cgroup, Some("memory")), Some("/box/job"));
        assert_eq!(cgroup_path(proc_cgroup, Some("cpuacct")), Some("/"));
        assert_eq!(cgroup_path("4:memory:/a\n", None), None);
        assert_eq!(mem_total("MemTotal:       25165824 kB\n"), Some(24 << 30));
        let status = "Name:\tx\nVmSize:\t   2048 kB\nVmData:\t  1024 kB\n";
        assert_eq!(vm_field(status, "VmSize:"), Some(2 << 20));
        assert_eq!(vm_field(status, "VmData:"), Some(1 << 20));
    }

    #[test]
    fn human_sizes() {
        assert_eq!(human(512.0), "512.0 B");
        assert_eq!(human(3.0 * 1024.0 * 1024.0), "3.0 MiB");
        assert!(human(f64::INFINITY).contains("inf"));
    }
}
