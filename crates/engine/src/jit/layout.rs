//! Where native code finds a program's numbers: one flat array, in the order [`numbers`]
//! walks the program, and the shape the code was compiled for.
//!
//! Native code holds no number of its own: every gain, setting, limit and breakpoint is read
//! from this array. So a live setting, which changes numbers and never the shape, needs no new
//! code: the numbers are laid out again and the same code runs on them. Each block's and each
//! guard's `emit` reads its numbers in exactly the order its `layout` pushed them; the whole
//! array holds first what an evaluation reads (the inline blocks, then the integrators'
//! inputs), then what the mode decision reads (the guards, then the limited integrators'
//! inputs and stops), then what the lamps' check reads (each watched input range: its input's
//! gain, lo, hi).

use super::walk::{Unit, Walk};
use crate::program::Program;
use std::hash::{Hash, Hasher};
use std::sync::Arc;

/// The numbers, how many of them an evaluation reads, where the lamps' input ranges start
/// (between the two: the mode decision's), where each limited integrator's stops are (its
/// state's index, its lower stop's place; the upper is next), and a fingerprint of the shape
/// the code depends on.
#[derive(Clone)]
pub(crate) struct Layout {
    pub numbers: Vec<f64>,
    pub eval_count: usize,
    pub range_at: usize,
    pub stops: Vec<(usize, usize)>,
    /// Where each op's numbers begin (an op not inline: where the next one's do).
    pub op_at: Vec<usize>,
    pub shape: u64,
    /// The shape exactly: every byte it was hashed from.
    pub key: Arc<[u8]>,
}

pub(crate) fn numbers(p: &Program) -> Layout {
    let mut w = Walk::new();
    (p.signals, p.states.len(), p.guards.len(), p.holds.len(), p.held_len).hash(&mut w.shape);
    let mut op_at = Vec::with_capacity(p.ops.len());
    for (dst, op) in &p.ops {
        op_at.push(w.out.len());
        dst.hash(&mut w.shape);
        op.kind_id().hash(&mut w.shape);
        op.inline().hash(&mut w.shape);
        if op.inline() {
            op.layout(&mut w);
        } else {
            // What a block called back for reads, the code stores for it (`read_back`).
            op.inputs().iter().for_each(|t| t.src.hash(&mut w.shape));
        }
    }
    for (dst, integ) in &p.states {
        dst.hash(&mut w.shape);
        (integ.ic_control.map(|c| c.1), integ.hold.map(|c| c.1)).hash(&mut w.shape);
        w.negated_terms(&integ.inputs); // the rate −Σ gᵢ·uᵢ
    }
    let eval_count = w.out.len();
    for (_, g) in &p.guards {
        g.kind_id().hash(&mut w.shape);
        g.layout(&mut w);
    }
    let mut stops = Vec::new();
    for (k, (_, integ)) in p.states.iter().enumerate() {
        integ.limits.is_some().hash(&mut w.shape);
        if let Some((lo, hi)) = integ.limits {
            w.terms(&integ.inputs);
            stops.push((k, w.out.len()));
            w.out.extend([lo, hi]);
        }
    }
    let range_at = w.out.len();
    for r in &p.ranges {
        w.term(&r.input);
        w.out.extend([r.lo, r.hi]);
    }
    crate::components::sincos::pairs(&p.ops).hash(&mut w.shape);
    // The code multiplies by a number of ±1 as exactly as by nothing (x·1 = x, x·(−1) = −x in
    // IEEE arithmetic) and so leaves those out: which numbers they are is part of the shape.
    for x in &w.out {
        Unit::of(*x).hash(&mut w.shape);
    }
    let key = Arc::from(&w.shape.bytes[..]);
    Layout { shape: w.shape.finish(), key, numbers: w.out, eval_count, range_at, stops, op_at }
}
