//! Paths written into a file that names another (a recording set's `patch:`, an extended
//! patch's `base:` and `mods:`): relative to the directory the file will stand in, as every
//! path inside a patch or a manifest is read.

use std::path::{Component, Path, PathBuf};

/// `to` as seen from the directory `from_dir`, both resolved (symlinks followed); `from_dir`
/// need not exist yet. The absolute path when they share nothing but the root, or when either
/// cannot be resolved.
pub fn relative_path(from_dir: &Path, to: &Path) -> String {
    let (Some(a), Ok(b)) = (resolved(from_dir), to.canonicalize()) else { return to.display().to_string() };
    let (ac, bc): (Vec<_>, Vec<_>) = (a.components().collect(), b.components().collect());
    let common = ac.iter().zip(&bc).take_while(|(x, y)| x == y).count();
    if common <= 1 {
        return b.display().to_string(); // nothing shared but the root: the absolute path reads best
    }
    let mut p = PathBuf::new();
    for _ in common..ac.len() {
        p.push("..");
    }
    for c in &bc[common..] {
        p.push(c);
    }
    p.display().to_string()
}

/// `dir` resolved as `canonicalize` would, though it need not exist: its nearest existing
/// ancestor resolved, and the rest appended.
fn resolved(dir: &Path) -> Option<PathBuf> {
    let abs = std::path::absolute(dir).ok()?;
    let mut rest = Vec::new();
    let mut at = abs.as_path();
    loop {
        if let Ok(mut out) = at.canonicalize() {
            for part in rest.iter().rev() {
                match part {
                    Component::ParentDir => {
                        out.pop();
                    }
                    Component::CurDir => {}
                    other => out.push(other.as_os_str()),
                }
            }
            return Some(out);
        }
        rest.push(at.components().next_back()?);
        at = at.parent()?;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_to_a_directory_not_made_yet() {
        let dir = std::env::temp_dir().join(format!("patchboard-paths-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("a")).unwrap();
        std::fs::write(dir.join("a/p.yaml"), "").unwrap();
        assert_eq!(relative_path(&dir.join("new/out"), &dir.join("a/p.yaml")), "../../a/p.yaml");
        assert_eq!(relative_path(&dir.join("a"), &dir.join("a/p.yaml")), "p.yaml");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
