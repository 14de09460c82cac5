//! Modifications: a file that adds components to a base patch and rewires its inputs.
//!
//! ```yaml
//! mod: fig10-viscous-damping
//! description: negative feedback of θ̇ across integrator 25 through pot 33
//! inputs:  {a33: 0.005}                       # new run inputs (a value already set is kept)
//! parameters: {rho: {value: 64, unit: lbm/ft^3}}
//! add:     {pot33: {kind: pot, input: int25, expression: a33}}
//! connect: {int25: [pot33*10]}                # appended to the inputs of existing components
//! set:     {pot31: {setting: 0.3}}            # fields of existing components replaced (`~` removes one)
//! remove:  [sw_friction]
//! pens:    [{id: t_d, signal: sum40, full_scale: 1e6, unit: in-lbf}]
//! ```
//!
//! Every reference to a component the patch does not have is an error, located in the mod.
//!
//! A hypothesis of the diagnosis is a mod whose run inputs declare `range: [lo, hi]` and
//! `neutral:` (the value at which the mod leaves the patch as it is), with a one-sentence
//! `physics:`.

use crate::diag::{closest, Diagnostic, Diagnostics};
use crate::fields::{check_keys, expect_map, text};
use crate::input::{read_text, TEXT_LIMIT};
use crate::patch::{Component, Patch, RunInput};
use crate::yaml::{self, Node, Value};
use std::path::{Path, PathBuf};
use std::sync::Arc;

const MOD_KEYS: &[&str] = &[
    "mod",
    "title",
    "description",
    "physics",
    "source",
    "inputs",
    "parameters",
    "add",
    "connect",
    "set",
    "remove",
    "pens",
];

/// A modification read from its file, ready to apply to any number of patches.
#[derive(Debug, Clone, PartialEq)]
pub struct ModFile {
    pub name: String,
    pub title: Option<String>,
    pub description: Option<String>,
    /// What the modification stands for, in one sentence (a hypothesis's physics).
    pub physics: Option<String>,
    pub path: PathBuf,
    root: Node,
}

impl ModFile {
    pub fn load(path: &Path) -> Result<ModFile, Diagnostics> {
        Self::parse(&read_text(path, "the mod", TEXT_LIMIT)?, path)
    }

    /// Reads a mod from text; `path` names it in messages and anchors its relative paths.
    pub fn parse(text_in: &str, path: &Path) -> Result<ModFile, Diagnostics> {
        let file = Arc::new(path.to_path_buf());
        let mut diags = Diagnostics::default();
        let Some(root) = yaml::read(text_in, &file, &mut diags) else { return Err(diags) };
        if expect_map(&root, "a mod file", &mut diags).is_none() {
            return Err(diags);
        }
        check_keys(&root, MOD_KEYS, "a mod", None, &mut diags);
        if let Some((b, _)) = root.as_map().and_then(|m| m.iter().find(|(k, _)| k.as_str() == Some("base"))) {
            diags.0.retain(|d| d.location != b.location);
            diags.push(
                Diagnostic::new(b.location.clone(), "a mod has no `base`: it applies to the patch it is given with")
                    .help("apply it with `--mod FILE` or list it under a patch's `mods:`; `base:` belongs in a patch"),
            );
        }
        if !diags.is_empty() {
            return Err(diags);
        }
        let s = |key: &str| root.get(key).and_then(|n| n.as_str()).map(str::to_string);
        Ok(ModFile {
            name: s("mod")
                .unwrap_or_else(|| path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default()),
            title: s("title"),
            description: s("description"),
            physics: s("physics"),
            path: path.to_path_buf(),
            root,
        })
    }

    /// The run inputs the mod declares, with their ranges and neutral values.
    pub fn inputs(&self) -> Result<Vec<RunInput>, Diagnostics> {
        let mut scratch = Patch::empty(&self.path);
        let mut diags = Diagnostics::default();
        if let Some(p) = self.root.get("parameters") {
            scratch.add_parameters(p, &mut diags);
        }
        if let Some(i) = self.root.get("inputs") {
            scratch.read_inputs(i, false, &mut diags);
        }
        diags.into_result(scratch.inputs)
    }

    /// Where a key of the mod stands (for messages about the mod as a whole).
    pub fn location_of(&self, key: &str) -> crate::Location {
        self.root
            .as_map()
            .and_then(|m| m.iter().find(|(k, _)| k.as_str() == Some(key)))
            .map_or_else(|| crate::Location::file_start(&self.path), |(k, _)| k.location.clone())
    }
}

impl Patch {
    /// Applies a modification file; all its mistakes are reported together.
    pub fn apply_mod(&mut self, path: &Path) -> Result<(), Diagnostics> {
        self.apply(&ModFile::load(path)?)
    }

    /// Applies a modification already read; all its mistakes are reported together.
    pub fn apply(&mut self, m: &ModFile) -> Result<(), Diagnostics> {
        let (root, name) = (&m.root, m.name.clone());
        let mut diags = Diagnostics::default();
        if let Some(p) = root.get("parameters") {
            self.add_parameters(p, &mut diags);
        }
        if let Some(i) = root.get("inputs") {
            self.read_inputs(i, false, &mut diags);
        }
        if let Some(remove) = root.get("remove") {
            for item in remove.as_seq().unwrap_or(std::slice::from_ref(remove)) {
                let Some(id) = self.existing(item, "remove", &mut diags) else { continue };
                self.components.retain(|c| c.id != id);
            }
        }
        if let Some(add) = root.get("add") {
            for (id, body) in expect_map(add, "`add`", &mut diags).unwrap_or(&[]) {
                let Some(c) = Component::parse_entry(id, body, &mut diags) else { continue };
                if self.component(&c.id).is_some() {
                    diags.push(
                        Diagnostic::new(c.location.clone(), "the mod adds a component the patch already has")
                            .component(&c.id)
                            .help("use `set:` to change an existing component, or choose a new id"),
                    );
                    continue;
                }
                self.components.push(c);
            }
        }
        if let Some(connect) = root.get("connect") {
            for (id, extra) in expect_map(connect, "`connect`", &mut diags).unwrap_or(&[]) {
                let Some(target) = self.existing(id, "connect to", &mut diags) else { continue };
                let extra: Vec<Node> = extra.as_seq().map(<[Node]>::to_vec).unwrap_or_else(|| vec![extra.clone()]);
                let c = self.component_mut(&target).expect("checked above");
                append_inputs(c, id, extra);
            }
        }
        if let Some(set) = root.get("set") {
            for (id, fields) in expect_map(set, "`set`", &mut diags).unwrap_or(&[]) {
                let Some(target) = self.existing(id, "set", &mut diags) else { continue };
                let Some(entries) = expect_map(fields, "the fields to set", &mut diags) else { continue };
                let c = self.component_mut(&target).expect("checked above");
                for (k, v) in entries {
                    if k.as_str() == Some("kind") {
                        c.kind = v.as_str().unwrap_or_default().to_string();
                    } else if v.is_null() {
                        c.fields.retain(|(key, _)| key.as_str() != k.as_str());
                    } else {
                        c.set_field(k.clone(), v.clone());
                    }
                }
            }
        }
        if let Some(pens) = root.get("pens") {
            self.read_pens(pens, false, &mut diags);
        }
        if !diags.is_empty() {
            return Err(diags);
        }
        self.mods.push(name);
        Ok(())
    }

    /// The id a mod names, when the patch has that component; else a located diagnostic.
    fn existing(&self, node: &Node, verb: &str, diags: &mut Diagnostics) -> Option<String> {
        let id = match text(node, "a component id") {
            Ok(id) => id,
            Err(d) => {
                diags.push(d);
                return None;
            }
        };
        if self.component(id).is_some() {
            return Some(id.to_string());
        }
        let mut d = Diagnostic::new(
            node.location.clone(),
            format!("the mod tries to {verb} `{id}`, which patch `{}` does not have", self.name),
        )
        .component(id);
        if let Some(s) = closest(id, self.components.iter().map(|c| c.id.as_str())) {
            d = d.help(format!("did you mean `{s}`?"));
        }
        diags.push(d);
        None
    }
}

/// Appends inputs to a component's `inputs` list; a single `input` becomes the list's first.
fn append_inputs(c: &mut Component, at: &Node, extra: Vec<Node>) {
    let key = |name: &str| Node {
        value: Value::Scalar { text: name.to_string(), quoted: false },
        location: at.location.clone(),
    };
    let mut items: Vec<Node> = Vec::new();
    if let Some(pos) = c.fields.iter().position(|(k, _)| k.as_str() == Some("input")) {
        items.push(c.fields.remove(pos).1);
    }
    if let Some(existing) = c.field("inputs") {
        match existing.as_seq() {
            Some(list) => items.extend(list.iter().cloned()),
            None => items.push(existing.clone()),
        }
    }
    items.extend(extra);
    c.set_field(key("inputs"), Node { value: Value::Seq(items), location: at.location.clone() });
}
