//! The observable table of each model: every column of `generations.csv` declared once,
//! as one [`Entry`] of a [`Table`] over the model's row of one generation. The entry says
//! the column's name, how its cell is written ([`Get`]: an integer, a real number, seconds),
//! how a checkpoint keeps it ([`Keep`]), whether `summary.json` reports it ([`Summary`])
//! and whether it is one of the figures of the in-memory simulation of the Python package.
//! From the table come the CSV header and rows, the rows a checkpoint keeps (their byte
//! layout and their least size), the per-column fields of `summary.json` and the figures'
//! names: none of them lists the columns again.
//!
//! The tables: [`offlattice::TABLE`] over
//! [`GenerationStats`](crate::offlattice::cycles::GenerationStats), [`lattice::TABLE`] over
//! [`lattice::Row`]. How a column is added: `CONTRIBUTING.md` ("How to add an observable");
//! the test `a_new_observable_is_one_declaration` below adds one to a table.

pub mod lattice;
pub mod offlattice;

use crate::io::output::num;
use crate::run::codec::{Reader, Writer};
use serde_json::{Map, Value};

/// A column's value in one row. Its kind says how the cell is written and how many bytes a
/// checkpoint keeps of it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Cell {
    /// A generation number: written as an integer, kept as a u32.
    Index(u32),
    /// A count: written as an integer, kept as a u64.
    Count(u64),
    /// A real number: written by [`num`] (the shortest text that reads back to the same
    /// f64; `NaN` for a mean over nothing), kept as its bits.
    Real(f64),
    /// Wall-clock seconds: written to the millisecond (finer is noise), kept as its bits.
    Seconds(f64),
}

impl Cell {
    /// The text of the cell in `generations.csv`.
    pub fn text(self) -> String {
        match self {
            Cell::Index(v) => v.to_string(),
            Cell::Count(v) => v.to_string(),
            Cell::Real(x) => num(x),
            Cell::Seconds(x) => format!("{x:.3}"),
        }
    }

    /// The value in `summary.json`: an integer, or a number (`null` when not finite).
    pub fn json(self) -> Value {
        match self {
            Cell::Index(v) => v.into(),
            Cell::Count(v) => v.into(),
            Cell::Real(x) | Cell::Seconds(x) => x.into(),
        }
    }

    /// The value as an integer (a count or a generation; a real truncated).
    pub fn int(self) -> u64 {
        match self {
            Cell::Index(v) => v as u64,
            Cell::Count(v) => v,
            Cell::Real(x) | Cell::Seconds(x) => x as u64,
        }
    }

    /// The value as a real number.
    pub fn real(self) -> f64 {
        match self {
            Cell::Index(v) => v as f64,
            Cell::Count(v) => v as f64,
            Cell::Real(x) | Cell::Seconds(x) => x,
        }
    }
}

/// How a column's value is read off the row: one function of each kind of [`Cell`], so
/// that the kind (and with it the checkpoint's bytes) is known without a row.
pub enum Get<R> {
    Index(fn(&R) -> u32),
    Count(fn(&R) -> u64),
    Real(fn(&R) -> f64),
    Seconds(fn(&R) -> f64),
}

/// What a checkpoint keeps of a column, so that a resumed run writes what an
/// uninterrupted one does.
pub enum Keep<R> {
    /// The value, in every row the checkpoint keeps, put back into the row by this.
    Stored(fn(&mut R, Cell)),
    /// Nothing of its own: it is computed again from what is kept (the row's other values,
    /// or, for a model whose checkpoint keeps no rows, its state).
    Derived,
}

/// Which per-column fields of `summary.json` a column has (the rest of the summary is the
/// model's own).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Summary {
    /// In `initial`: its value in generation 0.
    pub initial: bool,
    /// In `final`: its value in the last generation.
    pub last: bool,
    /// `<name>_total`: its sum over every generation.
    pub total: bool,
}

/// A column of `generations.csv`.
pub struct Column<R> {
    pub name: &'static str,
    pub get: Get<R>,
    pub keep: Keep<R>,
    pub summary: Summary,
    /// One of the figures of the Python package's in-memory simulation (the columns that
    /// do not depend on the clock or on how the settling went).
    pub figure: bool,
}

/// One entry of a table: a column, or a part of the checkpoint's row that is no column
/// itself.
pub enum Entry<R> {
    Column(Column<R>),
    /// A sequence of counters that several columns are computed from (their [`Keep`] is
    /// `Derived`), kept as its length and its items so that a counter added at its end
    /// still reads the checkpoints written before it (`set` decides what a shorter one
    /// means). Its place among the entries is its place in the checkpoint's row.
    Counters {
        get: fn(&R) -> Vec<u64>,
        set: fn(&mut R, &[u64]) -> Result<(), &'static str>,
    },
}

// By hand: derived, they would ask `R: Copy`, and an entry holds no `R`.
impl<R> Clone for Get<R> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<R> Copy for Get<R> {}
impl<R> Clone for Keep<R> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<R> Copy for Keep<R> {}
impl<R> Clone for Column<R> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<R> Copy for Column<R> {}
impl<R> Clone for Entry<R> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<R> Copy for Entry<R> {}

impl<R> Entry<R> {
    const fn column(name: &'static str, get: Get<R>) -> Entry<R> {
        Entry::Column(Column {
            name,
            get,
            keep: Keep::Derived,
            summary: Summary {
                initial: false,
                last: false,
                total: false,
            },
            figure: false,
        })
    }

    /// A generation number.
    pub const fn index(name: &'static str, get: fn(&R) -> u32) -> Entry<R> {
        Self::column(name, Get::Index(get))
    }

    /// A count.
    pub const fn count(name: &'static str, get: fn(&R) -> u64) -> Entry<R> {
        Self::column(name, Get::Count(get))
    }

    /// A real number.
    pub const fn real(name: &'static str, get: fn(&R) -> f64) -> Entry<R> {
        Self::column(name, Get::Real(get))
    }

    /// Wall-clock seconds.
    pub const fn seconds(name: &'static str, get: fn(&R) -> f64) -> Entry<R> {
        Self::column(name, Get::Seconds(get))
    }

    /// The checkpoint keeps the value in every row; `set` puts it back.
    pub const fn stored(self, set: fn(&mut R, Cell)) -> Entry<R> {
        let mut c = self.expect_column();
        c.keep = Keep::Stored(set);
        Entry::Column(c)
    }

    /// In `summary.json`'s `initial`.
    pub const fn initial(self) -> Entry<R> {
        let mut c = self.expect_column();
        c.summary.initial = true;
        Entry::Column(c)
    }

    /// In `summary.json`'s `final`.
    pub const fn last(self) -> Entry<R> {
        let mut c = self.expect_column();
        c.summary.last = true;
        Entry::Column(c)
    }

    /// `<name>_total` in `summary.json`.
    pub const fn total(self) -> Entry<R> {
        let mut c = self.expect_column();
        c.summary.total = true;
        Entry::Column(c)
    }

    /// One of the in-memory simulation's figures.
    pub const fn figure(self) -> Entry<R> {
        let mut c = self.expect_column();
        c.figure = true;
        Entry::Column(c)
    }

    const fn expect_column(self) -> Column<R> {
        match self {
            Entry::Column(c) => c,
            Entry::Counters { .. } => panic!("a counters entry is no column"),
        }
    }
}

impl<R> Column<R> {
    /// The column's value in `row`.
    pub fn cell(&self, row: &R) -> Cell {
        match self.get {
            Get::Index(f) => Cell::Index(f(row)),
            Get::Count(f) => Cell::Count(f(row)),
            Get::Real(f) => Cell::Real(f(row)),
            Get::Seconds(f) => Cell::Seconds(f(row)),
        }
    }

    /// The bytes a checkpoint keeps of it in a row.
    const fn kept_bytes(&self) -> u64 {
        match (self.keep, self.get) {
            (Keep::Derived, _) => 0,
            (Keep::Stored(_), Get::Index(_)) => 4,
            (Keep::Stored(_), _) => 8,
        }
    }
}

/// The observable table of a model: its entries in the order of `generations.csv`'s columns
/// (and of the checkpoint's row).
pub struct Table<R: 'static> {
    pub entries: &'static [Entry<R>],
}

impl<R> Table<R> {
    /// The number of columns.
    pub const fn len(&self) -> usize {
        let mut n = 0;
        let mut i = 0;
        while i < self.entries.len() {
            if let Entry::Column(_) = self.entries[i] {
                n += 1;
            }
            i += 1;
        }
        n
    }

    /// True when the table has no column.
    pub const fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The names of the columns, in order, as a constant (`N` is [`Self::len`]).
    pub const fn names<const N: usize>(&self) -> [&'static str; N] {
        let mut out = [""; N];
        let (mut i, mut k) = (0, 0);
        while i < self.entries.len() {
            if let Entry::Column(c) = &self.entries[i] {
                out[k] = c.name;
                k += 1;
            }
            i += 1;
        }
        assert!(k == N, "N is not the table's number of columns");
        out
    }

    /// The columns, in order.
    pub fn columns(&self) -> impl Iterator<Item = &Column<R>> {
        self.entries.iter().filter_map(|e| match e {
            Entry::Column(c) => Some(c),
            Entry::Counters { .. } => None,
        })
    }

    /// The row's cells of `generations.csv`.
    pub fn cells(&self, row: &R) -> Vec<String> {
        self.columns().map(|c| c.cell(row).text()).collect()
    }

    /// The row's figures (the columns marked [`Entry::figure`]), named; their kind says
    /// whether each is an integer.
    pub fn figures(&self, row: &R) -> Vec<(String, Cell)> {
        self.columns()
            .filter(|c| c.figure)
            .map(|c| (c.name.to_string(), c.cell(row)))
            .collect()
    }

    /// `summary.json`'s `initial` of the run whose generation 0 is `row`.
    pub fn initial(&self, row: &R) -> Map<String, Value> {
        self.fields(row, |s| s.initial)
    }

    /// `summary.json`'s `final` of the run whose last generation is `row`.
    pub fn last(&self, row: &R) -> Map<String, Value> {
        self.fields(row, |s| s.last)
    }

    fn fields(&self, row: &R, wanted: fn(&Summary) -> bool) -> Map<String, Value> {
        self.columns()
            .filter(|c| wanted(&c.summary))
            .map(|c| (c.name.to_string(), c.cell(row).json()))
            .collect()
    }

    /// `summary.json`'s `<name>_total` fields: each column's sum over `rows` (integers as
    /// integers).
    pub fn totals(&self, rows: &[R]) -> Map<String, Value> {
        self.columns()
            .filter(|c| c.summary.total)
            .map(|c| {
                let cells = rows.iter().map(|r| c.cell(r));
                let total = match c.get {
                    Get::Index(_) | Get::Count(_) => cells.map(Cell::int).sum::<u64>().into(),
                    Get::Real(_) | Get::Seconds(_) => {
                        crate::core::sum::sum(cells.map(Cell::real)).into()
                    }
                };
                (format!("{}_total", c.name), total)
            })
            .collect()
    }

    /// The least bytes one row takes in a checkpoint (a counters entry at least its
    /// length): what a count of rows is checked against before anything is allocated.
    pub const fn row_bytes(&self) -> u64 {
        let mut n = 0;
        let mut i = 0;
        while i < self.entries.len() {
            n += match &self.entries[i] {
                Entry::Column(c) => c.kept_bytes(),
                Entry::Counters { .. } => 8,
            };
            i += 1;
        }
        n
    }

    /// Write `rows` into a checkpoint: their number, then each row's kept entries in the
    /// table's order.
    pub fn write_rows(&self, rows: &[R], w: &mut Writer) {
        w.u64(rows.len() as u64);
        for row in rows {
            for e in self.entries {
                match e {
                    Entry::Column(c) if matches!(c.keep, Keep::Derived) => {}
                    Entry::Column(c) => match c.cell(row) {
                        Cell::Index(v) => w.u32(v),
                        Cell::Count(v) => w.u64(v),
                        Cell::Real(x) | Cell::Seconds(x) => w.f64(x),
                    },
                    Entry::Counters { get, .. } => w.u64s(&get(row)),
                }
            }
        }
    }

    /// Read the rows [`Self::write_rows`] wrote; a derived column is computed from the
    /// rest, so a row starts as `R::default()` and gets only what was kept.
    pub fn read_rows(&self, r: &mut Reader) -> Result<Vec<R>, String>
    where
        R: Default,
    {
        let n = r.count(self.row_bytes())?;
        let mut rows = Vec::with_capacity(n);
        for _ in 0..n {
            let mut row = R::default();
            for e in self.entries {
                match e {
                    Entry::Column(c) => {
                        let Keep::Stored(set) = c.keep else { continue };
                        let v = match c.get {
                            Get::Index(_) => Cell::Index(r.u32()?),
                            Get::Count(_) => Cell::Count(r.u64()?),
                            Get::Real(_) => Cell::Real(r.f64()?),
                            Get::Seconds(_) => Cell::Seconds(r.f64()?),
                        };
                        set(&mut row, v);
                    }
                    Entry::Counters { set, .. } => set(&mut row, &r.u64s()?)?,
                }
            }
            rows.push(row);
        }
        Ok(rows)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A model's row, for the tests: what `generations.csv` shows of a generation.
    #[derive(Clone, Debug, Default, PartialEq)]
    struct Demo {
        generation: u32,
        fragments: u64,
        height: f64,
        seconds: f64,
    }

    type E = Entry<Demo>;

    const BEFORE: Table<Demo> = Table {
        entries: &[
            E::index("generation", |r| r.generation)
                .stored(|r, v| r.generation = v.int() as u32)
                .figure(),
            E::count("fragments", |r| r.fragments)
                .stored(|r, v| r.fragments = v.int())
                .last()
                .total()
                .figure(),
            E::seconds("seconds", |r| r.seconds).stored(|r, v| r.seconds = v.real()),
        ],
    };

    /// The same table with one observable more: its only difference is the one entry
    /// that declares it.
    const AFTER: Table<Demo> = Table {
        entries: &[
            E::index("generation", |r| r.generation)
                .stored(|r, v| r.generation = v.int() as u32)
                .figure(),
            E::count("fragments", |r| r.fragments)
                .stored(|r, v| r.fragments = v.int())
                .last()
                .total()
                .figure(),
            E::real("height", |r| r.height)
                .stored(|r, v| r.height = v.real())
                .initial()
                .last()
                .figure(),
            E::seconds("seconds", |r| r.seconds).stored(|r, v| r.seconds = v.real()),
        ],
    };

    fn rows() -> Vec<Demo> {
        vec![
            Demo {
                generation: 0,
                fragments: 4,
                height: 2.5,
                seconds: 0.01234,
            },
            Demo {
                generation: 1,
                fragments: 6,
                height: 1.0 / 3.0,
                seconds: 2.0,
            },
        ]
    }

    #[test]
    fn a_new_observable_is_one_declaration() {
        const NAMES: [&str; AFTER.len()] = AFTER.names();
        assert_eq!(NAMES, ["generation", "fragments", "height", "seconds"]);
        let rows = rows();
        assert_eq!(BEFORE.cells(&rows[1]), ["1", "6", "2.000"]);
        assert_eq!(
            AFTER.cells(&rows[1]),
            ["1", "6", "0.3333333333333333", "2.000"]
        );
        assert_eq!(AFTER.row_bytes(), BEFORE.row_bytes() + 8);
        let mut w = Writer(Vec::new());
        AFTER.write_rows(&rows, &mut w);
        let back = AFTER.read_rows(&mut Reader::new(&w.0, 0)).unwrap();
        assert_eq!(back, rows, "the checkpoint keeps the new column");
        assert_eq!(
            Value::Object(AFTER.initial(&rows[0])),
            serde_json::json!({"height": 2.5})
        );
        assert_eq!(
            Value::Object(AFTER.last(&rows[1])),
            serde_json::json!({"fragments": 6, "height": 1.0 / 3.0})
        );
        assert_eq!(
            Value::Object(AFTER.totals(&rows)),
            serde_json::json!({"fragments_total": 10})
        );
        let names: Vec<String> = AFTER.figures(&rows[0]).into_iter().map(|f| f.0).collect();
        assert_eq!(names, ["generation", "fragments", "height"]);
    }

    #[test]
    fn kept_rows_are_laid_out_in_the_tables_order() {
        let rows = rows();
        let mut w = Writer(Vec::new());
        BEFORE.write_rows(&rows[1..], &mut w);
        let mut want = 1u64.to_le_bytes().to_vec();
        want.extend(1u32.to_le_bytes());
        want.extend(6u64.to_le_bytes());
        want.extend(2f64.to_bits().to_le_bytes());
        assert_eq!(w.0, want);
        assert_eq!(BEFORE.row_bytes(), 4 + 8 + 8);
        let err = BEFORE.read_rows(&mut Reader::new(&want[..want.len() - 1], 0));
        assert!(err.is_err(), "a truncated row is refused");
    }

    #[test]
    fn cells_are_written_by_their_kind() {
        assert_eq!(Cell::Index(7).text(), "7");
        assert_eq!(Cell::Count(u64::MAX).text(), u64::MAX.to_string());
        assert_eq!(Cell::Real(f64::NAN).text(), "NaN");
        assert_eq!(Cell::Real(0.1).text(), num(0.1));
        assert_eq!(Cell::Seconds(1.23456).text(), "1.235");
        assert_eq!(Cell::Real(f64::NAN).json(), Value::Null);
    }
}
