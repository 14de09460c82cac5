//! ARCHITECTURE.md's invariants, held against the code: no circle between the files of a crate,
//! each crate depending only on those below it, the commands of the CLI apart, one reader of
//! input files, and generic crates that know no system.

use crate::support::root;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// A crate's source files by module path (`jit::emitter`; `""` for `lib.rs`), their code
/// without comments and without the unit tests at their end.
fn modules(src: &Path) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    let mut stack = vec![src.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|x| x == "rs") {
                let rel = path.strip_prefix(src).unwrap().with_extension("");
                let mut parts: Vec<String> = rel.iter().map(|p| p.to_string_lossy().into_owned()).collect();
                if matches!(parts.last().map(String::as_str), Some("mod" | "lib" | "main")) {
                    parts.pop();
                }
                out.insert(parts.join("::"), code(&std::fs::read_to_string(&path).unwrap()));
            }
        }
    }
    out
}

/// The code of a file: comment lines dropped, and the `#[cfg(test)]` module at its end.
fn code(text: &str) -> String {
    let body = text.split("#[cfg(test)]").next().unwrap_or("");
    body.lines().filter(|l| !l.trim_start().starts_with("//")).collect::<Vec<_>>().join("\n")
}

/// Every path a file names from `crate::` or `super::`, as segments from the crate root
/// (`use crate::{a, b::c}` gives `a` and `b::c`).
fn paths_named(module: &str, code: &str) -> Vec<Vec<String>> {
    let ident = |s: &str| -> (String, usize) {
        let n = s.find(|c: char| !(c.is_alphanumeric() || c == '_')).unwrap_or(s.len());
        (s[..n].to_string(), n)
    };
    let mut out = Vec::new();
    for (anchor, base) in [("crate::", Vec::new()), ("super::", parent(module))] {
        for (at, _) in code.match_indices(anchor) {
            if at > 0 && code[..at].ends_with(|c: char| c.is_alphanumeric() || c == '_' || c == ':') {
                continue; // `self::super::`, `patchboard_x::crate::` …
            }
            let rest = &code[at + anchor.len()..];
            let heads: Vec<&str> = match rest.strip_prefix('{') {
                Some(group) => group.split('}').next().unwrap_or("").split(',').map(str::trim).collect(),
                None => vec![rest],
            };
            for head in heads {
                let mut segs = base.clone();
                let mut s = head;
                loop {
                    let (name, n) = ident(s);
                    if name.is_empty() {
                        break;
                    }
                    segs.push(name);
                    match s[n..].strip_prefix("::") {
                        Some(more) => s = more,
                        None => break,
                    }
                }
                out.push(segs);
            }
        }
    }
    out
}

fn parent(module: &str) -> Vec<String> {
    let mut parts: Vec<String> = module.split("::").filter(|s| !s.is_empty()).map(String::from).collect();
    parts.pop();
    parts
}

/// Which files each file imports: the longest module a named path starts with, leaving out the
/// file itself and its own ancestors (the module that declares a file holds what its children
/// share, and names them to declare them).
fn imports(files: &BTreeMap<String, String>) -> BTreeMap<String, BTreeSet<String>> {
    files
        .iter()
        .map(|(m, code)| {
            let deps = paths_named(m, code)
                .into_iter()
                .filter_map(|segs| (1..=segs.len()).rev().map(|k| segs[..k].join("::")).find(|c| files.contains_key(c)))
                .filter(|c| c != m && !m.starts_with(&format!("{c}::")))
                .collect();
            (m.clone(), deps)
        })
        .collect()
}

/// The strongly connected groups of more than one file (Tarjan's algorithm).
fn circles(graph: &BTreeMap<String, BTreeSet<String>>) -> Vec<Vec<String>> {
    struct Walk<'g> {
        graph: &'g BTreeMap<String, BTreeSet<String>>,
        index: BTreeMap<&'g str, usize>,
        low: BTreeMap<&'g str, usize>,
        stack: Vec<&'g str>,
        found: Vec<Vec<String>>,
    }
    impl<'g> Walk<'g> {
        fn visit(&mut self, v: &'g str) {
            let i = self.index.len();
            self.index.insert(v, i);
            self.low.insert(v, i);
            self.stack.push(v);
            for w in self.graph.get(v).into_iter().flatten() {
                if !self.index.contains_key(w.as_str()) {
                    self.visit(w);
                    let lw = self.low[w.as_str()];
                    self.low.insert(v, self.low[v].min(lw));
                } else if self.stack.contains(&w.as_str()) {
                    let iw = self.index[w.as_str()];
                    self.low.insert(v, self.low[v].min(iw));
                }
            }
            if self.low[v] == self.index[v] {
                let mut group = Vec::new();
                while let Some(w) = self.stack.pop() {
                    group.push(w.to_string());
                    if w == v {
                        break;
                    }
                }
                if group.len() > 1 {
                    group.sort();
                    self.found.push(group);
                }
            }
        }
    }
    let mut walk = Walk { graph, index: BTreeMap::new(), low: BTreeMap::new(), stack: Vec::new(), found: Vec::new() };
    for v in graph.keys() {
        if !walk.index.contains_key(v.as_str()) {
            walk.visit(v);
        }
    }
    walk.found
}

fn crates() -> Vec<(String, PathBuf)> {
    let mut out: Vec<(String, PathBuf)> = std::fs::read_dir(root().join("crates"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.join("Cargo.toml").exists())
        .map(|p| (p.file_name().unwrap().to_string_lossy().into_owned(), p))
        .collect();
    out.sort();
    out
}

#[test]
fn no_file_imports_one_that_imports_it_back() {
    let mut found = Vec::new();
    for (name, dir) in crates() {
        let files = modules(&dir.join("src"));
        for group in circles(&imports(&files)) {
            found.push(format!("crates/{name}: {}", group.join(" ↔ ")));
        }
    }
    assert!(found.is_empty(), "files that import each other (move what they share below them):\n{}", found.join("\n"));
}

#[test]
fn the_circle_finder_finds_a_circle_and_ignores_a_parent() {
    let files: BTreeMap<String, String> = [
        ("", "mod a; mod b; mod c;"),
        ("a", "use crate::b::X;"),
        ("b", "use crate::{c::Y, d};"),
        ("c", "fn f() { crate::a::g() }"),
        ("d", "pub mod e;"),
        ("d::e", "use super::Shared;"),
    ]
    .into_iter()
    .map(|(m, c)| (m.to_string(), code(c)))
    .collect();
    let graph = imports(&files);
    assert_eq!(graph["b"], BTreeSet::from(["c".to_string(), "d".to_string()]));
    assert!(graph["d::e"].is_empty(), "a child naming its parent is no import");
    assert_eq!(circles(&graph), [["a", "b", "c"]]);
}

/// The crates of the workspace that each crate's `[dependencies]` names.
fn dependencies(dir: &Path) -> BTreeSet<String> {
    let toml = std::fs::read_to_string(dir.join("Cargo.toml")).unwrap();
    let section = toml.split("[dependencies]").nth(1).unwrap_or("").split("\n[").next().unwrap_or("");
    section
        .lines()
        .filter_map(|l| l.split(['=', '.']).next())
        .map(str::trim)
        .filter(|n| !n.is_empty() && !n.starts_with('#'))
        .map(String::from)
        .collect()
}

#[test]
fn each_crate_depends_only_on_those_below_it() {
    // Bottom up: patch, plot and thesis stand on nothing of ours; the engine on the patch; the
    // diagnosis on the patch, the engine and the plot; the CLI on everything.
    let allowed: BTreeMap<&str, &[&str]> = BTreeMap::from([
        ("patch", &[][..]),
        ("plot", &[][..]),
        ("thesis", &[][..]),
        ("engine", &["patchboard-patch"][..]),
        ("diagnose", &["patchboard-patch", "patchboard-engine", "patchboard-plot"][..]),
        ("cli", &["patchboard-patch", "patchboard-engine", "patchboard-plot", "patchboard-diagnose"][..]),
    ]);
    for (name, dir) in crates() {
        let ours: BTreeSet<String> = dependencies(&dir).into_iter().filter(|d| d.starts_with("patchboard")).collect();
        let Some(may) = allowed.get(name.as_str()) else {
            panic!("crates/{name} is not in the layering: add it here and to ARCHITECTURE.md")
        };
        let beyond: Vec<&String> = ours.iter().filter(|d| !may.contains(&d.as_str())).collect();
        assert!(beyond.is_empty(), "crates/{name} depends on {beyond:?}, which stand above it or beside it");
    }
    // Only the plot crate draws, only the engine compiles native code.
    for (name, dir) in crates() {
        let deps = dependencies(&dir);
        assert_eq!(deps.contains("plotters"), name == "plot", "crates/{name}: plotters");
        assert_eq!(deps.iter().any(|d| d.starts_with("cranelift")), name == "engine", "crates/{name}: cranelift");
    }
}

#[test]
fn the_commands_of_the_cli_never_import_each_other() {
    let files = modules(&root().join("crates/cli/src"));
    let graph = imports(&files);
    let commands = ["compare", "sweep", "diagnose"];
    for c in commands {
        let named: Vec<&String> =
            graph[c].iter().filter(|d| commands.contains(&d.as_str()) || *d == "commands").collect();
        assert!(named.is_empty(), "crates/cli/src/{c}.rs imports {named:?}: shared steps belong in setup.rs");
    }
}

#[test]
fn only_the_input_module_opens_an_input_file() {
    // outdir.rs opens the directories it writes, to sync them: output, not input.
    let readers = ["read_to_string(", "fs::read(", "File::open("];
    let mut found = Vec::new();
    for (name, dir) in crates() {
        for (m, code) in modules(&dir.join("src")) {
            let exempt = (name == "patch" && m == "input") || (name == "cli" && m == "outdir");
            for r in readers.iter().filter(|r| !exempt && code.contains(**r)) {
                found.push(format!("crates/{name} {m}: {r}"));
            }
        }
    }
    assert!(found.is_empty(), "inputs read around patchboard_patch::input (read_text, read_named): {found:?}");
}

#[test]
fn the_generic_crates_know_no_steering_gear() {
    let ids = ["theta_dot", "\"p_l\"", "pot10", "int25", "speed_ratio", "theta0", "T_Fmax", "rate_damping"];
    let mut found = Vec::new();
    for name in ["patch", "engine", "plot", "diagnose"] {
        for (m, code) in modules(&root().join("crates").join(name).join("src")) {
            found.extend(ids.iter().filter(|id| code.contains(**id)).map(|id| format!("crates/{name} {m}: {id}")));
        }
    }
    assert!(found.is_empty(), "the steering gear named in a generic crate's code: {found:?}");
}
