//! One error type for the whole frontend: a one-line message and the exit code it
//! maps to (2 bad input, 3 the simulation failed, 130 interrupted).

use std::fmt;

/// Exit code of the `sdpd` binary.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Code {
    /// Bad input: usage, scene, file, checkpoint.
    Input = 2,
    /// The simulation failed (a core `StepError`), or an output could not be written
    /// while running.
    Sim = 3,
    /// Interrupted by Ctrl-C or SIGTERM.
    Interrupted = 130,
}

/// A failure with its exit code. The message is one line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Failure {
    /// Exit code.
    pub code: Code,
    /// One line naming the cause (field, value, allowed range where that applies).
    pub msg: String,
}

impl Failure {
    /// Bad input (exit 2).
    pub fn input(msg: impl Into<String>) -> Self {
        Failure {
            code: Code::Input,
            msg: one_line(msg.into()),
        }
    }

    /// Failed simulation or run-time I/O (exit 3).
    pub fn sim(msg: impl Into<String>) -> Self {
        Failure {
            code: Code::Sim,
            msg: one_line(msg.into()),
        }
    }

    /// Prefix the message with context (`"{ctx}: {msg}"`).
    pub fn context(mut self, ctx: impl fmt::Display) -> Self {
        self.msg = format!("{ctx}: {}", self.msg);
        self
    }
}

fn one_line(s: String) -> String {
    if s.contains('\n') {
        s.split_whitespace().collect::<Vec<_>>().join(" ")
    } else {
        s
    }
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.msg)
    }
}

impl std::error::Error for Failure {}

/// The larger of two floats (`f64::max` is banned workspace-wide for its signed
/// zeros; here only timings and counts go through it).
pub fn fmax(a: f64, b: f64) -> f64 {
    if a > b { a } else { b }
}

/// The cause of an error in words: the innermost error of its source chain (for
/// an I/O error inside an MCAP error, the operating system's words, e.g. `No space
/// left on device (os error 28)`), after the outer one when that adds something.
pub fn cause(e: &(dyn std::error::Error + 'static)) -> String {
    let mut inner = e;
    while let Some(s) = inner.source() {
        inner = s;
    }
    let (outer, deepest) = (e.to_string(), inner.to_string());
    if std::ptr::addr_eq(inner, e) || outer.starts_with("I/O error") {
        deepest
    } else {
        format!("{outer}: {deepest}")
    }
}

/// Result of the frontend.
pub type Result<T, E = Failure> = std::result::Result<T, E>;

/// Attach context to an I/O-like error as bad input (exit 2).
pub trait InputContext<T> {
    /// Map the error to a [`Failure::input`] with `ctx` in front.
    fn input(self, ctx: impl fmt::Display) -> Result<T>;
    /// Map the error to a [`Failure::sim`] with `ctx` in front.
    fn at_run(self, ctx: impl fmt::Display) -> Result<T>;
}

impl<T, E: fmt::Display> InputContext<T> for std::result::Result<T, E> {
    fn input(self, ctx: impl fmt::Display) -> Result<T> {
        self.map_err(|e| Failure::input(format!("{ctx}: {e}")))
    }
    fn at_run(self, ctx: impl fmt::Display) -> Result<T> {
        self.map_err(|e| Failure::sim(format!("{ctx}: {e}")))
    }
}

/// Attach context to a write error as a run failure (exit 3), with its cause in
/// words ([`cause`]).
pub trait WriteContext<T> {
    /// Map the error to a [`Failure::sim`] with `ctx` in front.
    fn written(self, ctx: impl fmt::Display) -> Result<T>;
}

impl<T, E: std::error::Error + 'static> WriteContext<T> for std::result::Result<T, E> {
    fn written(self, ctx: impl fmt::Display) -> Result<T> {
        self.map_err(|e| Failure::sim(format!("{ctx}: {}", cause(&e))))
    }
}
