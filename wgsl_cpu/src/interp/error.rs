//! What the interpreter does not evaluate, and where.

/// A construct the interpreter does not evaluate, with where it is.
#[derive(Debug, Clone)]
pub struct InterpError {
    pub construct: String,
    /// Byte offset into the composed source, when naga kept a span.
    pub offset: Option<u32>,
}

impl std::fmt::Display for InterpError {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(
            f,
            "unsupported by pbrcheck's interpreter: {}",
            self.construct
        )
    }
}

pub(super) type Res<T> = Result<T, InterpError>;

pub(super) fn unsupported<T>(what: impl Into<String>, offset: Option<u32>) -> Res<T> {
    Err(InterpError {
        construct: what.into(),
        offset,
    })
}
