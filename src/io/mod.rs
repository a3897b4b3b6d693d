//! What crosses the file system: packings written by other programs ([`import`]), inputs
//! read once and bounded ([`input`]), the run
//! atomic writes, tables, progress and pictures ([`output`]), who owns a directory and
//! output folders replaced whole ([`lock`]), what crumble may replace or remove
//! ([`ownership`]) and the font of the plots ([`plot`]). It knows
//! no model and no scene.

pub mod import;
pub mod input;
pub mod lock;
pub mod output;
pub mod ownership;
pub mod plot;
