//! A layered (Sugiyama) layout, left to right by signal flow.
//!
//! 1. Feedback: a depth-first search from the sources (nodes nothing feeds, in the order
//!    given) marks the edges that close a loop; they are reversed for the layering and drawn
//!    back along lanes under the drawing (`route`), so they neither bend the flow nor take
//!    room between the nodes.
//! 2. Layers: longest path from the sources, then every node that feeds others moved as far
//!    right as its consumers allow, so a pot stands beside the amplifier it feeds.
//! 3. Long edges pass through placeholder slots, one per layer and per source (a source's
//!    wires share them, as a bus would).
//! 4. Crossings: barycentre sweeps down and up the layers, keeping the best order found.
//! 5. Heights: each slot pulled toward the mean height of its neighbours (a placeholder
//!    toward its source's), in order and with a gap: the least-squares placement under those
//!    constraints (pool-adjacent-violators), a few rounds; then the jogs a bus is left with
//!    are taken out where there is room.

use super::geometry::{text_width, Dir, Layout, Net, Slot, GAP, LINE_H};
use super::{Schematic, Symbol};
use crate::PlotError;
use std::collections::HashMap;

const TOP: i32 = 64;
const DUMMY_H: i32 = 6;
const SWEEPS: usize = 24;
const ROUNDS: usize = 16;

/// A symbol's size for this many inputs.
fn symbol_size(symbol: Symbol, inputs: usize) -> (i32, i32) {
    let tall = (16 * inputs as i32 + 8).max(36);
    match symbol {
        Symbol::Summer => (40, tall),
        Symbol::Inverter => (30, (16 * inputs as i32 + 8).max(26)),
        Symbol::Integrator => (54, tall),
        Symbol::Pot => (30, 30),
        Symbol::Multiplier | Symbol::Divider => (32, tall.clamp(32, 40)),
        Symbol::Constant => (34, 24),
        _ => (46, (16 * inputs as i32 + 4).max(32)),
    }
}

fn fail(m: String) -> PlotError {
    PlotError::Schematic(m)
}

pub(crate) fn layout(s: &Schematic) -> Result<Layout, PlotError> {
    let n = s.nodes.len();
    let mut index: HashMap<&str, usize> = HashMap::new();
    for (i, node) in s.nodes.iter().enumerate() {
        if index.insert(node.id.as_str(), i).is_some() {
            return Err(fail(format!("two nodes are called `{}`", node.id)));
        }
    }
    let mut edges = Vec::with_capacity(s.edges.len());
    for e in &s.edges {
        let find = |id: &str| {
            index.get(id).copied().ok_or_else(|| fail(format!("the wire {} → {} names no node `{id}`", e.from, e.to)))
        };
        edges.push((find(&e.from)?, find(&e.to)?));
    }
    let back = feedback_edges(n, &edges);
    let layer = layers(n, &edges, &back);
    let layers_n = layer.iter().copied().max().map_or(1, |m| m + 1);

    // Slots: the nodes, then the placeholders of long wires. Feedback wires take none: they
    // run back along lanes under the whole drawing (see `route`).
    let mut inputs = vec![0usize; n];
    for &(_, v) in &edges {
        inputs[v] += 1;
    }
    let mut slots: Vec<Slot> = Vec::new();
    let mut sizes = Vec::with_capacity(n);
    for (i, node) in s.nodes.iter().enumerate() {
        let (sw, sh) = symbol_size(node.symbol, inputs[i]);
        let text = std::iter::once(&node.id).chain(node.lines.iter());
        let tw = text.clone().map(|t| text_width(t)).max().unwrap_or(0);
        let h = sh + 4 + LINE_H * text.count() as i32;
        sizes.push((sw.max(tw), h, sw, sh));
        slots.push(Slot { node: Some(i), layer: layer[i], h, mid: sh / 2, chain: None, y: 0 });
    }
    let mut dummies: HashMap<Net, usize> = HashMap::new();
    let mut routes: Vec<Vec<usize>> = Vec::with_capacity(edges.len());
    for (k, &(u, v)) in edges.iter().enumerate() {
        let mut r = vec![u];
        if !back[k] {
            for l in layer[u] + 1..layer[v] {
                r.push(*dummies.entry((u, l, Dir::Forward)).or_insert_with(|| {
                    slots.push(Slot { node: None, layer: l, h: DUMMY_H, mid: DUMMY_H / 2, chain: Some(u), y: 0 });
                    slots.len() - 1
                }));
            }
        }
        r.push(v);
        routes.push(r);
    }

    // Neighbours in adjacent layers, for the sweeps and the heights.
    let mut near: Vec<Vec<usize>> = vec![Vec::new(); slots.len()];
    for (k, r) in routes.iter().enumerate() {
        for w in r.windows(2).filter(|_| !back[k]) {
            near[w[0]].push(w[1]);
            near[w[1]].push(w[0]);
        }
    }
    for list in &mut near {
        list.sort_unstable();
        list.dedup();
    }
    let mut order: Vec<Vec<usize>> = vec![Vec::new(); layers_n];
    for (i, sl) in slots.iter().enumerate() {
        order[sl.layer].push(i);
    }
    let crossings = reduce_crossings(&slots, &near, &mut order);

    heights(&mut slots, &near, &order, &dummies);
    Ok(super::route::finish(super::route::Placement {
        s,
        edges,
        back,
        layer,
        layers: layers_n,
        slots,
        sizes,
        routes,
        crossings,
    }))
}

/// The slots' heights: each layer started centred on one line (so the rounds have no slope to
/// follow), placed by its neighbours in alternate sweeps down and up, the long wires
/// straightened, the whole moved to start at the top.
fn heights(slots: &mut [Slot], near: &[Vec<usize>], order: &[Vec<usize>], dummies: &HashMap<Net, usize>) {
    for list in order {
        let total: i32 = list.iter().map(|&i| slots[i].h + GAP as i32).sum();
        let mut y = TOP - total / 2;
        for &i in list {
            slots[i].y = y;
            y += slots[i].h + GAP as i32;
        }
    }
    for round in 0..ROUNDS {
        let down = round % 2 == 0;
        let ls: Vec<usize> = if down { (0..order.len()).collect() } else { (0..order.len()).rev().collect() };
        for l in ls {
            place_layer(slots, near, &order[l]);
        }
    }
    straighten(slots, order, dummies);
    let top = slots.iter().map(|s| s.y).min().unwrap_or(TOP);
    for sl in slots.iter_mut() {
        sl.y += TOP - top;
    }
}

/// The edges that close a loop, found by a depth-first search from the nodes nothing feeds.
fn feedback_edges(n: usize, edges: &[(usize, usize)]) -> Vec<bool> {
    let mut out: Vec<Vec<(usize, usize)>> = vec![Vec::new(); n];
    let mut fed = vec![false; n];
    for (k, &(u, v)) in edges.iter().enumerate() {
        out[u].push((v, k));
        fed[v] = true;
    }
    let mut back = vec![false; edges.len()];
    let mut state = vec![0u8; n]; // 0 new, 1 on the path, 2 done
    let roots = (0..n).filter(|&i| !fed[i]).chain(0..n);
    for root in roots {
        if state[root] != 0 {
            continue;
        }
        let mut stack: Vec<(usize, usize)> = vec![(root, 0)];
        state[root] = 1;
        while let Some(&mut (u, ref mut next)) = stack.last_mut() {
            if let Some(&(v, k)) = out[u].get(*next) {
                *next += 1;
                match state[v] {
                    0 => {
                        state[v] = 1;
                        stack.push((v, 0));
                    }
                    1 => back[k] = true,
                    _ => {}
                }
            } else {
                state[u] = 2;
                stack.pop();
            }
        }
    }
    back
}

/// Layers by longest path over the edges with the feedback reversed; then each node that
/// feeds others moved right up to its nearest consumer.
fn layers(n: usize, edges: &[(usize, usize)], back: &[bool]) -> Vec<usize> {
    let mut succ: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut indeg = vec![0usize; n];
    for (k, &(u, v)) in edges.iter().enumerate() {
        if u == v {
            continue;
        }
        let (a, b) = if back[k] { (v, u) } else { (u, v) };
        succ[a].push(b);
        indeg[b] += 1;
    }
    let mut topo = Vec::with_capacity(n);
    let mut ready: Vec<usize> = (0..n).rev().filter(|&i| indeg[i] == 0).collect();
    while let Some(u) = ready.pop() {
        topo.push(u);
        for &v in &succ[u] {
            indeg[v] -= 1;
            if indeg[v] == 0 {
                ready.push(v);
            }
        }
    }
    let mut layer = vec![0usize; n];
    for &u in &topo {
        for &v in &succ[u] {
            layer[v] = layer[v].max(layer[u] + 1);
        }
    }
    for &u in topo.iter().rev() {
        if let Some(m) = succ[u].iter().map(|&v| layer[v]).min() {
            layer[u] = layer[u].max(m.saturating_sub(1));
        }
    }
    layer
}

/// Orders each layer by the barycentre of its neighbours, sweeping down and up; returns the
/// crossings of the best order found, which `order` is left in.
fn reduce_crossings(slots: &[Slot], near: &[Vec<usize>], order: &mut [Vec<usize>]) -> usize {
    let mut pos = vec![0f64; slots.len()];
    let set_pos = |order: &[Vec<usize>], pos: &mut [f64]| {
        for list in order {
            for (j, &i) in list.iter().enumerate() {
                pos[i] = j as f64;
            }
        }
    };
    set_pos(order, &mut pos);
    let mut best = (count_crossings(slots, near, order, &pos), order.to_vec());
    let layers = order.len();
    for sweep in 0..SWEEPS {
        let down = sweep % 2 == 0;
        let ls: Vec<usize> = if down { (1..layers).collect() } else { (0..layers.saturating_sub(1)).rev().collect() };
        for l in ls {
            let reference = if down { l - 1 } else { l + 1 };
            let mut key: HashMap<usize, f64> = HashMap::new();
            for &i in &order[l] {
                let ns: Vec<f64> = near[i].iter().filter(|&&j| slots[j].layer == reference).map(|&j| pos[j]).collect();
                let k = if ns.is_empty() { pos[i] } else { ns.iter().sum::<f64>() / ns.len() as f64 };
                key.insert(i, k);
            }
            order[l].sort_by(|a, b| key[a].total_cmp(&key[b]));
            for (j, &i) in order[l].iter().enumerate() {
                pos[i] = j as f64;
            }
        }
        let c = count_crossings(slots, near, order, &pos);
        if c < best.0 {
            best = (c, order.to_vec());
        }
    }
    order.clone_from_slice(&best.1);
    best.0
}

fn count_crossings(slots: &[Slot], near: &[Vec<usize>], order: &[Vec<usize>], pos: &[f64]) -> usize {
    let mut total = 0;
    for (l, list) in order.iter().enumerate() {
        let pairs: Vec<(f64, f64)> = list
            .iter()
            .flat_map(|&i| near[i].iter().filter(|&&j| slots[j].layer == l + 1).map(move |&j| (pos[i], pos[j])))
            .collect();
        for a in 0..pairs.len() {
            for b in a + 1..pairs.len() {
                let (p, q) = (pairs[a], pairs[b]);
                if (p.0 - q.0) * (p.1 - q.1) < 0.0 {
                    total += 1;
                }
            }
        }
    }
    total
}

/// Moves a layer's slots toward the mean height of their neighbours, keeping their order and
/// a gap: the least-squares placement under those constraints (pool adjacent violators).
fn place_layer(slots: &mut [Slot], near: &[Vec<usize>], list: &[usize]) {
    if list.is_empty() {
        return;
    }
    let centre = |slots: &[Slot], i: usize| (slots[i].y + slots[i].mid) as f64;
    let mut desired: Vec<f64> = Vec::with_capacity(list.len());
    for &i in list {
        let mut ns: Vec<f64> = near[i].iter().map(|&j| centre(slots, j)).collect();
        if let Some(u) = slots[i].chain {
            // A long wire runs on at its source's height.
            ns = vec![centre(slots, u)];
        }
        desired.push(if ns.is_empty() { centre(slots, i) } else { ns.iter().sum::<f64>() / ns.len() as f64 });
    }
    // Minimum distance between successive centres, accumulated: z_i = c_i − offset_i must not decrease.
    let mut offset = vec![0f64; list.len()];
    for j in 1..list.len() {
        let (p, q) = (&slots[list[j - 1]], &slots[list[j]]);
        offset[j] = offset[j - 1] + (p.h - p.mid) as f64 + GAP + q.mid as f64;
    }
    let target: Vec<f64> = desired.iter().zip(&offset).map(|(d, o)| d - o).collect();
    let z = isotonic(&target);
    for (j, &i) in list.iter().enumerate() {
        slots[i].y = (z[j] + offset[j]).round() as i32 - slots[i].mid;
    }
}

/// Takes out the small jogs the placement leaves in a long wire: each placeholder moves to the
/// height of the one before it on its way, where its layer has room.
fn straighten(slots: &mut [Slot], order: &[Vec<usize>], dummies: &HashMap<Net, usize>) {
    let mut at = vec![0usize; slots.len()];
    for list in order {
        for (j, &i) in list.iter().enumerate() {
            at[i] = j;
        }
    }
    let visit = |i: usize, prev: usize, slots: &mut [Slot]| {
        let l = slots[i].layer;
        let want = slots[prev].y + slots[prev].mid - slots[i].mid;
        let j = at[i];
        let room_above = j == 0 || {
            let a = &slots[order[l][j - 1]];
            want >= a.y + a.h + (GAP / 2.0) as i32
        };
        let room_below = j + 1 == order[l].len() || {
            let b = &slots[order[l][j + 1]];
            want + slots[i].h + (GAP / 2.0) as i32 <= b.y
        };
        if room_above && room_below {
            slots[i].y = want;
        }
    };
    let mut keys: Vec<&Net> = dummies.keys().collect();
    // Each way left to right, from its source.
    keys.sort_unstable();
    for &(u, l, d) in keys {
        let prev = if slots[u].layer + 1 == l { Some(u) } else { dummies.get(&(u, l - 1, d)).copied() };
        if let Some(p) = prev {
            visit(dummies[&(u, l, d)], p, slots);
        }
    }
}

/// The non-decreasing sequence nearest to `v` in least squares.
fn isotonic(v: &[f64]) -> Vec<f64> {
    let mut blocks: Vec<(f64, usize)> = Vec::new(); // (mean, count)
    for &x in v {
        blocks.push((x, 1));
        while blocks.len() > 1 && blocks[blocks.len() - 2].0 > blocks[blocks.len() - 1].0 {
            let (m2, c2) = blocks.pop().expect("two blocks");
            let (m1, c1) = blocks.pop().expect("two blocks");
            blocks.push(((m1 * c1 as f64 + m2 * c2 as f64) / (c1 + c2) as f64, c1 + c2));
        }
    }
    blocks.into_iter().flat_map(|(m, c)| std::iter::repeat_n(m, c)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn isotonic_pools_the_violators() {
        assert_eq!(isotonic(&[1.0, 3.0, 2.0, 4.0]), vec![1.0, 2.5, 2.5, 4.0]);
    }

    #[test]
    fn a_loop_has_one_feedback_edge_and_layers_follow_the_flow() {
        // a → b → c → b: the edge c → b closes the loop.
        let edges = [(0, 1), (1, 2), (2, 1)];
        let back = feedback_edges(3, &edges);
        assert_eq!(back, vec![false, false, true]);
        let l = layers(3, &edges, &back);
        assert!(l[0] < l[1] && l[1] < l[2], "{l:?}");
    }
}
