//! The patch board as a graph to draw: a part per component, as its kind says it looks, and a
//! wire per input its kind's ports name, with the gain and the port's label; against the patch
//! loaded without its `--mod` files, what they add or change is highlighted. The plot crate
//! lays such a graph out and draws it, knowing nothing of patches (`patchboard draw`).

use crate::build::Input;
use crate::components::{kind, Look, INPUT};
use patchboard_patch::yaml::{Node as Yaml, Value};
use patchboard_patch::{Component, Patch};
use std::collections::HashSet;

/// The board: its parts (the commands first: a layout follows the signal from the parts
/// nothing feeds), its wires, and with a base, a caption saying what is highlighted.
#[derive(Debug, Clone, PartialEq)]
pub struct Board {
    pub parts: Vec<Part>,
    pub wires: Vec<Wire>,
    pub caption: Option<String>,
}

/// A component as drawn: its kind's look, then the few facts a reader of the board wants
/// beside any (limits, thresholds, widths).
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    pub id: String,
    pub look: Look,
    pub highlighted: bool,
}

/// A wire from a component's output into another's port.
#[derive(Debug, Clone, PartialEq)]
pub struct Wire {
    pub from: String,
    pub to: String,
    /// The port's label and the gain when it is not 1 (`ctl ×−1`).
    pub label: Option<String>,
    pub highlighted: bool,
}

impl Board {
    /// The board of `patch`; with `base`, what differs from it is highlighted.
    pub fn of(patch: &Patch, base: Option<&Patch>) -> Board {
        let ids: HashSet<&str> = patch.components.iter().map(|c| c.id.as_str()).collect();
        let old: HashSet<(String, String, Option<String>)> = base
            .map(|b| b.components.iter().flat_map(wires).map(|w| (w.from, w.to, w.label)).collect())
            .unwrap_or_default();
        let changed = |c: &Component| match base {
            None => false,
            Some(b) => b.component(&c.id).is_none_or(|old| !same_component(old, c)),
        };
        let (commands, rest): (Vec<&Component>, Vec<&Component>) =
            patch.components.iter().partition(|c| c.kind == "command");
        let parts = commands
            .into_iter()
            .chain(rest)
            .map(|c| Part { id: c.id.clone(), look: look(c), highlighted: changed(c) })
            .collect();
        let wires = patch
            .components
            .iter()
            .flat_map(wires)
            .filter(|w| ids.contains(w.from.as_str()))
            .map(|mut w| {
                w.highlighted = base.is_some() && !old.contains(&(w.from.clone(), w.to.clone(), w.label.clone()));
                w
            })
            .collect();
        let caption = base.map(|b| {
            let gone: Vec<&str> =
                b.components.iter().filter(|c| patch.component(&c.id).is_none()).map(|c| c.id.as_str()).collect();
            let mut s = format!("highlighted: what {} adds or changes", patch.mods.join(" + "));
            if !gone.is_empty() {
                s.push_str(&format!("; removed: {}", gone.join(", ")));
            }
            s
        });
        Board { parts, wires, caption }
    }
}

/// The component's look as its kind gives it (a plain box for a kind unknown), with the
/// limits, thresholds and widths written beside.
fn look(c: &Component) -> Look {
    let mut look = kind(&c.kind).map_or_else(|| Look::block(c), |k| (k.look)(c));
    if let Some(l) = c.field("limits").and_then(|n| n.as_seq()) {
        let v: Vec<String> = l.iter().filter_map(|n| n.as_str()).map(minus).collect();
        look = look.line(format!("limits [{}]", v.join(", ")));
    }
    for (key, what) in
        [("limit", "±"), ("lo", "lo "), ("hi", "hi "), ("width", "width "), ("on", "on "), ("off", "off ")]
    {
        if let Some(v) = Look::text(c, key) {
            look = look.line(format!("{what}{v}"));
        }
    }
    look
}

/// Every wire into a component, from the ports its kind declares (gain written when it is not
/// 1, the port's label when it has one).
fn wires(c: &Component) -> Vec<Wire> {
    let mut out = Vec::new();
    let ports = kind(&c.kind).map_or(INPUT, |k| k.ports);
    for (key, port) in ports {
        let Some(n) = c.field(key) else { continue };
        for item in n.as_seq().unwrap_or(std::slice::from_ref(n)) {
            let Ok(i) = Input::parse(item) else { continue };
            let gain = (i.gain != 1.0).then(|| minus(&format!("{}", i.gain)));
            let label = match (!port.is_empty(), gain) {
                (true, Some(g)) => Some(format!("{port} ×{g}")),
                (true, None) => Some(port.to_string()),
                (false, g) => g,
            };
            out.push(Wire { from: i.source, to: c.id.clone(), label, highlighted: false });
        }
    }
    out
}

/// Whether two components are the same, wherever their text stands.
fn same_component(a: &Component, b: &Component) -> bool {
    a.kind == b.kind
        && a.fields.len() == b.fields.len()
        && a.fields.iter().all(|(k, v)| b.field(k.as_str().unwrap_or_default()).is_some_and(|w| same(v, w)))
}

fn same(a: &Yaml, b: &Yaml) -> bool {
    match (&a.value, &b.value) {
        (Value::Scalar { text: x, .. }, Value::Scalar { text: y, .. }) => x == y,
        (Value::Seq(x), Value::Seq(y)) => x.len() == y.len() && x.iter().zip(y).all(|(p, q)| same(p, q)),
        (Value::Map(x), Value::Map(y)) => {
            x.len() == y.len() && x.iter().zip(y).all(|((k1, v1), (k2, v2))| same(k1, k2) && same(v1, v2))
        }
        _ => false,
    }
}

/// A number as printed: a true minus sign.
fn minus(s: &str) -> String {
    s.trim().replace('-', "−")
}
