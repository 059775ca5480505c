//! Printing that cannot fail a command: a closed pipe, a full log disk or a terminal that went
//! away never decides the fate of a run. `println!`/`eprintln!` panic when the write fails (Rust
//! ignores SIGPIPE, so a closed pipe is an EPIPE error, and they turn it into a panic, exit 101);
//! these write through the locked handle and drop the error. Every message of the application
//! goes through `say!` (standard output) or `note!` (standard error).

use std::fmt::Arguments;
use std::io::Write;

/// Writes one line to standard output; a failed write is ignored.
pub fn out_line(args: Arguments<'_>) {
    let mut out = std::io::stdout().lock();
    let _ = out.write_fmt(args).and_then(|_| out.write_all(b"\n")).and_then(|_| out.flush());
}

/// Writes text to standard output as it is (no newline added); a failed write is ignored.
pub fn out_text(text: &str) {
    let mut out = std::io::stdout().lock();
    let _ = out.write_all(text.as_bytes()).and_then(|_| out.flush());
}

/// Writes one line to standard error; a failed write is ignored.
pub fn err_line(args: Arguments<'_>) {
    let mut err = std::io::stderr().lock();
    let _ = err.write_fmt(args).and_then(|_| err.write_all(b"\n"));
}

/// A line on standard output (as `println!`, but a closed pipe is ignored).
#[macro_export]
macro_rules! say {
    ($($t:tt)*) => { $crate::console::out_line(format_args!($($t)*)) };
}

/// A line on standard error (as `eprintln!`, but a closed pipe is ignored).
#[macro_export]
macro_rules! note {
    ($($t:tt)*) => { $crate::console::err_line(format_args!($($t)*)) };
}
