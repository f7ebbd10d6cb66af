//! Library errors: each one names the file, key, line or time it concerns. `Display` is the
//! whole one-line message (what the binary prints); `source()` gives the typed cause where
//! there is one (an integration failure, an I/O, CSV or JSON error).

use std::path::PathBuf;

/// A foreign error kept as the cause of one of ours.
pub type Cause = Box<dyn std::error::Error + Send + Sync + 'static>;

/// Every failure the library can report; displayed as one line.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A scenario file could not be read or parsed.
    #[error("{path}: {message}")]
    Scenario { path: PathBuf, message: String },
    /// A ground-motion record could not be read or is malformed.
    #[error("{source_name}: {message}")]
    Record { source_name: String, message: String },
    /// Another input (a peer's results, a sweep shard's table) could not be read or is malformed.
    #[error("{path}: {message}")]
    Input {
        path: PathBuf,
        message: String,
        #[source]
        cause: Option<Cause>,
    },
    /// A model parameter is out of its physical range.
    #[error("invalid model: {0}")]
    Model(String),
    /// The time integration failed (divergence, Newton failure, non-finite state).
    #[error("{0}")]
    Integration(#[from] crate::failure::IntegrationError),
    /// The analysis of one record failed.
    #[error("{record}: {source}")]
    Analysis {
        record: String,
        #[source]
        source: crate::failure::IntegrationError,
    },
    /// The job was asked to stop ([`crate::interrupt`], Ctrl-C) before its results were
    /// complete; they are not written.
    #[error("interrupted before the results were complete")]
    Interrupted,
    /// An output file could not be written.
    #[error("{path}: {message}")]
    Output {
        path: PathBuf,
        message: String,
        #[source]
        cause: Option<Cause>,
    },
}

/// `s` with its line breaks (`\n`, `\r`) escaped, so that a message stays one line whatever a
/// name, key or value in it holds.
pub fn one_line(s: &str) -> String {
    s.replace('\n', "\\n").replace('\r', "\\r")
}

impl Error {
    /// An output error of `path` caused by `cause` (its message is the cause's).
    pub fn output(path: impl Into<PathBuf>, cause: impl std::error::Error + Send + Sync + 'static) -> Self {
        Self::Output { path: path.into(), message: cause.to_string(), cause: Some(Box::new(cause)) }
    }

    /// An output error of `path` with a message of ours.
    pub fn output_message(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        Self::Output { path: path.into(), message: message.into(), cause: None }
    }

    /// An input error of `path` caused by `cause`, after `context` (may be empty).
    pub fn input(
        path: impl Into<PathBuf>,
        context: &str,
        cause: impl std::error::Error + Send + Sync + 'static,
    ) -> Self {
        let message = if context.is_empty() { cause.to_string() } else { format!("{context}: {cause}") };
        Self::Input { path: path.into(), message, cause: Some(Box::new(cause)) }
    }

    /// An input error of `path` with a message of ours.
    pub fn input_message(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        Self::Input { path: path.into(), message: message.into(), cause: None }
    }
}

/// A value or key refused by a check before any work: the key or parameter it concerns, where
/// one does, and why, in words that name the value and its unit. The caller adds the file,
/// table or entry it came from.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
#[non_exhaustive]
pub struct Invalid {
    /// The key or parameter concerned, where one is: a scenario key (`length_m`) or, for a
    /// device's own check, the parameter as its message names it (`pendulum length`).
    pub key: Option<String>,
    /// What is wrong (names the value and its unit).
    pub message: String,
}

impl Invalid {
    /// `key` refused for `message`.
    pub fn key(key: impl Into<String>, message: impl Into<String>) -> Self {
        Self { key: Some(key.into()), message: message.into() }
    }
}

/// A check's message that names no single key.
impl From<String> for Invalid {
    fn from(message: String) -> Self {
        Self { key: None, message }
    }
}

/// See `From<String>`.
impl From<&str> for Invalid {
    fn from(message: &str) -> Self {
        message.to_string().into()
    }
}

/// The message, for callers that add their own context to it.
impl From<Invalid> for String {
    fn from(e: Invalid) -> Self {
        e.message
    }
}

/// Shorthand for results carrying [`Error`].
pub type Result<T> = std::result::Result<T, Error>;
