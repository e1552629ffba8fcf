//! The library's one error type.
//!
//! Every variant carries enough context for a one-line message: which file, which field (as a path into
//! the scene schema, e.g. `fingers[1].normal`), which contact. "Not stable" and "no equilibrium" are
//! *outcomes* of the analysis, never errors. A message is always one line: text quoted from an input
//! (file names, parser excerpts) has its line breaks and other control characters spelt `\u{..}`.

use std::path::PathBuf;

/// Result alias used throughout the crate.
pub type Result<T> = std::result::Result<T, Error>;

/// Everything that can go wrong in `graspless`.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A file could not be read or written.
    #[error("{}: {error}", shown(.path))]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating-system error.
        error: std::io::Error,
    },
    /// A file is not valid TOML/JSON, or does not match the schema (missing or unknown field, wrong type).
    #[error("{}: {}", shown(.path), one_line(.message))]
    Syntax {
        /// The file.
        path: PathBuf,
        /// One-line description, with line and column where known.
        message: String,
    },
    /// A value is present but not acceptable (NaN, zero-length normal, negative friction, ...).
    #[error("{}: {}", one_line(.field), one_line(.message))]
    Invalid {
        /// Path of the field in the input schema, e.g. `environment[2].velocity`.
        field: String,
        /// What is wrong with it.
        message: String,
    },
    /// An error inside a file (wraps [`Error::Invalid`] with the file name).
    #[error("{}: {error}", shown(.path))]
    InFile {
        /// The file.
        path: PathBuf,
        /// The error found in it.
        error: Box<Error>,
    },
    /// The LP solver did not reach a verdict (iteration limit, numerical trouble). The numbers of such a
    /// problem are never reported.
    #[error("LP solver failed while {task}: {status}")]
    Solver {
        /// What the LP was for, e.g. `stability LP for modes P F`.
        task: String,
        /// The solver's status.
        status: String,
    },
    /// A deadline given to the mode engine passed before it finished (the planner turns this into
    /// its time-limit stop; never reported for a command without a time limit).
    #[error("the time limit passed during mode determination")]
    Deadline,
}

/// A message as one line: line breaks and other control or invisible characters quoted from an
/// input (a parser's excerpt, a name) are spelt `\u{..}` ([`crate::io::visible`]).
fn one_line(text: &str) -> std::borrow::Cow<'_, str> {
    crate::io::visible(text)
}

/// A file name as one line ([`one_line`]).
fn shown(path: &std::path::Path) -> String {
    crate::io::visible(&path.display().to_string()).into_owned()
}

impl Error {
    /// Shorthand for [`Error::Invalid`].
    pub fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Invalid {
            field: field.into(),
            message: message.into(),
        }
    }

    /// Attach a file name to an error that does not already name one.
    pub fn in_file(self, path: impl Into<PathBuf>) -> Self {
        match self {
            e @ (Error::Io { .. } | Error::Syntax { .. } | Error::InFile { .. }) => e,
            e => Error::InFile {
                path: path.into(),
                error: Box::new(e),
            },
        }
    }
}
