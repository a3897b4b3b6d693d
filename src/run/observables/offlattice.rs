//! The off-lattice model's observable table: the columns of its `generations.csv` (their
//! definitions: `docs/run-directory.md`) over [`GenerationStats`], which
//! [`Simulation`](crate::offlattice::cycles::Simulation) fills for each generation.
//!
//! A checkpoint keeps every row (the summary's `initial` and totals read them all): the
//! stored columns in this order, with the rest counters ([`RestCounts::to_vec`]) as one
//! sequence after `mean_fragment_mass`, where the columns derived from them start.

use super::{Entry, Table};
use crate::offlattice::cycles::packing::RestCounts;
use crate::offlattice::cycles::GenerationStats;

type E = Entry<GenerationStats>;

pub const TABLE: Table<GenerationStats> = Table {
    entries: &[
        E::index("generation", |r| r.generation)
            .stored(|r, v| r.generation = v.int() as u32)
            .figure(),
        E::count("discs", |r| r.discs as u64)
            .stored(|r, v| r.discs = v.int() as usize)
            .figure(),
        E::real("height_mean_surface", |r| r.height_mean_surface)
            .stored(|r, v| r.height_mean_surface = v.real())
            .initial()
            .last()
            .figure(),
        E::real("height_2com", |r| r.height_2com)
            .stored(|r, v| r.height_2com = v.real())
            .last()
            .figure(),
        E::real("solid_fraction_bulk", |r| r.solid_fraction_bulk)
            .stored(|r, v| r.solid_fraction_bulk = v.real())
            .initial()
            .last()
            .figure(),
        E::count("portions", |r| r.portions as u64)
            .stored(|r, v| r.portions = v.int() as usize)
            .figure(),
        E::count("fragments", |r| r.fragments as u64)
            .stored(|r, v| r.fragments = v.int() as usize)
            .last()
            .figure(),
        E::real("mean_fragment_mass", |r| r.mean_fragment_mass)
            .stored(|r, v| r.mean_fragment_mass = v.real())
            .last()
            .figure(),
        E::Counters {
            get: |r| r.rests.to_vec(),
            set: |r, v| {
                r.rests = RestCounts::from_slice(v)
                    .ok_or("the checkpoint's rest counters do not match this crumble")?;
                Ok(())
            },
        },
        E::count("frozen_unresolved", |r| r.rests.frozen + r.rests.jammed).total(),
        E::count("frozen_cap", |r| r.rests.frozen).total(),
        E::count("jammed", |r| r.rests.jammed).total(),
        E::count("jammed_hooked", |r| r.rests.jammed_hooked).total(),
        E::count("hanging", |r| r.rests.hanging).total(),
        E::count("pivots", |r| r.rests.pivots),
        E::count("own_disc_pivots", |r| r.rests.own_disc_pivots),
        E::seconds("seconds", |r| r.seconds).stored(|r, v| r.seconds = v.real()),
        E::count("step_cap", |r| r.rests.step_cap).total(),
        E::count("violations", |r| r.rests.violations).total(),
        E::count("wakeups", |r| r.rests.wakeups).total(),
    ],
};

/// The columns of `generations.csv`.
pub const COLUMNS: &[&str] = &TABLE.names::<{ TABLE.len() }>();

#[cfg(test)]
mod tests {
    use super::*;
    use crate::run::codec::{Reader, Writer};

    fn row() -> GenerationStats {
        GenerationStats {
            generation: 3,
            discs: 500,
            height_mean_surface: 12.5,
            height_2com: 1.0 / 3.0,
            solid_fraction_bulk: 0.7,
            portions: 9,
            fragments: 40,
            mean_fragment_mass: f64::NAN,
            rests: RestCounts::from_slice(&[1, 2, 3, 4, 5, 6, 7, 8, 9, 10]).unwrap(),
            seconds: 0.25,
        }
    }

    #[test]
    fn checkpoint_rows_keep_the_layout_of_format_2() {
        // Laid out by hand: generation u32; discs u64; the three heights and fractions as
        // f64 bits; portions, fragments u64; the mean mass; the rest counters as a length
        // and its items; seconds.
        let r = row();
        let mut want = 1u64.to_le_bytes().to_vec();
        want.extend(3u32.to_le_bytes());
        want.extend(500u64.to_le_bytes());
        for x in [12.5, 1.0 / 3.0, 0.7] {
            want.extend(f64::to_bits(x).to_le_bytes());
        }
        want.extend(9u64.to_le_bytes());
        want.extend(40u64.to_le_bytes());
        want.extend(f64::NAN.to_bits().to_le_bytes());
        want.extend(10u64.to_le_bytes());
        for c in 1..=10u64 {
            want.extend(c.to_le_bytes());
        }
        want.extend(0.25f64.to_bits().to_le_bytes());
        let mut w = Writer(Vec::new());
        TABLE.write_rows(std::slice::from_ref(&r), &mut w);
        assert_eq!(w.0, want);
        let back = TABLE.read_rows(&mut Reader::new(&w.0, 0)).unwrap();
        assert_eq!(TABLE.cells(&back[0]), TABLE.cells(&r));
    }

    #[test]
    fn rows_of_a_checkpoint_before_wakeups_read_with_none() {
        let mut r = row();
        r.rests.wakeups = 0;
        let mut w = Writer(Vec::new());
        w.u64(1);
        w.u32(r.generation);
        w.u64(r.discs as u64);
        for x in [r.height_mean_surface, r.height_2com, r.solid_fraction_bulk] {
            w.f64(x);
        }
        w.u64(r.portions as u64);
        w.u64(r.fragments as u64);
        w.f64(r.mean_fragment_mass);
        w.u64s(&r.rests.to_vec()[..9]);
        w.f64(r.seconds);
        let back = TABLE.read_rows(&mut Reader::new(&w.0, 0)).unwrap();
        assert_eq!(TABLE.cells(&back[0]), TABLE.cells(&r));
    }

    #[test]
    fn cells_and_summary_fields_are_the_columns_of_generations_csv() {
        let r = row();
        let cells = TABLE.cells(&r);
        assert_eq!(cells.len(), COLUMNS.len());
        assert_eq!(cells[0], "3");
        assert_eq!(cells[7], "NaN");
        // frozen_unresolved: frozen + jammed (4 + 3); seconds to the millisecond.
        assert_eq!(cells[8], "7");
        assert_eq!(cells[15], "0.250");
        assert_eq!(COLUMNS[15], "seconds");
        let totals = TABLE.totals(&[r.clone(), r.clone()]);
        assert_eq!(totals["frozen_unresolved_total"], 14);
        assert_eq!(totals["wakeups_total"], 20);
        assert!(!totals.contains_key("pivots_total"));
        let names: Vec<String> = TABLE.figures(&r).into_iter().map(|f| f.0).collect();
        assert_eq!(names, COLUMNS[..8]);
    }
}
