//! Reading one patched component into a typed block: its inputs and its settings, each
//! mistake a located diagnostic.

use crate::signal::Term;
use patchboard_patch::expr::Expr;
use patchboard_patch::fields::{check_keys, number};
use patchboard_patch::yaml::Node;
use patchboard_patch::{Component, Diagnostic, Diagnostics, InputValue, Location, RunInput, Scope};

/// Which number a potentiometer uses when it has both a setting and an expression.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PotMode {
    /// The numeric `setting`, as the machine's operator set the dial.
    #[default]
    Settings,
    /// The `expression` evaluated from the parameters and run inputs.
    Computed,
}

/// One wire into a component: the source's id and the amplifier input gain.
#[derive(Debug, Clone, PartialEq)]
pub struct Input {
    pub source: String,
    pub gain: f64,
    pub location: Location,
}

impl Input {
    /// Reads `id`, `id*gain`, `gain*id` or `{from: id, gain: g}`.
    pub fn parse(node: &Node) -> Result<Input, Diagnostic> {
        let bad = |what: &str| {
            Diagnostic::new(node.location.clone(), format!("cannot read the input {}: {what}", node.describe()))
                .help("write an input as `ID`, `ID*GAIN` (e.g. `pot3*10`) or `{from: ID, gain: GAIN}`")
        };
        if node.as_map().is_some() {
            let from = node.get("from").and_then(|n| n.as_str()).ok_or_else(|| bad("no `from`"))?;
            let gain = match node.get("gain") {
                Some(g) => number(g, "an input gain")?,
                None => 1.0,
            };
            return Ok(Input { source: from.to_string(), gain, location: node.location.clone() });
        }
        if node.as_seq().is_some() {
            return Err(Diagnostic::new(node.location.clone(), "an input is one wire, not a list").help(
                "several inputs go under `inputs: [...]`; one is `ID`, `ID*GAIN` (e.g. `pot3*10`) or `{from: ID, gain: GAIN}`",
            ));
        }
        let text = node.as_str().ok_or_else(|| bad("not text"))?.trim();
        let mut source = None;
        let mut gain = 1.0;
        for part in text.split('*').map(str::trim) {
            if let Some(g) = patchboard_patch::yaml::parse_number(part) {
                gain *= g;
            } else if source.is_none() && !part.is_empty() {
                source = Some(part);
            } else {
                return Err(bad("it names more than one source, or none"));
            }
        }
        let mut source = source.ok_or_else(|| bad("it names no source"))?;
        if let Some(rest) = source.strip_prefix('-') {
            source = rest.trim();
            gain = -gain;
        }
        if !source.chars().all(|c| c.is_alphanumeric() || c == '_' || c == '.') {
            return Err(bad("an id has only letters, digits, `_` and `.`"));
        }
        Ok(Input { source: source.to_string(), gain, location: node.location.clone() })
    }
}

/// What a component builder reads its fields through.
pub struct Ctx<'a> {
    /// The run inputs and parameters, as the machine holds them now.
    pub scope: Scope<'a>,
    pub component: &'a Component,
    pub pots: PotMode,
    /// A pot's dial set from outside (a live setting), over its `setting` and `expression`.
    pub dial: Option<f64>,
    pub diags: &'a mut Diagnostics,
    /// Every run input and parameter the component's numbers were read from: what a change
    /// must rebuild.
    pub used: Vec<String>,
    /// Every wire the builder read, in order: the block's [`Term`]s number them (`src`) until
    /// the machine resolves each to the component it names.
    pub wires: Vec<Input>,
}

impl<'a> Ctx<'a> {
    pub fn new(scope: Scope<'a>, component: &'a Component, pots: PotMode, diags: &'a mut Diagnostics) -> Self {
        Ctx { scope, component, pots, dial: None, diags, used: Vec::new(), wires: Vec::new() }
    }

    pub fn id(&self) -> &str {
        &self.component.id
    }

    fn here(&self, node: Option<&Node>) -> Location {
        node.map(|n| n.location.clone()).unwrap_or_else(|| self.component.location.clone())
    }

    /// Records a diagnostic about this component.
    pub fn error(&mut self, at: Option<&Node>, message: impl Into<String>, help: Option<String>) {
        let mut d = Diagnostic::new(self.here(at), message).component(self.component.id.clone());
        if let Some(h) = help {
            d = d.help(h);
        }
        self.diags.push(d);
    }

    /// Reports fields this kind does not read.
    pub fn keys(&mut self, known: &[&str]) {
        let node = Node {
            value: patchboard_patch::yaml::Value::Map(self.component.fields.clone()),
            location: self.component.location.clone(),
        };
        let what = article(&self.component.kind);
        check_keys(&node, known, &what, Some(&self.component.id), self.diags);
    }

    /// A wire read: its term, numbered among the wires until the machine resolves it.
    fn wire(&mut self, input: Input) -> Term {
        let term = Term { src: self.wires.len() as u32, gain: input.gain };
        self.wires.push(input);
        term
    }

    /// A list of inputs under `inputs` (or a single one under `input`); `min` are required.
    pub fn inputs(&mut self, min: usize) -> Vec<Term> {
        let mut nodes: Vec<&Node> = Vec::new();
        if let Some(n) = self.component.field("input") {
            nodes.push(n);
        }
        if let Some(n) = self.component.field("inputs") {
            match n.as_seq() {
                Some(items) => nodes.extend(items.iter()),
                None => nodes.push(n),
            }
        }
        let mut out = Vec::new();
        let mut unreadable = false;
        for n in nodes {
            match Input::parse(n) {
                Ok(i) => out.push(self.wire(i)),
                Err(d) => {
                    unreadable = true;
                    self.diags.push(d.component(self.component.id.clone()));
                }
            }
        }
        // An input that could not be read is reported already; do not also call it missing.
        if out.len() < min && !unreadable {
            let kind = self.component.kind.clone();
            self.error(
                None,
                format!(
                    "{} needs {min} input{}; {} connected",
                    article(&kind),
                    if min == 1 { "" } else { "s" },
                    out.len()
                ),
                Some(format!("connect it with `inputs: [ID, ID*10]`{}", if min == 1 { " or `input: ID`" } else { "" })),
            );
        }
        out
    }

    /// One required input under `key` (a named port such as a switch's `control`).
    pub fn port(&mut self, key: &str) -> Option<Term> {
        match self.component.field(key) {
            Some(n) => match Input::parse(n) {
                Ok(i) => Some(self.wire(i)),
                Err(d) => {
                    self.diags.push(d.component(self.component.id.clone()));
                    None
                }
            },
            None => {
                let kind = self.component.kind.clone();
                self.error(
                    None,
                    format!("required input `{key}` of this `{kind}` is unconnected"),
                    Some(format!("add `{key}: ID`")),
                );
                None
            }
        }
    }

    /// A number under `key`; `default` when absent, an error when absent and required.
    pub fn number(&mut self, key: &str, default: Option<f64>) -> Option<f64> {
        let component = self.component;
        match component.field(key) {
            Some(n) => match self.value(n) {
                Ok(v) => Some(v),
                Err(m) => {
                    self.error(Some(n), format!("`{key}`: {m}"), None);
                    None
                }
            },
            None if default.is_some() => default,
            None => {
                let kind = self.component.kind.clone();
                self.error(None, format!("{} needs `{key}`", article(&kind)), None);
                None
            }
        }
    }

    /// A number written as a literal or as an expression over the patch's names.
    pub fn value(&mut self, node: &Node) -> Result<f64, String> {
        if let Some(v) = node.as_f64() {
            return Ok(v);
        }
        let src = node.as_str().ok_or_else(|| format!("expected a number, found {}", node.describe()))?;
        self.expression(src)
    }

    /// Evaluates an expression, naming unknown parameters with the closest known one.
    pub fn expression(&mut self, src: &str) -> Result<f64, String> {
        let e = Expr::parse(src).map_err(|e| format!("bad expression `{src}`: {e}"))?;
        self.used.extend(e.names().into_iter().map(str::to_string));
        let scope = self.scope;
        e.eval(&|n| scope.lookup(n)).map_err(|err| {
            let mut m = format!("expression `{src}`: {err}");
            if let patchboard_patch::expr::EvalError::Unknown(n) = &err {
                let names = scope.names();
                if let Some(s) = patchboard_patch::closest(n, names.iter().copied()) {
                    m.push_str(&format!("; did you mean `{s}`?"));
                }
            }
            m
        })
    }

    /// A run input by name, recorded as used.
    pub fn run_input(&mut self, name: &str) -> Option<&'a RunInput> {
        self.used.push(name.to_string());
        self.scope.input(name)
    }

    /// The value of a run input a command reads.
    pub fn signal(&mut self, name: &str) -> Option<&'a InputValue> {
        self.run_input(name).map(|i| &i.value)
    }

    /// A list of numbers under `key`.
    pub fn numbers(&mut self, key: &str) -> Option<Vec<f64>> {
        let component = self.component;
        let n = component.field(key)?;
        let Some(items) = n.as_seq() else {
            self.error(Some(n), format!("`{key}` must be a list of numbers"), None);
            return None;
        };
        let vals: Result<Vec<f64>, String> = items.iter().map(|i| self.value(i)).collect();
        match vals {
            Ok(v) => Some(v),
            Err(m) => {
                self.error(Some(n), format!("`{key}`: {m}"), None);
                None
            }
        }
    }

    /// Optional `limits: [lo, hi]` with lo < hi, and within ±1 when `full_scale`: `Some(None)`
    /// when absent, `None` when written wrong (the diagnostic is recorded), as every reader here.
    pub fn limits(&mut self, full_scale: bool) -> Option<Option<(f64, f64)>> {
        let present = self.field("limits").is_some();
        match self.numbers("limits") {
            Some(l) if l.len() == 2 && l[0] < l[1] && (!full_scale || (l[0] >= -1.0 && l[1] <= 1.0)) => {
                Some(Some((l[0], l[1])))
            }
            Some(_) => {
                let at = self.field("limits").cloned();
                let (what, help) = if full_scale {
                    (
                        "`limits` must be [lo, hi] with −1 ≤ lo < hi ≤ 1",
                        "a feedback limiter bounds the output within full scale",
                    )
                } else {
                    ("`limits` must be [lo, hi] with lo < hi", "for example `limits: [-1, 1]`")
                };
                self.error(at.as_ref(), what, Some(help.into()));
                None
            }
            None if present => None,
            None => Some(None),
        }
    }

    pub fn text(&mut self, key: &str) -> Option<String> {
        self.component.field(key).and_then(|n| n.as_str()).map(str::to_string)
    }

    pub fn field(&self, key: &str) -> Option<&Node> {
        self.component.field(key)
    }
}

/// "a `pot`", "an `integrator`": a component kind with its article.
pub fn article(kind: &str) -> String {
    let an = kind.starts_with(|c: char| "aeiou".contains(c.to_ascii_lowercase()));
    format!("{} `{kind}`", if an { "an" } else { "a" })
}
