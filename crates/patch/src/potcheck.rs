//! The pot check: every potentiometer's expression evaluated from the parameter file, set
//! beside the patch's dial setting and the published table (Table II), with a status.
//!
//! The patch's own expression gives `computed`; the table's (corrected) expression gives the
//! reference. A pot is ok when its setting, its computed value, the table's value and the
//! published setting all agree within the tolerance; otherwise the row says by how much and
//! why that is likely. Every published number says where it was published (`source`: the
//! table itself, a footnote, the text), and the messages name that place.

use crate::diag::{Diagnostic, Diagnostics, Location};
use crate::expr::Expr;
use crate::patch::Patch;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// A published pot table (Table II).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PotTable {
    #[serde(default)]
    pub title: Option<String>,
    #[serde(default)]
    pub source: Option<String>,
    /// Agreement needed for "ok".
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
    pub pots: BTreeMap<String, TableEntry>,
}

fn default_tolerance() -> f64 {
    5e-4
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TableEntry {
    #[serde(default)]
    pub expression: Option<String>,
    #[serde(default)]
    pub published: Option<f64>,
    #[serde(default)]
    pub role: Option<String>,
    /// Where `published` comes from: "Table II", "the text", a footnote ….
    #[serde(default)]
    pub source: Option<String>,
    #[serde(default)]
    pub footnote: Option<String>,
    /// What was first communicated, when the table's footnote calls it wrong.
    #[serde(default)]
    pub communicated: Option<Communicated>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Communicated {
    pub expression: String,
    pub published: f64,
    /// Where the communicated value is published.
    #[serde(default)]
    pub source: Option<String>,
}

impl PotTable {
    pub fn load(path: &Path) -> Result<PotTable, Diagnostics> {
        let text = crate::input::read_text(path, "the pot table", crate::input::TEXT_LIMIT)?;
        // The located reader first: a key given twice, a second document or too deep a nesting
        // is refused as in every file (serde would keep one key, and libyaml crawls through
        // deep brackets), then serde reads the entries.
        crate::yaml::parse(&text, &std::sync::Arc::new(path.to_path_buf()))?;
        serde_yaml::from_str(&text).map_err(|e| {
            let (line, column) = e.location().map(|l| (l.line(), l.column())).unwrap_or((1, 1));
            Diagnostics::from(
                Diagnostic::new(
                    Location { file: std::sync::Arc::new(path.to_path_buf()), line, column },
                    format!("bad pot table: {e}"),
                )
                .help("each entry reads `potN: {expression: …, published: 0.1234, source: …, role: …}`"),
            )
        })
    }
}

/// One line of the comparison.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PotRow {
    pub pot: String,
    pub expression: Option<String>,
    /// The patch's expression (or the table's, when the patch has none), evaluated.
    pub computed: Option<f64>,
    /// The patch's dial setting.
    pub setting: Option<f64>,
    pub published: Option<f64>,
    /// Where the published number comes from (the table, a footnote, the text).
    pub source: Option<String>,
    /// `ok` or `out of tolerance`.
    pub status: String,
    /// Largest disagreement among setting, computed and published.
    pub difference: Option<f64>,
    pub reason: Option<String>,
}

impl PotRow {
    pub fn ok(&self) -> bool {
        self.status == "ok"
    }
}

fn eval(patch: &Patch, src: &str) -> Result<f64, String> {
    let e = Expr::parse(src).map_err(|e| format!("bad expression `{src}`: {e}"))?;
    e.eval(&|n| patch.lookup(n)).map_err(|e| format!("`{src}`: {e}"))
}

/// Compares every pot of the patch (and every table entry the patch lacks is left out).
pub fn check(patch: &Patch, table: Option<&PotTable>, default_tol: f64) -> Vec<PotRow> {
    let tol = table.map_or(default_tol, |t| t.tolerance);
    let mut rows: Vec<PotRow> = patch
        .components
        .iter()
        .filter(|c| c.kind == "pot")
        .map(|c| {
            let entry = table.and_then(|t| t.pots.get(&c.id));
            let expression = c
                .field("expression")
                .and_then(|n| n.as_str().map(str::to_string).or_else(|| n.as_f64().map(|v| v.to_string())));
            let setting = c.field("setting").and_then(|n| n.as_f64());
            let published = entry.and_then(|e| e.published).or_else(|| c.field("published").and_then(|n| n.as_f64()));
            let source = match entry {
                Some(e) if e.published.is_some() => e.source.clone(),
                _ => c.field("published").map(|_| "the patch file".to_string()),
            };
            row(patch, &c.id, expression, setting, (published, source), entry, tol)
        })
        .collect();
    rows.sort_by_key(|r| natural_key(&r.pot));
    rows
}

fn natural_key(id: &str) -> (String, u64) {
    let digits: String =
        id.chars().rev().take_while(|c| c.is_ascii_digit()).collect::<Vec<_>>().into_iter().rev().collect();
    let stem = id[..id.len() - digits.len()].to_string();
    (stem, digits.parse().unwrap_or(0))
}

fn row(
    patch: &Patch,
    pot: &str,
    expression: Option<String>,
    setting: Option<f64>,
    (published, source): (Option<f64>, Option<String>),
    entry: Option<&TableEntry>,
    tol: f64,
) -> PotRow {
    let mut reasons: Vec<String> = Vec::new();
    let place = source.clone().unwrap_or_else(|| "the table".into());
    let own = expression.as_deref().map(|e| eval(patch, e));
    let reference = entry.and_then(|e| e.expression.as_deref()).map(|e| eval(patch, e));
    let communicated = entry.and_then(|e| e.communicated.as_ref());
    let communicated_value = communicated.and_then(|c| eval(patch, &c.expression).ok());
    let computed = match (&own, &reference) {
        (Some(Ok(v)), _) => Some(*v),
        (None, Some(Ok(v))) => Some(*v),
        _ => None,
    };
    for r in [&own, &reference].into_iter().flatten() {
        if let Err(m) = r {
            reasons.push(m.clone());
        }
    }
    let near = |a: f64, b: f64| (a - b).abs() <= tol + 1e-12;
    let mut worst: f64 = 0.0;
    let mut note = |d: f64| worst = if d.abs() > worst.abs() { d } else { worst };

    if let (Some(Ok(mine)), Some(Ok(table_value))) = (&own, &reference) {
        if !near(*mine, *table_value) {
            note(mine - table_value);
            let mut m = format!("the patch's expression gives {mine:.4}, the table's (corrected) one {table_value:.4}");
            if communicated_value.is_some_and(|c| near(c, *mine)) {
                m.push_str(
                    ": the patch has the expression as first communicated, which the table's footnote calls incorrect",
                );
            }
            reasons.push(m);
        }
    }
    match (setting, computed) {
        (Some(s), Some(c)) if !near(s, c) => {
            note(s - c);
            let why = if communicated.is_some_and(|k| near(k.published, s)) {
                "the setting is the value first communicated, computed with the wrong expression".to_string()
            } else if published.is_some_and(|p| near(p, s)) {
                format!("the setting is the published one ({place}); a fresh computation from Table I gives {c:.4} ({:+.2} %): rounding or arithmetic in the thesis", 100.0 * (s - c) / c)
            } else {
                format!("the dial is set {:+.4} off its expression: re-set the pot or check the expression", s - c)
            };
            reasons.push(why);
        }
        (None, Some(_)) => {}
        (None, None) if expression.is_none() && entry.is_none_or(|e| e.expression.is_none()) => {
            reasons.push("no expression to check the setting against".into())
        }
        _ => {}
    }
    if let (Some(p), Some(c)) = (published, computed) {
        let used = setting.unwrap_or(c);
        if !near(p, used) && !communicated.is_some_and(|k| near(k.published, p)) {
            note(used - p);
            if let Some(k) = communicated.filter(|k| near(k.published, used)) {
                let from = k.source.as_deref().map(|s| format!(" ({s})")).unwrap_or_default();
                reasons.push(format!(
                    "the patch uses {used:.4}, the value first communicated{from}; {place} gives the corrected {p:.4}"
                ));
            } else if !reasons.iter().any(|r| r.contains("the published one")) {
                reasons.push(format!("the patch uses {used:.4} where {place} gives {p:.4}"));
            }
        }
    }
    if !reasons.is_empty() {
        if let Some(f) = entry.and_then(|e| e.footnote.as_ref()) {
            reasons.push(format!("footnote: {f}"));
        }
    }
    let bad = worst != 0.0 || reasons.iter().any(|r| r.starts_with("bad expression") || r.contains(": unknown"));
    PotRow {
        pot: pot.to_string(),
        expression: expression.or_else(|| entry.and_then(|e| e.expression.clone())),
        computed,
        setting,
        published,
        source,
        status: if bad { "out of tolerance".into() } else { "ok".into() },
        difference: (worst != 0.0).then_some(worst),
        reason: (!reasons.is_empty()).then(|| reasons.join("; ")),
    }
}
