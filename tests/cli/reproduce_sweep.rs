//! `crumble sweep` on tiny runs: finished runs are skipped; a sweep interrupted (a run
//! directory left half-written, a `summary.json` missing, a run never started) and
//! restarted ends with the same files as one never interrupted; shards 0..M−1 together
//! run every run exactly once; several runs at once change no run's files; and the
//! analysis of the result writes its report, tables and every plot.

use crumble::studies::reproduce::sweep::{run_sweep, Shard, SweepFile};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

const OFF: &str = "Sweep(base: OffLattice(discs: 600, width: 40.0, mesh: 5.0, generations: 1), \
    meshes: [5.0, 10.0, 20.0], seeds: Count(2), generations: List([6, 7, 8]))";
const LAT: &str = "Sweep(base: Lattice(particles: 4096, width: 64, mesh: 8, generations: 1), \
    meshes: [8.0, 16.0, 32.0], seeds: Count(3), generations: Rule(n0_per_mesh: 0.5, relaxation_times: 2.0, min: 8, cap: 20))";

/// Every file under `dir` (relative path → contents), with the wall-time fields blanked:
/// the `seconds` column of generations.csv and the timing fields of summary.json.
fn tree(dir: &Path) -> BTreeMap<PathBuf, String> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
                continue;
            }
            let rel = p.strip_prefix(dir).unwrap().to_path_buf();
            if rel.to_string_lossy().ends_with(".lock") {
                // A directory's lock (its owner's pid), not part of the output.
                continue;
            }
            let bytes = std::fs::read(&p).unwrap();
            let name = rel.file_name().unwrap().to_string_lossy().into_owned();
            let text = match name.as_str() {
                "generations.csv" => {
                    let t = String::from_utf8(bytes).unwrap();
                    let header: Vec<&str> = t.lines().next().unwrap().split(',').collect();
                    let j = header.iter().position(|h| *h == "seconds").unwrap();
                    t.lines()
                        .map(|l| {
                            let mut c: Vec<&str> = l.split(',').collect();
                            c[j] = "-";
                            c.join(",")
                        })
                        .collect::<Vec<_>>()
                        .join("\n")
                }
                "summary.json" => {
                    let mut v: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
                    let o = v.as_object_mut().unwrap();
                    for k in [
                        "seconds_total",
                        "microseconds_per_disc_per_generation",
                        "peak_memory_bytes",
                        "timing",
                    ] {
                        o.remove(k);
                    }
                    if let Some(i) = o.get_mut("initial").and_then(|i| i.as_object_mut()) {
                        i.remove("seconds");
                        i.remove("discs_per_second");
                    }
                    v.to_string()
                }
                _ => format!("{:?}", bytes),
            };
            out.insert(rel, text);
        }
    }
    out
}

fn sweep(
    text: &str,
    out: &Path,
    jobs: usize,
    shard: Shard,
) -> crumble::studies::reproduce::sweep::SweepReport {
    run_sweep(
        &SweepFile::from_ron(text).unwrap(),
        text,
        out,
        jobs,
        shard,
        true,
    )
    .unwrap()
}

#[test]
fn finished_runs_are_skipped_and_an_interrupted_sweep_restarted_gives_the_same_files() {
    let a = tempfile::tempdir().unwrap();
    let r = sweep(OFF, a.path(), 2, Shard::ALL);
    assert_eq!((r.ran.len(), r.skipped.len()), (6, 0));
    sweep(LAT, a.path(), 1, Shard::ALL);
    let reference = tree(a.path());
    assert!(reference
        .keys()
        .any(|k| k.ends_with("offlattice/mesh_20/seed_2/summary.json")));
    // Rerunning skips everything and changes nothing (not even the timings).
    let before: Vec<u8> =
        std::fs::read(a.path().join("offlattice/mesh_5/seed_1/generations.csv")).unwrap();
    let r = sweep(OFF, a.path(), 2, Shard::ALL);
    assert_eq!((r.ran.len(), r.skipped.len()), (0, 6));
    assert_eq!(
        std::fs::read(a.path().join("offlattice/mesh_5/seed_1/generations.csv")).unwrap(),
        before
    );

    // An interrupted copy: one run lost its summary.json (killed just before writing it),
    // one was cut off mid-run in its partial directory, one never started.
    let b = tempfile::tempdir().unwrap();
    sweep(OFF, b.path(), 1, Shard::ALL);
    sweep(LAT, b.path(), 2, Shard::ALL);
    std::fs::remove_file(b.path().join("offlattice/mesh_10/seed_1/summary.json")).unwrap();
    let seed2 = b.path().join("offlattice/mesh_20/seed_2");
    let partial = b.path().join("offlattice/mesh_20/.seed_2.partial");
    std::fs::rename(&seed2, &partial).unwrap();
    std::fs::remove_file(partial.join("summary.json")).unwrap();
    let gens = partial.join("generations.csv");
    let t = std::fs::read_to_string(&gens).unwrap();
    std::fs::write(&gens, &t[..t.len() / 2]).unwrap();
    // A temporary file of a killed crumble (pid 4242): crumble's by its exact pattern.
    std::fs::write(partial.join(".crumble-4242-0.tmp"), "half").unwrap();
    std::fs::remove_dir_all(b.path().join("lattice/mesh_32/seed_3")).unwrap();
    let r = sweep(OFF, b.path(), 2, Shard::ALL);
    assert_eq!(r.ran.len(), 2);
    let r = sweep(LAT, b.path(), 2, Shard::ALL);
    assert_eq!(r.ran, [PathBuf::from("lattice/mesh_32/seed_3")]);
    assert!(!partial.exists());
    assert_eq!(tree(b.path()), reference);
}

#[test]
fn an_unfinished_run_holding_a_foreign_file_is_not_deleted() {
    let s = SweepFile::from_ron(LAT).unwrap();
    // Folders made by hand where the sweep writes (no manifest: not crumble's).
    let a = tempfile::tempdir().unwrap();
    let d = a.path().join("lattice/mesh_8/seed_1");
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(d.join("notes.txt"), "mine").unwrap();
    let e = run_sweep(&s, LAT, a.path(), 1, Shard::ALL, true).unwrap_err();
    assert!(e.contains("was not written by crumble"), "{e}");
    assert_eq!(
        std::fs::read_to_string(d.join("notes.txt")).unwrap(),
        "mine"
    );
    // A run of the sweep's own, unfinished, holding the user's file.
    let b = tempfile::tempdir().unwrap();
    run_sweep(&s, LAT, b.path(), 1, Shard::ALL, true).unwrap();
    let d = b.path().join("lattice/mesh_8/seed_1");
    std::fs::remove_file(d.join("summary.json")).unwrap();
    std::fs::write(d.join("notes.txt"), "mine").unwrap();
    let e = run_sweep(&s, LAT, b.path(), 1, Shard::ALL, true).unwrap_err();
    assert!(e.contains("notes.txt"), "{e}");
    assert_eq!(
        std::fs::read_to_string(d.join("notes.txt")).unwrap(),
        "mine"
    );
}

#[test]
fn shards_together_run_every_run_exactly_once_and_jobs_do_not_change_the_files() {
    let all = tempfile::tempdir().unwrap();
    sweep(LAT, all.path(), 1, Shard::ALL);
    let sharded = tempfile::tempdir().unwrap();
    let mut ran = Vec::new();
    for k in 0..4 {
        let r = sweep(LAT, sharded.path(), 2, Shard { k, m: 4 });
        assert!(r.skipped.is_empty());
        ran.extend(r.ran);
    }
    ran.sort();
    let mut expect: Vec<PathBuf> = SweepFile::from_ron(LAT)
        .unwrap()
        .runs()
        .unwrap()
        .into_iter()
        .map(|r| r.rel_dir)
        .collect();
    expect.sort();
    assert_eq!(ran, expect);
    assert_eq!(tree(sharded.path()), tree(all.path()));
    assert!(
        "3/3".parse::<Shard>().is_err()
            && "1/0".parse::<Shard>().is_err()
            && "x".parse::<Shard>().is_err()
    );
}

#[test]
fn analysis_of_a_tiny_sweep_writes_the_report_tables_and_every_plot() {
    let a = tempfile::tempdir().unwrap();
    sweep(OFF, a.path(), 2, Shard::ALL);
    sweep(LAT, a.path(), 2, Shard::ALL);
    let out = a.path().join("results");
    let report = a.path().join("elsewhere/REPORT.md");
    std::fs::create_dir_all(report.parent().unwrap()).unwrap();
    crumble::studies::reproduce::analyse::analyse_into(
        a.path(),
        &out,
        &crumble::studies::reproduce::analyse::Provenance {
            command: "test".into(),
            ..Default::default()
        },
        Some(&report),
    )
    .unwrap();
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("analysis.json")).unwrap()).unwrap();
    for k in [
        "alpha",
        "z",
        "d_f",
        "portion_mass_exponent",
        "fragment_mass_exponent",
        "fragments_per_portion_exponent",
        "tau",
        "m_c_prefactor",
        "m_c_exponent",
        "scaling_relation",
        "solid_fraction_exponent",
    ] {
        assert!(
            json["offlattice"]["quantities"].get(k).is_some(),
            "offlattice {k}"
        );
    }
    for k in ["nu_exponent", "boxcount_d_f", "z"] {
        assert!(
            json["lattice"]["quantities"].get(k).is_some(),
            "lattice {k}"
        );
    }
    for stem in [
        "fig2_height",
        "height_relaxation",
        "fig3_fragment_mass",
        "fig4_mass_distribution",
        "fig5_chunk_mass",
        "solid_fraction",
        "fig7_density",
        "fig8_boxcount",
        "lattice_relaxation_time",
        "lattice_density_relaxation",
    ] {
        for ext in ["svg", "png", "csv"] {
            let p = out.join("plots").join(format!("{stem}.{ext}"));
            assert!(
                std::fs::metadata(&p).unwrap().len() > 100,
                "{}",
                p.display()
            );
        }
    }
    let png = std::fs::read(out.join("plots/fig2_height.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    // A fit's legend gives its statistical and its systematic error, the values
    // analysis.json holds (a consistency check between the plot and the analysis; the
    // spread itself is checked on synthetic data in tests/oracles/reproduce_systematics.rs).
    for (model, key, stem, label) in [
        ("offlattice", "alpha", "fig2_height", "fit α = "),
        (
            "offlattice",
            "solid_fraction_exponent",
            "solid_fraction",
            "crumble, slope ",
        ),
        ("lattice", "nu_exponent", "fig7_density", "fit slope "),
    ] {
        let q = &json[model]["quantities"][key];
        let f = |k: &str| {
            q[k].as_f64()
                .unwrap_or_else(|| panic!("{model} {key} {k}: {q}"))
        };
        let want = format!(
            "{label}{:.3} ± {:.3} (stat) ± {:.3} (sys)",
            f("value"),
            f("se"),
            f("sys")
        );
        // The CSV writes a label's commas as semicolons.
        let want = want.replace(',', ";");
        let csv = std::fs::read_to_string(out.join("plots").join(format!("{stem}.csv"))).unwrap();
        assert!(
            csv.lines().any(|l| l.contains(&want)),
            "{stem}.csv has no series labelled {want:?}"
        );
    }
    let md = std::fs::read_to_string(&report).unwrap();
    assert!(
        md.contains("](../results/plots/fig2_height.png)"),
        "links into the output folder"
    );
    assert!(std::fs::read_to_string(out.join("REPORT.md"))
        .unwrap()
        .contains("](plots/fig2_height.png)"));

    // The same analysis again, beside the sweep's runs and with the first one as another
    // reading: its differences from the paper name the other reading under each.
    let beside = format!("first={}", out.display());
    crumble::studies::reproduce::analyse::analyse_into(
        a.path(),
        a.path(),
        &crumble::studies::reproduce::analyse::Provenance {
            command: "test".into(),
            beside: vec![crumble::studies::reproduce::analyse::Beside::parse(&beside).unwrap()],
            ..Default::default()
        },
        None,
    )
    .unwrap();
    let md = std::fs::read_to_string(a.path().join("REPORT.md")).unwrap();
    let section = &md[md.find("## Where crumble and the paper differ").unwrap()..];
    assert!(section.contains("Under each quantity listed"), "{section}");
    // One line of the other reading under every difference and every wide quantity.
    let lists = &section[..section.find("Significant on the statistical").unwrap()];
    let listed = lists
        .lines()
        .filter(|l| l.starts_with("- ") && !l.contains("no uncertainty could be estimated"))
        .count();
    assert!(
        listed > 0,
        "the tiny sweep has differences to explain: {section}"
    );
    let under = format!("  - under first (`{}`)", out.display());
    assert_eq!(
        lists.lines().filter(|l| l.starts_with(&under)).count(),
        listed,
        "{section}"
    );
    // Side by side with a folder that holds no runs: the relaxation estimators of the one
    // that does are still given, the other's column empty.
    let sbs = crumble::studies::reproduce::side_by_side::side_by_side(
        a.path(),
        &out,
        ("with runs", "without"),
        "test",
        None,
    )
    .unwrap();
    assert!(
        sbs.contains("The runs of without are not in its folder"),
        "{sbs}"
    );
    let row = sbs
        .lines()
        .find(|l| l.starts_with("| height_mean_surface: "))
        .unwrap_or_else(|| panic!("no h_n row: {sbs}"));
    let cells: Vec<&str> = row.split('|').map(str::trim).collect();
    assert!(cells[2] != "n/a" && cells[3] == "n/a", "{row}");
}

#[test]
fn report_run_summarises_a_run_directory() {
    let a = tempfile::tempdir().unwrap();
    sweep(LAT, a.path(), 2, Shard::ALL);
    let dir = a.path().join("lattice/mesh_16/seed_2");
    let md = crumble::studies::reproduce::report_run::report_run(
        &dir,
        "crumble report-run X",
        Some("loaded"),
    )
    .unwrap();
    assert!(md.starts_with("Command: `crumble report-run X`"));
    for want in [
        "Lattice(",
        "| `final.density_bulk` |",
        "| generation | particles | height_mean_surface",
        "## Box counting of the bulk slab, generation 16",
        "| 1 | ",
        "Note: loaded",
    ] {
        assert!(md.contains(want), "missing `{want}` in\n{md}");
    }
    // The last generation's row is there: generations.csv's last line, first cell.
    let gens = std::fs::read_to_string(dir.join("generations.csv")).unwrap();
    let last = gens
        .lines()
        .last()
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .to_string();
    assert!(md.contains(&format!("\n| {last} | 4096 |")));
}

/// A run of a sweep interrupted after a checkpoint continues from it
/// (as `crumble run --resume`) when the sweep is restarted, and the sweep still ends with
/// the files of one never interrupted. The checkpoint after generation 2 is built through
/// the library with the tables of the uninterrupted run's first generations; the run's
/// later generations can then only come out right if the resume took them from it.
#[test]
fn a_sweep_restarted_continues_an_unfinished_run_from_its_checkpoint() {
    let a = tempfile::tempdir().unwrap();
    sweep(OFF, a.path(), 1, Shard::ALL);
    let reference = tree(a.path());
    let b = tempfile::tempdir().unwrap();
    sweep(OFF, b.path(), 1, Shard::ALL);
    let spec = SweepFile::from_ron(OFF)
        .unwrap()
        .runs()
        .unwrap()
        .into_iter()
        .find(|r| r.rel_dir.ends_with("mesh_20/seed_2"))
        .unwrap();
    let finished = b.path().join(&spec.rel_dir);
    let partial = finished.with_file_name(".seed_2.partial");
    std::fs::rename(&finished, &partial).unwrap();
    std::fs::remove_file(partial.join("summary.json")).unwrap();
    // The state after generation 2, and the tables as the run had written them by then.
    let crumble::scene::Scene::OffLattice(s) = &spec.scene else {
        panic!()
    };
    let mut progress = crumble::io::output::Progress::new("t", 0, "discs", true);
    let (mut sim, st0) = crumble::offlattice::cycles::Simulation::new(s, &mut progress).unwrap();
    let (st1, _) = sim.generation(1);
    let (st2, _) = sim.generation(2);
    // Their wall times are marked (a value no run measures), so that the files show
    // whether the restarted sweep continued this run or redid it.
    let gens = std::fs::read_to_string(partial.join("generations.csv")).unwrap();
    let header: Vec<&str> = gens.lines().next().unwrap().split(',').collect();
    let j = header.iter().position(|h| *h == "seconds").unwrap();
    let gens: String = gens
        .lines()
        .take(4)
        .enumerate()
        .map(|(i, l)| {
            let mut c: Vec<&str> = l.split(',').collect();
            if i > 0 {
                c[j] = "9999.000";
            }
            c.join(",") + "\n"
        })
        .collect();
    let masses = std::fs::read_to_string(partial.join("fragment_masses.csv")).unwrap();
    let masses: String = masses
        .lines()
        .enumerate()
        .filter(|(i, l)| *i == 0 || l.split(',').next().unwrap().parse::<u32>().unwrap() <= 2)
        .map(|(_, l)| format!("{l}\n"))
        .collect();
    let rd = crumble::run::dir::RunDir::resume(&partial, gens, masses, true).unwrap();
    crumble::run::checkpoint::Checkpoint::new(
        &spec.scene,
        2,
        &rd,
        crumble::run::checkpoint::ModelState::OffLattice {
            rmax: sim.rmax,
            bond_gap: sim.bond_gap,
            discs: sim
                .deposit
                .discs()
                .iter()
                .map(|d| (d.x, d.y, d.r))
                .collect(),
            body: sim.body.clone(),
            rest: sim.rest.clone(),
            stats: vec![st0, st1, st2],
        },
    )
    .write(&partial)
    .unwrap();
    let r = sweep(OFF, b.path(), 1, Shard::ALL);
    assert_eq!(r.ran, [spec.rel_dir.clone()]);
    assert!(!partial.exists());
    assert_eq!(tree(b.path()), reference);
    let resumed = std::fs::read_to_string(finished.join("generations.csv")).unwrap();
    let marked = resumed
        .lines()
        .skip(1)
        .take(3)
        .all(|l| l.split(',').nth(j) == Some("9999.000"));
    assert!(marked, "the run was redone, not continued:\n{resumed}");
}
