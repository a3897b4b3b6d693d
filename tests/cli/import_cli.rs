//! `crumble check` prints the load report of an imported packing; `crumble run` writes it
//! into `summary.json`, what the import applied as comments in `scene.ron` (which loads
//! again to the same run), and the imported packing as generation 0. The legacy
//! `File(..)` reads a 12-digit CSV whose rounding makes touching discs overlap slightly.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn crumble(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_crumble"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn check_prints_the_load_report_of_the_shipped_lammps_pour() {
    let scene = root().join("scenes/import_lammps.ron");
    let (ok, out, err) = crumble(&["check", scene.to_str().unwrap()]);
    assert!(ok, "{err}");
    for want in [
        "Load report",
        "discs                 1200",
        "timestep 49854 (the last of 2 snapshots)",
        "coordination number",
        "2757 pairs beyond the contact tolerance",
        "29 discs below the floor",
        "gaps near contact",
    ] {
        assert!(out.contains(want), "`{want}` not in:\n{out}");
    }
}

#[test]
fn run_records_the_report_the_applied_frame_and_generation_0() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let scene = root().join("scenes/import_lammps.ron");
    let (ok, _, err) = crumble(&[
        "run",
        scene.to_str().unwrap(),
        "--set",
        "generations=2",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(ok, "{err}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let report = &summary["load_report"];
    assert_eq!(report["discs"], 1200);
    assert_eq!(report["overlapping_pairs"], 2757);
    assert_eq!(summary["discs"], 1200);
    let text = std::fs::read_to_string(out.join("scene.ron")).unwrap();
    assert!(text.contains("// Packing import applied:"), "{text}");
    assert!(text.contains("floor FromBox"), "{text}");
    assert!(out.join("packing_0000.png").exists() && out.join("packing_0000.csv").exists());
    // The recorded scene runs again to the same generations (the seconds column aside).
    let again = dir.path().join("again");
    let (ok, _, err) = crumble(&[
        "run",
        out.join("scene.ron").to_str().unwrap(),
        "--out",
        again.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(ok, "{err}");
    // Every column but the wall time, found by its header name.
    let strip = |p: &Path| -> Vec<String> {
        let text = std::fs::read_to_string(p).unwrap();
        let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
        let seconds = header.iter().position(|c| *c == "seconds").unwrap();
        text.lines()
            .map(|l| {
                let cells: Vec<&str> = l.split(',').collect();
                [&cells[..seconds], &cells[seconds + 1..]]
                    .concat()
                    .join(",")
            })
            .collect()
    };
    let (a, b) = (
        strip(&out.join("generations.csv")),
        strip(&again.join("generations.csv")),
    );
    assert_eq!(a.len(), 4);
    assert_eq!(a, b);
}

#[test]
fn the_legacy_file_form_reads_the_rounded_csv() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("legacy.ron");
    let csv = root().join("scenes/packings/sediment_12digits.csv");
    std::fs::write(
        &scene,
        format!(
            "OffLattice(width: 30.0, mesh: 10.0, generations: 1, initial: File({:?}))",
            csv.to_str().unwrap()
        ),
    )
    .unwrap();
    let (ok, out, err) = crumble(&["check", scene.to_str().unwrap()]);
    assert!(ok, "{err}");
    assert!(out.contains("discs                 3000"), "{out}");
}
