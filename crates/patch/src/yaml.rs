//! A YAML tree that remembers where each node stands, built from yaml-rust2's marked events.
//!
//! serde_yaml forgets positions once it has deserialised; a patch needs them so that every
//! diagnostic can name its line. Only plain data is supported: scalars, sequences, mappings.

use crate::diag::{Diagnostic, Diagnostics, Location};
use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Arc;
use yaml_rust2::parser::{Event, Parser};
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

/// The deepest nesting of mappings and lists a file may have. A patch needs about five
/// levels; far deeper text is no patch, and building it would only spend the stack.
pub const MAX_DEPTH: usize = 64;

/// Parses one YAML document into a located tree. A syntax error comes back located; so do a
/// key given twice in one mapping (YAML would keep one silently), a second document, an alias
/// and nesting beyond [`MAX_DEPTH`].
pub fn parse(text: &str, file: &Arc<PathBuf>) -> Result<Node, Diagnostics> {
    let mut diags = Diagnostics::default();
    match read(text, file, &mut diags) {
        Some(node) if diags.is_empty() => Ok(node),
        _ => Err(diags),
    }
}

/// As [`parse`], for a loader that goes on to find every other mistake too: the problems go
/// to `diags`, and the tree comes back whenever it could be built (a key given twice, a second
/// document or an alias leave one to read on; a syntax error or too deep a nesting do not).
///
/// The events are pulled one at a time and the tree is built on an explicit stack:
/// yaml-rust2's own `Parser::load` recurses once per level, so a deep enough file would
/// overflow the stack before any limit could be checked.
pub fn read(text: &str, file: &Arc<PathBuf>, diags: &mut Diagnostics) -> Option<Node> {
    let mut builder = Builder { file: Arc::clone(file), stack: Vec::new(), root: None, diags: Diagnostics::default() };
    let mut complete = true;
    let mut parser = Parser::new_from_str(text);
    let mut documents = 0;
    loop {
        let (ev, mark) = match parser.next_token() {
            Ok(e) => e,
            Err(e) => {
                let at = Location::new(file, e.marker().line().max(1), e.marker().col() + 1);
                // The scanner's own limit on brackets inside brackets, read ahead of any event.
                builder.diags.push(if e.info() == "recursion limit exceeded" {
                    Diagnostic::new(at, format!("the YAML nests more than {MAX_DEPTH} levels deep here"))
                        .help("a patch, a mod or a manifest needs a few levels; is this the right file?")
                } else {
                    Diagnostic::new(at, format!("YAML syntax error: {}", e.info()))
                        .help("check the indentation and the `key: value` layout near this place")
                });
                complete = false;
                break;
            }
        };
        match ev {
            Event::StreamEnd => break,
            Event::DocumentStart => {
                documents += 1;
                if documents > 1 {
                    builder.diags.push(
                        Diagnostic::new(builder.loc(&mark), "a second YAML document starts here (after a `---` line)")
                            .help("a file holds one document: remove the `---` line, or split the file in two"),
                    );
                    break;
                }
            }
            ev => {
                if let Err(d) = builder.event(ev, &mark) {
                    builder.diags.push(d);
                    complete = false;
                    break;
                }
            }
        }
    }
    diags.extend(builder.diags);
    complete
        .then(|| builder.root.unwrap_or(Node { value: Value::Map(Vec::new()), location: Location::new(file, 1, 1) }))
}

enum Open {
    Seq(Location, Vec<Node>),
    Map(Location, Vec<(Node, Node)>, Option<Node>),
}

struct Builder {
    file: Arc<PathBuf>,
    stack: Vec<Open>,
    root: Option<Node>,
    diags: Diagnostics,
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

    fn open(&mut self, open: Open, at: Location) -> Result<(), Diagnostic> {
        if self.stack.len() >= MAX_DEPTH {
            return Err(Diagnostic::new(at, format!("the YAML nests more than {MAX_DEPTH} levels deep here"))
                .help("a patch, a mod or a manifest needs a few levels; is this the right file?"));
        }
        self.stack.push(open);
        Ok(())
    }

    /// Every key written twice in a mapping, located where it is written again.
    fn check_keys(&mut self, entries: &[(Node, Node)]) {
        let mut seen: HashMap<&str, &Location> = HashMap::with_capacity(entries.len());
        for (k, _) in entries {
            let Some(key) = k.as_str() else { continue };
            if let Some(first) = seen.insert(key, &k.location) {
                self.diags.push(
                    Diagnostic::new(
                        k.location.clone(),
                        format!("the key `{key}` is given twice in one mapping (first at line {})", first.line),
                    )
                    .help("give each key once: YAML would silently keep only one of them"),
                );
            }
        }
    }

    fn event(&mut self, ev: Event, mark: &Marker) -> Result<(), Diagnostic> {
        let location = self.loc(mark);
        match ev {
            Event::Scalar(text, style, _, _) => {
                let quoted = !matches!(style, TScalarStyle::Plain);
                self.add(Node { value: Value::Scalar { text, quoted }, location });
            }
            Event::SequenceStart(..) => self.open(Open::Seq(location.clone(), Vec::new()), location)?,
            Event::MappingStart(..) => self.open(Open::Map(location.clone(), Vec::new(), None), location)?,
            Event::SequenceEnd | Event::MappingEnd => {
                let node = match self.stack.pop() {
                    Some(Open::Seq(location, items)) => Node { value: Value::Seq(items), location },
                    Some(Open::Map(location, entries, _)) => {
                        self.check_keys(&entries);
                        Node { value: Value::Map(entries), location }
                    }
                    None => return Ok(()),
                };
                self.add(node);
            }
            Event::Alias(_) => {
                self.diags.push(
                    Diagnostic::new(location.clone(), "YAML anchors and aliases are not supported in patch files")
                        .help("write each component out in full"),
                );
                self.add(Node { value: Value::Scalar { text: String::new(), quoted: true }, location });
            }
            _ => {}
        }
        Ok(())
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
        assert!(e.0[0].location.line >= 2, "{e}");
        assert!(e.0[0].message.starts_with("YAML syntax error"));
    }

    fn messages(text: &str) -> Vec<String> {
        parse(text, &file())
            .unwrap_err()
            .0
            .iter()
            .map(|d| format!("{}:{}: {}", d.location.line, d.location.column, d.message))
            .collect()
    }

    #[test]
    fn deep_nesting_is_refused_without_recursion() {
        // On a small stack, as the test threads and rayon workers have.
        std::thread::Builder::new()
            .stack_size(256 << 10)
            .spawn(|| {
                for text in ["- ".repeat(100_000) + "1", "[".repeat(100_000), "a: {".repeat(20_000)] {
                    let m = messages(&text);
                    assert!(m.iter().any(|m| m.contains("nests more than 64 levels deep")), "{m:?}");
                }
                let ok = "- ".repeat(MAX_DEPTH) + "1";
                assert!(parse(&ok, &file()).is_ok());
            })
            .unwrap()
            .join()
            .unwrap();
    }

    #[test]
    fn a_key_twice_a_second_document_and_aliases_are_errors() {
        assert_eq!(
            messages("a: 1\nb:\n  c: 1\n  c: 2\na: 3\n"),
            [
                "4:3: the key `c` is given twice in one mapping (first at line 3)",
                "5:1: the key `a` is given twice in one mapping (first at line 1)"
            ]
        );
        assert_eq!(messages("a: 1\n---\nb: 2\n"), ["2:1: a second YAML document starts here (after a `---` line)"]);
        assert_eq!(messages("a: &x 1\nb: *x\n"), ["2:4: YAML anchors and aliases are not supported in patch files"]);
        assert!(parse("---\na: 1\n...\n", &file()).is_ok(), "one document, marked");
    }
}
