//! The experiment and campaign file schemas: serde types that any self-describing
//! format deserializes into (the CLI reads TOML, the Python package hands over the
//! JSON of the dict `tomllib` read), validated into the library's inputs
//! ([`Protocol`](crate::Protocol)s, [`CampaignRun`](crate::fit::CampaignRun)s). The
//! library reads no TOML itself: an error says where in the file it stands as a
//! [`KeyPath`], which the reader of the text turns into a line.

pub mod campaign;
pub mod experiment;
pub mod stack;

/// The version of the model specification that results follow: the physics of
/// MODEL.md as implemented, and the settings a [`ModelSpec`](crate::ModelSpec)
/// serializes (the `[model]` table of a file, the `context.model` of a report). It
/// is raised by a deliberate change that moves results or renames a setting, so
/// that an installed CLI or Python package says which specification its numbers
/// follow.
pub const MODEL_SPEC_VERSION: u32 = 1;

/// The version that `poroslide --version` and the Python package's `__version__`
/// report: the package version with the model specification's as its PEP 440 local
/// label, e.g. `0.1.0+spec1`.
///
/// ```
/// let v = poroslide::schema::version();
/// assert!(v.ends_with(&format!("+spec{}", poroslide::schema::MODEL_SPEC_VERSION)));
/// ```
pub fn version() -> String {
    format!("{}+spec{MODEL_SPEC_VERSION}", env!("CARGO_PKG_VERSION"))
}

use std::fmt;

use thiserror::Error;

use crate::{DataError, ParameterError};

/// One step of a [`KeyPath`]: a key of a table or a position (from 0) in an array.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Key {
    /// A key of a table (`velocity`, `segment`).
    Name(&'static str),
    /// A position in an array of tables or values, from 0.
    Index(usize),
}

/// Where a value stands in a file: the keys from the top level down, e.g.
/// `run[1].segment[0].velocity`. The empty path is the file as a whole.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct KeyPath(pub Vec<Key>);

impl KeyPath {
    /// The file as a whole.
    pub fn root() -> Self {
        KeyPath(Vec::new())
    }

    /// This path followed by the key `name`.
    pub fn key(&self, name: &'static str) -> Self {
        let mut keys = self.0.clone();
        keys.push(Key::Name(name));
        KeyPath(keys)
    }

    /// This path followed by the array position `index`.
    pub fn index(&self, index: usize) -> Self {
        let mut keys = self.0.clone();
        keys.push(Key::Index(index));
        KeyPath(keys)
    }

    /// Whether the path is the file as a whole.
    pub fn is_root(&self) -> bool {
        self.0.is_empty()
    }
}

impl fmt::Display for KeyPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, key) in self.0.iter().enumerate() {
            match key {
                Key::Name(name) if i == 0 => write!(f, "{name}")?,
                Key::Name(name) => write!(f, ".{name}")?,
                Key::Index(index) => write!(f, "[{index}]")?,
            }
        }
        Ok(())
    }
}

/// An experiment or campaign file that does not describe a valid input.
#[derive(Debug, Error)]
pub enum SchemaError {
    /// A value or a combination of keys is not usable; `at` is where it stands
    /// (the root when the message is about the file as a whole).
    #[error("{message}")]
    Invalid {
        /// Where in the file.
        at: KeyPath,
        /// What is wrong, naming the key and what was expected.
        message: String,
    },
    /// The probe and load do not make a contact (see [`ParameterError`]).
    #[error(transparent)]
    Parameter(#[from] ParameterError),
    /// A campaign's data file is unusable (the error names that file and line).
    #[error(transparent)]
    Data(#[from] DataError),
    /// A campaign's image stack cannot be read or measured (the error names the
    /// file and frame).
    #[error(transparent)]
    Stack(#[from] crate::images::stack::StackError),
}

impl SchemaError {
    /// A value at `at` is not usable.
    fn at(at: KeyPath, message: impl Into<String>) -> Self {
        SchemaError::Invalid {
            at,
            message: message.into(),
        }
    }

    /// A problem of the file as a whole.
    fn file(message: impl Into<String>) -> Self {
        Self::at(KeyPath::root(), message)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn key_paths_read_like_the_dict() {
        let p = KeyPath::root().key("run").index(1).key("segment").index(0);
        assert_eq!(p.key("velocity").to_string(), "run[1].segment[0].velocity");
        assert!(KeyPath::root().is_root() && !p.is_root());
    }
}
