//! Scene files (lumol style): every file in `tests/scenes/good/` loads; every file in
//! `tests/scenes/bad/` starts with a line `// error: <substring>` and fails with a message
//! containing that substring; every scene shipped in `scenes/` loads. "Fails" means: fails
//! the checks `crumble run` makes before it simulates anything, the one prepare step
//! (`run::prepare::prepare`: parse and validate, read the discs given by a list or a file
//! and check them for overlaps, admit the memory).
//! `--set` overrides are tested through `Scene::set` and `Scene::apply_overrides` (which
//! validates).

use crumble::scene::{RadiusDistribution, Scene};
use std::path::{Path, PathBuf};

fn pre_run_checks(path: &Path) -> Result<Scene, String> {
    // The one prepare step `crumble run` and `crumble check` make before they simulate.
    crumble::run::prepare::prepare(Some(path), &[], 1)
        .map(|(s, _)| s)
        .map_err(|e| e.to_string())
}

fn ron_files(dir: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .collect();
    v.sort();
    v
}

#[test]
fn good_scenes_load() {
    let files = ron_files("tests/scenes/good");
    assert!(files.len() >= 7, "{files:?}");
    for p in files {
        if let Err(e) = pre_run_checks(&p) {
            panic!("{}: {e}", p.display());
        }
    }
}

#[test]
fn bad_scenes_fail_with_their_message() {
    let files = ron_files("tests/scenes/bad");
    assert!(files.len() >= 15, "{files:?}");
    let mut wrong = Vec::new();
    for p in files {
        let text = std::fs::read_to_string(&p).unwrap();
        let want = text
            .lines()
            .next()
            .and_then(|l| l.strip_prefix("// error: "))
            .unwrap_or_else(|| panic!("{} lacks its `// error: ` line", p.display()))
            .trim();
        assert!(!want.is_empty());
        match pre_run_checks(&p) {
            Ok(_) => wrong.push(format!(
                "{} loads, expected an error containing `{want}`",
                p.display()
            )),
            Err(e) if !e.contains(want) => wrong.push(format!(
                "{}: error `{e}` does not contain `{want}`",
                p.display()
            )),
            Err(_) => {}
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn shipped_scenes_load_and_their_packing_files_read() {
    let files = ron_files("scenes");
    assert!(
        files.iter().any(|p| p.ends_with("default.ron")),
        "{files:?}"
    );
    for p in files {
        // scenes/reproduce_*.ron (the sweeps of `crumble reproduce`) and
        // scenes/sweep_*.ron are sweep files, not scenes.
        if p.file_name().is_some_and(|n| {
            let n = n.to_string_lossy();
            n.starts_with("reproduce_") || n.starts_with("sweep_")
        }) {
            crumble::studies::reproduce::sweep::SweepFile::load(&p)
                .unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            continue;
        }
        // scenes/rule_variants*.ron are plans of `crumble rule-variants`: every
        // variant's overrides must make a valid scene; a plan with dynamics variants is
        // refused by name by a build without the feature (and must load with it).
        if p.file_name()
            .is_some_and(|n| n.to_string_lossy().starts_with("rule_variants"))
        {
            let text = std::fs::read_to_string(&p).unwrap();
            let plan = match crumble::studies::reproduce::rule_variants::Plan::from_ron(&text) {
                Ok(plan) => plan,
                Err(e)
                    if !cfg!(feature = "dynamics")
                        && text.contains("settling=Dynamics")
                        && e.contains("settling")
                        && e.contains("--features dynamics") =>
                {
                    continue
                }
                Err(e) => panic!("{}: {e}", p.display()),
            };
            for quick in [false, true] {
                let base = plan.profile(quick).base_sweep().unwrap();
                for v in &plan.variants {
                    crumble::studies::reproduce::rule_variants::variant_sweep(&base, v)
                        .unwrap_or_else(|e| panic!("{}: variant {}: {e}", p.display(), v.slug));
                }
            }
            continue;
        }
        match pre_run_checks(&p) {
            Ok(_) => {}
            // A shipped scene that settles by rigid-body dynamics is refused by name by a
            // build without the feature (and must load with it).
            Err(e)
                if !cfg!(feature = "dynamics")
                    && e.contains("settling")
                    && e.contains("--features dynamics") => {}
            Err(e) => panic!("{}: {e}", p.display()),
        }
    }
    // The embedded default is scenes/default.ron.
    let default = Scene::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/default.ron"));
    assert_eq!(default.unwrap(), Scene::default_scene());
}

#[test]
fn loaded_scene_values_and_defaults_are_what_the_file_says() {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes/good/minimal.ron");
    let Scene::OffLattice(s) = Scene::load(&p).unwrap() else {
        panic!("not off-lattice")
    };
    assert_eq!(
        (s.discs, s.width, s.mesh, s.generations, s.seed),
        (Some(100), 20.0, 10.0, 2, 0)
    );
    // The paper's default: Gaussian radii, mean 1, 10 % relative standard deviation.
    match s.radius {
        RadiusDistribution::Gaussian {
            mean, relative_sd, ..
        } => {
            assert_eq!((mean, relative_sd), (1.0, 0.1))
        }
        other => panic!("default radius distribution {other:?}"),
    }
    // A relative packing file path is resolved against the scene's folder and read.
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes/good/packing_file.ron");
    let scene = pre_run_checks(&p).unwrap();
    let Scene::OffLattice(s) = scene else {
        panic!()
    };
    let discs = s.given_discs().unwrap().unwrap();
    assert_eq!(discs.len(), 3);
    assert_eq!(discs[2], (2.0, 2.7320508075688772, 1.0));
}

#[test]
fn unknown_field_error_gives_line_and_column() {
    let err = Scene::from_ron("OffLattice(\n  discs: 10,\n  widht: 20.0,\n)").unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("3:"), "no line number in `{msg}`");
    assert!(
        msg.contains("widht"),
        "the unknown field is not named in `{msg}`"
    );
}

fn base() -> Scene {
    Scene::from_ron("OffLattice(discs: 100, width: 20.0, mesh: 10.0, generations: 2)").unwrap()
}

#[test]
fn set_overrides_scalar_fields() {
    let mut s = base();
    for o in [
        "discs=5000",
        "width=400",
        "mesh=20",
        "generations=50",
        "seed=7",
        "radius=Fixed(1.0)",
    ] {
        s.set(o).unwrap_or_else(|e| panic!("--set {o}: {e}"));
    }
    let Scene::OffLattice(o) = &s else { panic!() };
    assert_eq!(
        (
            o.discs,
            o.width,
            o.mesh,
            o.generations,
            o.seed,
            o.radius.clone()
        ),
        (
            Some(5000),
            400.0,
            20.0,
            50,
            7,
            RadiusDistribution::Fixed(1.0)
        )
    );
    let mut l =
        Scene::from_ron("Lattice(particles: 100, width: 64, mesh: 8, generations: 1)").unwrap();
    l.set("width=128").unwrap();
    let Scene::Lattice(ls) = &l else { panic!() };
    assert_eq!(ls.width, 128);
}

#[test]
fn set_rejects_unknown_keys_bad_values_and_invalid_results() {
    let cases = [
        ("disks=10", "no such field"),
        ("discs", "not of the form key=value"),
        ("discs=abc", "override `discs=abc`"),
        ("discs=-3", "override `discs=-3`"),
        ("width=wide", "not a number"),
        ("width=25", "multiple of mesh"),
        ("mesh=0", "`mesh` = 0"),
        ("output.snapshots=[9]", "output.snapshots"),
        ("particles=10", "no such field"),
    ];
    for (o, want) in cases {
        let mut s = base();
        let err = s
            .apply_overrides(&[o.to_string()])
            .expect_err(o)
            .to_string();
        assert!(
            err.contains(want),
            "--set {o}: `{err}` does not contain `{want}`"
        );
    }
    let mut l =
        Scene::from_ron("Lattice(particles: 100, width: 64, mesh: 8, generations: 1)").unwrap();
    let err = l
        .apply_overrides(&["width=60".to_string()])
        .unwrap_err()
        .to_string();
    assert!(err.contains("multiple of mesh"), "{err}");
}
