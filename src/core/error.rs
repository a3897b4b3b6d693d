//! The error of a scene that cannot be run: parse, field, file, override and resource
//! errors, each naming what is wrong. Shared by the scene, the imports and the checks that
//! load a packing, so it lives below all of them.

use std::fmt;

/// A scene that cannot be run, and why.
#[derive(Debug, Clone, PartialEq)]
pub enum SceneError {
    /// RON could not parse the text (position is line:column).
    Parse(String),
    /// A field has a value outside its allowed range.
    Field {
        field: String,
        value: String,
        allowed: String,
    },
    /// A file the scene names could not be read or parsed.
    File(String),
    /// A `--set key=value` override names no field or has a bad value.
    Override(String),
    /// The scene needs more memory than the machine has (the scene's memory estimate).
    Resources(String),
}

impl SceneError {
    pub fn field(field: &str, value: impl fmt::Display, allowed: impl Into<String>) -> Self {
        SceneError::Field {
            field: field.to_string(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SceneError::Parse(m) => write!(f, "scene does not parse: {m}"),
            SceneError::Field {
                field,
                value,
                allowed,
            } => write!(
                f,
                "scene field `{field}` = {value} is out of range: allowed {allowed}"
            ),
            SceneError::File(m) => write!(f, "scene: {m}"),
            SceneError::Override(m) => write!(f, "--set: {m}"),
            SceneError::Resources(m) => write!(f, "scene too big: {m}"),
        }
    }
}

impl std::error::Error for SceneError {}
