//! What crosses the file system: packings written by other programs ([`import`]), the run
//! atomic writes, tables, progress and pictures ([`output`]) and the font of the plots
//! ([`plot`]). It knows no model and no scene.

pub mod import;
pub mod output;
pub mod plot;
