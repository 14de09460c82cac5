//! Parameter files: named physical constants with units (Table I), usable in pot expressions.
//!
//! ```yaml
//! title: Table I — system values
//! parameters:
//!   A:     {value: 80, unit: in^2, description: ram area}
//!   Q_max: {value: K5*z_max*sqrt(p_max), unit: in^3/s}   # an expression over earlier entries
//! ```

use crate::diag::{Diagnostic, Diagnostics, Location};
use crate::expr::Expr;
use crate::fields::{check_keys, expect_map, text};
use crate::yaml::{self, Node};
use std::path::Path;
use std::sync::Arc;

#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    pub name: String,
    pub value: f64,
    /// The expression the value was derived from, when it was written as one: a change to a
    /// parameter it names derives it again.
    pub expression: Option<Expr>,
    pub unit: Option<String>,
    pub description: Option<String>,
    pub location: Location,
}

/// An ordered set of named constants.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Parameters {
    pub title: Option<String>,
    pub entries: Vec<Parameter>,
}

impl Parameters {
    pub fn get(&self, name: &str) -> Option<f64> {
        self.entries.iter().find(|p| p.name == name).map(|p| p.value)
    }

    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.entries.iter().map(|p| p.name.as_str())
    }

    /// Sets an existing parameter's value (a `--set` override) and derives again every later
    /// entry written as an expression, so that `--set W=30000` moves `S_a = W + K9*theta_max`
    /// too. Returns the names whose values changed (none when there is no such parameter); the
    /// set parameter itself loses its expression.
    pub fn set(&mut self, name: &str, value: f64) -> Vec<String> {
        let Some(at) = self.entries.iter().position(|p| p.name == name) else { return Vec::new() };
        let mut changed = Vec::new();
        let entry = &mut self.entries[at];
        entry.expression = None;
        if entry.value.to_bits() != value.to_bits() {
            entry.value = value;
            changed.push(name.to_string());
        }
        for k in at + 1..self.entries.len() {
            let Some(e) = self.entries[k].expression.clone() else { continue };
            let earlier = &self.entries[..k];
            let lookup = |n: &str| earlier.iter().find(|p| p.name == n).map(|p| p.value);
            if let Ok(v) = e.eval(&lookup) {
                if v.to_bits() != self.entries[k].value.to_bits() {
                    self.entries[k].value = v;
                    changed.push(self.entries[k].name.clone());
                }
            }
        }
        changed
    }

    pub fn load(path: &Path) -> Result<Parameters, Diagnostics> {
        let text = crate::input::read_text(path, "the parameter file", crate::input::TEXT_LIMIT)?;
        Self::parse(&text, path)
    }

    pub fn parse(text_in: &str, path: &Path) -> Result<Parameters, Diagnostics> {
        let file = Arc::new(path.to_path_buf());
        let mut diags = Diagnostics::default();
        let Some(root) = yaml::read(text_in, &file, &mut diags) else { return Err(diags) };
        check_keys(&root, &["title", "parameters", "source"], "a parameter file", None, &mut diags);
        let mut out =
            Parameters { title: root.get("title").and_then(|t| t.as_str()).map(str::to_string), entries: Vec::new() };
        let Some(list) = root.get("parameters") else {
            diags.push(
                Diagnostic::new(root.location.clone(), "the parameter file has no `parameters:` mapping")
                    .help("list the constants as `parameters: {NAME: {value: 1.0, unit: in}}`"),
            );
            return diags.into_result(out);
        };
        let mut seen = std::collections::HashSet::new();
        for (k, v) in expect_map(list, "`parameters`", &mut diags).unwrap_or(&[]) {
            let name = match text(k, "a parameter name") {
                Ok(n) => n.to_string(),
                Err(d) => {
                    diags.push(d);
                    continue;
                }
            };
            if !seen.insert(name.clone()) {
                continue; // the YAML reader has reported the name given twice
            }
            match out.read_entry(&name, v) {
                Ok(p) => out.entries.push(p),
                Err(d) => diags.extend(d),
            }
        }
        diags.into_result(out)
    }

    fn read_entry(&self, name: &str, v: &Node) -> Result<Parameter, Diagnostics> {
        let (value_node, unit, description) = if v.as_map().is_some() {
            let mut diags = Diagnostics::default();
            check_keys(v, &["value", "unit", "description", "reading"], "a parameter", None, &mut diags);
            if !diags.is_empty() {
                return Err(diags);
            }
            let value = v
                .get("value")
                .ok_or_else(|| Diagnostic::new(v.location.clone(), format!("parameter `{name}` has no `value`")))?;
            let s = |k: &str| v.get(k).and_then(|n| n.as_str()).map(str::to_string);
            (value, s("unit"), s("description"))
        } else {
            (v, None, None)
        };
        let (value, expression) = self.evaluate(name, value_node)?;
        Ok(Parameter {
            name: name.to_string(),
            value,
            expression,
            unit,
            description,
            location: value_node.location.clone(),
        })
    }

    fn evaluate(&self, name: &str, node: &Node) -> Result<(f64, Option<Expr>), Diagnostic> {
        if let Some(x) = node.as_f64() {
            return Ok((x, None));
        }
        let src = node.as_str().unwrap_or("");
        let e = Expr::parse(src).map_err(|e| {
            Diagnostic::new(node.location.clone(), format!("parameter `{name}`: bad expression `{src}`: {e}"))
        })?;
        let v = e.eval(&|n| self.get(n)).map_err(|e| {
            Diagnostic::new(node.location.clone(), format!("parameter `{name}`: {e}"))
                .help("an expression may use only parameters defined above it")
        })?;
        Ok((v, Some(e)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_units_and_derived_entries() {
        let p = Parameters::parse(
            "parameters:\n  a: {value: 2, unit: in}\n  b: 3\n  c: {value: a*b}\n",
            Path::new("p.yaml"),
        )
        .unwrap();
        assert_eq!(p.get("c"), Some(6.0));
        assert_eq!(p.entries[0].unit.as_deref(), Some("in"));
    }

    #[test]
    fn setting_a_parameter_derives_its_dependents_again() {
        let mut p =
            Parameters::parse("parameters:\n  a: 2\n  b: 3\n  c: {value: a*b}\n  d: c+1\n", Path::new("p.yaml"))
                .unwrap();
        assert_eq!(p.set("a", 5.0), ["a", "c", "d"]);
        assert_eq!((p.get("c"), p.get("d")), (Some(15.0), Some(16.0)));
        assert_eq!(p.set("c", 1.0), ["c", "d"]);
        assert_eq!(p.set("a", 7.0), ["a"], "c was set by hand: it no longer follows a");
        assert!(p.set("zz", 1.0).is_empty());
    }

    #[test]
    fn mistakes_are_all_reported() {
        let e = Parameters::parse("parameters:\n  a: {valu: 2}\n  b: c*2\n  b: 1\n", Path::new("p.yaml")).unwrap_err();
        assert_eq!(e.len(), 3, "{e}");
        assert!(e.to_string().contains("did you mean `value`?"));
        assert!(e.to_string().contains("4:3: the key `b` is given twice in one mapping (first at line 3)"), "{e}");
    }
}
