//! `crumble._crumble`: the extension module behind the `crumble` Python package. It is a
//! thin layer over the library: every scene is parsed, overridden and validated by
//! `crumble::scene` and `crumble::run::prepare`, every run goes through
//! `crumble::run::run_with` (the one run loop of `crumble run`), sweeps, analyses and
//! structure reports through the same functions the command line calls. The pure-Python
//! wrapper (`crumble/__init__.py`) adds the readers of a run directory (pandas, numpy).
//!
//! Ctrl-C: Python owns SIGINT (its handler turns it into KeyboardInterrupt). Long work runs
//! on a worker thread with the GIL released while this thread polls
//! `Python::check_signals` every [`POLL`]; on KeyboardInterrupt it sets the run loop's
//! interrupt flag (`crumble::run::signals::request`), so the run finishes its generation
//! and checkpoints exactly as on SIGINT from a shell, waits for it, clears the flag and
//! raises KeyboardInterrupt with the run's own message (how to resume).

use crumble::offlattice::cycles::packing::RestKind;
use crumble::run::checkpoint::RunOptions;
use crumble::run::observables::Cell;
use crumble::run::signals;
use crumble::scene::{InitialPacking, Scene as RScene, SceneError as RSceneError};
use pyo3::create_exception;
use pyo3::exceptions::{PyKeyboardInterrupt, PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use std::path::{Path, PathBuf};
use std::time::Duration;

create_exception!(
    _crumble,
    SceneError,
    PyValueError,
    "A scene that cannot be run (the library's SceneError): `kind` is parse, field, file, override or resources; `field`, `value` and `allowed` name what is wrong where the error names a field (else None)."
);
create_exception!(
    _crumble,
    RunError,
    PyRuntimeError,
    "A run, sweep or analysis that failed for another reason than its scene (a run directory held by another process, a different run found in `out`, an I/O error): the command line's message."
);

/// How often the waiting thread looks for a Ctrl-C (a human's reaction time is longer).
const POLL: Duration = Duration::from_millis(50);

/// The first name in backticks of a message (`field`, `key`): the field an error names.
fn backticked(m: &str) -> Option<String> {
    let a = m.find('`')?;
    let b = m[a + 1..].find('`')?;
    let name = &m[a + 1..a + 1 + b];
    // `key=value` of an override: the key.
    let name = name.split('=').next().unwrap_or(name).trim();
    (!name.is_empty()).then(|| name.to_string())
}

fn scene_err(py: Python<'_>, e: &RSceneError) -> PyErr {
    let err = SceneError::new_err(e.to_string());
    let (kind, field, value, allowed) = match e {
        RSceneError::Field {
            field,
            value,
            allowed,
        } => (
            "field",
            Some(field.clone()),
            Some(value.clone()),
            Some(allowed.clone()),
        ),
        RSceneError::Parse(m) => ("parse", field_of_parse(m), None, None),
        RSceneError::Override(m) => ("override", backticked(m), None, None),
        RSceneError::File(_) => ("file", None, None, None),
        RSceneError::Resources(_) => ("resources", None, None, None),
    };
    let v = err.value(py);
    let _ = v.setattr("kind", kind);
    let _ = v.setattr("field", field);
    let _ = v.setattr("value", value);
    let _ = v.setattr("allowed", allowed);
    err
}

/// The field a parse error names: serde_json's "unknown field `x`" and "missing field
/// `x`", RON's "field named `x`", or the scene's "field `x` (allowed …)" of an integer out
/// of bounds.
fn field_of_parse(m: &str) -> Option<String> {
    for key in [
        "unknown field `",
        "missing field `",
        "field named `",
        "field `",
    ] {
        if let Some(i) = m.find(key) {
            return backticked(&m[i + key.len() - 1..]);
        }
    }
    None
}

/// What a worker thread hands back: Send, unlike the library's `Box<dyn Error>`.
enum Failure {
    Scene(RSceneError),
    Interrupted(String),
    Other(String),
}

impl Failure {
    fn of(e: Box<dyn std::error::Error>) -> Failure {
        if let Some(s) = e.downcast_ref::<RSceneError>() {
            Failure::Scene(s.clone())
        } else if let Some(i) = e.downcast_ref::<signals::Interrupted>() {
            Failure::Interrupted(interrupted_message(i))
        } else {
            Failure::Other(e.to_string())
        }
    }

    fn into_py(self, py: Python<'_>) -> PyErr {
        match self {
            Failure::Scene(e) => scene_err(py, &e),
            Failure::Interrupted(m) => PyKeyboardInterrupt::new_err(m),
            Failure::Other(m) => RunError::new_err(m),
        }
    }
}

fn interrupted_message(i: &signals::Interrupted) -> String {
    format!(
        "interrupted after generation {}; checkpoint written; continue with crumble.resume({:?}) (or: crumble run --resume {})",
        i.generation,
        i.dir.display().to_string(),
        i.dir.display()
    )
}

/// Run `work` on a worker thread with the GIL released, turning a Ctrl-C into the run
/// loop's interrupt flag (see the module's header).
fn interruptible<T: Send>(
    py: Python<'_>,
    work: impl FnOnce() -> Result<T, Failure> + Send,
) -> PyResult<T> {
    signals::clear();
    let mut ctrl_c: Option<PyErr> = None;
    let out = std::thread::scope(|scope| {
        // The work on a thread of the pool, where a large fragment's searches split over
        // it (`Deposit::min_over`).
        let h = scope.spawn(|| rayon::scope(|_| work()));
        loop {
            let finished = py.detach(|| {
                let t = std::time::Instant::now();
                while !h.is_finished() && t.elapsed() < POLL {
                    std::thread::sleep(Duration::from_millis(5));
                }
                h.is_finished()
            });
            if finished {
                break;
            }
            if ctrl_c.is_none() {
                if let Err(e) = py.check_signals() {
                    // The same stop as SIGINT from a shell: the generation ends, the
                    // checkpoint and the interrupted summary are written.
                    signals::request(2);
                    ctrl_c = Some(e);
                }
            }
        }
        h.join()
    });
    signals::clear();
    let out = out.map_err(|_| RunError::new_err("crumble panicked (a bug: please report it)"))?;
    match (out, ctrl_c) {
        (Err(f), _) => Err(f.into_py(py)),
        // The work ended before it saw the flag (its last generation): the interrupt
        // still reaches the caller.
        (Ok(_), Some(e)) => Err(e),
        (Ok(v), None) => Ok(v),
    }
}

/// A validated scene, with the `--set` overrides it was made with (recorded as comments in
/// the run directory's `scene.ron`, as `crumble run --set` records them).
#[pyclass(name = "_Scene", module = "crumble._crumble", frozen)]
#[derive(Clone)]
struct PyScene {
    scene: RScene,
    overrides: Vec<String>,
}

#[pymethods]
impl PyScene {
    /// The scene as RON, as `scene.ron` of a run directory holds it (without the comments).
    fn to_ron(&self) -> String {
        self.scene.to_ron()
    }

    /// The scene as JSON (serde's form: `{"OffLattice": {...}}`), what `from_json` reads.
    fn to_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.scene).map_err(|e| RunError::new_err(e.to_string()))
    }

    #[getter]
    fn model(&self) -> &'static str {
        match self.scene {
            RScene::OffLattice(_) => "OffLattice",
            RScene::Lattice(_) => "Lattice",
        }
    }

    #[getter]
    fn overrides(&self) -> Vec<String> {
        self.overrides.clone()
    }

    /// The scene with `key=value` overrides applied, exactly as `--set` applies them.
    fn with_overrides(&self, py: Python<'_>, overrides: Vec<String>) -> PyResult<PyScene> {
        let mut s = self.scene.clone();
        apply_overrides(&mut s, &overrides).map_err(|e| scene_err(py, &e))?;
        let mut all = self.overrides.clone();
        all.extend(overrides);
        Ok(PyScene {
            scene: s,
            overrides: all,
        })
    }

    /// Check what `crumble check` checks: the packing file, the memory estimate; returns
    /// the estimate in bytes.
    fn check(&self, py: Python<'_>) -> PyResult<f64> {
        crumble::run::prepare::check_runnable(&self.scene, rayon::current_num_threads())
            .map(|e| e.bytes())
            .map_err(|e| scene_err(py, &e))
    }

    fn __eq__(&self, other: &PyScene) -> bool {
        self.scene == other.scene
    }
}

/// `--set` as `run::prepare` applies it (the packing read again afterwards).
fn apply_overrides(s: &mut RScene, overrides: &[String]) -> Result<(), RSceneError> {
    s.apply_overrides(overrides)?;
    crumble::run::prepare::read_given(s)
}

/// `Scene.from_file`: a RON scene file, read as `crumble run FILE` reads it.
/// The writer the manifests of this call's outputs record, and its `--force`: the same as
/// the command line's for the same command, so a folder written from Python is the CLI's
/// to the byte and either may continue it.
fn writer(command: &str, force: bool) {
    crumble::io::ownership::set_command(command);
    crumble::io::ownership::set_force(force);
}

#[pyfunction]
fn scene_from_file(py: Python<'_>, path: PathBuf) -> PyResult<PyScene> {
    let scene =
        crumble::run::prepare::load_with(Some(&path), &[]).map_err(|e| scene_err(py, &e))?;
    Ok(PyScene {
        scene,
        overrides: Vec::new(),
    })
}

/// The embedded default scene (`crumble run` without a scene).
#[pyfunction]
fn default_scene() -> PyScene {
    PyScene {
        scene: RScene::default_scene(),
        overrides: Vec::new(),
    }
}

/// `Scene(**fields)`: a scene from its JSON form (`{"OffLattice": {...}}`), parsed by the
/// scene's own serde schema (unknown fields refused, defaults filled in), then validated
/// and its packing file read as a scene file's is; relative paths are taken from the
/// working directory.
#[pyfunction]
fn scene_from_json(py: Python<'_>, text: &str) -> PyResult<PyScene> {
    let mut scene: RScene = serde_json::from_str(text)
        .map_err(|e| scene_err(py, &RSceneError::Parse(e.to_string())))?;
    if let Ok(cwd) = std::env::current_dir() {
        scene.absolute_packing_path(&cwd);
    }
    scene.validate().map_err(|e| scene_err(py, &e))?;
    if let RScene::OffLattice(s) = &mut scene {
        if s.import_spec().is_some() || matches!(s.initial, InitialPacking::File(_)) {
            s.resolve_packing().map_err(|e| scene_err(py, &e))?;
        }
    }
    Ok(PyScene {
        scene,
        overrides: Vec::new(),
    })
}

/// The worker threads of a run (`--threads N`): a pool of its own for this call (the
/// global one can be set only once per process), or rayon's global pool (every core).
fn pool(threads: Option<usize>) -> PyResult<Option<rayon::ThreadPool>> {
    match threads {
        None => Ok(None),
        Some(0) => Err(PyValueError::new_err(
            "threads: 0 worker threads; allowed >= 1 (default: all cores). Results do not depend on it",
        )),
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map(Some)
            .map_err(|e| RunError::new_err(format!("threads: {e}"))),
    }
}

/// Run `work` in `pool` (or where it is, without one).
fn in_pool<T: Send>(pool: &Option<rayon::ThreadPool>, work: impl FnOnce() -> T + Send) -> T {
    match pool {
        Some(p) => p.install(work),
        None => work(),
    }
}

/// `crumble run SCENE --out OUT [--set …] [--force] [--quiet] [--threads N]`.
#[pyfunction]
#[pyo3(signature = (scene, out, quiet=false, force=false, threads=None))]
fn run(
    py: Python<'_>,
    scene: &PyScene,
    out: PathBuf,
    quiet: bool,
    force: bool,
    threads: Option<usize>,
) -> PyResult<()> {
    writer("run", force);
    let pool = pool(threads)?;
    let opts = RunOptions {
        quiet,
        force,
        resume: false,
    };
    let (s, o) = (&scene.scene, &scene.overrides);
    interruptible(py, || {
        in_pool(&pool, || {
            crumble::run::run_with(s, o, &out, opts).map_err(Failure::of)
        })
    })
}

/// `crumble run --resume DIR [--threads N]`: the scene its `scene.ron` records.
#[pyfunction]
#[pyo3(signature = (dir, quiet=false, threads=None))]
fn resume(py: Python<'_>, dir: PathBuf, quiet: bool, threads: Option<usize>) -> PyResult<()> {
    writer("run", false);
    let pool = pool(threads)?;
    let recorded = dir.join("scene.ron");
    if !recorded.exists() {
        return Err(RunError::new_err(format!(
            "nothing to resume: {} does not exist",
            recorded.display()
        )));
    }
    let (scene, _) = crumble::run::prepare::prepare(
        Some(&recorded),
        &[],
        threads.unwrap_or_else(rayon::current_num_threads),
    )
    .map_err(|e| scene_err(py, &e))?;
    let opts = RunOptions {
        quiet,
        force: false,
        resume: true,
    };
    interruptible(py, || {
        in_pool(&pool, || {
            crumble::run::run_with(&scene, &[], &dir, opts).map_err(Failure::of)
        })
    })
}

/// `crumble sweep FILE --out OUT [--jobs N] [--shard K/M]`; returns what ran and what was
/// skipped as JSON.
#[pyfunction]
#[pyo3(signature = (sweep, out, jobs=None, shard=None, quiet=false))]
fn sweep(
    py: Python<'_>,
    sweep: PathBuf,
    out: PathBuf,
    jobs: Option<usize>,
    shard: Option<String>,
    quiet: bool,
) -> PyResult<String> {
    writer("sweep", false);
    use crumble::studies::reproduce::sweep::{run_sweep, Shard, SweepFile};
    if jobs == Some(0) {
        return Err(PyValueError::new_err(
            "jobs: 0 runs at once; allowed >= 1 (default: the number of cores)",
        ));
    }
    let jobs = jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let shard: Shard = match shard {
        Some(s) => s
            .parse()
            .map_err(|e| PyValueError::new_err(format!("shard: {e}")))?,
        None => Shard::ALL,
    };
    let text = std::fs::read_to_string(&sweep)
        .map_err(|e| PyOSError::new_err(format!("cannot read {}: {e}", sweep.display())))?;
    let file = SweepFile::from_ron(&text)
        .map_err(|e| SceneError::new_err(format!("{}: {e}", sweep.display())))?;
    let r = interruptible(py, || {
        run_sweep(&file, &text, &out, jobs, shard, quiet).map_err(|m| {
            if signals::interrupted().is_some() {
                Failure::Interrupted(format!(
                    "sweep interrupted: {m}; the stopped runs hold checkpoints, crumble.sweep with the same arguments continues them"
                ))
            } else {
                Failure::Other(m)
            }
        })
    })?;
    let rel = |v: &[PathBuf]| {
        v.iter()
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>()
    };
    Ok(serde_json::json!({
        "out": out.display().to_string(),
        "ran": rel(&r.ran),
        "skipped": rel(&r.skipped),
    })
    .to_string())
}

/// `crumble analyse DIR [--out OUT] [--partial]`; returns `analysis.json`'s text.
#[pyfunction]
#[pyo3(signature = (dir, out=None, partial=false))]
fn analyse(py: Python<'_>, dir: PathBuf, out: Option<PathBuf>, partial: bool) -> PyResult<String> {
    writer("analyse", false);
    use crumble::studies::reproduce::analyse::{analyse_into_partial, Provenance};
    if !dir.is_dir() {
        return Err(RunError::new_err(format!(
            "{}: not a sweep directory; give the directory crumble.sweep wrote",
            dir.display()
        )));
    }
    let target = out.clone().unwrap_or_else(|| dir.clone());
    // The command it is the equivalent of, as the command line records it.
    let mut command = format!("crumble analyse {}", dir.display());
    if let Some(o) = &out {
        command.push_str(&format!(" --out {}", o.display()));
    }
    if partial {
        command.push_str(" --partial");
    }
    let prov = Provenance {
        command,
        ..Default::default()
    };
    interruptible(py, || {
        analyse_into_partial(&dir, &target, &prov, None, partial).map_err(Failure::Other)
    })?;
    read_text(&target.join("analysis.json"))
}

/// `crumble structure RUNDIR [--generation G | --generations a..b]`; returns
/// `structure/structure.json`'s text.
#[pyfunction]
#[pyo3(signature = (dir, generations=None, contact_tol=None))]
fn structure(
    py: Python<'_>,
    dir: PathBuf,
    generations: Option<String>,
    contact_tol: Option<f64>,
) -> PyResult<String> {
    writer("structure", false);
    use crumble::offlattice::structure::report;
    let tol = contact_tol.unwrap_or(crumble::core::tolerances::CONTACT_TOL);
    let max = crumble::io::import::MAX_BOND_GAP;
    if !(tol.is_finite() && tol > 0.0 && tol <= max) {
        return Err(PyValueError::new_err(format!(
            "contact_tol: {tol:?}; allowed a finite number in (0, {max}] (mean radii)"
        )));
    }
    let sel = match &generations {
        Some(g) => report::Selection::parse(g).map_err(PyValueError::new_err)?,
        None => report::Selection::Last,
    };
    let stopped = || match signals::interrupted() {
        Some(_) => Err(format!(
            "interrupted; {} left as it was",
            dir.join("structure").display()
        )),
        None => Ok(()),
    };
    interruptible(py, || {
        report::measure(&dir, sel, tol, &stopped).map_err(|m| {
            if signals::interrupted().is_some() {
                Failure::Interrupted(m)
            } else {
                Failure::Other(m)
            }
        })
    })?;
    read_text(&dir.join("structure").join("structure.json"))
}

fn read_text(p: &Path) -> PyResult<String> {
    std::fs::read_to_string(p)
        .map_err(|e| PyOSError::new_err(format!("cannot read {}: {e}", p.display())))
}

/// A lattice snapshot (`lattice_NNNN.bin`) read by the library's reader (format checked):
/// `(width, rows, sites)`, `sites` one byte per site (1 occupied), row 0 (the floor) first.
#[pyfunction]
fn read_lattice<'py>(py: Python<'py>, path: PathBuf) -> PyResult<(u32, u32, Bound<'py, PyBytes>)> {
    let l = crumble::lattice::io::read_lattice(&path)
        .map_err(|e| PyOSError::new_err(format!("{}: {e}", path.display())))?;
    Ok((l.width, l.rows, PyBytes::new(py, &sites(&l))))
}

fn sites(l: &crumble::lattice::bits::Lattice) -> Vec<u8> {
    let mut v = Vec::with_capacity(l.width as usize * l.rows as usize);
    for y in 0..l.rows {
        for x in 0..l.width {
            v.push(l.get(x, y) as u8);
        }
    }
    v
}

/// In-memory stepping: the model's state, advanced a generation at a time, no files.
enum Sim {
    Off(Box<crumble::offlattice::cycles::Simulation>),
    Lat {
        scene: crumble::scene::LatticeScene,
        state: crumble::lattice::deposit::Container,
    },
}

/// A simulation held in memory: generation 0 built at construction, `step()` builds the
/// next with the same code (and seeded streams) as a run, so generation g here is
/// generation g of `crumble.run` of the same scene.
#[pyclass(name = "_Simulation", module = "crumble._crumble", unsendable)]
struct PySimulation {
    sim: Sim,
    generation: u32,
    /// The figures of `generations.csv` of the last generation built (without `seconds`).
    last: Vec<(String, Figure)>,
}

/// A figure as Python sees it: an int for a count or a generation number, a float for a
/// real number (the kind its column declares).
#[derive(Clone, Copy, Debug)]
enum Figure {
    Int(u64),
    Real(f64),
}

impl<'py> IntoPyObject<'py> for Figure {
    type Target = PyAny;
    type Output = Bound<'py, PyAny>;
    type Error = std::convert::Infallible;

    fn into_pyobject(self, py: Python<'py>) -> Result<Self::Output, Self::Error> {
        Ok(match self {
            Figure::Int(v) => v.into_pyobject(py)?.into_any(),
            Figure::Real(x) => x.into_pyobject(py)?.into_any(),
        })
    }
}

fn figures(cells: Vec<(String, Cell)>) -> Vec<(String, Figure)> {
    cells
        .into_iter()
        .map(|(name, c)| {
            let f = match c {
                Cell::Index(_) | Cell::Count(_) => Figure::Int(c.int()),
                Cell::Real(x) | Cell::Seconds(x) => Figure::Real(x),
            };
            (name, f)
        })
        .collect()
}

/// The figures of an off-lattice generation, as its observable table names them.
fn off_figures(st: &crumble::offlattice::cycles::GenerationStats) -> Vec<(String, Figure)> {
    figures(crumble::run::observables::offlattice::TABLE.figures(st))
}

/// The figures of lattice generation `g` built by `cut` (a run's seconds are not among them).
fn lat_figures(
    g: u32,
    st: &crumble::lattice::analysis::StateStats,
    cut: &crumble::lattice::deposit::CutStats,
) -> Vec<(String, Figure)> {
    let row = crumble::run::observables::lattice::Row::new(g, st, cut, f64::NAN);
    figures(crumble::run::observables::lattice::TABLE.figures(&row))
}

#[pymethods]
impl PySimulation {
    #[new]
    fn new(py: Python<'_>, scene: &PyScene) -> PyResult<PySimulation> {
        crumble::run::prepare::check_runnable(&scene.scene, rayon::current_num_threads())
            .map_err(|e| scene_err(py, &e))?;
        match &scene.scene {
            RScene::OffLattice(s) => {
                let mut progress = crumble::io::output::Progress::new("generation 0", 0, "", true);
                let (sim, st) = crumble::offlattice::cycles::Simulation::new(s, &mut progress)
                    .map_err(|e| scene_err(py, &e))?;
                Ok(PySimulation {
                    sim: Sim::Off(Box::new(sim)),
                    generation: 0,
                    last: off_figures(&st),
                })
            }
            RScene::Lattice(s) => {
                let state = crumble::lattice::initial_state(s);
                let st = crumble::lattice::analysis::state_stats(&state.lattice, &state.heights);
                Ok(PySimulation {
                    last: lat_figures(0, &st, &crumble::lattice::initial_cut(s.particles)),
                    sim: Sim::Lat {
                        scene: s.clone(),
                        state,
                    },
                    generation: 0,
                })
            }
        }
    }

    /// The generation the state is at (0 after construction).
    #[getter]
    fn generation(&self) -> u32 {
        self.generation
    }

    /// Build the next generation; returns its figures (the columns of `generations.csv`
    /// that do not depend on the clock).
    fn step(&mut self, py: Python<'_>) -> Vec<(String, Figure)> {
        let g = self.generation + 1;
        let sim = &mut self.sim;
        let figures = py.detach(|| match sim {
            Sim::Off(s) => off_figures(&s.generation(g).0),
            Sim::Lat { scene, state } => {
                let (next, cut) = crumble::lattice::next_generation(scene, g, &state.lattice);
                *state = next;
                let st = crumble::lattice::analysis::state_stats(&state.lattice, &state.heights);
                lat_figures(g, &st, &cut)
            }
        });
        self.generation = g;
        self.last = figures.clone();
        figures
    }

    /// The figures of the current generation.
    fn figures(&self) -> Vec<(String, Figure)> {
        self.last.clone()
    }

    /// Off-lattice: `(x, y, r, fragment, rest)` of the current packing as bytes of f64
    /// (x, y, r), i32 (fragment; -1 for a given disc) and the rest words; lattice: `(width,
    /// rows, sites)` as `read_lattice`.
    fn packing<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        match &self.sim {
            Sim::Off(s) => {
                let discs = s.deposit.discs();
                let mut xyr = Vec::with_capacity(discs.len() * 24);
                for d in discs {
                    for v in [d.x, d.y, d.r] {
                        xyr.extend_from_slice(&v.to_le_bytes());
                    }
                }
                let given = s.rest.iter().map(|k| *k == RestKind::Given);
                let frag: Vec<u8> = s
                    .body
                    .iter()
                    .zip(given)
                    .flat_map(|(&b, g)| (if g { -1 } else { b as i32 }).to_le_bytes())
                    .collect();
                let rest: Vec<&'static str> = s.rest.iter().map(|k| k.word()).collect();
                Ok((PyBytes::new(py, &xyr), PyBytes::new(py, &frag), rest)
                    .into_pyobject(py)?
                    .into_any())
            }
            Sim::Lat { state, .. } => {
                let l = &state.lattice;
                Ok((l.width, l.rows, PyBytes::new(py, &sites(l)))
                    .into_pyobject(py)?
                    .into_any())
            }
        }
    }
}

#[pymodule]
fn _crumble(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("SceneError", py.get_type::<SceneError>())?;
    m.add("RunError", py.get_type::<RunError>())?;
    m.add_class::<PyScene>()?;
    m.add_class::<PySimulation>()?;
    m.add_function(wrap_pyfunction!(scene_from_file, m)?)?;
    m.add_function(wrap_pyfunction!(scene_from_json, m)?)?;
    m.add_function(wrap_pyfunction!(default_scene, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(resume, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(analyse, m)?)?;
    m.add_function(wrap_pyfunction!(structure, m)?)?;
    m.add_function(wrap_pyfunction!(read_lattice, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
