//! Every output file goes through here. A regular file is written whole or not at all: into a
//! temporary beside it, then renamed over it; through any symlinks, so the link stays and its
//! target changes. A device, a FIFO or an open descriptor (`/dev/null`, `/dev/fd/3`) is
//! written in place, as `cat > PATH` would, and `/dev/stdout` is this process's standard
//! output, in order with what it prints. A temporary left by a killed process is removed.
//!
//! Every output path of a command is checked through [`Outputs`] before the work starts: its
//! directory made, a file of it probed, and the same file named twice refused.

use crate::Exit;
use anyhow::Context;
use std::collections::HashMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Where an output path's bytes land.
#[derive(Debug, Clone, PartialEq)]
enum Target {
    /// This process's standard output or error.
    Stdout,
    Stderr,
    /// A character device, a FIFO, a socket or a descriptor: opened and written as it is.
    InPlace(PathBuf),
    /// A regular file, or none yet: the end of any symlinks.
    File(PathBuf),
}

/// Follows `path` to what a write would reach.
fn resolve(path: &Path) -> std::io::Result<Target> {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        if let Some(fd) = descriptor(&p) {
            return Ok(match fd {
                1 => Target::Stdout,
                2 => Target::Stderr,
                _ => Target::InPlace(p),
            });
        }
        let meta = match std::fs::symlink_metadata(&p) {
            // Not there yet (or a file stands where its directory should be: said when the
            // directory is made).
            Err(e) if matches!(e.kind(), std::io::ErrorKind::NotFound | std::io::ErrorKind::NotADirectory) => {
                return Ok(Target::File(p))
            }
            Err(e) => return Err(e),
            Ok(m) => m,
        };
        let kind = meta.file_type();
        if kind.is_symlink() {
            let to = std::fs::read_link(&p)?;
            p = if to.is_absolute() { to } else { p.parent().unwrap_or(Path::new(".")).join(to) };
            continue;
        }
        if kind.is_file() {
            return Ok(Target::File(p));
        }
        if kind.is_dir() {
            return Err(std::io::Error::other("that is a directory; name a file inside it"));
        }
        #[cfg(unix)]
        if std::os::unix::fs::FileTypeExt::is_block_device(&kind) {
            return Err(std::io::Error::other("that is a disk device; name a file"));
        }
        return Ok(Target::InPlace(p));
    }
    Err(std::io::Error::other("too many levels of symbolic links"))
}

/// The descriptor a path names: `/dev/stdout`, `/dev/stderr`, `/dev/fd/N`, `/proc/self/fd/N`.
fn descriptor(p: &Path) -> Option<u32> {
    match p.to_str()? {
        "/dev/stdout" => Some(1),
        "/dev/stderr" => Some(2),
        s => s.strip_prefix("/dev/fd/").or_else(|| s.strip_prefix("/proc/self/fd/"))?.parse().ok(),
    }
}

/// `.NAME.PID.tmp` beside `target`.
fn temporary(target: &Path) -> PathBuf {
    let name = target.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    dir_of(target).join(format!(".{name}.{}.tmp", std::process::id()))
}

fn dir_of(path: &Path) -> &Path {
    path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."))
}

/// Writes what `fill` writes to `path` (see the module for where it lands).
pub fn write_atomic(path: &Path, fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> anyhow::Result<()> {
    let fail = || format!("cannot write {}", path.display());
    match resolve(path).with_context(fail)? {
        Target::Stdout => {
            let mut bytes = Vec::new();
            fill(&mut bytes).with_context(fail)?;
            crate::console::write_bytes(&bytes);
            Ok(())
        }
        Target::Stderr => {
            let mut err = std::io::stderr().lock();
            fill(&mut err).and_then(|()| err.flush()).with_context(fail)
        }
        Target::InPlace(p) => {
            let f = std::fs::OpenOptions::new().write(true).open(&p).with_context(fail)?;
            let mut w = std::io::BufWriter::new(f);
            fill(&mut w).and_then(|()| w.flush()).with_context(fail)
        }
        Target::File(target) => {
            let dir = dir_of(&target);
            clean_stale(dir);
            let tmp = temporary(&target);
            let _in_flight = crate::signals::InFlight::new(&tmp);
            let result = (|| -> std::io::Result<()> {
                let mut f = std::io::BufWriter::new(crate::signals::making(|| std::fs::File::create(&tmp))?);
                fill(&mut f)?;
                let f = f.into_inner().map_err(|e| e.into_error())?;
                if let Ok(old) = std::fs::metadata(&target) {
                    f.set_permissions(old.permissions())?;
                }
                f.sync_all()?;
                std::fs::rename(&tmp, &target)
            })();
            if result.is_err() {
                let _ = std::fs::remove_file(&tmp);
            }
            result.with_context(fail)
        }
    }
}

/// Writes `bytes` to `path`, as [`write_atomic`].
pub fn write_bytes(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    write_atomic(path, |w| w.write_all(bytes))
}

/// The output paths of one command, checked together before the work starts.
#[derive(Debug, Default)]
pub struct Outputs {
    /// Each regular file named so far (its directory resolved) and the option that named it.
    files: HashMap<PathBuf, String>,
    /// The files the command reads: none may be written over.
    inputs: Vec<PathBuf>,
    /// The same files as (device, inode): a hard link to an input is the input.
    inodes: Vec<(u64, u64)>,
}

/// A file's (device, inode), where the platform has them.
fn inode(path: &Path) -> Option<(u64, u64)> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        std::fs::metadata(path).ok().map(|m| (m.dev(), m.ino()))
    }
    #[cfg(not(unix))]
    {
        let _ = path;
        None
    }
}

impl Outputs {
    pub fn new() -> Self {
        Outputs::default()
    }

    /// A file the command reads (the patch, a mod): an output that names it is refused.
    pub fn reads(mut self, path: &Path) -> Self {
        if let Ok(p) = path.canonicalize() {
            self.inputs.push(p);
        }
        self.inodes.extend(inode(path));
        self
    }

    /// Makes ready to write the file `path` (named by the option `what`, e.g. `--csv`): its
    /// directory is made as needed and a temporary file tried in it; a directory, a disk, a
    /// directory that cannot be made or written, a file named twice or one the command reads
    /// is explained and exits 2, before any run.
    pub fn file(&mut self, path: &Path, what: &str) -> anyhow::Result<()> {
        if path.file_name().is_none() {
            return refuse(format!("{what} {}: name a file", path.display()));
        }
        let target = match resolve(path) {
            Ok(t) => t,
            Err(e) => return refuse(format!("{what} {}: {e}", path.display())),
        };
        let Target::File(target) = target else { return Ok(()) };
        let dir = dir_of(&target);
        make_dir(dir, what, path)?;
        let key = dir.canonicalize().unwrap_or_else(|_| dir.to_path_buf()).join(target.file_name().unwrap_or_default());
        if let Some(other) = self.files.get(&key) {
            return refuse(format!(
                "{what} {} names the file {other} writes too: give each output its own file",
                path.display()
            ));
        }
        if self.inputs.contains(&key) || inode(&key).is_some_and(|i| self.inodes.contains(&i)) {
            return refuse(format!("{what} {}: that is a file the command reads; name another", path.display()));
        }
        if let Err(e) = probe(&target) {
            return refuse(format!("{what} {}: cannot write in {}: {e}", path.display(), dir.display()));
        }
        self.files.insert(key, what.to_string());
        Ok(())
    }

    /// Makes ready the directory `dir` for `what` (e.g. `--out`): created as needed; a file
    /// there, or a directory that cannot be made, is explained and exits 2.
    pub fn dir(&mut self, dir: &Path, what: &str) -> anyhow::Result<()> {
        if dir.exists() && !dir.is_dir() {
            return refuse(format!("{what} {}: that is a file, not a directory", dir.display()));
        }
        make_dir(dir, what, dir)
    }
}

/// Creates and removes the temporary the write of `target` would use.
fn probe(target: &Path) -> std::io::Result<()> {
    let tmp = temporary(target);
    std::fs::OpenOptions::new().write(true).create_new(true).open(&tmp)?;
    std::fs::remove_file(&tmp)
}

fn make_dir(dir: &Path, what: &str, path: &Path) -> anyhow::Result<()> {
    if let Err(e) = std::fs::create_dir_all(dir) {
        let why = if e.kind() == std::io::ErrorKind::AlreadyExists || dir.ancestors().any(Path::is_file) {
            "a file stands where a directory should be".to_string()
        } else {
            e.to_string()
        };
        return refuse(format!("{what} {}: cannot make the directory {}: {why}", path.display(), dir.display()));
    }
    Ok(())
}

fn refuse(message: String) -> anyhow::Result<()> {
    errln!("error: {message}");
    Err(Exit(2).into())
}

/// Removes what patchboard processes that no longer run left in `dir`: temporaries of files
/// (`.NAME.PID.tmp`) and of directories written as a unit (`.NAME.tmp-PID`, `.NAME.old-PID`).
/// Each directory is looked through once per process.
pub fn clean_stale(dir: &Path) {
    static CLEANED: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
    let key = dir.canonicalize().unwrap_or_else(|_| dir.to_path_buf());
    match CLEANED.lock() {
        Ok(mut done) if !done.contains(&key) => done.push(key),
        _ => return,
    }
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for e in entries.filter_map(|e| e.ok()) {
        let f = e.file_name().to_string_lossy().into_owned();
        if let Some(pid) = stale_pid(&f) {
            if pid != std::process::id() && !alive(pid) {
                let p = e.path();
                let _ = if p.is_dir() { std::fs::remove_dir_all(&p) } else { std::fs::remove_file(&p) };
            }
        }
    }
}

/// The process id in a temporary's name, when it is one of ours.
fn stale_pid(file: &str) -> Option<u32> {
    let rest = file.strip_prefix('.')?;
    let (name, tail) = match rest.strip_suffix(".tmp") {
        Some(r) => r.rsplit_once('.')?,
        None => rest.rsplit_once(".tmp-").or_else(|| rest.rsplit_once(".old-"))?,
    };
    if name.is_empty() || tail.is_empty() || !tail.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    tail.parse().ok()
}

#[cfg(unix)]
fn alive(pid: u32) -> bool {
    let Ok(pid) = libc::pid_t::try_from(pid) else { return false };
    // SAFETY: signal 0 only asks whether the process exists.
    unsafe { libc::kill(pid, 0) == 0 || std::io::Error::last_os_error().raw_os_error() == Some(libc::EPERM) }
}

#[cfg(not(unix))]
fn alive(_: u32) -> bool {
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_resolve_to_where_the_bytes_land() {
        assert_eq!(resolve(Path::new("/dev/stdout")).unwrap(), Target::Stdout);
        assert_eq!(resolve(Path::new("/proc/self/fd/2")).unwrap(), Target::Stderr);
        assert_eq!(resolve(Path::new("/dev/null")).unwrap(), Target::InPlace("/dev/null".into()));
        let dir = tempfile::tempdir().unwrap();
        let (link, file) = (dir.path().join("link.csv"), dir.path().join("sub/file.csv"));
        std::os::unix::fs::symlink("sub/file.csv", &link).unwrap();
        assert_eq!(resolve(&link).unwrap(), Target::File(dir.path().join("sub/file.csv")));
        assert_eq!(resolve(&file).unwrap(), Target::File(file));
        assert!(resolve(dir.path()).is_err());
    }

    #[test]
    fn only_our_temporaries_are_stale() {
        assert_eq!(stale_pid(".fig5.csv.4242.tmp"), Some(4242));
        assert_eq!(stale_pid(".recordings.tmp-17"), Some(17));
        assert_eq!(stale_pid(".diagnosis.old-9"), Some(9));
        for other in ["fig5.csv", ".fig5.csv.tmp", ".4242.tmp", ".x.12a.tmp", ".vimrc", ".x.tmp-"] {
            assert_eq!(stale_pid(other), None, "{other}");
        }
    }
}
