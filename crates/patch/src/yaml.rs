//! A YAML tree that remembers where each node stands, built from yaml-rust2's marked events.
//!
//! serde_yaml forgets positions once it has deserialised; a patch needs them so that every
//! diagnostic can name its line. Only plain data is supported: scalars, sequences, mappings.

use crate::diag::{Diagnostic, Location};
use std::path::PathBuf;
use std::sync::Arc;
use yaml_rust2::parser::{Event, MarkedEventReceiver, Parser};
use yaml_rust2::scanner::{Marker, TScalarStyle};

/// A YAML node with the place it starts.
#[derive(Debug, Clone, PartialEq)]
pub struct Node {
    pub value: Value,
    pub location: Location,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A scalar as written; `quoted` scalars are never numbers.
    Scalar {
        text: String,
        quoted: bool,
    },
    Seq(Vec<Node>),
    /// Keys keep their order and their own places.
    Map(Vec<(Node, Node)>),
}

impl Node {
    pub fn as_str(&self) -> Option<&str> {
        match &self.value {
            Value::Scalar { text, .. } => Some(text),
            _ => None,
        }
    }

    /// A number, when the node is an unquoted scalar that reads as one.
    pub fn as_f64(&self) -> Option<f64> {
        match &self.value {
            Value::Scalar { text, quoted: false } => parse_number(text),
            _ => None,
        }
    }

    pub fn as_bool(&self) -> Option<bool> {
        match self.as_str()? {
            "true" | "True" | "yes" => Some(true),
            "false" | "False" | "no" => Some(false),
            _ => None,
        }
    }

    pub fn as_seq(&self) -> Option<&[Node]> {
        match &self.value {
            Value::Seq(items) => Some(items),
            _ => None,
        }
    }

    pub fn as_map(&self) -> Option<&[(Node, Node)]> {
        match &self.value {
            Value::Map(entries) => Some(entries),
            _ => None,
        }
    }

    /// The value under `key` in a mapping.
    pub fn get(&self, key: &str) -> Option<&Node> {
        self.as_map()?.iter().find(|(k, _)| k.as_str() == Some(key)).map(|(_, v)| v)
    }

    pub fn is_null(&self) -> bool {
        matches!(&self.value, Value::Scalar { text, quoted: false } if text == "~" || text == "null" || text.is_empty())
    }

    /// A short description of what the node is, for messages ("a mapping", "the text `abc`").
    pub fn describe(&self) -> String {
        match &self.value {
            Value::Scalar { text, .. } if text.is_empty() => "nothing".to_string(),
            Value::Scalar { text, .. } => format!("`{text}`"),
            Value::Seq(_) => "a list".to_string(),
            Value::Map(_) => "a mapping".to_string(),
        }
    }
}

/// YAML 1.2 core-schema numbers, plus the `.inf`/`.nan` spellings.
pub fn parse_number(text: &str) -> Option<f64> {
    let t = text.trim();
    match t {
        ".inf" | "+.inf" | ".Inf" => return Some(f64::INFINITY),
        "-.inf" | "-.Inf" => return Some(f64::NEG_INFINITY),
        _ => {}
    }
    let first = t.chars().next()?;
    if !(first.is_ascii_digit() || first == '-' || first == '+' || first == '.') {
        return None;
    }
    t.replace('_', "").parse::<f64>().ok().filter(|v| v.is_finite())
}

/// Parses one YAML document into a located tree. A syntax error comes back located.
pub fn parse(text: &str, file: &Arc<PathBuf>) -> Result<Node, Diagnostic> {
    let mut builder = Builder { file: Arc::clone(file), stack: Vec::new(), root: None, alias: false };
    let mut parser = Parser::new_from_str(text);
    if let Err(e) = parser.load(&mut builder, false) {
        let m = e.marker();
        return Err(Diagnostic::new(
            Location::new(file, m.line().max(1), m.col() + 1),
            format!("YAML syntax error: {}", e.info()),
        )
        .help("check the indentation and the `key: value` layout near this place"));
    }
    if builder.alias {
        return Err(Diagnostic::new(
            Location::new(file, 1, 1),
            "YAML anchors and aliases are not supported in patch files",
        )
        .help("write each component out in full"));
    }
    Ok(builder.root.unwrap_or(Node { value: Value::Map(Vec::new()), location: Location::new(file, 1, 1) }))
}

enum Open {
    Seq(Location, Vec<Node>),
    Map(Location, Vec<(Node, Node)>, Option<Node>),
}

struct Builder {
    file: Arc<PathBuf>,
    stack: Vec<Open>,
    root: Option<Node>,
    alias: bool,
}

impl Builder {
    fn loc(&self, m: &Marker) -> Location {
        Location::new(&self.file, m.line().max(1), m.col() + 1)
    }

    fn add(&mut self, node: Node) {
        match self.stack.last_mut() {
            None => self.root = Some(node),
            Some(Open::Seq(_, items)) => items.push(node),
            Some(Open::Map(_, entries, key)) => match key.take() {
                None => *key = Some(node),
                Some(k) => entries.push((k, node)),
            },
        }
    }
}

impl MarkedEventReceiver for Builder {
    fn on_event(&mut self, ev: Event, mark: Marker) {
        match ev {
            Event::Scalar(text, style, _, _) => {
                let quoted = !matches!(style, TScalarStyle::Plain);
                let location = self.loc(&mark);
                self.add(Node { value: Value::Scalar { text, quoted }, location });
            }
            Event::SequenceStart(..) => {
                let l = self.loc(&mark);
                self.stack.push(Open::Seq(l, Vec::new()));
            }
            Event::MappingStart(..) => {
                let l = self.loc(&mark);
                self.stack.push(Open::Map(l, Vec::new(), None));
            }
            Event::SequenceEnd | Event::MappingEnd => {
                let node = match self.stack.pop() {
                    Some(Open::Seq(location, items)) => Node { value: Value::Seq(items), location },
                    Some(Open::Map(location, entries, _)) => Node { value: Value::Map(entries), location },
                    None => return,
                };
                self.add(node);
            }
            Event::Alias(_) => {
                self.alias = true;
                let location = self.loc(&mark);
                self.add(Node { value: Value::Scalar { text: String::new(), quoted: true }, location });
            }
            _ => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn file() -> Arc<PathBuf> {
        Arc::new(PathBuf::from("t.yaml"))
    }

    #[test]
    fn nodes_carry_their_lines() {
        let n = parse("a: 1\nb:\n  c: [x, 2.5]\n", &file()).unwrap();
        let c = n.get("b").unwrap().get("c").unwrap();
        assert_eq!(c.location.line, 3);
        let items = c.as_seq().unwrap();
        assert_eq!(items[0].as_str(), Some("x"));
        assert_eq!(items[1].as_f64(), Some(2.5));
        assert_eq!(n.get("a").unwrap().location.line, 1);
    }

    #[test]
    fn quoted_numbers_stay_text() {
        let n = parse("a: '1'\n", &file()).unwrap();
        assert_eq!(n.get("a").unwrap().as_f64(), None);
    }

    #[test]
    fn syntax_errors_are_located() {
        let e = parse("a: 1\nb: [1, 2\n", &file()).unwrap_err();
        assert!(e.location.line >= 2, "{e}");
        assert!(e.message.starts_with("YAML syntax error"));
    }
}
