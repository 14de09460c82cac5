//! Where native code finds a program's numbers: one flat array, in the order [`numbers`]
//! walks the program, and the shape the code was compiled for.
//!
//! Native code holds no number of its own: every gain, setting, limit and breakpoint is read
//! from this array. So a live setting, which changes numbers and never the shape, needs no new
//! code: the numbers are laid out again and the same code runs on them. The emitter
//! (`emit.rs`) reads the numbers of each block in exactly the order written here: first what an
//! evaluation reads (the blocks, then the integrators' inputs), then what the mode decision
//! reads (the guards, then the limited integrators' inputs and stops), then what the lamps'
//! check reads (each watched input range: its input's gain, lo, hi).

use crate::components::{Block, Command, Function, Term};
use crate::program::{Guard, Program};
use patchboard_patch::TimeFunction;
use std::collections::hash_map::DefaultHasher;
use std::hash::{Hash, Hasher};

/// The numbers, how many of them an evaluation reads, where the lamps' input ranges start
/// (between the two: the mode decision's), and a fingerprint of the shape the code depends on.
pub(crate) struct Layout {
    pub numbers: Vec<f64>,
    pub eval_count: usize,
    pub range_at: usize,
    pub shape: u64,
}

/// Commands with at most this many steps are evaluated inline; others are called back for.
pub(crate) const INLINE_STEPS: usize = 16;

struct Walk {
    out: Vec<f64>,
    shape: DefaultHasher,
}

impl Walk {
    fn term(&mut self, t: &Term) {
        t.src.hash(&mut self.shape);
        self.out.push(t.gain);
    }

    fn terms(&mut self, ts: &[Term]) {
        ts.len().hash(&mut self.shape);
        for t in ts {
            self.term(t);
        }
    }

    /// The terms of −Σ gᵢ·uᵢ, as Σ (−gᵢ)·uᵢ: equal in IEEE arithmetic, whose rounding is
    /// symmetric about zero (only the sign of an exact zero can differ), and it needs no
    /// negation at the end.
    fn negated_terms(&mut self, ts: &[Term]) {
        ts.len().hash(&mut self.shape);
        for t in ts {
            t.src.hash(&mut self.shape);
            self.out.push(-t.gain);
        }
    }
}

pub(crate) fn numbers(p: &Program) -> Layout {
    let mut w = Walk { out: Vec::new(), shape: DefaultHasher::new() };
    (p.signals, p.states.len(), p.guards.len(), p.holds.len(), p.held_len).hash(&mut w.shape);
    for (dst, op) in &p.ops {
        dst.hash(&mut w.shape);
        std::mem::discriminant(op).hash(&mut w.shape);
        match op {
            Block::Potentiometer(b) => {
                w.out.push(b.setting);
                w.term(&b.input);
            }
            Block::Summer(b) => {
                // −scale·Σ: without a feedback pot scale is 1, the sum's gains negated; with
                // one, the gains as they are and −scale after them.
                b.feedback.is_some().hash(&mut w.shape);
                if b.feedback.is_some() {
                    w.terms(&b.inputs);
                    w.out.push(-b.scale);
                } else {
                    w.negated_terms(&b.inputs);
                }
                b.limits.is_some().hash(&mut w.shape);
                if let Some((lo, hi)) = b.limits {
                    w.out.extend([lo, hi]);
                }
            }
            Block::Constant(b) => w.out.push(b.value),
            Block::Command(c) => {
                inline_command(c).hash(&mut w.shape);
                match &c.function {
                    TimeFunction::Constant(v) if inline_command(c).is_some() => w.out.push(*v),
                    TimeFunction::Steps(points) if inline_command(c).is_some() => {
                        w.out.extend(points.iter().flat_map(|&(t, v)| [t, v]))
                    }
                    _ => {}
                }
                if inline_command(c).is_some() {
                    w.out.push(c.full_scale);
                }
            }
            Block::Multiplier(b) => {
                w.term(&b.a);
                w.term(&b.b);
            }
            Block::Function(b) if inline_function(&b.function) => {
                std::mem::discriminant(&b.function).hash(&mut w.shape);
                w.term(&b.input);
            }
            Block::Limiter(b) => {
                w.term(&b.input);
                w.out.extend([b.lo, b.hi]);
            }
            Block::DeadZone(b) => {
                w.term(&b.input);
                b.bias.is_some().hash(&mut w.shape);
                match &b.bias {
                    Some((up, lo)) => {
                        w.term(up);
                        w.term(lo);
                    }
                    None => w.out.push(b.width),
                }
            }
            Block::Comparator(b) => b.slot.hash(&mut w.shape),
            Block::Relay(b) => b.slot.hash(&mut w.shape),
            Block::Logic(b) => b.slot.hash(&mut w.shape),
            Block::FlipFlop(b) => b.slot.hash(&mut w.shape),
            Block::Switch(b) => {
                w.term(&b.control);
                w.term(&b.positive);
                b.negative.is_some().hash(&mut w.shape);
                if let Some(n) = &b.negative {
                    w.term(n);
                }
            }
            Block::SinCos(b) => {
                b.cosine.hash(&mut w.shape);
                w.term(&b.input);
                w.out.push(b.full_scale_deg);
            }
            Block::TrackHold(b) => {
                (b.slot, b.hold).hash(&mut w.shape);
                w.term(&b.input);
            }
            Block::SampleHold(b) => b.slot.hash(&mut w.shape),
            // Called back for: the interpreter's own evaluation, no numbers here.
            Block::Divider(_)
            | Block::Function(_)
            | Block::SSurface(_)
            | Block::Delay(_)
            | Block::Backlash(_)
            | Block::Noise(_)
            | Block::Select(_) => {}
            Block::Integrator(_) => unreachable!("integrators are states"),
        }
    }
    for (dst, integ) in &p.states {
        dst.hash(&mut w.shape);
        (integ.ic_control.map(|c| c.1), integ.hold.map(|c| c.1)).hash(&mut w.shape);
        w.negated_terms(&integ.inputs); // the rate −Σ gᵢ·uᵢ
    }
    let eval_count = w.out.len();
    for (_, g) in &p.guards {
        std::mem::discriminant(g).hash(&mut w.shape);
        match g {
            Guard::Comparator(terms) => w.terms(terms),
            Guard::Relay { inputs, on, off } => {
                w.terms(inputs);
                w.out.extend([*on, *off]);
            }
            Guard::Track { control } | Guard::Mode { control, .. } => w.term(control),
            Guard::Logic { gate, inputs } => {
                gate.hash(&mut w.shape);
                w.terms(inputs);
            }
            Guard::FlipFlop { set, reset, .. } => {
                w.term(set);
                w.term(reset);
            }
        }
    }
    for (_, integ) in &p.states {
        integ.limits.is_some().hash(&mut w.shape);
        if let Some((lo, hi)) = integ.limits {
            w.terms(&integ.inputs);
            w.out.extend([lo, hi]);
        }
    }
    let range_at = w.out.len();
    for r in &p.ranges {
        w.term(&r.input);
        w.out.extend([r.lo, r.hi]);
    }
    fused_trig(p).hash(&mut w.shape);
    // The code multiplies by a number of ±1 as exactly as by nothing (x·1 = x, x·(−1) = −x in
    // IEEE arithmetic) and so leaves those out: which numbers they are is part of the shape.
    for x in &w.out {
        Unit::of(*x).hash(&mut w.shape);
    }
    Layout { shape: w.shape.finish(), numbers: w.out, eval_count, range_at }
}

/// Sine and cosine generators of the same argument (the same input, gain and full scale)
/// computed by one `sincos` call, as compilers fuse `sin x` and `cos x`: for each op, the op it
/// is paired with. Which ops pair is part of the shape, since it depends on numbers.
pub(crate) fn fused_trig(p: &Program) -> Vec<Option<usize>> {
    let mut pair = vec![None; p.ops.len()];
    if !cfg!(all(target_os = "linux", target_env = "gnu")) {
        return pair;
    }
    let key = |op: &Block<Term>| match op {
        Block::SinCos(b) => Some((b.input.src, b.input.gain.to_bits(), b.full_scale_deg.to_bits(), b.cosine)),
        _ => None,
    };
    for i in 0..p.ops.len() {
        let Some((src, g, fs, cosine)) = key(&p.ops[i].1) else { continue };
        if pair[i].is_some() {
            continue;
        }
        let partner =
            (i + 1..p.ops.len()).find(|&j| pair[j].is_none() && key(&p.ops[j].1) == Some((src, g, fs, !cosine)));
        if let Some(j) = partner {
            pair[i] = Some(j);
            pair[j] = Some(i);
        }
    }
    pair
}

/// A number the code need not read: +1 or −1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(crate) enum Unit {
    One,
    MinusOne,
    Other,
}

impl Unit {
    pub fn of(x: f64) -> Unit {
        if x == 1.0 {
            Unit::One
        } else if x == -1.0 {
            Unit::MinusOne
        } else {
            Unit::Other
        }
    }
}

/// The function generators native code computes itself; the rest it calls back for.
pub(crate) fn inline_function(f: &Function) -> bool {
    !matches!(f, Function::Table(_) | Function::Log { .. } | Function::Exp { .. } | Function::Tanh { .. })
}

/// How many steps an inline command has (0 for a constant); `None`: called back for.
pub(crate) fn inline_command(c: &Command) -> Option<usize> {
    match &c.function {
        TimeFunction::Constant(_) => Some(0),
        TimeFunction::Steps(p) if p.len() <= INLINE_STEPS => Some(p.len()),
        _ => None,
    }
}
