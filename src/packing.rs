//! The initial packing of the off-lattice model: random sequential sedimentation of single
//! discs by the settling rule (Visscher & Bolsterli 1972), or discs given by the user (a
//! file of `x,y,r` rows, or a list in the scene), checked for overlaps.

use crate::deposit::{Deposit, Disc};
use crate::output::Progress;
use crate::rng::Rng;
use crate::scene::{check_listed_discs, InitialPacking, OffLatticeScene, SceneError};
use crate::settling::{Fragment, Rest, Settler, CONTACT_TOL};

/// How the settlings of a phase ended.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RestCounts {
    pub stable: u64,
    pub hanging: u64,
    pub jammed: u64,
    pub frozen: u64,
    pub pivots: u64,
    pub own_disc_pivots: u64,
    pub jammed_hooked: u64,
}

impl RestCounts {
    pub fn add(&mut self, rest: Rest, steps: crate::settling::Steps) {
        match rest {
            Rest::Stable => self.stable += 1,
            Rest::Hanging => self.hanging += 1,
            Rest::Jammed => self.jammed += 1,
            Rest::Frozen => self.frozen += 1,
        }
        self.pivots += steps.pivots as u64;
        self.own_disc_pivots += steps.own_disc_pivots as u64;
        self.jammed_hooked += steps.hooked as u64;
    }
}

/// Discs as (x, y, r), the form scenes and packing files give them in.
pub type DiscList = Vec<(f64, f64, f64)>;

/// The discs given by the scene (file or list), or None for sedimentation.
pub fn given_discs(scene: &OffLatticeScene) -> Result<Option<DiscList>, SceneError> {
    let discs = match &scene.initial {
        InitialPacking::Sedimentation => return Ok(None),
        InitialPacking::Discs(list) => list.clone(),
        InitialPacking::File(path) => read_packing_file(path)?,
    };
    check_listed_discs("initial", &discs, scene.width)?;
    let rmax = discs.iter().fold(0.0f64, |m, d| m.max(d.2));
    scene.check_sizes(rmax)?;
    check_no_overlaps(&discs, scene.width, rmax)?;
    if let Some(n) = scene.discs {
        if n != discs.len() {
            return Err(SceneError::field(
                "discs",
                n,
                format!("the number of discs in the packing ({})", discs.len()),
            ));
        }
    }
    Ok(Some(discs))
}

/// Read a packing file: one disc `x,y,r` per line; a header line, blank lines and lines
/// starting with `#` are skipped.
pub fn read_packing_file(path: &std::path::Path) -> Result<Vec<(f64, f64, f64)>, SceneError> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        SceneError::File(format!("cannot read packing file {}: {e}", path.display()))
    })?;
    let mut out = Vec::new();
    let mut header_allowed = true;
    for (n, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        if std::mem::take(&mut header_allowed) && line.starts_with(|c: char| c.is_alphabetic()) {
            continue; // the header line, `x,y,r`
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let parsed: Result<Vec<f64>, _> = fields.iter().map(|f| f.parse::<f64>()).collect();
        match parsed {
            Ok(v) if v.len() == 3 => out.push((v[0], v[1], v[2])),
            _ => {
                return Err(SceneError::File(format!(
                    "{}:{}: expected three numbers `x,y,r`, found `{line}`",
                    path.display(),
                    n + 1
                )))
            }
        }
    }
    Ok(out)
}

/// Build the initial packing into an empty container; returns it with the rest counts of
/// the sedimentation (all zero for given discs).
pub fn initial_packing(
    scene: &OffLatticeScene,
    given: Option<&[(f64, f64, f64)]>,
    rmax: f64,
    progress: &mut Progress,
) -> Result<(Deposit, RestCounts), SceneError> {
    let mut counts = RestCounts::default();
    match given {
        Some(discs) => {
            let mut dep = Deposit::with_capacity(scene.width, rmax, discs.len());
            for &(x, y, r) in discs {
                dep.insert(x, y, r);
            }
            progress.inc(discs.len() as u64);
            Ok((dep, counts))
        }
        None => {
            let n = scene
                .discs
                .expect("validated: discs given for sedimentation");
            let mut rng = Rng::new(scene.seed, 0);
            let mut dep = Deposit::with_capacity(scene.width, rmax, n);
            let mut settler =
                Settler::new(scene.max_pivot_steps).with_own_disc_pivot(scene.own_disc_pivot);
            let mut frag = Fragment {
                discs: vec![(0.0, 0.0, 1.0)],
            };
            for k in 0..n {
                frag.discs[0].2 = scene.radius.sample(&mut rng);
                let x = rng.uniform() * scene.width;
                let (rest, steps) = settler.settle(&frag, x, 0.0, &mut dep);
                counts.add(rest, steps);
                if k % 4096 == 4095 {
                    progress.inc(4096);
                }
            }
            progress.inc((n % 4096) as u64);
            Ok((dep, counts))
        }
    }
}

/// Given discs must not overlap (beyond the contact tolerance): name the pair that
/// overlaps most.
pub fn check_no_overlaps(
    discs: &[(f64, f64, f64)],
    width: f64,
    rmax: f64,
) -> Result<(), SceneError> {
    let (overlap, pair) = worst_overlap(discs.iter().copied(), width, rmax);
    match pair {
        Some((i, j)) if overlap > CONTACT_TOL => {
            let (x, y, r) = discs[i];
            Err(SceneError::field(
                &format!("initial[{i}]"),
                format!("({x}, {y}, {r})"),
                format!("no overlap with other discs; overlaps initial[{j}] by {overlap:e}"),
            ))
        }
        _ => Ok(()),
    }
}

/// The largest overlap between any two discs of a packing (0 if none), for checks.
pub fn max_overlap(discs: &[Disc], width: f64, rmax: f64) -> f64 {
    worst_overlap(discs.iter().map(|d| (d.x, d.y, d.r)), width, rmax).0
}

/// The largest overlap (at least 0) between two of the discs, and the pair (later, earlier
/// index) where it is, periodic images included: each disc against those before it, over
/// the deposit grid.
fn worst_overlap(
    discs: impl ExactSizeIterator<Item = (f64, f64, f64)>,
    width: f64,
    rmax: f64,
) -> (f64, Option<(usize, usize)>) {
    let mut dep = Deposit::with_capacity(width, rmax, discs.len());
    let (mut worst, mut pair) = (0.0f64, None);
    for (i, (x, y, r)) in discs.enumerate() {
        dep.for_each_near(x, y, r + rmax, |j, xj, d| {
            let overlap = r + d.r - ((xj - x).powi(2) + (d.y - y).powi(2)).sqrt();
            if overlap > worst {
                (worst, pair) = (overlap, Some((i, j as usize)));
            }
        });
        dep.insert(x, y, r);
    }
    (worst, pair)
}
