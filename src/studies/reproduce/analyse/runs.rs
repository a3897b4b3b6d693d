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

fn read_csv(path: &Path) -> Result<(Vec<String>, Vec<Vec<f64>>), String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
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
    let text = std::fs::read_to_string(dir.join("scene.ron"))
        .map_err(|e| format!("{}: {e}", dir.join("scene.ron").display()))?;
    let scene = Scene::from_ron(&text).map_err(|e| format!("{}: {e}", dir.display()))?;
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
        &std::fs::read_to_string(dir.join("summary.json")).map_err(|e| e.to_string())?,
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
