//! Schematics: boxes and wires in the standard analog-computer symbols, laid out left to right
//! by signal flow.
//!
//! A [`Schematic`] is generic: nodes with an id, a [`Symbol`], label lines and a highlighted
//! flag, and edges from node to node with an optional gain label. The caller says what each
//! component is; this module only places and draws. [`Schematic::layout`] is the placement
//! alone, as numbers, so it can be checked without drawing.

mod draw;
mod geometry;
mod layout;
mod route;

use crate::render::{self, Figure, Format};
use crate::PlotError;
pub use geometry::{Layout, Placed, Wire};

/// The drawing of a component.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Symbol {
    /// Triangle with Σ: an inverting summer.
    Summer,
    /// Small triangle with −1.
    Inverter,
    /// Triangle behind a bar with ∫.
    Integrator,
    /// Circle with the pot's number inside.
    Pot,
    /// Square with ×.
    Multiplier,
    /// Square with ÷.
    Divider,
    /// Box with f(x).
    Function,
    /// Box with a step.
    Comparator,
    /// Box with a contact.
    Switch,
    /// Small box with the value: a reference.
    Constant,
    /// Box with a step and the run input's name.
    Command,
    /// Box with a saturation curve.
    Limiter,
    /// Box with a dead-zone curve.
    DeadZone,
    /// Box with sin or cos (the `inside` text).
    SinCos,
    /// Box with T/H or S/H (the `inside` text).
    Hold,
    /// Box with a hysteresis loop.
    Relay,
    /// A plain box with its `inside` text.
    Block,
}

impl Symbol {
    /// Every symbol, with the name a caller may give it by.
    pub const NAMED: &[(&str, Symbol)] = &[
        ("summer", Symbol::Summer),
        ("inverter", Symbol::Inverter),
        ("integrator", Symbol::Integrator),
        ("pot", Symbol::Pot),
        ("multiplier", Symbol::Multiplier),
        ("divider", Symbol::Divider),
        ("function", Symbol::Function),
        ("comparator", Symbol::Comparator),
        ("switch", Symbol::Switch),
        ("constant", Symbol::Constant),
        ("command", Symbol::Command),
        ("limiter", Symbol::Limiter),
        ("dead_zone", Symbol::DeadZone),
        ("sincos", Symbol::SinCos),
        ("hold", Symbol::Hold),
        ("relay", Symbol::Relay),
        ("block", Symbol::Block),
    ];

    /// The symbol of that name; a plain box for a name it does not know.
    pub fn named(name: &str) -> Symbol {
        Symbol::NAMED.iter().find(|(n, _)| *n == name).map_or(Symbol::Block, |(_, s)| *s)
    }
}

/// One component.
#[derive(Debug, Clone, PartialEq)]
pub struct Node {
    pub id: String,
    pub symbol: Symbol,
    /// A short text inside the symbol: a pot's number, `sin`, a function's f(x).
    pub inside: Option<String>,
    /// Lines written under the symbol, after the id: a setting, an IC, a function's name.
    pub lines: Vec<String>,
    /// Drawn in the highlight ink (e.g. what a modification adds or changes).
    pub highlighted: bool,
}

impl Node {
    pub fn new(id: impl Into<String>, symbol: Symbol) -> Self {
        Node { id: id.into(), symbol, inside: None, lines: Vec::new(), highlighted: false }
    }
    pub fn inside(mut self, text: impl Into<String>) -> Self {
        self.inside = Some(text.into());
        self
    }
    pub fn line(mut self, text: impl Into<String>) -> Self {
        self.lines.push(text.into());
        self
    }
    pub fn highlighted(mut self, on: bool) -> Self {
        self.highlighted = on;
        self
    }
}

/// A wire from one node's output to an input of another, its gain (or port) written there.
#[derive(Debug, Clone, PartialEq)]
pub struct Edge {
    pub from: String,
    pub to: String,
    pub label: Option<String>,
    pub highlighted: bool,
}

impl Edge {
    pub fn new(from: impl Into<String>, to: impl Into<String>) -> Self {
        Edge { from: from.into(), to: to.into(), label: None, highlighted: false }
    }
    pub fn label(mut self, text: impl Into<String>) -> Self {
        self.label = Some(text.into());
        self
    }
    pub fn highlighted(mut self, on: bool) -> Self {
        self.highlighted = on;
        self
    }
}

/// A whole schematic under a title, with an optional caption line (e.g. a key to the
/// highlight).
///
/// The layout follows the signal from the nodes nothing feeds, in the order given, and the
/// edges that close a loop on that way are drawn back: list the program's inputs first.
#[derive(Debug, Clone, PartialEq)]
pub struct Schematic {
    pub title: String,
    pub caption: Option<String>,
    pub nodes: Vec<Node>,
    pub edges: Vec<Edge>,
}

impl Schematic {
    /// Where every node and wire goes; an edge naming no node, or two nodes of one id, is an
    /// error.
    pub fn layout(&self) -> Result<Layout, PlotError> {
        crate::font::register_font();
        layout::layout(self)
    }

    /// The schematic as PNG or SVG bytes, at the size its layout needs.
    pub fn render(&self, format: Format) -> Result<Vec<u8>, PlotError> {
        let layout = self.layout()?;
        let (w, h) = (layout.width, layout.height);
        render::render(&Drawing { schematic: self, layout }, format, w, h)
    }
}

/// A schematic with its layout, ready to draw.
struct Drawing<'a> {
    schematic: &'a Schematic,
    layout: Layout,
}

impl Figure for Drawing<'_> {
    fn is_empty(&self) -> bool {
        self.schematic.nodes.is_empty()
    }

    fn draw<DB: plotters::prelude::DrawingBackend>(
        &self,
        root: &plotters::prelude::DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<(), String> {
        draw::draw(self.schematic, &self.layout, root)
    }
}
