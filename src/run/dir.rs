//! The run directory of `crumble run`, shared by both models.

use crate::io::output::{is_snapshot_name, say, with_path, write_atomic, CsvTable};

use std::path::{Path, PathBuf};

/// The run directory of `crumble run`, shared by both models: `scene.ron`,
/// `generations.csv` (model-specific columns), `fragment_masses.csv`, `summary.json`
/// and the snapshot files.
pub struct RunDir {
    pub path: PathBuf,
    pub generations: CsvTable,
    pub masses: CsvTable,
    pub quiet: bool,
}

impl RunDir {
    /// Create (or reuse) `path` and write the resolved scene with the overrides recorded.
    pub fn create(
        path: &Path,
        scene: &crate::scene::Scene,
        overrides: &[String],
        generation_columns: &[&str],
        quiet: bool,
    ) -> std::io::Result<RunDir> {
        crate::io::ownership::create_dir_all(path)?;
        // Nothing is ever deleted here (the folder may hold the user's files, or the very
        // packing this run reads). Snapshots of an earlier run that this run will not
        // overwrite are pointed out instead.
        let mut stale: Vec<String> = std::fs::read_dir(path)
            .map_err(|e| with_path(path, e))?
            .filter_map(|e| e.ok().map(|e| e.file_name().to_string_lossy().into_owned()))
            .filter(|n| is_snapshot_name(n))
            .collect();
        stale.sort();
        if !stale.is_empty() && !quiet {
            say(&format!(
                "note: {} already holds {} snapshot file(s) of an earlier run ({} ...); this run replaces those it writes again and leaves the others",
                path.display(),
                stale.len(),
                stale[0]
            ));
        }
        let mut text = format!(
            "// Resolved scene written by crumble {} (seed and every default filled in).\n",
            env!("CARGO_PKG_VERSION")
        );
        if overrides.is_empty() {
            text.push_str("// Overrides: none\n");
        } else {
            for o in overrides {
                text.push_str(&format!("// Override: --set {o}\n"));
            }
        }
        text.push_str(&scene.to_ron());
        text.push('\n');
        write_atomic(&path.join("scene.ron"), text.as_bytes())?;
        Ok(RunDir {
            path: path.to_path_buf(),
            generations: CsvTable::new(path.join("generations.csv"), generation_columns),
            masses: CsvTable::new(
                path.join("fragment_masses.csv"),
                &["generation", "mass", "count"],
            ),
            quiet,
        })
    }

    /// Reopen the run directory `path` of a run resumed from a checkpoint: its tables
    /// continue the checkpoint's copies; `scene.ron` stays as the run wrote it.
    pub fn resume(
        path: &Path,
        generations_csv: String,
        masses_csv: String,
        quiet: bool,
    ) -> std::io::Result<RunDir> {
        Ok(RunDir {
            path: path.to_path_buf(),
            generations: CsvTable::resume(path.join("generations.csv"), generations_csv)?,
            masses: CsvTable::resume(path.join("fragment_masses.csv"), masses_csv)?,
            quiet,
        })
    }

    pub fn file(&self, name: &str) -> PathBuf {
        self.path.join(name)
    }

    /// Append the fragment mass histogram of generation `g` (mass ascending), written in
    /// one append.
    pub fn push_masses(
        &mut self,
        g: u32,
        histogram: &std::collections::BTreeMap<u64, u64>,
    ) -> std::io::Result<()> {
        for (m, c) in histogram {
            self.masses
                .push_no_flush(&[g.to_string(), m.to_string(), c.to_string()]);
        }
        self.masses.flush()
    }

    pub fn write_summary(&self, summary: &serde_json::Value) -> std::io::Result<()> {
        let text = serde_json::to_string_pretty(summary).expect("json") + "\n";
        write_atomic(&self.file("summary.json"), text.as_bytes())
    }

    /// Print a one-line account of a finished generation (always, tty or not).
    pub fn report(&self, line: &str) {
        if !self.quiet {
            say(line);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_directory_never_deletes_files_it_finds() {
        assert!(is_snapshot_name("packing_0040.png") && is_snapshot_name("boxcount_0000.csv"));
        assert!(
            !is_snapshot_name("packing_initial.csv") && !is_snapshot_name("packing_0040.csv.bak")
        );
        let dir = tempfile::tempdir().unwrap();
        let scene = crate::scene::Scene::default_scene();
        // The user's files, one named like a snapshot (it may be the packing a run reads),
        // survive a first run into the folder and a second one.
        std::fs::write(dir.path().join("packing_0007.csv"), "mine").unwrap();
        std::fs::write(dir.path().join("notes.txt"), "mine").unwrap();
        for _ in 0..2 {
            RunDir::create(dir.path(), &scene, &[], &["generation"], true).unwrap();
            assert_eq!(
                std::fs::read_to_string(dir.path().join("packing_0007.csv")).unwrap(),
                "mine"
            );
            assert!(dir.path().join("notes.txt").exists());
        }
    }
}
