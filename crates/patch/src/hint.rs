//! What to say when a name given on the command line is not the patch's: a mod beside the patch
//! that declares it, else the known name it is likely a typo of.

use crate::diag::closest;
use crate::input::read_text;
use crate::yaml;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The help for `name`, unknown to the patch read from `patch_file` whose names are `known`:
/// the mods in the patch's directory and its `mods/` that declare `name` (as a run input, a
/// parameter or a component they add), else the closest known name.
pub fn unknown_name_help<'a>(
    patch_file: &Path,
    name: &str,
    known: impl IntoIterator<Item = &'a str>,
) -> Option<String> {
    let declaring = mods_declaring(patch_file, name);
    if !declaring.is_empty() {
        let list: Vec<String> = declaring.iter().map(|p| format!("`--mod {}`", p.display())).collect();
        return Some(format!("`{name}` is declared by a mod: add {}", list.join(" or ")));
    }
    closest(name, known).map(|s| format!("did you mean `{s}`?"))
}

/// The mod files beside `patch_file` (in its directory and in its `mods/`) that declare `name`.
pub fn mods_declaring(patch_file: &Path, name: &str) -> Vec<PathBuf> {
    let dir = patch_file.parent().unwrap_or(Path::new(""));
    let mut found = Vec::new();
    for d in [dir.to_path_buf(), dir.join("mods")] {
        let Ok(entries) = std::fs::read_dir(&d) else { continue };
        let mut files: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "yaml" || x == "yml") && p != patch_file)
            .collect();
        files.sort();
        for f in files {
            if declares(&f, name) {
                found.push(f);
            }
        }
    }
    found
}

/// Whether the file is a mod (it has a `mod:` key) that declares `name`: a run input or
/// parameter, or a component it adds. Read as YAML only, so a mod with other mistakes still
/// answers.
fn declares(file: &Path, name: &str) -> bool {
    let Ok(text) = read_text(file, "a mod", 1 << 20) else { return false };
    let Ok(root) = yaml::parse(&text, &Arc::new(file.to_path_buf())) else { return false };
    root.get("mod").is_some()
        && ["inputs", "parameters", "add"].iter().any(|key| {
            root.get(key).and_then(|n| n.as_map()).is_some_and(|m| m.iter().any(|(k, _)| k.as_str() == Some(name)))
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_name_a_mod_declares_is_named_with_the_mod() {
        let dir = std::env::temp_dir().join(format!("patchboard-hint-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("mods")).unwrap();
        let patch = dir.join("p.yaml");
        std::fs::write(&patch, "name: p\ncomponents: {}\n").unwrap();
        std::fs::write(dir.join("mods/damp.yaml"), "mod: damp\ninputs:\n  a33: {default: 0.1}\n").unwrap();
        std::fs::write(dir.join("mods/other.yaml"), "mod: other\nadd:\n  pot40: {kind: pot, setting: 0.5}\n").unwrap();
        let help = unknown_name_help(&patch, "a33", ["A"]).unwrap();
        assert!(help.contains("mods/damp.yaml") && !help.contains("other"), "{help}");
        assert!(unknown_name_help(&patch, "pot40", ["A"]).unwrap().contains("other.yaml"));
        assert_eq!(unknown_name_help(&patch, "zz", ["A"]), None);
        assert_eq!(unknown_name_help(&patch, "pot1O", ["pot10"]).as_deref(), Some("did you mean `pot10`?"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
