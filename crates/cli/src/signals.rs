//! Ctrl-C and `kill` mid-write: the temporaries of writes in flight are removed before the
//! process ends, so a stopped command leaves nothing half-written and nothing beside its target
//! (a temporary left by a process killed outright is removed at the next write of that path:
//! `output::clean_stale`).
//!
//! SIGINT and SIGTERM are blocked in every thread from the start of `main` (threads started
//! later inherit the mask) and taken by one thread that waits for them with `sigwait`: it runs
//! ordinary code, so it may lock the list of temporaries and remove files, which a signal
//! handler may not. It ends the process as the signal would have: exit 128 + the signal.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The temporaries being written now (files and directories).
static IN_FLIGHT: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// A temporary in flight, removed from the list when dropped (after its rename, or after it
/// was removed on an error).
pub struct InFlight(PathBuf);

impl InFlight {
    pub fn new(path: &Path) -> InFlight {
        IN_FLIGHT.lock().unwrap_or_else(|p| p.into_inner()).push(path.to_path_buf());
        InFlight(path.to_path_buf())
    }
}

/// Runs `make`, which makes a listed temporary (or tries one and removes it again), while a
/// signal cannot end the process: the signal thread takes the list's lock and holds it to the
/// end, so a temporary is either not made yet, and never will be, or made and removed.
pub fn making<T>(make: impl FnOnce() -> T) -> T {
    let _listed = IN_FLIGHT.lock().unwrap_or_else(|p| p.into_inner());
    make()
}

impl Drop for InFlight {
    fn drop(&mut self) {
        let mut all = IN_FLIGHT.lock().unwrap_or_else(|p| p.into_inner());
        if let Some(k) = all.iter().position(|p| *p == self.0) {
            all.swap_remove(k);
        }
    }
}

/// Takes SIGINT and SIGTERM from here on (call first thing in `main`).
#[cfg(unix)]
pub fn install() {
    // SAFETY: a sigset_t is plain data; sigemptyset and sigaddset initialise it, and
    // pthread_sigmask only changes this thread's mask (inherited by the threads it starts).
    let set = unsafe {
        let mut set: libc::sigset_t = std::mem::zeroed();
        libc::sigemptyset(&mut set);
        libc::sigaddset(&mut set, libc::SIGINT);
        libc::sigaddset(&mut set, libc::SIGTERM);
        if libc::pthread_sigmask(libc::SIG_BLOCK, &set, std::ptr::null_mut()) != 0 {
            return;
        }
        set
    };
    let waiter = std::thread::Builder::new().name("signals".into()).spawn(move || {
        let mut sig: libc::c_int = 0;
        // SAFETY: `set` is an initialised signal set, `sig` a valid place for the answer.
        if unsafe { libc::sigwait(&set, &mut sig) } == 0 {
            // The lock is held to the end: no temporary is made meanwhile (`making`).
            let mut listed = IN_FLIGHT.lock().unwrap_or_else(|p| p.into_inner());
            for p in listed.drain(..) {
                remove(&p);
            }
            std::process::exit(128 + sig);
        }
    });
    if waiter.is_err() {
        // No thread to take them: let the signals end the process as they would have.
        // SAFETY: as above; unblocking the same set.
        unsafe { libc::pthread_sigmask(libc::SIG_UNBLOCK, &set, std::ptr::null_mut()) };
    }
}

/// Removes a temporary while its writer may still be adding to it: a file written into a
/// directory as it is being removed makes the removal fail (not empty), so it is removed again
/// until nothing is left (once it is gone, the writer's next write fails).
#[cfg(unix)]
fn remove(p: &Path) {
    for _ in 0..1000 {
        let _ = if p.is_dir() { std::fs::remove_dir_all(p) } else { std::fs::remove_file(p) };
        if std::fs::symlink_metadata(p).is_err() {
            return;
        }
    }
}

#[cfg(not(unix))]
pub fn install() {}
