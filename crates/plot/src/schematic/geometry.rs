//! What a schematic's layout is made of: the boxes placed, the wires routed, the slots of the
//! layers, and the measures both the layout (`layout.rs`) and the router (`route.rs`) keep to.

use plotters::style::IntoFont;

/// Where one node went: its box (symbol and text), its symbol's box and its ports.
#[derive(Debug, Clone, PartialEq)]
pub struct Placed {
    pub id: String,
    pub layer: usize,
    /// Top-left corner and size of the whole node (symbol and text under it).
    pub x: i32,
    pub y: i32,
    pub w: i32,
    pub h: i32,
    /// The symbol's box: x, y, width, height.
    pub symbol: (i32, i32, i32, i32),
}

/// One wire as drawn: an orthogonal polyline from the source's output to the target's input.
#[derive(Debug, Clone, PartialEq)]
pub struct Wire {
    pub from: String,
    pub to: String,
    pub label: Option<String>,
    pub highlighted: bool,
    /// Drawn back, right to left: the edge closes a loop.
    pub feedback: bool,
    pub points: Vec<(i32, i32)>,
}

/// A schematic placed: nodes in the order given, wires in the order of the edges.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    pub nodes: Vec<Placed>,
    pub wires: Vec<Wire>,
    /// Where a wire branches (drawn as a dot).
    pub junctions: Vec<(i32, i32)>,
    pub layers: usize,
    /// Crossings between adjacent layers in the order chosen.
    pub crossings: usize,
    pub width: u32,
    pub height: u32,
}

pub(crate) const FONT_PX: u32 = 12;
pub(crate) const LINE_H: i32 = 14;
pub(super) const MARGIN: i32 = 24;
pub(super) const GAP: f64 = 20.0;

/// The width of a text in the schematic's font.
pub(crate) fn text_width(text: &str) -> i32 {
    let font = ("sans-serif", FONT_PX).into_font();
    font.box_size(text).map(|(w, _)| w as i32).unwrap_or(7 * text.chars().count() as i32)
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(super) enum Dir {
    Forward,
    Back,
}

/// A source, a layer or channel, and a way: the key of a placeholder, and of a net (a source's
/// wires one way in one channel, which share a vertical track).
pub(super) type Net = (usize, usize, Dir);

pub(super) struct Slot {
    pub node: Option<usize>,
    pub layer: usize,
    pub h: i32,
    /// From the slot's top to where wires meet it (the symbol's middle).
    pub mid: i32,
    /// A placeholder's source: its placeholders want one height, so its bus runs straight.
    pub chain: Option<usize>,
    pub y: i32,
}
