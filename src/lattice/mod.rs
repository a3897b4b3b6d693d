//! The lattice model of the paper (section "The lattice model").
//!
//! Particles occupy sites of a square lattice of width `W` with periodic sides; bonds are
//! 4-connected adjacencies. The initial state is `particles` single particles, each
//! dropped into a uniformly random column and stopping on top of it ([`deposit::initial`],
//! stream 0 of the seed). Each generation g (stream g) cuts the lattice into
//! `mesh × mesh` cells anchored at the scene's `mesh_offset` (`Fixed(x, y)`; or `Random`, the default: drawn
//! for each generation from a stream of its own,
//! [`crate::core::rng::Rng::mesh_offset`]; [`fragments::CellMesh`]), traverses the cells
//! from the bottom row up, each row left to right (from the cell at the x offset; the
//! last one straddles the periodic side), finds each cell's 4-connected fragments (connectivity
//! inside the cell only; [`fragments`]) in the order of their lowest, then leftmost site,
//! and deposits each, unrotated, into an empty container of width `W`: its leftmost column
//! goes to a uniformly random column `below(W)` (columns to its right wrap around), and it
//! sinks straight down until one of its sites is directly above an occupied site or on the
//! floor ([`deposit::Container::deposit`]). Horizontal contacts do not stop it.
//!
//! # Run directory
//! - `scene.ron`, `summary.json`, `fragment_masses.csv` (`generation, mass, count`: the
//!   fragments that built generation g; generation 0 lists the `particles` single
//!   particles of the initial deposition).
//! - `generations.csv`, one row per generation, generation 0 the initial state; columns
//!   (declared in `run/observables/lattice.rs`):
//!   - `generation`;
//!   - `particles`: occupied sites;
//!   - `height_mean_surface`: mean over the W columns of the column height, the top
//!     occupied row + 1 (0 for an empty column);
//!   - `height_2com`: twice the mean of (row + 0.5) over the particles (row 0 is the
//!     floor), the height of a uniform slab with the same centre of mass;
//!   - `height_max`: highest column height (rows of the lattice);
//!   - `density_bulk`: occupied fraction of the sites of the **bulk slab**, the rows
//!     `floor(h/4) <= y < floor(3h/4)` over the full width, where h = `height_mean_surface`;
//!   - `portions`: non-empty cells of the cut that built this generation (0 for
//!     generation 0);
//!   - `fragments`: fragments deposited to build this generation (generation 0: the
//!     `particles` single particles); `mean_fragment_mass` = particles / fragments;
//!   - `seconds`: wall time of the generation (cut and deposition, not the output).
//! - Snapshots (generations of `output`, 0 and the last always):
//!   - `lattice_NNNN.bin`: the lattice, format in [`io`], read back by [`io::read_lattice`];
//!   - `lattice_NNNN.png` (if `output.pictures`): each fragment of the cut that built the
//!     generation in its own colour where it landed (generation 0: the fragments of its
//!     first cut), the mesh in grey ([`io::picture_deposited`]); one pixel per site, or per
//!     `s × s` block of sites (the block's mean colour, empty sites white) so that no side
//!     exceeds 4096 px;
//!   - `boxcount_NNNN.csv`: `epsilon,boxes` for ε = 1, 2, 4, … ≤ W, the number of ε × ε
//!     boxes holding at least one particle over the bulk slab (same rows as
//!     `density_bulk`), boxes aligned at (x = 0, y = floor(h/4)); boxes cut by the top
//!     of the slab count their part inside ([`analysis::box_count`]).
//! - Timing-dependent values are only the `seconds` column of `generations.csv` and the
//!   `timing` object of `summary.json`; every other file, and every other value, is the
//!   same for the same scene and seed whatever the number of threads.
//!
//! # Speed and memory
//! Fragment finding works on runs of set bits (union–find of runs, cell rows in parallel
//! with rayon, pipelined with the deposition of the previous batch); deposition is
//! sequential and per fragment a column-profile update. Memory: two lattices of 1 bit per
//! site (old and new) plus the runs of the cell rows in flight.

pub mod analysis;
pub mod bits;
pub mod deposit;
pub mod fragments;
pub mod io;
pub mod memory;

use crate::core::rng::Rng;
use crate::scene::LatticeScene;
use bits::Lattice;
use deposit::{generation, generation_placed, initial, Container, CutStats};
use fragments::CellMesh;

/// The figures of the "cut" that builds generation 0: no cell, the `particles` single
/// particles of the initial deposition.
pub fn initial_cut(particles: u64) -> CutStats {
    CutStats {
        portions: 0,
        fragments: particles,
        mass_counts: vec![0, particles],
    }
}

/// The initial state of a scene (stream 0 of its seed).
pub fn initial_state(s: &LatticeScene) -> Container {
    let mut rng = Rng::new(s.seed, 0);
    initial(s.particles, s.width, &mut |w| rng.below(w as u64) as u32)
}

/// The mesh of the cut that builds generation `g` (>= 1).
pub fn cut_mesh(s: &LatticeScene, g: u32) -> CellMesh {
    let (x0, y0) = s.mesh_offset.at(s.seed, g, s.mesh);
    CellMesh {
        size: s.mesh,
        x0,
        y0,
    }
}

/// Generation `g` (>= 1) built from `old` (stream g of the seed).
pub fn next_generation(s: &LatticeScene, g: u32, old: &Lattice) -> (Container, CutStats) {
    let mut rng = Rng::new(s.seed, g as u64);
    generation(old, cut_mesh(s, g), &mut |w| rng.below(w as u64) as u32)
}

/// [`next_generation`], keeping where each fragment went (for the coloured picture of
/// the generation, [`io::picture_deposited`]); the same state.
pub fn next_generation_placed(s: &LatticeScene, g: u32, old: &Lattice) -> (Container, CutStats) {
    let mut rng = Rng::new(s.seed, g as u64);
    generation_placed(old, cut_mesh(s, g), &mut |w| rng.below(w as u64) as u32)
}
