//! `patchboard draw`: a patch board as a schematic, in the analog computer's symbols: the
//! engine's [`Board`] (what each kind looks like, its wires, what a mod changes) as the plot
//! crate's generic nodes and edges, which it lays out and draws.

use patchboard_engine::board::Board;
use patchboard_patch::Patch;
use patchboard_plot::{Edge, Node, Schematic, Symbol};

/// The patch as a schematic under `title`; with `base`, what differs from it is highlighted.
pub fn schematic(patch: &Patch, base: Option<&Patch>, title: &str) -> Schematic {
    let board = Board::of(patch, base);
    let nodes = board
        .parts
        .into_iter()
        .map(|p| Node {
            id: p.id,
            symbol: Symbol::named(p.look.symbol),
            inside: p.look.inside,
            lines: p.look.lines,
            highlighted: p.highlighted,
        })
        .collect();
    let edges = board
        .wires
        .into_iter()
        .map(|w| Edge { from: w.from, to: w.to, label: w.label, highlighted: w.highlighted })
        .collect();
    Schematic { title: title.to_string(), caption: board.caption, nodes, edges }
}
