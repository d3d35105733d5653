//! One error convention for everything pbrcheck reads, runs and writes: what went wrong, and
//! where first (file:line:column when the input has lines), and the exit code it ends with.

use std::fmt;
use std::path::PathBuf;

/// Where in an input a problem lies: a file, and a line and column where the input has them
/// (0 when it does not).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Location {
    pub file: PathBuf,
    pub line: usize,
    pub column: usize,
}

impl Location {
    /// A whole file.
    pub fn file(file: impl Into<PathBuf>) -> Self {
        Location {
            file: file.into(),
            line: 0,
            column: 0,
        }
    }
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match (self.line, self.column) {
            (0, _) => write!(f, "{}", self.file.display()),
            (l, 0) => write!(f, "{}:{l}", self.file.display()),
            (l, c) => write!(f, "{}:{l}:{c}", self.file.display()),
        }
    }
}

/// Why pbrcheck could not do what it was asked.
#[derive(Debug)]
pub enum Error {
    /// An input that is wrong or that pbrcheck does not support: a shader that does not parse or
    /// has the wrong signature, a construct the interpreter lacks, a bad file or option.
    Input {
        at: Option<Location>,
        message: String,
    },
    /// An image that cannot be read.
    Image(images::ImageError),
    /// No usable Vulkan adapter.
    NoAdapter(String),
    /// A file or folder that cannot be written.
    Output {
        path: PathBuf,
        source: std::io::Error,
    },
    /// The GPU or pbrcheck itself did something it must not (a dispatch that returned the wrong
    /// number of values).
    Internal(String),
}

/// Exit codes (docs/DESIGN.md, "Outputs"): 1 is a failed check, which is not an error.
pub const EXIT_USAGE: u8 = 2;
pub const EXIT_NO_GPU: u8 = 3;

impl Error {
    /// A bad input, with no place to point at.
    pub fn input(message: impl Into<String>) -> Self {
        Error::Input {
            at: None,
            message: message.into(),
        }
    }
    /// A bad input at a place.
    pub fn at(at: Location, message: impl Into<String>) -> Self {
        Error::Input {
            at: Some(at),
            message: message.into(),
        }
    }
    pub fn output(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Output {
            path: path.into(),
            source,
        }
    }
    pub fn internal(message: impl Into<String>) -> Self {
        Error::Internal(message.into())
    }
    /// The process's exit code for this error.
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::NoAdapter(_) => EXIT_NO_GPU,
            _ => EXIT_USAGE,
        }
    }
    /// The same error with `context` before its message (for an input, after its location).
    pub fn context(self, context: &str) -> Self {
        match self {
            Error::Input { at, message } => Error::Input {
                at,
                message: format!("{context}: {message}"),
            },
            Error::Internal(m) => Error::Internal(format!("{context}: {m}")),
            other => other,
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self {
            Error::Input {
                at: Some(at),
                message,
            } => write!(f, "{at}: {message}"),
            Error::Input { at: None, message } => write!(f, "{message}"),
            Error::Image(e) => write!(f, "{e}"),
            Error::NoAdapter(m) => write!(f, "{m}"),
            Error::Output { path, source } => {
                write!(f, "{}: cannot write: {source}", path.display())
            }
            Error::Internal(m) => write!(f, "internal error: {m}"),
        }
    }
}

impl std::error::Error for Error {}

impl From<images::ImageError> for Error {
    fn from(e: images::ImageError) -> Self {
        Error::Image(e)
    }
}
