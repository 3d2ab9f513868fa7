//! [`SceneError`]: every way a scene file can be wrong, each naming the file, line and field.

use std::path::PathBuf;

/// A scene that could not be read or is invalid.
///
/// `Display` reads `FILE:LINE: FIELD: MESSAGE`, e.g.
/// `scenes/foo.toml:12: light[2].vertices: needs at least 3 vertices, got 2`. Lines count from
/// 1; fields are written `table[index].key`, with `[index]` counting `[[table]]` entries from 0.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// The file could not be read (missing, unreadable, not UTF-8).
    #[error("{}: cannot read scene file: {source}", path.display())]
    Read {
        /// The path as given.
        path: PathBuf,
        /// Why it could not be read.
        #[source]
        source: std::io::Error,
    },
    /// The file was read but is not a valid scene (TOML syntax, a missing or unknown key, a
    /// wrong type, or a value that fails validation).
    #[error("{file}:{line}: {field}: {message}")]
    Invalid {
        /// The file name as given to [`crate::Scene::load`] or [`crate::Scene::parse`].
        file: String,
        /// 1-based line of the offending value (or of its table when the value is missing).
        line: usize,
        /// The offending field, e.g. `material[1].roughness`.
        field: String,
        /// What is wrong with it.
        message: String,
    },
}

impl SceneError {
    /// The line of an [`SceneError::Invalid`] error.
    #[must_use]
    pub fn line(&self) -> Option<usize> {
        match self {
            Self::Invalid { line, .. } => Some(*line),
            Self::Read { .. } => None,
        }
    }

    /// The field of an [`SceneError::Invalid`] error.
    #[must_use]
    pub fn field(&self) -> Option<&str> {
        match self {
            Self::Invalid { field, .. } => Some(field),
            Self::Read { .. } => None,
        }
    }
}
