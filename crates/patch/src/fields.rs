//! Small readers shared by the file loaders: typed values out of located YAML nodes, each
//! failure a located diagnostic.

use crate::diag::{closest, Diagnostic, Diagnostics};
use crate::yaml::Node;

/// Reads the entries of a mapping node, reporting keys not in `known`.
pub fn check_keys(node: &Node, known: &[&str], what: &str, component: Option<&str>, diags: &mut Diagnostics) {
    let Some(entries) = node.as_map() else { return };
    for (k, _) in entries {
        let key = k.as_str().unwrap_or("");
        if !known.contains(&key) {
            let mut d = Diagnostic::new(k.location.clone(), format!("unknown key `{key}` in {what}"));
            d = match closest(key, known.iter().copied()) {
                Some(s) => d.help(format!("did you mean `{s}`?")),
                None => d.help(format!("the keys of {what} are: {}", known.join(", "))),
            };
            if let Some(c) = component {
                d = d.component(c);
            }
            diags.push(d);
        }
    }
}

/// A required mapping node.
pub fn expect_map<'a>(node: &'a Node, what: &str, diags: &mut Diagnostics) -> Option<&'a [(Node, Node)]> {
    let m = node.as_map();
    if m.is_none() {
        diags.push(
            Diagnostic::new(node.location.clone(), format!("{what} must be a mapping, found {}", node.describe()))
                .help("write it as `key: value` lines indented under its name"),
        );
    }
    m
}

/// A number, or a diagnostic.
pub fn number(node: &Node, what: &str) -> Result<f64, Diagnostic> {
    node.as_f64().ok_or_else(|| {
        Diagnostic::new(node.location.clone(), format!("{what} must be a number, found {}", node.describe()))
    })
}

/// Text, or a diagnostic.
pub fn text<'a>(node: &'a Node, what: &str) -> Result<&'a str, Diagnostic> {
    node.as_str().filter(|s| !s.is_empty()).ok_or_else(|| {
        Diagnostic::new(node.location.clone(), format!("{what} must be text, found {}", node.describe()))
    })
}

/// A list of `[time, value]` pairs with strictly increasing times.
pub fn breakpoints(node: &Node, what: &str) -> Result<Vec<(f64, f64)>, Diagnostic> {
    let bad = || {
        Diagnostic::new(node.location.clone(), format!("{what} must be a list of [time, value] pairs"))
            .help("for example `[[0.0, 35.0], [5.0, 0.0]]`")
    };
    let items = node.as_seq().ok_or_else(bad)?;
    let mut out = Vec::with_capacity(items.len());
    for item in items {
        let pair = item.as_seq().filter(|p| p.len() == 2).ok_or_else(bad)?;
        let t = number(&pair[0], "a breakpoint time")?;
        let v = number(&pair[1], "a breakpoint value")?;
        if let Some(&(prev, _)) = out.last() {
            if t <= prev {
                return Err(Diagnostic::new(
                    item.location.clone(),
                    format!("breakpoint times must increase: {t} follows {prev}"),
                ));
            }
        }
        out.push((t, v));
    }
    if out.is_empty() {
        return Err(bad());
    }
    Ok(out)
}
