//! Sweep files, lumol style: every file in `tests/sweeps/good/` loads; every file in
//! `tests/sweeps/bad/` starts with `// error: <substring>` and fails with a message that
//! contains it (the field named, with its allowed range). The shipped sweep files of
//! `crumble reproduce` load too, and the paper profiles have the paper's sizes.

use crumble::scene::Scene;
use crumble::studies::reproduce::sweep::SweepFile;
use std::path::PathBuf;

fn ron_files(dir: &str) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .collect();
    v.sort();
    assert!(!v.is_empty(), "no sweep files in {dir}");
    v
}

#[test]
fn good_sweep_files_load() {
    for p in ron_files("tests/sweeps/good") {
        let s = SweepFile::load(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        assert!(!s.runs().unwrap().is_empty());
    }
}

#[test]
fn bad_sweep_files_fail_with_their_message() {
    for p in ron_files("tests/sweeps/bad") {
        let text = std::fs::read_to_string(&p).unwrap();
        let want = text
            .lines()
            .next()
            .and_then(|l| l.strip_prefix("// error: "))
            .unwrap_or_else(|| panic!("{} lacks its `// error:` line", p.display()))
            .trim();
        match SweepFile::load(&p) {
            Ok(_) => panic!("{} loaded but should fail with `{want}`", p.display()),
            Err(e) => assert!(
                e.to_string().contains(want),
                "{}: error `{e}` does not contain `{want}`",
                p.display()
            ),
        }
    }
}

#[test]
fn generations_rule_is_clamped_multiple_of_the_relaxation_estimate() {
    let s = SweepFile::load(std::path::Path::new("tests/sweeps/good/lattice_rule.ron")).unwrap();
    // 4 × 0.5 × l = 16, 32, 64, clamped to [10, 40].
    let g: Vec<u32> = s.runs().unwrap().iter().map(|r| r.generations).collect();
    assert_eq!(g, [16, 16, 16, 32, 32, 32, 40, 40, 40]);
    let dirs: Vec<String> = s
        .runs()
        .unwrap()
        .iter()
        .map(|r| r.rel_dir.display().to_string())
        .collect();
    assert_eq!(dirs[0], "lattice/mesh_8/seed_1");
    assert_eq!(dirs[8], "lattice/mesh_32/seed_3");
}

#[test]
fn shipped_sweep_files_load_and_paper_profiles_have_the_papers_sizes() {
    for name in ["quick", "paper"] {
        for (file, text) in crumble::studies::reproduce::profile(name).unwrap() {
            let s = SweepFile::from_ron(text).unwrap_or_else(|e| panic!("{file}: {e}"));
            // The embedded text is the file in scenes/.
            assert_eq!(std::fs::read_to_string(file).unwrap(), text);
            let runs = s.runs().unwrap();
            if name == "paper" {
                assert_eq!(s.seeds().len(), 6, "{file}");
                match &s.base {
                    Scene::OffLattice(o) => {
                        assert!(o.discs.unwrap() >= 1_000_000);
                        assert!(s.meshes.first() <= Some(&5.0) && s.meshes.last() >= Some(&80.0));
                    }
                    Scene::Lattice(l) => {
                        assert_eq!((l.particles, l.width), (1 << 26, 4096));
                        assert_eq!(s.meshes, [16.0, 32.0, 64.0, 128.0, 256.0]);
                    }
                }
            }
            for w in s.meshes.windows(2) {
                assert_eq!(w[1], 2.0 * w[0], "{file}: meshes in factors of 2");
            }
            assert!(runs.iter().all(|r| !r.scene.output().pictures));
        }
    }
}
