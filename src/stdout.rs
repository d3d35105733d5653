//! Standard output that a closed pipe does not crash: `pbrcheck kernels | head -1` reads what it
//! wants and closes the pipe; what is left to print goes nowhere, and the command finishes its
//! work (a report it was asked to write included) and exits with its own code.

use std::io::{ErrorKind, Write};
use std::sync::atomic::{AtomicBool, Ordering};

static CLOSED: AtomicBool = AtomicBool::new(false);

/// Write `text` to standard output; once the reader has gone, nothing more is written.
pub fn emit(text: &str) {
    if CLOSED.load(Ordering::Relaxed) {
        return;
    }
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
        if e.kind() == ErrorKind::BrokenPipe {
            CLOSED.store(true, Ordering::Relaxed);
        } else {
            eprintln!("pbrcheck: cannot write to standard output: {e}");
            CLOSED.store(true, Ordering::Relaxed);
        }
    }
}

/// `println!` through `emit`.
macro_rules! outln {
    ($($t:tt)*) => {
        crate::stdout::emit(&format!("{}\n", format_args!($($t)*)))
    };
}

/// `print!` through `emit`.
macro_rules! out {
    ($($t:tt)*) => {
        crate::stdout::emit(&format!($($t)*))
    };
}
