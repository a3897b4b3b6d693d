//! Reading a sweep's finished runs back from their directories.

use crate::scene::Scene;
use std::collections::BTreeMap;
use std::path::Path;

/// One finished run, read back from its directory.
#[derive(Clone, Debug)]
pub struct Run {
    pub mesh: f64,
    pub seed: u64,
    pub generations: u32,
    pub width: f64,
    /// Discs or particles.
    pub size: f64,
    pub columns: BTreeMap<String, Vec<f64>>,
    /// (generation, mass, count).
    pub masses: Vec<(u32, u64, u64)>,
    /// Box counts of the last generation (lattice), (ε, boxes).
    pub boxcount: Option<Vec<(f64, f64)>>,
    pub seconds: f64,
}

impl Run {
    /// Column `name` of its `generations.csv`; empty when the run did not write it.
    pub fn column(&self, name: &str) -> &[f64] {
        self.columns.get(name).map_or(&[], |v| v.as_slice())
    }
}

fn read_csv(path: &Path) -> Result<(Vec<String>, Vec<Vec<f64>>), String> {
    let text = crate::io::input::read_text(path, "table")?;
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .ok_or_else(|| format!("{}: empty", path.display()))?
        .split(',')
        .map(str::to_string)
        .collect();
    let mut rows = Vec::new();
    for (i, l) in lines.enumerate() {
        let row: Result<Vec<f64>, _> = l.split(',').map(|c| c.trim().parse::<f64>()).collect();
        rows.push(row.map_err(|e| format!("{}: line {}: {e}", path.display(), i + 2))?);
    }
    Ok((header, rows))
}

/// Read a finished run directory.
pub fn read_run(dir: &Path) -> Result<Run, String> {
    let text = crate::io::input::read_to_string(dir.join("scene.ron"))
        .map_err(|e| format!("{}: {e}", dir.join("scene.ron").display()))?;
    let scene = Scene::from_recorded_ron(&text).map_err(|e| format!("{}: {e}", dir.display()))?;
    let (mesh, seed, generations, width, size) = match &scene {
        Scene::OffLattice(s) => (
            s.mesh,
            s.seed,
            s.generations,
            s.width,
            s.discs.unwrap_or(0) as f64,
        ),
        Scene::Lattice(s) => (
            s.mesh as f64,
            s.seed,
            s.generations,
            s.width as f64,
            s.particles as f64,
        ),
    };
    let (header, rows) = read_csv(&dir.join("generations.csv"))?;
    let mut columns = BTreeMap::new();
    for (j, h) in header.iter().enumerate() {
        columns.insert(h.clone(), rows.iter().map(|r| r[j]).collect::<Vec<f64>>());
    }
    let (_, mrows) = read_csv(&dir.join("fragment_masses.csv"))?;
    let masses = mrows
        .iter()
        .map(|r| (r[0] as u32, r[1] as u64, r[2] as u64))
        .collect();
    let bc = dir.join(format!("boxcount_{generations:04}.csv"));
    let boxcount = if bc.exists() {
        Some(read_csv(&bc)?.1.iter().map(|r| (r[0], r[1])).collect())
    } else {
        None
    };
    let summary: serde_json::Value = serde_json::from_str(
        &crate::io::input::read_to_string(dir.join("summary.json"))
            .map_err(|e| format!("{}: {e}", dir.join("summary.json").display()))?,
    )
    .map_err(|e| format!("{}: {e}", dir.join("summary.json").display()))?;
    let seconds = summary["seconds_total"]
        .as_f64()
        .or(summary["timing"]["wall_seconds"].as_f64())
        .unwrap_or(f64::NAN);
    Ok(Run {
        mesh,
        seed,
        generations,
        width,
        size,
        columns,
        masses,
        boxcount,
        seconds,
    })
}

/// Every finished run under `DIR/<model>/` (mesh ascending, then seed).
pub fn read_model(model_dir: &Path) -> Result<Vec<Run>, String> {
    let mut runs = Vec::new();
    if !model_dir.is_dir() {
        return Ok(runs);
    }
    for m in std::fs::read_dir(model_dir).map_err(|e| e.to_string())? {
        let m = m.map_err(|e| e.to_string())?.path();
        if !m.is_dir()
            || !m
                .file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with("mesh_")
        {
            continue;
        }
        for s in std::fs::read_dir(&m).map_err(|e| e.to_string())? {
            let s = s.map_err(|e| e.to_string())?.path();
            let name = s.file_name().unwrap().to_string_lossy().into_owned();
            if s.is_dir() && name.starts_with("seed_") && s.join("summary.json").is_file() {
                runs.push(read_run(&s)?);
            }
        }
    }
    runs.sort_by(|a, b| a.mesh.total_cmp(&b.mesh).then(a.seed.cmp(&b.seed)));
    Ok(runs)
}

/// The finished runs of one model's sweep that belong to it, and the runs it lacks.
#[derive(Clone, Debug, Default)]
pub struct SweepRuns {
    pub runs: Vec<Run>,
    /// Runs of `sweep.ron` with no finished directory, as `<model>/mesh_<l>/seed_<s>`.
    pub missing: Vec<String>,
    /// The seeds with a run in `missing`.
    pub incomplete_seeds: std::collections::BTreeSet<u64>,
    /// The finished runs (as `missing`) of those seeds: [`Self::whole_seeds_only`] leaves
    /// them out of a partial analysis.
    pub of_incomplete_seeds: Vec<String>,
}

impl SweepRuns {
    /// Keep only the runs of seeds whose every mesh finished, and return the runs left
    /// out. A seed is one independent estimate of every exponent, a fit over its whole
    /// mesh series; a seed with meshes missing would enter the mean over seeds with a fit
    /// over fewer meshes (another fit range), so a partial analysis leaves it out whole.
    pub fn whole_seeds_only(&mut self) -> Vec<String> {
        let incomplete = &self.incomplete_seeds;
        self.runs.retain(|r| !incomplete.contains(&r.seed));
        std::mem::take(&mut self.of_incomplete_seeds)
    }
}

/// Fields where two scenes differ (dotted paths, `model` when they are not of one model).
fn differing_fields(a: &Scene, b: &Scene) -> Vec<String> {
    fn walk(a: &serde_json::Value, b: &serde_json::Value, path: &str, out: &mut Vec<String>) {
        use serde_json::Value::Object;
        match (a, b) {
            (Object(x), Object(y)) => {
                let keys: std::collections::BTreeSet<&String> = x.keys().chain(y.keys()).collect();
                for k in keys {
                    let p = if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    };
                    let null = serde_json::Value::Null;
                    walk(
                        x.get(k).unwrap_or(&null),
                        y.get(k).unwrap_or(&null),
                        &p,
                        out,
                    );
                }
            }
            _ if a != b => out.push(if path.is_empty() {
                "scene".into()
            } else {
                path.into()
            }),
            _ => {}
        }
    }
    if std::mem::discriminant(a) != std::mem::discriminant(b) {
        return vec!["model".into()];
    }
    let (va, vb) = (
        serde_json::to_value(a).unwrap_or_default(),
        serde_json::to_value(b).unwrap_or_default(),
    );
    // One key: the model's variant; the fields are below it.
    let inner = |v: &serde_json::Value| v.as_object().and_then(|m| m.values().next().cloned());
    let mut out = Vec::new();
    match (inner(&va), inner(&vb)) {
        (Some(x), Some(y)) => walk(&x, &y, "", &mut out),
        _ => walk(&va, &vb, "", &mut out),
    }
    if out.is_empty() && a != b {
        out.push("scene".into());
    }
    out
}

/// The finished run directories under `model_dir` (`mesh_*/seed_*` with `summary.json`),
/// relative to `model_dir`.
fn finished_dirs(model_dir: &Path) -> Result<Vec<std::path::PathBuf>, String> {
    let mut dirs = Vec::new();
    for m in std::fs::read_dir(model_dir).map_err(|e| format!("{}: {e}", model_dir.display()))? {
        let m = m.map_err(|e| e.to_string())?.path();
        let mname = m.file_name().unwrap().to_string_lossy().into_owned();
        if !m.is_dir() || !mname.starts_with("mesh_") {
            continue;
        }
        for s in std::fs::read_dir(&m).map_err(|e| format!("{}: {e}", m.display()))? {
            let s = s.map_err(|e| e.to_string())?.path();
            let name = s.file_name().unwrap().to_string_lossy().into_owned();
            if s.is_dir() && name.starts_with("seed_") && s.join("summary.json").is_file() {
                dirs.push(Path::new(&mname).join(name));
            }
        }
    }
    dirs.sort();
    Ok(dirs)
}

/// A lattice sweep recorded while the fixed mesh was the lattice's default: its
/// `sweep.ron` and its runs' `scene.ron` leave the offset out (every lattice scene crumble
/// writes today names it), and its runs are of the fixed mesh, which its base is set to so
/// that they are recognised as the sweep's ([`Scene::from_recorded_ron`]).
fn legacy_lattice_offset(
    sweep: &mut crate::studies::reproduce::sweep::SweepFile,
    sweep_path: &Path,
    model_dir: &Path,
    found: &[std::path::PathBuf],
) {
    let Scene::Lattice(base) = &mut sweep.base else {
        return;
    };
    let names_offset = |p: &Path| {
        crate::io::input::read_to_string(p)
            .map_or(true, |t| !Scene::recorded_before_lattice_offsets(&t))
    };
    let legacy_run = found
        .first()
        .is_some_and(|rel| !names_offset(&model_dir.join(rel).join("scene.ron")));
    if legacy_run && !names_offset(sweep_path) {
        base.mesh_offset = crate::scene::MeshOffset::Fixed(0, 0);
    }
}

/// Every finished run under `DIR/<model>/`, each checked against the sweep it belongs to,
/// `DIR/<model>/sweep.ron`, so that no foreign run is folded into the fits: its `scene.ron`
/// must be the scene the sweep gives its mesh and seed
/// ([`SweepFile::runs`](crate::studies::reproduce::sweep::SweepFile::runs), the resolution
/// `crumble sweep` runs). A run of another scene (foreign) or a second copy of a run
/// (duplicate) is an error naming its directory and the fields that differ; the sweep's
/// runs without a finished directory are returned as missing.
pub fn read_sweep_model(dir: &Path, model: &str) -> Result<SweepRuns, String> {
    use crate::studies::reproduce::sweep::{model_name, SweepFile};
    let model_dir = dir.join(model);
    if !model_dir.is_dir() {
        return Ok(SweepRuns::default());
    }
    let found = finished_dirs(&model_dir)?;
    let sweep_path = model_dir.join("sweep.ron");
    if !sweep_path.is_file() {
        if found.is_empty() {
            return Ok(SweepRuns::default());
        }
        return Err(format!(
            "{}: no sweep.ron, so no run under it can be told to belong to a sweep; analyse the directory `crumble sweep --out` wrote",
            model_dir.display()
        ));
    }
    let mut sweep =
        SweepFile::load(&sweep_path).map_err(|e| format!("{}: {e}", sweep_path.display()))?;
    legacy_lattice_offset(&mut sweep, &sweep_path, &model_dir, &found);
    if model_name(&sweep.base) != model {
        return Err(format!(
            "{}: a sweep of the {} model under {model}/",
            sweep_path.display(),
            model_name(&sweep.base)
        ));
    }
    let specs = sweep
        .runs()
        .map_err(|e| format!("{}: {e}", sweep_path.display()))?;
    let mut runs = Vec::new();
    let mut taken = std::collections::BTreeSet::new();
    for rel in &found {
        let run_dir = model_dir.join(rel);
        let p = run_dir.join("scene.ron");
        let text = crate::io::input::read_text(&p, "run scene")?;
        let theirs =
            Scene::from_recorded_ron(&text).map_err(|e| format!("{}: {e}", p.display()))?;
        let full_rel = Path::new(model).join(rel);
        match specs.iter().position(|s| s.rel_dir == full_rel) {
            Some(i) if specs[i].scene == theirs => {
                taken.insert(i);
            }
            Some(i) => {
                return Err(format!(
                    "{} is not a run of {}: its scene.ron differs from the sweep's scene for mesh {} and seed {} in {}; move it away and rerun",
                    run_dir.display(),
                    sweep_path.display(),
                    crate::io::output::num(specs[i].mesh),
                    specs[i].seed,
                    differing_fields(&specs[i].scene, &theirs)
                        .iter()
                        .map(|f| format!("`{f}`"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ))
            }
            None => {
                // Not a directory the sweep makes: a copy of one of its runs, or foreign.
                let closest = specs
                    .iter()
                    .map(|s| (differing_fields(&s.scene, &theirs), s))
                    .min_by_key(|(d, _)| d.len());
                let why = match closest {
                    Some((d, s)) if d.is_empty() => format!(
                        "a duplicate of the sweep's run {} (the same scene)",
                        s.rel_dir.display()
                    ),
                    Some((d, s)) => format!(
                        "not a directory of the sweep, and its scene.ron differs from the nearest run of the sweep ({}) in {}",
                        s.rel_dir.display(),
                        d.iter()
                            .map(|f| format!("`{f}`"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                    None => "not a directory of the sweep".into(),
                };
                return Err(format!(
                    "{} is not a run of {}: {why}; move it away and rerun",
                    run_dir.display(),
                    sweep_path.display()
                ));
            }
        }
        runs.push(read_run(&run_dir)?);
    }
    runs.sort_by(|a, b| a.mesh.total_cmp(&b.mesh).then(a.seed.cmp(&b.seed)));
    let missing = specs
        .iter()
        .enumerate()
        .filter(|(i, _)| !taken.contains(i))
        .map(|(_, s)| s.rel_dir.display().to_string())
        .collect();
    let incomplete = incomplete_seeds(&specs, &taken);
    let of_incomplete_seeds = specs
        .iter()
        .enumerate()
        .filter(|(i, s)| taken.contains(i) && incomplete.contains(&s.seed))
        .map(|(_, s)| s.rel_dir.display().to_string())
        .collect();
    Ok(SweepRuns {
        runs,
        missing,
        incomplete_seeds: incomplete,
        of_incomplete_seeds,
    })
}

/// The seeds of `specs` with a run not in `taken` (not finished).
fn incomplete_seeds(
    specs: &[crate::studies::reproduce::sweep::RunSpec],
    taken: &std::collections::BTreeSet<usize>,
) -> std::collections::BTreeSet<u64> {
    specs
        .iter()
        .enumerate()
        .filter(|(i, _)| !taken.contains(i))
        .map(|(_, s)| s.seed)
        .collect()
}
