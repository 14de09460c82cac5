//! Located diagnostics: every mistake in a patch names its file, line, column and component.

use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A place in a source file (1-based line and column; a line of 0 is the file as a whole, a
/// column of 0 the line as a whole).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    pub file: Arc<PathBuf>,
    pub line: usize,
    pub column: usize,
}

impl Location {
    pub fn new(file: &Arc<PathBuf>, line: usize, column: usize) -> Self {
        Location { file: Arc::clone(file), line, column }
    }

    /// The start of a file, for problems that belong to a file as a whole.
    pub fn file_start(file: &Path) -> Self {
        Location { file: Arc::new(file.to_path_buf()), line: 1, column: 1 }
    }

    /// A file (or directory) with no place inside it to point at: one that cannot be read.
    pub fn file(file: &Path) -> Self {
        Location { file: Arc::new(file.to_path_buf()), line: 0, column: 0 }
    }
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.line, self.column) {
            (0, _) => write!(f, "{}", self.file.display()),
            (line, 0) => write!(f, "{}:{line}", self.file.display()),
            (line, column) => write!(f, "{}:{line}:{column}", self.file.display()),
        }
    }
}

/// One mistake found in a patch, a modification or a parameter file.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnostic {
    pub location: Location,
    /// The component the mistake belongs to, when there is one.
    pub component: Option<String>,
    /// What is wrong.
    pub message: String,
    /// What would be right.
    pub help: Option<String>,
}

impl Diagnostic {
    /// A diagnostic; text quoted in `message` (between backticks) is shortened to
    /// [`QUOTE_LIMIT`] characters, so that a huge input is never echoed back whole.
    pub fn new(location: Location, message: impl Into<String>) -> Self {
        Diagnostic { location, component: None, message: clip_quotes(&message.into()), help: None }
    }

    pub fn component(mut self, id: impl Into<String>) -> Self {
        self.component = Some(clip(&id.into(), QUOTE_LIMIT));
        self
    }

    pub fn help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(clip_quotes(&help.into()));
        self
    }
}

/// The most characters of an input a message quotes.
pub const QUOTE_LIMIT: usize = 80;
/// The most diagnostics printed; the rest are counted.
pub const PRINT_LIMIT: usize = 50;

/// `text` cut to its first `limit` characters, saying how long it was.
pub fn clip(text: &str, limit: usize) -> String {
    let n = text.chars().count();
    if n <= limit {
        return text.to_string();
    }
    let head: String = text.chars().take(limit).collect();
    format!("{head}… ({n} characters)")
}

/// Every backtick-quoted part of `message` clipped to [`QUOTE_LIMIT`] characters, and the
/// whole to a few lines' worth.
fn clip_quotes(message: &str) -> String {
    if message.len() <= QUOTE_LIMIT {
        return message.to_string();
    }
    let out: Vec<String> = message
        .split('`')
        .enumerate()
        .map(|(i, part)| if i % 2 == 1 { clip(part, QUOTE_LIMIT) } else { part.to_string() })
        .collect();
    clip(&out.join("`"), 8 * QUOTE_LIMIT)
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "error: {}: ", self.location)?;
        if let Some(c) = &self.component {
            write!(f, "component `{c}`: ")?;
        }
        write!(f, "{}", self.message)?;
        if let Some(h) = &self.help {
            write!(f, "\n  help: {h}")?;
        }
        Ok(())
    }
}

/// Every mistake found, in source order; shown one per paragraph.
#[derive(Debug, Clone, PartialEq, Default, thiserror::Error)]
pub struct Diagnostics(pub Vec<Diagnostic>);

impl Diagnostics {
    pub fn push(&mut self, d: Diagnostic) {
        self.0.push(d);
    }
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
    pub fn len(&self) -> usize {
        self.0.len()
    }
    pub fn extend(&mut self, other: Diagnostics) {
        self.0.extend(other.0);
    }
    /// `Ok(value)` when nothing was found, else every diagnostic sorted by place.
    pub fn into_result<T>(mut self, value: T) -> Result<T, Diagnostics> {
        if self.0.is_empty() {
            Ok(value)
        } else {
            self.0.sort_by(|a, b| {
                (a.location.file.as_ref(), a.location.line, a.location.column).cmp(&(
                    b.location.file.as_ref(),
                    b.location.line,
                    b.location.column,
                ))
            });
            self.0.dedup();
            Err(self)
        }
    }
}

impl From<Diagnostic> for Diagnostics {
    fn from(d: Diagnostic) -> Self {
        Diagnostics(vec![d])
    }
}

/// The first [`PRINT_LIMIT`] diagnostics, one per paragraph, then how many more there are.
impl fmt::Display for Diagnostics {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, d) in self.0.iter().take(PRINT_LIMIT).enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            write!(f, "{d}")?;
        }
        let n = self.0.len();
        if n > PRINT_LIMIT {
            write!(f, "\n… and {} more, not shown: mend these first", n - PRINT_LIMIT)?;
        }
        write!(f, "\n{n} error{}", if n == 1 { "" } else { "s" })
    }
}

/// The known name closest to `name`, when it is close enough to be a likely typo.
pub fn closest<'a>(name: &str, known: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let limit = (name.chars().count() / 3).max(1) + 1;
    known
        .into_iter()
        .map(|k| (edit_distance(name, k), k))
        .filter(|(d, k)| {
            let (a, b) = (name.chars().count(), k.chars().count());
            // Not a name wholly replaced; but one key pressed twice or missed (`Xx` for `X`).
            *d <= limit && (*d < a.min(b) || (*d == 1 && a.max(b) >= 2))
        })
        .min_by_key(|(d, k)| (*d, k.len()))
        .map(|(_, k)| k)
}

/// Levenshtein distance, case-insensitive.
fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.to_lowercase().chars().collect();
    let b: Vec<char> = b.to_lowercase().chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut cur = vec![i + 1];
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != cb);
            cur.push(sub.min(prev[j + 1] + 1).min(cur[j] + 1));
        }
        prev = cur;
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closest_finds_typos_and_ignores_strangers() {
        let known = ["pot10", "pot11", "int25", "sum12"];
        assert_eq!(closest("pot100", known), Some("pot10"));
        assert_eq!(closest("int52", known), Some("int25"));
        assert_eq!(closest("int26", known), Some("int25"));
        assert_eq!(closest("theta", known), None);
        assert_eq!(closest("zz", ["A"]), None, "a name wholly replaced is no typo");
        assert_eq!(closest("a33", ["A"]), None);
        assert_eq!(closest("Xx", ["X", "pk"]), Some("X"), "a key pressed twice");
        assert_eq!(closest("a", ["b"]), None);
    }

    #[test]
    fn long_quotes_are_clipped_and_long_lists_counted() {
        let at = Location::file_start(Path::new("p.yaml"));
        let long = "x".repeat(100_000);
        let d = Diagnostic::new(at.clone(), format!("unknown key `{long}` in a patch")).help(format!("not `{long}`"));
        assert!(d.message.len() < 200 && d.message.contains("(100000 characters)"), "{}", d.message);
        assert!(d.message.ends_with("` in a patch"), "{}", d.message);
        assert!(d.help.as_ref().is_some_and(|h| h.len() < 200));
        let all = Diagnostics((0..1000).map(|i| Diagnostic::new(at.clone(), format!("error {i}"))).collect());
        let text = all.to_string();
        assert_eq!(text.matches("error: p.yaml").count(), PRINT_LIMIT);
        assert!(text.contains("… and 950 more") && text.ends_with("1000 errors"), "{text}");
    }
}
