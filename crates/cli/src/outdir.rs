//! Directories written as a unit (a recording set, a diagnosis report): every file into a
//! fresh temporary directory beside the target, then swapped in, so that a kill, a full disk
//! or a failure leaves the previous directory whole. On Linux the swap is one atomic
//! `renameat2(RENAME_EXCHANGE)`; elsewhere two renames.
//!
//! A directory is only ever replaced when it holds nothing but what the command writes, so a
//! wrong `--out` cannot take a user's files with it; that is checked, and the temporary
//! directory tried, before any work starts. An `--out` that is a symlink is written where it
//! points, and stays a link.

use anyhow::{bail, Context};
use std::path::{Path, PathBuf};

/// Whether `dir` may be written: it does not exist (and its parent can hold it), or it is a
/// directory of files `owned` recognises. Call before the work, so a bad `--out` fails fast.
pub fn check(dir: &Path, owned: &dyn Fn(&str) -> bool, what: &str) -> anyhow::Result<()> {
    let dir = &resolved(dir)?;
    match std::fs::metadata(dir) {
        Ok(m) if !m.is_dir() => bail!("{} is not a directory: name a directory for {what}", dir.display()),
        Ok(_) => {
            let strangers: Vec<String> = std::fs::read_dir(dir)
                .with_context(|| format!("cannot read {}", dir.display()))?
                .filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| !owned(n))
                .collect();
            if !strangers.is_empty() {
                bail!(
                    "{} holds files that are not {what} ({}): choose another directory, or empty it",
                    dir.display(),
                    strangers.iter().take(5).cloned().collect::<Vec<_>>().join(", ")
                );
            }
        }
        Err(_) => {
            let parent = parent(dir);
            std::fs::create_dir_all(&parent).with_context(|| format!("cannot create {}", parent.display()))?;
        }
    }
    let tmp = temporary(dir);
    crate::signals::making(|| std::fs::create_dir(&tmp).and_then(|()| std::fs::remove_dir(&tmp)))
        .with_context(|| format!("cannot write {} beside {}", tmp.display(), dir.display()))
}

/// Where `dir` is: the end of its symlinks when it is one, and named (`.` is the directory
/// it stands for).
fn resolved(dir: &Path) -> anyhow::Result<PathBuf> {
    match std::fs::symlink_metadata(dir) {
        Ok(m) if m.file_type().is_symlink() || dir.file_name().is_none() => {
            dir.canonicalize().with_context(|| format!("{} leads nowhere", dir.display()))
        }
        _ => Ok(dir.to_path_buf()),
    }
}

fn parent(dir: &Path) -> PathBuf {
    dir.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new(".")).to_path_buf()
}

/// `.NAME.tmp-PID` beside `dir`.
fn temporary(dir: &Path) -> PathBuf {
    let name = dir.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "out".into());
    parent(dir).join(format!(".{name}.tmp-{}", std::process::id()))
}

/// Writes `files` (name, bytes) as the whole content of `dir`.
pub fn write(dir: &Path, files: &[(String, Vec<u8>)]) -> anyhow::Result<()> {
    for (i, (f, _)) in files.iter().enumerate() {
        let plain = !f.is_empty() && !f.starts_with('.') && !f.contains(['/', '\\']);
        if !plain || files[..i].iter().any(|(g, _)| g == f) {
            bail!(
                "cannot write {}: `{f}` is no file name of its own (empty, hidden, a path, or given twice)",
                dir.display()
            );
        }
    }
    let dir = &resolved(dir)?;
    crate::output::clean_stale(&parent(dir));
    let tmp = temporary(dir);
    let _in_flight = crate::signals::InFlight::new(&tmp);
    let result = (|| -> std::io::Result<()> {
        crate::signals::making(|| std::fs::create_dir_all(&tmp))?;
        for (f, bytes) in files {
            let path = tmp.join(f);
            std::fs::write(&path, bytes)?;
            std::fs::File::open(&path)?.sync_all()?;
        }
        std::fs::File::open(&tmp)?.sync_all()?;
        Ok(())
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_dir_all(&tmp);
        return Err(e).with_context(|| format!("cannot write {}", dir.display()));
    }
    swap_in(&tmp, dir).with_context(|| format!("cannot put {} in place", dir.display()))
}

#[cfg(target_os = "linux")]
fn exchange(a: &Path, b: &Path) -> std::io::Result<()> {
    use std::os::unix::ffi::OsStrExt;
    let ca = std::ffi::CString::new(a.as_os_str().as_bytes()).map_err(std::io::Error::other)?;
    let cb = std::ffi::CString::new(b.as_os_str().as_bytes()).map_err(std::io::Error::other)?;
    // SAFETY: two valid NUL-terminated paths; renameat2 reads them and touches nothing else.
    let r = unsafe { libc::renameat2(libc::AT_FDCWD, ca.as_ptr(), libc::AT_FDCWD, cb.as_ptr(), libc::RENAME_EXCHANGE) };
    if r == 0 {
        Ok(())
    } else {
        Err(std::io::Error::last_os_error())
    }
}

#[cfg(not(target_os = "linux"))]
fn exchange(_: &Path, _: &Path) -> std::io::Result<()> {
    Err(std::io::Error::other("no atomic exchange here"))
}

/// Puts the finished `tmp` where `dir` is, `dir`'s old content removed after.
fn swap_in(tmp: &Path, dir: &Path) -> std::io::Result<()> {
    if !dir.exists() {
        return std::fs::rename(tmp, dir);
    }
    if exchange(tmp, dir).is_ok() {
        return std::fs::remove_dir_all(tmp); // now the old content
    }
    let old = tmp.with_file_name(format!(
        ".{}.old-{}",
        dir.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default(),
        std::process::id()
    ));
    std::fs::rename(dir, &old)?;
    std::fs::rename(tmp, dir)?;
    std::fs::remove_dir_all(old)
}
