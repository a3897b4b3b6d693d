//! The picture part of the estimate is that of one pixel per site with each side capped at
//! 4096, which bounds every packing's picture, and counts the colour sums of the coloured
//! picture.
//!
//! Pins: the lattice memory estimate, "an upper bound", was below the peak of a run with
//! pictures. It sized the picture of the tallest packing the scene allows (the particles at
//! solid fraction 0.05), which is drawn coarsely (1 pixel per s × s sites, no side above
//! 4096); a packing below 4096 rows is drawn at one pixel per site and has more pixels.
//! 2^20 particles, W = 1024: estimated 65.8 MiB, peak 81.7 MiB (the picture 1024 × 3822
//! pixels).
//!
//! The peak is the run's own `timing.peak_rss_bytes` (VmHWM of /proc/self/status, whole
//! process); the estimate is the library's, for the same scene and thread count.

use crumble::scene::Scene;

#[test]
fn lattice_run_with_pictures_peaks_below_its_memory_estimate() {
    if !std::path::Path::new("/proc/self/status").exists() {
        return; // no VmHWM to measure the peak with
    }
    // The fixed mesh keeps the packing below 4096 rows at generation 10 (the random offset
    // loosens it faster and past that height, drawn at 2 sites per pixel), so its picture
    // is the case pinned: the largest drawn at one pixel per site.
    let text = "Lattice(particles: 1048576, width: 1024, mesh: 32, mesh_offset: Fixed(0, 0), generations: 10, seed: 1,
                output: (snapshot_every: 5, pictures: true))";
    let dir = tempfile::tempdir().unwrap();
    let scene_file = dir.path().join("s.ron");
    std::fs::write(&scene_file, text).unwrap();
    let out = dir.path().join("run");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_crumble"))
        .arg("run")
        .arg(&scene_file)
        .args(["--threads", "2", "--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let peak = summary["timing"]["peak_rss_bytes"]
        .as_f64()
        .expect("peak_rss_bytes");
    let Scene::Lattice(s) = Scene::from_ron(text).unwrap() else {
        unreachable!()
    };
    let est = crumble::lattice::memory::estimate_lattice(&s, 2).bytes();
    // The pictures of this run are tall ones drawn at one pixel per site.
    let png = crumble::io::output::Picture::read_png(&out.join("lattice_0010.png")).unwrap();
    assert_eq!(png.width, 1024, "one pixel per site");
    assert!(
        peak < est,
        "peak {:.1} MiB above the estimate {:.1} MiB",
        peak / 1048576.0,
        est / 1048576.0
    );
}
