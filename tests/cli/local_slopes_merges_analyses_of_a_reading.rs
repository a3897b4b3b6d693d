//! `crumble local-slopes` merges the analyses of one reading into one mesh series (the
//! paper profile and a sweep at larger meshes), writes the CSV with `l_low,l_high,slope,se`
//! first, the Markdown beside it and the plot, and refuses an --out that is not a .csv.
//! The slopes of a pure power law are its exponent (hand-worked data, not an analysis run).

use std::path::Path;
use std::process::{Command, Output};

fn run(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_crumble"))
        .args(args)
        .current_dir(cwd)
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn write(dir: &Path, name: &str, text: &str) {
    std::fs::write(dir.join(name), text).unwrap();
}

fn analysis(dir: &std::path::Path, name: &str, meshes: &[f64], e: f64) {
    let mut runs = Vec::new();
    for &l in meshes {
        for (s, n) in [0.01f64, -0.02, 0.0].iter().enumerate() {
            runs.push(format!(
                "{{\"mesh\": {l}, \"seed\": {s}, \"h_inf\": {}}}",
                2.0 * l.powf(e) * (1.0 + n)
            ));
        }
    }
    std::fs::create_dir_all(dir.join(name)).unwrap();
    write(
        dir,
        &format!("{name}/analysis.json"),
        &format!("{{\"offlattice\": {{\"runs\": [{}]}}}}", runs.join(",")),
    );
}

#[test]
fn two_analyses_of_one_reading_give_one_series_of_slopes() {
    let dir = tempfile::tempdir().unwrap();
    analysis(dir.path(), "small", &[5.0, 10.0, 20.0], 0.36);
    analysis(dir.path(), "large", &[40.0], 0.36);
    let o = run(
        &[
            "local-slopes",
            "Fixed=small",
            "Fixed=large",
            "--out",
            "s.csv",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let csv = std::fs::read_to_string(dir.path().join("s.csv")).unwrap();
    let mut lines = csv.lines();
    assert!(lines
        .next()
        .unwrap()
        .starts_with("l_low,l_high,slope,se,reading"));
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    assert_eq!(rows.len(), 3, "{csv}");
    for r in &rows {
        let slope: f64 = r[2].parse().unwrap();
        assert!((slope - 0.36).abs() < 1e-9, "{csv}");
    }
    assert_eq!((rows[2][0].as_str(), rows[2][1].as_str()), ("20", "40"));
    let md = std::fs::read_to_string(dir.path().join("s.md")).unwrap();
    assert!(
        md.contains("Written by `crumble local-slopes Fixed=small Fixed=large"),
        "{md}"
    );
    assert!(md.contains("Stamp: crumble commit"), "{md}");
    for ext in ["svg", "png", "csv"] {
        assert!(
            dir.path().join(format!("s_plot.{ext}")).exists(),
            "no s_plot.{ext}"
        );
    }
}

#[test]
fn an_out_that_is_not_a_csv_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    analysis(dir.path(), "small", &[5.0, 10.0], 0.36);
    let o = run(&["local-slopes", "F=small", "--out", "s.md"], dir.path());
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("--out s.md: give a .csv file"),
        "{}",
        stderr(&o)
    );
}
