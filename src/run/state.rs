//! The state of a model after a generation, as a checkpoint ([`crate::run::checkpoint`])
//! holds it: what the run needs to continue and to write what an uninterrupted run writes.
//! Each is written as a tag byte (0 off-lattice, 1 lattice) and its fields in the order
//! they are declared; the off-lattice rows through their table
//! ([`crate::run::observables::offlattice::TABLE`]).

use crate::lattice::bits::Lattice;
use crate::offlattice::cycles::packing::RestKind;
use crate::offlattice::cycles::GenerationStats;
use crate::run::codec::{Reader, Writer};
use crate::run::observables::offlattice::TABLE;

/// The state of the model after a generation.
#[derive(Clone, Debug, PartialEq)]
pub enum ModelState {
    OffLattice {
        rmax: f64,
        bond_gap: f64,
        /// The discs `x, y, r` in deposit order.
        discs: Vec<(f64, f64, f64)>,
        /// The fragment id of each disc.
        body: Vec<u32>,
        /// How each disc's fragment came to rest (the snapshots' `rest` column).
        rest: Vec<RestKind>,
        /// Per generation: the row of `generations.csv` (as numbers).
        stats: Vec<GenerationStats>,
    },
    Lattice {
        lattice: Lattice,
        /// The column heights.
        heights: Vec<u32>,
        /// The figures of the last cut.
        portions: u64,
        fragments: u64,
        mass_counts: Vec<u64>,
        /// The bulk density of every generation so far (the summary's mean over the
        /// second half).
        densities: Vec<f64>,
        /// The seconds of the generations after the first, summed (the summary's timing).
        gen_seconds: f64,
    },
}

impl ModelState {
    pub fn write(&self, w: &mut Writer) {
        match self {
            ModelState::OffLattice {
                rmax,
                bond_gap,
                discs,
                body,
                rest,
                stats,
            } => {
                w.u8(0);
                w.f64(*rmax);
                w.f64(*bond_gap);
                w.u64(discs.len() as u64);
                for &(x, y, r) in discs {
                    w.f64(x);
                    w.f64(y);
                    w.f64(r);
                }
                w.u32s(body);
                w.u64(rest.len() as u64);
                for k in rest {
                    w.u8(k.index());
                }
                TABLE.write_rows(stats, w);
            }
            ModelState::Lattice {
                lattice,
                heights,
                portions,
                fragments,
                mass_counts,
                densities,
                gen_seconds,
            } => {
                w.u8(1);
                w.u32(lattice.width);
                w.u32(lattice.rows);
                w.u64s(&lattice.bits[..lattice.rows as usize * lattice.words_per_row]);
                w.u32s(heights);
                w.u64(*portions);
                w.u64(*fragments);
                w.u64s(mass_counts);
                w.f64s(densities);
                w.f64(*gen_seconds);
            }
        }
    }

    pub fn read(r: &mut Reader) -> Result<ModelState, String> {
        match r.u8()? {
            0 => read_offlattice(r),
            1 => read_lattice(r),
            m => Err(format!("unknown model tag {m}")),
        }
    }
}

fn read_offlattice(r: &mut Reader) -> Result<ModelState, String> {
    let rmax = r.f64()?;
    let bond_gap = r.f64()?;
    let n = r.count(24)?;
    let mut discs = Vec::with_capacity(n);
    for _ in 0..n {
        discs.push((r.f64()?, r.f64()?, r.f64()?));
    }
    let body = r.u32s()?;
    let n = r.count(1)?;
    let rest = (0..n)
        .map(|_| {
            let i = r.u8()?;
            RestKind::from_index(i).ok_or_else(|| format!("rest kind {i} unknown"))
        })
        .collect::<Result<Vec<_>, String>>()?;
    let stats = TABLE.read_rows(r)?;
    if body.len() != discs.len() || rest.len() != discs.len() {
        return Err("fragment ids, rest kinds and discs differ in number".into());
    }
    Ok(ModelState::OffLattice {
        rmax,
        bond_gap,
        discs,
        body,
        rest,
        stats,
    })
}

fn read_lattice(r: &mut Reader) -> Result<ModelState, String> {
    let width = r.u32()?;
    let rows = r.u32()?;
    let bits = r.u64s()?;
    let words_per_row = (width as usize).div_ceil(64);
    if bits.len() != rows as usize * words_per_row {
        return Err("lattice words do not fit its width and rows".into());
    }
    let heights = r.u32s()?;
    if heights.len() != width as usize {
        return Err("column heights do not fit the lattice width".into());
    }
    let portions = r.u64()?;
    let fragments = r.u64()?;
    let mass_counts = r.u64s()?;
    let densities = r.f64s()?;
    let gen_seconds = r.f64()?;
    Ok(ModelState::Lattice {
        lattice: Lattice {
            width,
            rows,
            words_per_row,
            bits,
        },
        heights,
        portions,
        fragments,
        mass_counts,
        densities,
        gen_seconds,
    })
}
