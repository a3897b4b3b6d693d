//! The lattice model's observable table: the columns of its `generations.csv` (their
//! definitions: [`crate::lattice`]) over [`Row`], one generation's state and the cut that
//! built it.
//!
//! A checkpoint keeps no rows: every column is computed again from the lattice it keeps
//! (and the figures of its last cut), so every column is `Derived`. What the summary needs
//! of past generations, the bulk densities and the summed seconds, the lattice's run keeps
//! beside its state ([`crate::run::state::ModelState::Lattice`]).

use super::{Entry, Table};
use crate::lattice::analysis::StateStats;
use crate::lattice::deposit::CutStats;

/// One generation of a lattice run, as `generations.csv` shows it.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub generation: u32,
    /// The state after the generation.
    pub state: StateStats,
    /// Non-empty cells of the cut that built it.
    pub portions: u64,
    /// Fragments deposited to build it.
    pub fragments: u64,
    /// Sites of those fragments.
    pub deposited: u64,
    /// Wall time of the cut and the deposition.
    pub seconds: f64,
}

impl Row {
    /// Generation `generation`: its state, the cut that built it, its seconds.
    pub fn new(generation: u32, state: &StateStats, cut: &CutStats, seconds: f64) -> Row {
        Row {
            generation,
            state: state.clone(),
            portions: cut.portions,
            fragments: cut.fragments,
            deposited: cut.particles(),
            seconds,
        }
    }

    /// Sites per fragment; NaN (a mean over nothing) when there are none.
    pub fn mean_fragment_mass(&self) -> f64 {
        if self.fragments > 0 {
            self.deposited as f64 / self.fragments as f64
        } else {
            f64::NAN
        }
    }
}

type E = Entry<Row>;

pub const TABLE: Table<Row> = Table {
    entries: &[
        E::index("generation", |r| r.generation).figure(),
        E::count("particles", |r| r.state.particles).figure(),
        E::real("height_mean_surface", |r| r.state.height_mean_surface)
            .last()
            .figure(),
        E::real("height_2com", |r| r.state.height_2com)
            .last()
            .figure(),
        E::count("height_max", |r| r.state.height_max as u64)
            .last()
            .figure(),
        E::real("density_bulk", |r| r.state.density_bulk)
            .last()
            .figure(),
        E::count("portions", |r| r.portions).last().figure(),
        E::count("fragments", |r| r.fragments).last().figure(),
        E::real("mean_fragment_mass", Row::mean_fragment_mass),
        E::real("seconds", |r| r.seconds),
    ],
};

/// The columns of `generations.csv`.
pub const COLUMNS: &[&str] = &TABLE.names::<{ TABLE.len() }>();

#[cfg(test)]
mod tests {
    use super::*;
    use crate::run::observables::Keep;

    #[test]
    fn every_lattice_column_is_computed_from_the_kept_state() {
        assert!(TABLE.columns().all(|c| matches!(c.keep, Keep::Derived)));
        assert_eq!(TABLE.row_bytes(), 0);
    }

    #[test]
    fn a_row_is_written_as_generations_csv_shows_it() {
        let state = StateStats {
            particles: 12,
            height_mean_surface: 2.5,
            height_2com: 3.0,
            height_max: 4,
            slab: (0, 1),
            density_bulk: f64::NAN,
        };
        let cut = CutStats {
            portions: 2,
            fragments: 5,
            mass_counts: vec![0, 2, 5],
        };
        let row = Row::new(7, &state, &cut, 0.5);
        assert_eq!(
            TABLE.cells(&row),
            ["7", "12", "2.5", "3", "4", "NaN", "2", "5", "2.4", "0.5"]
        );
        let names: Vec<String> = TABLE.figures(&row).into_iter().map(|f| f.0).collect();
        assert_eq!(names, COLUMNS[..8]);
    }
}
