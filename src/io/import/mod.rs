//! Packings written by other programs, read into discs `(x, y, r)` in the scene's frame.
//!
//! One file per format ([`csv`]: `x,y,r` rows; [`lammps`]: LAMMPS/LIGGGHTS `dump custom`;
//! [`columns`]: whitespace-separated text with a column map, e.g. Yade's `x y z r`), each
//! reading the file into a [`Raw`] packing in the file's own units; `offlattice::model::import_frame` brings it to
//! crumble's frame (lengths in mean radii, floor at y = 0, x in [0, W)) and checks its
//! contacts against the declared tolerances; `offlattice::model::import_report` describes what was loaded.
//!
//! The scene names an import as
//!
//! ```ron
//! initial: Import(path: "packings/pour.dump", format: LammpsDump(timestep: None),
//!                 scale: MeanRadius, floor: Lowest, width: FromBox,
//!                 overlap_tolerance: 0.25, bond_gap: 1e-6)
//! ```
//!
//! and the older `File("x.csv")` is the same as
//! `Import(path: "x.csv", format: Csv, scale: Factor(1.0), floor: Offset(0.0), overlap_tolerance: 1e-6)`:
//! lengths already in mean radii, the floor at y = 0, only rounding tolerated.

pub mod columns;
pub mod csv;
pub mod lammps;
pub mod precision;

use crate::core::error::SceneError;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Default `overlap_tolerance` of an `Import`, in mean radii. Soft-sphere DEM packings
/// (Hookean or Hertzian contacts) overlap at their contacts: a LAMMPS pour with soft
/// contacts was seen at up to 0.2 radii, and discs pressed into the floor wall by 0.25.
/// A quarter radius accepts those, and still rejects what a wrong file looks like: a
/// diameter column read as radii (every contact then overlaps by about one radius),
/// duplicated rows or two packings written over each other (overlaps near 2 radii).
pub const DEFAULT_OVERLAP_TOLERANCE: f64 = 0.25;

/// Default `bond_gap` (and the overlap tolerance of a legacy `File`), in mean radii: gaps
/// below it are contacts. Printed coordinates carry rounding: 12 significant digits at
/// heights of a few hundred radii leave about 1e-9 on each coordinate (seen: a rounded
/// contact overlapping by 1.26e-9), 10^4 radii high about 1e-7 on a gap. 1e-6 covers
/// those; gaps that small between discs that were never in contact are rare (gaps are
/// O(1) random numbers; the report's gap histogram shows how many a file has). Files
/// printed with fewer digits (LAMMPS' default `%g` has 6) need a larger `bond_gap`: the
/// report estimates the rounding and says so.
pub const DEFAULT_BOND_GAP: f64 = 1e-6;

/// Largest `overlap_tolerance`: one mean radius (beyond it a small disc can lie wholly
/// inside a large one, and nothing is a packing any more).
pub const MAX_OVERLAP_TOLERANCE: f64 = 1.0;

/// Largest `bond_gap`: half a mean radius (a gap that wide is no contact in any model).
pub const MAX_BOND_GAP: f64 = 0.5;

/// A packing file to read, and how to bring it into the scene's frame.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Import {
    /// The file, relative to the scene file.
    pub path: PathBuf,
    /// Its format; default: from the extension (`.csv`: Csv; `.dump`, `.lammpstrj`,
    /// `.liggghts`: LammpsDump of the last snapshot).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub format: Option<Format>,
    /// How lengths are brought to mean radii.
    #[serde(default)]
    pub scale: Scale,
    /// Where the floor (y = 0) is.
    #[serde(default)]
    pub floor: Floor,
    /// Where the container's width comes from.
    #[serde(default)]
    pub width: WidthFrom,
    /// Overlaps up to this (in mean radii) are accepted and count as contacts; a larger
    /// one is an error naming the pair. Discs below the floor by up to this are accepted
    /// as touching it.
    #[serde(default = "default_overlap_tolerance")]
    pub overlap_tolerance: f64,
    /// Gaps below this (in mean radii) count as contacts in the first cut.
    #[serde(default = "default_bond_gap")]
    pub bond_gap: f64,
}

fn default_overlap_tolerance() -> f64 {
    DEFAULT_OVERLAP_TOLERANCE
}

fn default_bond_gap() -> f64 {
    DEFAULT_BOND_GAP
}

/// File formats.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub enum Format {
    /// `x,y,r` rows, comma separated, with or without a header line (a header may name
    /// the columns `x`, `y` and `r`/`radius` or `d`/`diameter`, in any order); lines
    /// starting with `#` are comments.
    Csv,
    /// LAMMPS/LIGGGHTS `dump custom` text: columns from the `ITEM: ATOMS` line (`x`/`xu`/
    /// `xs`, `y`/`yu`/`ys`, and `radius` or `diameter`); the snapshot of this timestep, or
    /// the last one when None.
    LammpsDump {
        #[serde(default)]
        timestep: Option<u64>,
    },
    /// Whitespace-separated numbers, one disc a line, columns counted from 1: `x` the
    /// horizontal axis, `y` the vertical one (e.g. Yade's `x y z r` export with z up:
    /// `Columns(x: 1, y: 3, size: Radius(4))`); lines starting with `#` and the first
    /// `skip_lines` lines are skipped.
    Columns {
        x: usize,
        y: usize,
        size: Size,
        #[serde(default)]
        skip_lines: usize,
    },
}

/// The size column of a [`Format::Columns`] file.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
pub enum Size {
    Radius(usize),
    Diameter(usize),
}

/// Units of the file's lengths.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize, PartialEq)]
pub enum Scale {
    /// Divide every length by the packing's mean radius (crumble's unit).
    #[default]
    MeanRadius,
    /// Multiply every length by this factor (1.0: the file is in mean radii already).
    Factor(f64),
}

/// Where the floor is, in the file's coordinates.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize, PartialEq)]
pub enum Floor {
    /// At the packing's lowest point (min of y - r).
    #[default]
    Lowest,
    /// At this y, in the file's units (a DEM code's floor wall).
    Offset(f64),
    /// At the lower y bound of the LAMMPS box (`ITEM: BOX BOUNDS`).
    FromBox,
}

/// Where the container's width comes from.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize, PartialEq)]
pub enum WidthFrom {
    /// The scene's `width` (x is wrapped into [0, width)).
    #[default]
    Scene,
    /// The x extent of the LAMMPS box, scaled; the scene's `width` may be left out.
    FromBox,
}

/// A packing as the file gives it, in the file's units.
#[derive(Clone, Debug, Default)]
pub struct Raw {
    /// `(x, y, r)`, radii (diameters already halved).
    pub discs: Vec<(f64, f64, f64)>,
    /// A name for each disc in messages (LAMMPS atom ids), when the file has one.
    pub ids: Option<Vec<i64>>,
    /// The box, when the file gives one.
    pub bounds: Option<BoxBounds>,
    /// What was read, in words (format, snapshot).
    pub source: String,
    /// The printed precision of the numbers.
    pub precision: precision::Precision,
    /// What the reader dropped or assumed, in words, for the load report (e.g. a dump's
    /// non-zero z, projected onto the plane).
    pub notes: Vec<String>,
}

/// A LAMMPS box (`ITEM: BOX BOUNDS`), in the file's units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoxBounds {
    pub xlo: f64,
    pub xhi: f64,
    pub ylo: f64,
    pub yhi: f64,
    /// The x boundary flag is `pp` (periodic).
    pub x_periodic: bool,
}

impl Import {
    /// The import a legacy `File(path)` stands for.
    pub fn legacy_file(path: &Path) -> Import {
        Import {
            path: path.to_path_buf(),
            format: Some(Format::Csv),
            scale: Scale::Factor(1.0),
            floor: Floor::Offset(0.0),
            width: WidthFrom::Scene,
            overlap_tolerance: DEFAULT_BOND_GAP,
            bond_gap: DEFAULT_BOND_GAP,
        }
    }

    /// The format, given or from the file's extension.
    pub fn format(&self) -> Result<Format, SceneError> {
        if let Some(f) = &self.format {
            return Ok(f.clone());
        }
        let ext = self
            .path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase())
            .unwrap_or_default();
        match ext.as_str() {
            "csv" => Ok(Format::Csv),
            "dump" | "lammpstrj" | "liggghts" => Ok(Format::LammpsDump { timestep: None }),
            _ => Err(SceneError::field(
                "initial.format",
                format!(
                    "(missing; `{}` has no known extension)",
                    self.path.display()
                ),
                "Csv, LammpsDump(timestep: None), or Columns(x: .., y: .., size: Radius(..))",
            )),
        }
    }

    /// Check the values of the spec itself (the file is read later).
    pub fn validate(&self) -> Result<(), SceneError> {
        let tol = self.overlap_tolerance;
        if !(tol.is_finite() && (0.0..=MAX_OVERLAP_TOLERANCE).contains(&tol)) {
            return Err(SceneError::field(
                "initial.overlap_tolerance",
                tol,
                format!("0 ..= {MAX_OVERLAP_TOLERANCE} (mean radii)"),
            ));
        }
        let gap = self.bond_gap;
        if !(gap.is_finite() && gap > 0.0 && gap <= MAX_BOND_GAP) {
            return Err(SceneError::field(
                "initial.bond_gap",
                gap,
                format!("> 0 and <= {MAX_BOND_GAP} (mean radii)"),
            ));
        }
        if let Scale::Factor(f) = self.scale {
            if !(f.is_finite() && f > 0.0) {
                return Err(SceneError::field(
                    "initial.scale",
                    format!("Factor({f})"),
                    "Factor(f) with f a finite number > 0, or MeanRadius",
                ));
            }
        }
        if let Floor::Offset(y) = self.floor {
            if !y.is_finite() {
                return Err(SceneError::field(
                    "initial.floor",
                    format!("Offset({y})"),
                    "Offset(y) with y finite, Lowest, or FromBox",
                ));
            }
        }
        if let Some(Format::Columns { x, y, size, .. }) = &self.format {
            let s = match size {
                Size::Radius(c) | Size::Diameter(c) => *c,
            };
            for (name, c) in [("x", *x), ("y", *y), ("size", s)] {
                if c == 0 {
                    return Err(SceneError::field(
                        &format!("initial.format.{name}"),
                        0,
                        "a column number >= 1 (columns are counted from 1)",
                    ));
                }
            }
            if *x == *y || *x == s || *y == s {
                return Err(SceneError::field(
                    "initial.format",
                    format!("x: {x}, y: {y}, size: {s}"),
                    "three different columns",
                ));
            }
        }
        let needs_box = matches!(self.floor, Floor::FromBox) || self.width == WidthFrom::FromBox;
        if needs_box && !matches!(self.format()?, Format::LammpsDump { .. }) {
            return Err(SceneError::field(
                "initial.floor / initial.width",
                "FromBox",
                "FromBox only with a LammpsDump (other formats have no box)",
            ));
        }
        Ok(())
    }

    /// Read the file into a [`Raw`] packing.
    pub fn read(&self) -> Result<Raw, SceneError> {
        self.read_admitting(&|_| Ok(()))
    }

    /// [`Self::read`], with `admit` asked about a count of discs the file declares (a
    /// dump's `NUMBER OF ATOMS`) before anything is allocated for them: the caller's
    /// memory estimate.
    pub fn read_admitting(
        &self,
        admit: &dyn Fn(usize) -> Result<(), SceneError>,
    ) -> Result<Raw, SceneError> {
        let text = self.text()?;
        self.parse_admitting(&text, admit)
    }

    /// The file's text, read once and bounded ([`crate::io::input::read_text`]), recorded
    /// as an input of the run.
    pub fn text(&self) -> Result<String, SceneError> {
        self.format()?;
        // An input of the run: never among what it overwrites or removes.
        crate::io::ownership::register_input(&self.path);
        crate::io::input::read_text(&self.path, "packing file").map_err(SceneError::File)
    }

    /// [`Self::read_admitting`] of a text already read ([`Self::text`]).
    pub fn parse_admitting(
        &self,
        text: &str,
        admit: &dyn Fn(usize) -> Result<(), SceneError>,
    ) -> Result<Raw, SceneError> {
        let format = self.format()?;
        // A UTF-8 byte order mark (spreadsheets write one) is not part of the first line.
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let raw = match format {
            Format::Csv => csv::read(text, &self.path)?,
            Format::LammpsDump { timestep } => lammps::read(text, &self.path, timestep, admit)?,
            Format::Columns {
                x,
                y,
                size,
                skip_lines,
            } => columns::read(text, &self.path, x, y, size, skip_lines)?,
        };
        if raw.discs.is_empty() {
            return Err(SceneError::File(format!(
                "{}: no discs in the file",
                self.path.display()
            )));
        }
        Ok(raw)
    }
}

/// Read a packing file of `x,y,r` rows as they stand (no frame applied): a header line,
/// blank lines and lines starting with `#` are skipped.
pub fn read_packing_file(path: &Path) -> Result<Vec<(f64, f64, f64)>, SceneError> {
    Ok(Import::legacy_file(path).read()?.discs)
}

/// A line-numbered parse error of a packing file.
pub(crate) fn line_error(path: &Path, line: usize, what: impl std::fmt::Display) -> SceneError {
    SceneError::File(format!("{}:{line}: {what}", path.display()))
}
