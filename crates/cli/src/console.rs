//! Standard output and error that never end the work: `println!` panics when the reader has
//! gone (`patchboard run … | head -1`) or the disk is full (`kinds > /dev/full`), and the
//! default SIGPIPE kills the process before it writes its files. Here a failed write is kept,
//! later printing is skipped, and `main` reports it once the command has finished: a reader
//! that went away is no error; any other failure is, with exit 1.

use std::io::{self, Write};
use std::sync::Mutex;

/// The first failure writing to standard output.
static FAILED: Mutex<Option<io::Error>> = Mutex::new(None);

fn failed() -> bool {
    FAILED.lock().map(|f| f.is_some()).unwrap_or(true)
}

/// Writes to standard output, unless an earlier write failed; a failure is kept for `finish`.
pub fn write_out(args: std::fmt::Arguments) {
    if failed() {
        return;
    }
    if let Err(e) = io::stdout().lock().write_fmt(args) {
        keep(e);
    }
}

/// Writes bytes to standard output (a `--csv /dev/stdout`), as [`write_out`].
pub fn write_bytes(bytes: &[u8]) {
    if failed() {
        return;
    }
    let mut out = io::stdout().lock();
    if let Err(e) = out.write_all(bytes).and_then(|()| out.flush()) {
        keep(e);
    }
}

/// Writes to standard error; a failure there has nowhere to be told, so it is dropped.
pub fn write_err(args: std::fmt::Arguments) {
    let _ = io::stderr().lock().write_fmt(args);
}

fn keep(e: io::Error) {
    if let Ok(mut f) = FAILED.lock() {
        f.get_or_insert(e);
    }
}

/// Flushes standard output; the failure to report, if there was one that matters.
pub fn finish() -> Option<io::Error> {
    if !failed() {
        if let Err(e) = io::stdout().lock().flush() {
            keep(e);
        }
    }
    let e = FAILED.lock().ok()?.take()?;
    (e.kind() != io::ErrorKind::BrokenPipe).then_some(e)
}

/// `println!` to standard output, never panicking (see the module).
macro_rules! outln {
    () => { $crate::console::write_out(format_args!("\n")) };
    ($($t:tt)*) => { $crate::console::write_out(format_args!("{}\n", format_args!($($t)*))) };
}

/// `print!` to standard output, never panicking.
macro_rules! out {
    ($($t:tt)*) => { $crate::console::write_out(format_args!($($t)*)) };
}

/// `eprintln!`, never panicking.
macro_rules! errln {
    ($($t:tt)*) => { $crate::console::write_err(format_args!("{}\n", format_args!($($t)*))) };
}
