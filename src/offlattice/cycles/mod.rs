//! The fragmentation–reagglomeration cycles of the off-lattice model, and `crumble run`'s
//! run directory for it.
//!
//! Generation 0 is the initial packing. Generation g ≥ 1 cuts the packing of generation
//! g − 1 into fragments ([`crate::offlattice::model::fragments`]) and settles them one by one, in order, into
//! an initially empty container ([`crate::offlattice::settle`]), each turned by a random angle and
//! released at a random x drawn from stream g of the scene's seed. The mesh of the cut is
//! anchored at the scene's `mesh_offset` for generation g ([`Simulation::mesh`]).

pub mod in_order;
pub mod packing;
pub mod parallel;

pub use parallel::{
    settle_speculatively, InOrder, Speculation, LANES_TAKE_EVERY_FRAGMENT, SPECULATIVE_LANES,
};

use crate::core::rng::Rng;
use crate::io::output::{Picture, Progress};
use crate::offlattice::model::analysis;
use crate::offlattice::model::deposit::Deposit;
use crate::offlattice::model::fragments;
use crate::offlattice::picture::draw_packing;
use crate::offlattice::settle::registry::method_for;
use crate::offlattice::settle::{Contact, Fragment, Release, Rest, SettlingMethod};
use crate::scene::{OffLatticeScene, SceneError};
use packing::{RestCounts, RestKind};
use std::collections::BTreeMap;
use std::time::Instant;

/// One generation's figures: a row of `generations.csv`, whose columns are declared over
/// it in `run/observables/offlattice.rs`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GenerationStats {
    pub generation: u32,
    pub discs: usize,
    pub height_mean_surface: f64,
    pub height_2com: f64,
    pub solid_fraction_bulk: f64,
    pub portions: usize,
    pub fragments: usize,
    pub mean_fragment_mass: f64,
    pub rests: RestCounts,
    pub seconds: f64,
}

/// What a test may look at after each fragment settles.
pub struct Settled<'a> {
    pub fragment: &'a Fragment,
    /// World positions before wrapping (x unwrapped).
    pub world: &'a [(f64, f64, f64)],
    pub contacts: &'a [Contact],
    pub rest: Rest,
    /// The deposit, this fragment's discs being its last `fragment.len()` ones.
    pub deposit: &'a Deposit,
}

/// An off-lattice simulation: the current packing and what is needed to cycle it.
pub struct Simulation {
    pub scene: OffLatticeScene,
    pub deposit: Deposit,
    /// For each disc of the deposit, the index of the fragment it settled in (for pictures).
    pub body: Vec<u32>,
    pub rmax: f64,
    /// Two discs are bonded in the cut when their gap is below this (see [`fragments::cut`]).
    pub bond_gap: f64,
    settler: Box<dyn SettlingMethod>,
    /// The load report of an imported (`File` or `Import`) packing.
    pub load_report: Option<crate::offlattice::model::import_report::LoadReport>,
    /// What the import applied, one line each (for the run directory's `scene.ron`).
    pub import_notes: Vec<String>,
    /// The packing is an imported one not cut yet: the next cut bonds every pair with a
    /// gap below `bond_gap`. Later cuts bond pairs of one body (fragment of the last
    /// cycle) with a gap below `bond_gap`, and other pairs below the settling method's
    /// contact tolerance only (see [`Simulation::bonds`]).
    pub imported_uncut: bool,
    /// For each disc of the deposit, how its fragment came to rest (beside [`Self::body`]).
    pub rest: Vec<RestKind>,
    /// The settling methods of the lanes of the speculative parallel settling (one per
    /// thread of the run, built when first needed).
    lanes: Vec<Box<dyn SettlingMethod>>,
    /// Settle the cycles in batches or speculatively in parallel when the scene asks for
    /// it (`Dynamics(batch: K)`, or `Dynamics(parallel: true)` on more than one thread):
    /// true; false forces the plain sequential loop, the reference of the tests. With
    /// lanes that gives the same output; with batches it does not (a batch's bits depend
    /// on which fragments share its world). Generation 0 follows the scene alone.
    pub speculate: bool,
    /// What the speculative settling did, summed over the generations this process ran
    /// (it depends on the number of lanes; the output does not).
    pub speculation: Speculation,
    /// The generation the deposit holds (the next cut is that of generation + 1).
    pub generation: u32,
}

impl Simulation {
    /// Build the initial packing (generation 0).
    pub fn new(
        scene: &OffLatticeScene,
        progress: &mut Progress,
    ) -> Result<(Simulation, GenerationStats), SceneError> {
        let t0 = Instant::now();
        let mut scene = scene.clone();
        let imported = scene.resolve_packing()?;
        let scene = &scene;
        let given = match &imported {
            Some(l) => Some(l.discs.clone()),
            None => scene.given_discs()?,
        };
        let rmax = scene.radius_range(given.as_deref().unwrap_or(&[])).1;
        let (deposit, rests, kinds, speculation) =
            packing::initial_packing(scene, given.as_deref(), rmax, progress)?;
        let n = deposit.len();
        let settled = given.is_none();
        let settler = method_for(scene);
        let sim = Simulation {
            scene: scene.clone(),
            body: (0..n as u32).collect(),
            deposit,
            rmax,
            bond_gap: imported
                .as_ref()
                .map_or(settler.bond_gap(), |l| l.bond_gap.max(settler.bond_gap())),
            settler,
            load_report: imported
                .as_ref()
                .map(crate::offlattice::model::import_report::LoadReport::of),
            import_notes: imported.map(|l| l.notes).unwrap_or_default(),
            imported_uncut: false,
            rest: kinds,
            lanes: Vec::new(),
            speculate: true,
            speculation,
            generation: 0,
        };
        let mut sim = sim;
        sim.imported_uncut = sim.load_report.is_some();
        let stats = sim.stats(
            0,
            0,
            if settled { n } else { 0 },
            rests,
            t0.elapsed().as_secs_f64(),
        );
        Ok((sim, stats))
    }

    /// The simulation in the state a checkpoint recorded (the resume entry point): the
    /// discs in deposit order (inserted in that order, the deposit's columns are the same)
    /// and the fragment id of each.
    pub fn from_state(
        scene: &OffLatticeScene,
        discs: &[(f64, f64, f64)],
        body: Vec<u32>,
        rest: Vec<RestKind>,
        rmax: f64,
        bond_gap: f64,
    ) -> Simulation {
        let mut deposit = Deposit::with_capacity(scene.width, rmax, discs.len());
        for &(x, y, r) in discs {
            deposit.insert(x, y, r);
        }
        Simulation {
            scene: scene.clone(),
            deposit,
            body,
            rmax,
            bond_gap,
            settler: method_for(scene),
            load_report: None,
            import_notes: Vec::new(),
            imported_uncut: false,
            rest,
            lanes: Vec::new(),
            speculate: true,
            speculation: Speculation::default(),
            generation: 0,
        }
    }

    /// Does this generation settle in batches or speculatively in parallel (the scene asks
    /// for it, and [`Self::speculate`])?
    fn in_order(&self) -> Option<InOrder> {
        parallel::in_order_for(&*self.settler).filter(|_| self.speculate)
    }

    fn stats(
        &self,
        g: u32,
        portions: usize,
        fragments: usize,
        rests: RestCounts,
        seconds: f64,
    ) -> GenerationStats {
        let discs = self.deposit.discs();
        let w = self.scene.width;
        let h = analysis::height_mean_surface(discs, w);
        GenerationStats {
            generation: g,
            discs: discs.len(),
            height_mean_surface: h,
            height_2com: analysis::height_2com(discs),
            solid_fraction_bulk: analysis::solid_fraction_bulk(discs, w, h),
            portions,
            fragments,
            // A given packing before its first cut has no fragments: no mean, NaN
            // (written "NaN"), never a 0 that reads as a mass.
            mean_fragment_mass: if fragments > 0 {
                discs.len() as f64 / fragments as f64
            } else {
                f64::NAN
            },
            rests,
            seconds,
        }
    }

    /// One fragmentation–reagglomeration cycle (generation `g` ≥ 1). Returns its figures and
    /// the histogram of fragment masses.
    pub fn generation(&mut self, g: u32) -> (GenerationStats, BTreeMap<u64, u64>) {
        self.generation_observed(g, &mut |_| {})
    }

    /// [`Self::generation`], calling `observe` after each fragment settles.
    pub fn generation_observed(
        &mut self,
        g: u32,
        observe: &mut dyn FnMut(&Settled),
    ) -> (GenerationStats, BTreeMap<u64, u64>) {
        let t0 = Instant::now();
        let cut = self.cut(g);
        self.imported_uncut = false;
        let masses = analysis::mass_histogram(cut.fragments.iter().map(|f| f.len() as u64));
        let (portions, fragments) = (cut.portions, cut.fragments.len());
        let mut rng = Rng::new(self.scene.seed, g as u64);
        // The cut holds every disc of the packing (as its fragments): the packing's own
        // storage, emptied, receives the next generation, so that a cycle holds one
        // deposit and the fragments, never two deposits (a deposit's columns are most of
        // a run's memory).
        let n = self.deposit.len();
        let mut next =
            std::mem::replace(&mut self.deposit, Deposit::new(self.scene.width, self.rmax));
        next.clear();
        let mut body = Vec::with_capacity(n);
        let mut kinds = Vec::with_capacity(n);
        let mut rests = RestCounts::default();
        let order = self.in_order().filter(|o| {
            !matches!(o, InOrder::Lanes(_))
                || parallel::lanes_pay(&*self.settler, cut.fragments.iter().map(|f| f.len()))
        });
        // Each fragment takes its discs out of the cut as it is made, so that the cut's
        // copy of the packing shrinks as the fragments are made.
        let mut world = cut.fragments;
        drop(cut.fragment_of);
        if let Some(InOrder::Lanes(threads)) = order {
            while self.lanes.len() < threads {
                self.lanes.push(method_for(&self.scene));
            }
        }
        // Each fragment's release angle, then its x: a cycle's draws.
        let width = self.scene.width;
        let mut make = |k: usize, frag: &mut Fragment| {
            frag.take_world(std::mem::take(&mut world[k]));
            let angle = rng.uniform() * std::f64::consts::TAU;
            let x = rng.uniform() * width;
            Release { x, angle }
        };
        let mut commit = |k: usize,
                          frag: &Fragment,
                          out: &crate::offlattice::settle::Outcome,
                          world: &[(f64, f64, f64)],
                          contacts: &[Contact],
                          deposit: &Deposit| {
            rests.add(out.rest, out.steps);
            body.extend(std::iter::repeat_n(k as u32, frag.len()));
            kinds.extend(std::iter::repeat_n(
                RestKind::of(out.rest, out.steps),
                frag.len(),
            ));
            observe(&Settled {
                fragment: frag,
                world,
                contacts,
                rest: out.rest,
                deposit,
            });
        };
        let spec = in_order::settle_in_order(
            &mut *self.settler,
            &mut self.lanes,
            order,
            in_order::LaneBlock::Whole,
            fragments,
            &mut make,
            &mut next,
            &mut commit,
        );
        self.speculation.add(&spec);
        self.deposit = next;
        self.body = body;
        self.rest = kinds;
        self.generation = g;
        let stats = self.stats(g, portions, fragments, rests, t0.elapsed().as_secs_f64());
        (stats, masses)
    }

    /// The mesh of the cut that builds generation `g` (>= 1).
    pub fn mesh(&self, g: u32) -> fragments::Mesh {
        let l = self.scene.mesh;
        let (x0, y0) = self.scene.mesh_offset.at(self.scene.seed, g, l);
        fragments::Mesh { l, x0, y0 }
    }

    /// The cut of the packing by the mesh of generation `g`: every pair closer than the
    /// bond gap of its kind of packing is bonded ([`Self::bonds`]).
    pub fn cut(&self, g: u32) -> fragments::Cut {
        let mesh = self.mesh(g);
        if self.imported_uncut || self.bond_gap <= self.settler.tolerance() {
            fragments::cut_by(&self.deposit, mesh, self.bond_gap)
        } else {
            fragments::cut_with_bonds_by(&self.deposit, mesh, self.bonds(mesh.wraps()))
        }
    }

    /// The bonds of the next cut (the rule of each kind of packing, `docs/settling-rule.md`
    /// "Which pairs the cut bonds"): pairs with a gap below `bond_gap`; once an imported
    /// packing was cut, of those only pairs inside one body (a fragment of the last cycle)
    /// or with a gap below the settling method's own contact tolerance
    /// ([`SettlingMethod::tolerance`]). A fragment is carried rigidly, so the gaps inside
    /// it are those the file gave: the imported contacts stay bonded while the mesh leaves
    /// them in one portion (overlapping pairs too: their gap is negative). Between bodies,
    /// every contact is one the settling made, and a pair is in contact exactly when the
    /// method says so: to `CONTACT_TOL` for the kinematic methods, to `contact_tol` for the
    /// dynamics, whose resting gaps are rapier's (of order 1e-9 to 1e-3 radii).
    /// `periodic`: also the pairs touching through the periodic boundary (for a mesh
    /// whose portion straddles it).
    pub fn bonds(&self, periodic: bool) -> Vec<(u32, u32)> {
        let mut pairs = if periodic {
            self.deposit.touching_pairs_periodic(self.bond_gap)
        } else {
            self.deposit.touching_pairs(self.bond_gap)
        };
        if !self.imported_uncut {
            let settled = self.settler.tolerance();
            let discs = self.deposit.discs();
            let w = self.scene.width;
            pairs.retain(|&(j, k)| {
                let (a, b) = (discs[j as usize], discs[k as usize]);
                // The nearest image: a pair through the periodic boundary is W apart in x.
                let mut dx = a.x - b.x;
                if dx.abs() > 0.5 * w {
                    dx -= w.copysign(dx);
                }
                self.body[j as usize] == self.body[k as usize]
                    || dx.hypot(a.y - b.y) - (a.r + b.r) < settled
            });
        }
        pairs
    }

    /// Picture of the packing, discs to scale, each fragment of the last cycle in its own
    /// colour, the fragmentation mesh in light grey.
    pub fn picture(&self) -> Picture {
        draw_packing(
            self.deposit.discs(),
            &self.body,
            self.scene.width,
            self.mesh(self.generation.saturating_add(1)),
        )
    }

    /// Picture of the packing coloured by the fragments of its next cut, where they are
    /// before they settle (generation 0 as the paper's Fig. 1 a) draws it: the initial
    /// packing cut by the mesh), mesh in light grey.
    pub fn picture_cut(&self) -> Picture {
        let g = self.generation.saturating_add(1);
        draw_packing(
            self.deposit.discs(),
            &self.cut(g).fragment_of,
            self.scene.width,
            self.mesh(g),
        )
    }
}

/// The bond gap of the cut of a packing settled by the scene's method
/// ([`SettlingMethod::bond_gap`]).
pub fn bond_gap_for(scene: &OffLatticeScene) -> f64 {
    method_for(scene).bond_gap()
}
