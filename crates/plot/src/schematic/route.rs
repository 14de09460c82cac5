//! Wires for a placed schematic: orthogonal, their vertical runs on tracks in the channels
//! between layers, and the feedback wires along lanes under the whole drawing.
//!
//! A source's runs one way in one channel share a track, so a fan-out reads as one wire
//! branching (with a dot where it does). A feedback wire leaves its source to the right, drops
//! to its lane, runs back left and rises into its target from the left, as on a program
//! drawing; lanes are shared by feedback that spans different layers.

use super::geometry::{text_width, Dir, Layout, Net, Placed, Slot, Wire, GAP, MARGIN};
use super::Schematic;
use std::collections::HashMap;

const TRACK: i32 = 9;
const PAD_L: i32 = 10;
const LANE: i32 = 12;

/// What the layering and placement leave for the routing.
pub(super) struct Placement<'a> {
    pub s: &'a Schematic,
    pub edges: Vec<(usize, usize)>,
    pub back: Vec<bool>,
    pub layer: Vec<usize>,
    pub layers: usize,
    pub slots: Vec<Slot>,
    /// Per node: width, height, symbol width, symbol height.
    pub sizes: Vec<(i32, i32, i32, i32)>,
    pub routes: Vec<Vec<usize>>,
    pub crossings: usize,
}

/// A vertical run of a wire: its channel (left of that layer), its net, from y, to y.
type Run = (usize, Net, i32, i32);

impl Placement<'_> {
    fn mid(&self, i: usize) -> i32 {
        self.slots[i].y + self.slots[i].mid
    }

    /// Lanes under the drawing, from `floor` down: one per source's feedback, shared where
    /// spans do not meet; each source's lane height, and how many lanes.
    fn lanes(&self, floor: i32) -> (HashMap<usize, i32>, usize) {
        let (edges, layer) = (&self.edges, &self.layer);
        let mut spans: HashMap<usize, (usize, usize)> = HashMap::new();
        for (_, &(u, v)) in edges.iter().enumerate().filter(|(k, _)| self.back[*k]) {
            let e = spans.entry(u).or_insert((layer[v], layer[u]));
            e.0 = e.0.min(layer[v]);
        }
        let mut by_start: Vec<(usize, (usize, usize))> = spans.into_iter().collect();
        by_start.sort_by_key(|&(u, (a, b))| (a, b, u));
        let mut lane_end: Vec<usize> = Vec::new();
        let mut lane_of: HashMap<usize, i32> = HashMap::new();
        for (u, (a, b)) in by_start {
            let lane = match lane_end.iter().position(|&e| e + 1 < a) {
                Some(l) => l,
                None => {
                    lane_end.push(0);
                    lane_end.len() - 1
                }
            };
            lane_end[lane] = b;
            lane_of.insert(u, floor + lane as i32 * LANE + LANE / 2);
        }
        (lane_of, lane_end.len())
    }

    /// Input ports: a node's wires in the order of the heights they come from.
    fn ports(&self, lane_of: &HashMap<usize, i32>) -> Vec<i32> {
        let (edges, routes) = (&self.edges, &self.routes);
        let comes_from =
            |k: usize| if self.back[k] { lane_of[&edges[k].0] } else { self.mid(routes[k][routes[k].len() - 2]) };
        let mut port = vec![0i32; edges.len()];
        for v in 0..self.s.nodes.len() {
            let mut incoming: Vec<(i32, usize)> =
                (0..edges.len()).filter(|&k| edges[k].1 == v).map(|k| (comes_from(k), k)).collect();
            incoming.sort();
            let (sh, count) = (self.sizes[v].3, incoming.len() as i32);
            for (j, (_, k)) in incoming.into_iter().enumerate() {
                port[k] = self.slots[v].y + (j as i32 + 1) * sh / (count + 1);
            }
        }
        port
    }

    /// Every wire's vertical runs (channel c is left of layer c).
    fn runs(&self, lane_of: &HashMap<usize, i32>, port: &[i32]) -> Vec<Vec<Run>> {
        let layer = &self.layer;
        let mut runs: Vec<Vec<Run>> = Vec::with_capacity(self.edges.len());
        for (k, r) in self.routes.iter().enumerate() {
            let (u, v) = self.edges[k];
            if self.back[k] {
                let lane = lane_of[&u];
                runs.push(vec![
                    (layer[u] + 1, (u, layer[u] + 1, Dir::Back), self.mid(u), lane),
                    (layer[v], (u, layer[v], Dir::Back), lane, port[k]),
                ]);
            } else {
                let list = (0..r.len() - 1)
                    .map(|j| {
                        let c = self.slots[r[j + 1]].layer;
                        let to = if j + 2 == r.len() { port[k] } else { self.mid(r[j + 1]) };
                        (c, (u, c, Dir::Forward), self.mid(r[j]), to)
                    })
                    .collect();
                runs.push(list);
            }
        }
        runs
    }

    /// Columns and channels across: each layer's column width and x, each channel's width
    /// (its tracks, and room at its right for the labels at the next layer's inputs), and the
    /// drawing's width (wide enough for the title, 20 px, and the caption, 13 px, too).
    fn columns(&self, tracks: &[i32]) -> (Vec<i32>, Vec<i32>, i32) {
        let (s, layer, layers) = (self.s, &self.layer, self.layers);
        let mut col_w = vec![30i32; layers];
        for (i, sz) in self.sizes.iter().enumerate() {
            col_w[layer[i]] = col_w[layer[i]].max(sz.0);
        }
        let mut label_w = vec![0i32; layers + 1];
        for (k, e) in s.edges.iter().enumerate() {
            if let Some(t) = &e.label {
                let c = layer[self.edges[k].1];
                label_w[c] = label_w[c].max(text_width(t) * 11 / 12);
            }
        }
        let ch_w: Vec<i32> =
            tracks.iter().zip(&label_w).map(|(&t, &lw)| (PAD_L + t * TRACK + lw + 14).max(36)).collect();
        let mut col_x = vec![0i32; layers];
        let mut x = MARGIN + ch_w[0];
        for l in 0..layers {
            col_x[l] = x;
            x += col_w[l] + ch_w[l + 1];
        }
        let heading = (text_width(&s.title) * 20 / 12).max(s.caption.as_deref().map_or(0, |c| text_width(c) * 13 / 12));
        (col_w, col_x, (x + MARGIN).max(heading + 2 * MARGIN))
    }
}

/// Each net's track within its channel, and how many tracks each channel has: nets whose
/// spans do not meet share a track.
fn tracks(runs: &[Vec<Run>], layers: usize) -> (HashMap<Net, i32>, Vec<i32>) {
    let mut extent: HashMap<Net, (i32, i32)> = HashMap::new();
    for &(_, net, a, b) in runs.iter().flatten() {
        let e = extent.entry(net).or_insert((a.min(b), a.max(b)));
        *e = (e.0.min(a.min(b)), e.1.max(a.max(b)));
    }
    let mut track: HashMap<Net, i32> = HashMap::new();
    let mut tracks = vec![0i32; layers + 1];
    for (c, count) in tracks.iter_mut().enumerate() {
        let mut here: Vec<(Net, (i32, i32))> = extent.iter().filter(|(k, _)| k.1 == c).map(|(k, v)| (*k, *v)).collect();
        here.sort_by_key(|&(k, (a, b))| (a, b, k.0, k.2 == Dir::Back));
        let mut ends: Vec<i32> = Vec::new();
        for (net, (a, b)) in here {
            let t = match ends.iter().position(|&e| e + 8 < a) {
                Some(t) => t,
                None => {
                    ends.push(i32::MIN);
                    ends.len() - 1
                }
            };
            ends[t] = b;
            track.insert(net, t as i32);
        }
        *count = ends.len() as i32;
    }
    (track, tracks)
}

pub(super) fn finish(p: Placement) -> Layout {
    let floor = p.slots.iter().map(|s| s.y + s.h).max().unwrap_or(0) + GAP as i32;
    let (lane_of, lane_count) = p.lanes(floor);
    let port = p.ports(&lane_of);
    let runs = p.runs(&lane_of, &port);
    let (track, track_counts) = tracks(&runs, p.layers);
    let (col_w, col_x, width) = p.columns(&track_counts);
    let Placement { s, edges, back, layer, layers, slots, sizes, routes, crossings } = p;
    let track_x = |net: &Net| {
        let c = net.1;
        let start = if c == 0 { MARGIN } else { col_x[c - 1] + col_w[c - 1] };
        start + PAD_L + track[net] * TRACK
    };

    let nodes: Vec<Placed> = s
        .nodes
        .iter()
        .enumerate()
        .map(|(i, node)| {
            let (w, h, sw, sh) = sizes[i];
            let l = layer[i];
            let x = col_x[l] + (col_w[l] - w) / 2;
            let y = slots[i].y;
            Placed { id: node.id.clone(), layer: l, x, y, w, h, symbol: (x + (w - sw) / 2, y, sw, sh) }
        })
        .collect();
    let left = |i: usize| match slots[i].node {
        Some(v) => nodes[v].symbol.0,
        None => col_x[slots[i].layer],
    };
    let right = |i: usize| match slots[i].node {
        Some(v) => nodes[v].symbol.0 + nodes[v].symbol.2,
        None => col_x[slots[i].layer] + col_w[slots[i].layer],
    };

    let mut wires = Vec::with_capacity(edges.len());
    for (k, r) in routes.iter().enumerate() {
        let mut pts: Vec<(i32, i32)> = Vec::new();
        if back[k] {
            let (out, into) = (&runs[k][0], &runs[k][1]);
            let (tx_out, tx_in) = (track_x(&out.1), track_x(&into.1));
            pts.extend([(right(r[0]), out.2), (tx_out, out.2), (tx_out, out.3), (tx_in, into.2), (tx_in, into.3)]);
            pts.push((left(r[1]), into.3));
        } else {
            for (j, &(_, net, ya, yb)) in runs[k].iter().enumerate() {
                let tx = track_x(&net);
                pts.extend([(right(r[j]), ya), (tx, ya), (tx, yb), (left(r[j + 1]), yb)]);
            }
        }
        let e = &s.edges[k];
        wires.push(Wire {
            from: e.from.clone(),
            to: e.to.clone(),
            label: e.label.clone(),
            highlighted: e.highlighted,
            feedback: back[k],
            points: simplify(pts),
        });
    }
    let junctions = junctions(&edges, &wires);
    let height = floor + lane_count as i32 * LANE + MARGIN;
    Layout { nodes, wires, junctions, layers, crossings, width: width as u32, height: height as u32 }
}

/// A polyline without repeated points or points in the middle of a straight run.
fn simplify(pts: Vec<(i32, i32)>) -> Vec<(i32, i32)> {
    let mut out: Vec<(i32, i32)> = Vec::with_capacity(pts.len());
    for p in pts {
        if out.last() == Some(&p) {
            continue;
        }
        if out.len() >= 2 {
            let (a, b) = (out[out.len() - 2], out[out.len() - 1]);
            if (a.0 == b.0 && b.0 == p.0) || (a.1 == b.1 && b.1 == p.1) {
                out.pop();
            }
        }
        out.push(p);
    }
    out
}

/// Points where one source's wires meet from three or four sides.
fn junctions(edges: &[(usize, usize)], wires: &[Wire]) -> Vec<(i32, i32)> {
    let mut by_source: HashMap<usize, Vec<usize>> = HashMap::new();
    for (k, &(u, _)) in edges.iter().enumerate() {
        by_source.entry(u).or_default().push(k);
    }
    let mut out = Vec::new();
    for ks in by_source.values() {
        if ks.len() < 2 {
            continue;
        }
        let segs: Vec<((i32, i32), (i32, i32))> =
            ks.iter().flat_map(|&k| wires[k].points.windows(2).map(|w| (w[0], w[1]))).collect();
        let mut arms: HashMap<(i32, i32), u8> = HashMap::new();
        let points: Vec<(i32, i32)> = ks.iter().flat_map(|&k| wires[k].points.iter().copied()).collect();
        for &p in &points {
            let mut m = 0u8;
            for &(a, b) in &segs {
                for (q, other) in [(a, b), (b, a)] {
                    if q == p {
                        m |= arm(p, other);
                    }
                }
                if on_inside(p, a, b) {
                    m |= arm(p, a) | arm(p, b);
                }
            }
            arms.insert(p, m);
        }
        out.extend(arms.into_iter().filter(|(_, m)| m.count_ones() >= 3).map(|(p, _)| p));
    }
    out.sort_unstable();
    out.dedup();
    out
}

fn arm(p: (i32, i32), q: (i32, i32)) -> u8 {
    match ((q.0 - p.0).signum(), (q.1 - p.1).signum()) {
        (1, _) => 1,
        (-1, _) => 2,
        (_, 1) => 4,
        (_, -1) => 8,
        _ => 0,
    }
}

fn on_inside(p: (i32, i32), a: (i32, i32), b: (i32, i32)) -> bool {
    (a.0 == b.0 && p.0 == a.0 && p.1 > a.1.min(b.1) && p.1 < a.1.max(b.1))
        || (a.1 == b.1 && p.1 == a.1 && p.0 > a.0.min(b.0) && p.0 < a.0.max(b.0))
}
