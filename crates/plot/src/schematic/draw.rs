//! The symbols of an analog-computer program drawing, on the recorder's paper.

use super::geometry::{Layout, FONT_PX, LINE_H};
use super::{Schematic, Symbol};
use crate::draw::{err, INKS, INK_TEXT, PAPER};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

const INK: RGBColor = RGBColor(30, 30, 30);
const WIRE: RGBColor = RGBColor(70, 70, 70);
const FEEDBACK: RGBColor = INKS[1];
const HIGHLIGHT: RGBColor = INKS[0];
const HIGHLIGHT_FILL: RGBColor = RGBColor(255, 236, 170);
const LABEL: RGBColor = RGBColor(20, 90, 120);

type P = (i32, i32);

pub(crate) fn draw<DB: DrawingBackend>(s: &Schematic, l: &Layout, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
    root.fill(&PAPER).map_err(err)?;
    let title = ("sans-serif", 20).into_font().color(&INK_TEXT);
    root.draw(&Text::new(s.title.clone(), (24, 14), title)).map_err(err)?;
    if let Some(c) = &s.caption {
        root.draw(&Text::new(c.clone(), (24, 40), ("sans-serif", 13).into_font().color(&INK_TEXT))).map_err(err)?;
    }
    for w in l.wires.iter().filter(|w| !w.highlighted) {
        wire(root, &w.points, if w.feedback { FEEDBACK } else { WIRE }, 1)?;
    }
    for w in l.wires.iter().filter(|w| w.highlighted) {
        wire(root, &w.points, HIGHLIGHT, 2)?;
    }
    for &p in &l.junctions {
        root.draw(&Circle::new(p, 3, WIRE.filled())).map_err(err)?;
    }
    let label_font = ("sans-serif", 11).into_font().color(&LABEL).pos(Pos::new(HPos::Right, VPos::Bottom));
    for w in &l.wires {
        if let (Some(text), Some(&end)) = (&w.label, w.points.last()) {
            root.draw(&Text::new(text.clone(), (end.0 - 8, end.1 - 1), label_font.clone())).map_err(err)?;
        }
    }
    for (node, placed) in s.nodes.iter().zip(&l.nodes) {
        let (ink, fill) = if node.highlighted { (HIGHLIGHT, HIGHLIGHT_FILL) } else { (INK, PAPER) };
        symbol(root, node.symbol, node.inside.as_deref(), placed.symbol, ink, fill)?;
        let cx = placed.x + placed.w / 2;
        let mut y = placed.symbol.1 + placed.symbol.3 + 3;
        let id_font = ("sans-serif", FONT_PX).into_font().color(&ink).pos(Pos::new(HPos::Center, VPos::Top));
        let line_font = ("sans-serif", FONT_PX).into_font().color(&INK_TEXT).pos(Pos::new(HPos::Center, VPos::Top));
        root.draw(&Text::new(node.id.clone(), (cx, y), id_font)).map_err(err)?;
        for line in &node.lines {
            y += LINE_H;
            root.draw(&Text::new(line.clone(), (cx, y), line_font.clone())).map_err(err)?;
        }
    }
    Ok(())
}

fn wire<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, pts: &[P], ink: RGBColor, width: u32) -> Result<(), String> {
    root.draw(&PathElement::new(pts.to_vec(), ink.stroke_width(width))).map_err(err)?;
    if let Some(&(x, y)) = pts.last() {
        // Every wire enters its input from the left.
        root.draw(&Polygon::new(vec![(x - 7, y - 4), (x - 7, y + 4), (x, y)], ink.filled())).map_err(err)?;
    }
    Ok(())
}

fn poly<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, pts: Vec<P>, ink: RGBColor) -> Result<(), String> {
    root.draw(&PathElement::new(pts, ink.stroke_width(1))).map_err(err)
}

fn outline<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    pts: Vec<P>,
    ink: RGBColor,
    fill: RGBColor,
) -> Result<(), String> {
    root.draw(&Polygon::new(pts.clone(), fill.filled())).map_err(err)?;
    let mut closed = pts;
    closed.push(closed[0]);
    root.draw(&PathElement::new(closed, ink.stroke_width(1))).map_err(err)
}

fn centred<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    text: &str,
    at: P,
    size: u32,
    ink: RGBColor,
) -> Result<(), String> {
    let font = ("sans-serif", size).into_font().color(&ink).pos(Pos::new(HPos::Center, VPos::Center));
    root.draw(&Text::new(text.to_string(), at, font)).map_err(err)
}

fn symbol<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    kind: Symbol,
    inside: Option<&str>,
    (x, y, w, h): (i32, i32, i32, i32),
    ink: RGBColor,
    fill: RGBColor,
) -> Result<(), String> {
    let (cx, cy) = (x + w / 2, y + h / 2);
    let rect = vec![(x, y), (x + w, y), (x + w, y + h), (x, y + h)];
    // Letters, not characters: a combining mark (ẋ as x and U+0307) takes no room.
    let text_size = |t: &str| if t.chars().filter(|&c| !crate::raster::is_mark(c)).count() > 3 { 10 } else { 13 };
    match kind {
        Symbol::Summer | Symbol::Inverter => {
            outline(root, vec![(x, y), (x + w, cy), (x, y + h)], ink, fill)?;
            let glyph = if kind == Symbol::Summer { "Σ" } else { "−1" };
            centred(root, inside.unwrap_or(glyph), (x + w / 3, cy), if kind == Symbol::Summer { 15 } else { 10 }, ink)?;
        }
        Symbol::Integrator => {
            let bar = 14;
            outline(root, vec![(x, y), (x + bar, y), (x + bar, y + h), (x, y + h)], ink, fill)?;
            outline(root, vec![(x + bar, y), (x + w, cy), (x + bar, y + h)], ink, fill)?;
            centred(root, "∫", (x + bar + (w - bar) / 3, cy), 16, ink)?;
        }
        Symbol::Pot => {
            root.draw(&Circle::new((cx, cy), w / 2, fill.filled())).map_err(err)?;
            root.draw(&Circle::new((cx, cy), w / 2, ink.stroke_width(1))).map_err(err)?;
            if let Some(t) = inside {
                centred(root, t, (cx, cy), text_size(t).min(12), ink)?;
            }
        }
        Symbol::Multiplier | Symbol::Divider => {
            outline(root, rect, ink, fill)?;
            centred(root, if kind == Symbol::Multiplier { "×" } else { "÷" }, (cx, cy), 18, ink)?;
        }
        Symbol::Function => {
            outline(root, rect, ink, fill)?;
            centred(root, inside.unwrap_or("f(x)"), (cx, cy), 12, ink)?;
        }
        Symbol::Comparator => {
            outline(root, rect, ink, fill)?;
            poly(root, vec![(x + 8, y + h - 9), (cx, y + h - 9), (cx, y + 9), (x + w - 8, y + 9)], ink)?;
        }
        Symbol::Switch => {
            outline(root, rect, ink, fill)?;
            let (a, b) = ((x + 10, cy + 5), (x + w - 10, cy + 5));
            for p in [a, b] {
                root.draw(&Circle::new(p, 2, ink.filled())).map_err(err)?;
            }
            poly(root, vec![a, (x + w - 12, cy - 7)], ink)?;
        }
        Symbol::Command => {
            outline(root, rect, ink, fill)?;
            poly(root, vec![(x + 7, y + h - 8), (x + w / 3, y + h - 8), (x + w / 3, y + 8), (x + w - 7, y + 8)], ink)?;
        }
        Symbol::Limiter => {
            outline(root, rect, ink, fill)?;
            poly(root, vec![(x + 6, y + h - 8), (x + 15, y + h - 8), (x + w - 15, y + 8), (x + w - 6, y + 8)], ink)?;
        }
        Symbol::DeadZone => {
            outline(root, rect, ink, fill)?;
            poly(root, vec![(x + 6, y + h - 6), (cx - 7, cy), (cx + 7, cy), (x + w - 6, y + 6)], ink)?;
        }
        Symbol::Relay => {
            outline(root, rect, ink, fill)?;
            poly(root, vec![(x + 6, y + h - 8), (cx + 5, y + h - 8), (cx + 5, y + 8), (x + w - 6, y + 8)], ink)?;
            poly(root, vec![(cx + 5, y + 8), (cx - 5, y + 8), (cx - 5, y + h - 8)], ink)?;
        }
        Symbol::Constant | Symbol::SinCos | Symbol::Hold | Symbol::Block => {
            outline(root, rect, ink, fill)?;
            if let Some(t) = inside {
                centred(root, t, (cx, cy), text_size(t), ink)?;
            }
        }
    }
    Ok(())
}
