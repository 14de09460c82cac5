//! The program's derivative at one point, for many directions at once: what a run's
//! sensitivities evaluate at every stage of every step (`tangent/`).
//!
//! With every mode held, each block's output moves with its inputs and, along a direction p,
//! with p itself where p sets the block's numbers; each integrator's rate likewise:
//!
//! ```text
//! dvᵢ = Σⱼ ∂yᵢ/∂uⱼ · dv[srcⱼ] + bᵢ,    dẋₖ = −Σⱼ gⱼ · dv[srcⱼ] + cₖ    (0 on a stop, in IC or HOLD)
//! ```
//!
//! from the states' tangents s, with bᵢ = ∂yᵢ/∂p and cₖ = ∂ẋₖ/∂p. ∂yᵢ/∂uⱼ is the block's own
//! ([`Component::partials`]): taken once a run for a linear block, at the point for any other,
//! by a difference of the block's value alone where it gives none. bᵢ is nought but for the
//! few blocks a direction changes (a pot, the gains of the blocks that read it; a run input,
//! its command): for a linear block the change of its partials times its inputs, for any
//! other the difference of its value as set at p + δ and as it is, on the same inputs.
//!
//! The chain is the same for every direction, so it is run backwards once, from each rate
//! (and each pen, where a sample is taken) to every signal: aᵢₖ = ∂ẋₖ/∂vᵢ (reverse
//! accumulation). Then each direction costs a product with its own tangent alone,
//!
//! ```text
//! dẋₖ = Σₗ a[state l]ₖ · sₗ + Σᵢ aᵢₖ · bᵢ + cₖ,
//! ```
//!
//! and a Jacobian of many columns costs about one pass through the blocks a point.

use crate::components::{At, Component, Integrator};
use crate::jit::{ChainCall, ChainCode, ChainPlan};
use crate::program::{Modes, Program};
use std::ops::Range;

/// The relative step of a difference of one block's value: √ε.
const REL: f64 = 1.4901161193847656e-8;

/// One op's partials: `coef[start..start + len]`, one per input; `fixed` when taken once.
#[derive(Clone, Copy)]
struct Row {
    start: usize,
    len: usize,
    fixed: bool,
}

/// How a changed block moves with its direction at a point.
enum How {
    /// A linear block's: the change of its partials over δ, by input signal.
    Gains(Vec<(u32, f64)>),
    /// Any other's: its value as set at p + δ, differenced.
    Value(Box<dyn Component>),
}

/// An op a direction changes: its signal, and how.
struct Seed {
    signal: u32,
    how: How,
    delta: f64,
}

/// The chain run back to the signals some outputs read, through them alone: each signal
/// (every op's, the last first, then the states'), with where its readers end in `readers`,
/// each the place of its partial in `coef` and the reader's signal (a fixed partial of
/// nought left out); and the ops whose partials it takes (those not fixed).
#[derive(Default)]
struct Chain {
    back: Vec<(u32, u32)>,
    readers: Vec<(u32, u32)>,
    ops: Vec<usize>,
    /// Those of `ops` that native code does not compute (`Component::inline`).
    called: Vec<usize>,
}

/// The chained derivative of one program along several directions.
pub(crate) struct Linear {
    /// The states' signals, and the pens' (the signals a sample records).
    states: Vec<u32>,
    pens: Vec<u32>,
    rows: Vec<Row>,
    /// Each op's inputs' signals, as `coef` lays them out.
    src: Vec<u32>,
    coef: Vec<f64>,
    /// The chain run back from the rates, and from the rates and the pens.
    chains: [Chain; 2],
    /// Each direction's changed ops, and its changed integrators (as set at p + δ, and δ),
    /// with their b and c at the point.
    seeds: Vec<Vec<Seed>>,
    b: Vec<Vec<f64>>,
    rates: Vec<Vec<(usize, Integrator, f64)>>,
    c: Vec<Vec<f64>>,
    /// aᵢₖ at `adj[k / 4][i][k % 4]`: k the rates, then (where pens are asked for) the pens,
    /// four to a block, which the compiler steps at once; `direct` likewise, the gains by
    /// which each output reads a signal itself (an integrator its input, a pen its signal).
    adj: Vec<Vec<[f64; 4]>>,
    direct: Vec<Vec<[f64; 4]>>,
    blocks: usize,
    /// How many of them the last point ran.
    blocks_now: usize,
    /// At the last point, the state Jacobian ∂ẋₖ/∂xₗ at `jac[k·n + l]`, and each direction's
    /// ∂ẋₖ/∂p at `dp[k·lanes + lane]`: the directions' rates are then one small dense product.
    jac: Vec<f64>,
    dp: Vec<f64>,
    /// The signals, a block's input moved in turn (its differences).
    scratch: Vec<f64>,
    /// The chains as native code, where the program runs as native code and it could be made.
    native: Option<ChainCode>,
    /// Which states are held still at the point (on a stop, in IC or HOLD).
    still: Vec<bool>,
}

impl Linear {
    /// The derivative of `p` along each direction of `dirs` (p as set at p + δ, and δ), read
    /// at `pens` where samples are taken. A direction whose program is not `p`'s in shape
    /// (other blocks, other wiring) is said why at its place in the second value.
    pub fn new(p: &Program, dirs: &[(&Program, f64)], pens: Vec<u32>) -> (Linear, Vec<Option<String>>) {
        let (mut rows, mut src) = (Vec::with_capacity(p.ops.len()), Vec::new());
        for (_, op) in &p.ops {
            let inputs = op.inputs();
            rows.push(Row { start: src.len(), len: inputs.len(), fixed: inputs.is_empty() || op.linear() });
            src.extend(inputs.iter().map(|t| t.src));
        }
        let (n, blocks) = (p.states.len(), (p.states.len() + pens.len()).div_ceil(4));
        let mut direct = vec![vec![[0.0; 4]; p.signals]; blocks];
        for (k, (_, integ)) in p.states.iter().enumerate() {
            for t in &integ.inputs {
                direct[k / 4][t.src as usize][k % 4] -= t.gain;
            }
        }
        for (e, s) in pens.iter().enumerate() {
            direct[(n + e) / 4][*s as usize][(n + e) % 4] += 1.0;
        }
        let mut lin = Linear {
            chains: Default::default(),
            states: p.states.iter().map(|(s, _)| *s).collect(),
            pens,
            coef: vec![0.0; src.len()],
            rows,
            src,
            seeds: Vec::new(),
            b: Vec::new(),
            rates: Vec::new(),
            c: Vec::new(),
            adj: vec![vec![[0.0; 4]; p.signals]; blocks],
            direct,
            blocks,
            blocks_now: 0,
            jac: vec![0.0; p.states.len() * p.states.len()],
            dp: Vec::new(),
            scratch: vec![0.0; p.signals],
            native: None,
            still: Vec::new(),
        };
        for (i, (_, op)) in p.ops.iter().enumerate() {
            let r = lin.rows[i];
            if r.fixed {
                fixed_partials(p, &**op, &mut lin.coef[r.start..r.start + r.len]);
            }
        }
        lin.chain(p);
        let why = dirs.iter().map(|&(q, delta)| lin.seed(p, q, delta).err()).collect();
        lin.dp = vec![0.0; dirs.len() * p.states.len()];
        if p.is_native() {
            lin.native = lin.compiled(p);
        }
        (lin, why)
    }

    /// The chains run back, from the fixed partials laid out: from the rates, and from the
    /// rates and the pens.
    fn chain(&mut self, p: &Program) {
        let n = self.states.len();
        for (c, pens) in [(0, false), (1, true)] {
            // Which signals the outputs read, through partials that may not be nought.
            let mut reach = vec![false; p.signals];
            for (b, block) in self.direct.iter().enumerate() {
                for (i, d) in block.iter().enumerate() {
                    reach[i] |= d.iter().enumerate().any(|(l, g)| *g != 0.0 && (pens || 4 * b + l < n));
                }
            }
            let live = |r: &Row, j: usize| !r.fixed || self.coef[j] != 0.0;
            for ((dst, _), r) in p.ops.iter().zip(&self.rows).rev() {
                if reach[*dst as usize] {
                    for j in (r.start..r.start + r.len).filter(|&j| live(r, j)) {
                        reach[self.src[j] as usize] = true;
                    }
                }
            }
            let mut readers: Vec<Vec<(u32, u32)>> = vec![Vec::new(); p.signals];
            let chain = &mut self.chains[c];
            for (i, ((dst, _), r)) in
                p.ops.iter().zip(&self.rows).enumerate().filter(|(_, ((d, _), _))| reach[*d as usize])
            {
                for j in (r.start..r.start + r.len).filter(|&j| live(r, j)) {
                    readers[self.src[j] as usize].push((j as u32, *dst));
                }
                if !r.fixed {
                    chain.ops.push(i);
                    if !p.ops[i].1.inline() {
                        chain.called.push(i);
                    }
                }
            }
            let order = p.ops.iter().rev().map(|(s, _)| *s).chain(self.states.iter().copied());
            for s in order.filter(|s| reach[*s as usize]) {
                chain.readers.extend(&readers[s as usize]);
                chain.back.push((s, chain.readers.len() as u32));
            }
        }
    }

    /// The chains as native code, or none where the code cannot be made (the interpreter then
    /// chains: the same derivative). What is read of the adjoints: the states' and the blocks
    /// the directions change.
    fn compiled(&self, p: &Program) -> Option<ChainCode> {
        let rows: Vec<_> = self.rows.iter().map(|r| (r.start, r.len)).collect();
        let mut read = vec![false; p.signals];
        for &s in self.states.iter().chain(self.seeds.iter().flatten().map(|s| &s.signal)) {
            read[s as usize] = true;
        }
        let n = self.states.len().div_ceil(4);
        let plans = [(0, n), (1, self.blocks)].map(|(c, blocks)| {
            let c = &self.chains[c];
            ChainPlan { ops: &c.ops, back: &c.back, readers: &c.readers, direct: &self.direct[..blocks] }
        });
        ChainCode::new(p, (&rows, &self.src), &plans, &read).ok()
    }

    /// The blocks `q` changes from `p`, as the next direction's.
    fn seed(&mut self, p: &Program, q: &Program, delta: f64) -> Result<(), String> {
        let (mut seeds, mut rates) = (Vec::new(), Vec::new());
        let shaped = shaped(p, q);
        if shaped {
            for (index, ((signal, x), (_, y))) in p.ops.iter().zip(&q.ops).enumerate() {
                if x.same(&**y) {
                    continue;
                }
                let r = self.rows[index];
                let how = if r.fixed && r.len > 0 && y.linear() {
                    let mut d = vec![0.0; r.len];
                    fixed_partials(q, &**y, &mut d);
                    let old = &self.coef[r.start..r.start + r.len];
                    let gains = self.src[r.start..r.start + r.len].iter().zip(d.iter().zip(old));
                    How::Gains(gains.map(|(&s, (new, old))| (s, (new - old) / delta)).filter(|g| g.1 != 0.0).collect())
                } else {
                    How::Value(y.clone())
                };
                seeds.push(Seed { signal: *signal, how, delta });
            }
            for (k, ((_, x), (_, y))) in p.states.iter().zip(&q.states).enumerate() {
                if x.inputs != y.inputs {
                    rates.push((k, y.clone(), delta));
                }
            }
        }
        self.b.push(vec![0.0; seeds.len()]);
        self.c.push(vec![0.0; rates.len()]);
        self.seeds.push(seeds);
        self.rates.push(rates);
        match shaped {
            true => Ok(()),
            false => Err("set so, the patch compiles to another program (other blocks or wiring)".into()),
        }
    }

    /// The chain at one point of the run: problem time and pieces `tp`, `pp`, the run's signals
    /// `v` there under `modes`; back from the pens too where `pens`.
    pub fn at(&mut self, p: &Program, (tp, pp): (f64, f64), v: &[f64], modes: &Modes, held: &[f64], pens: bool) {
        let at = At { tp, pp, v, sw: &modes.switches, held };
        let chain = usize::from(pens);
        match &self.native {
            Some(code) => {
                code.partials(p, chain, ChainCall { tp, pp, v, modes, held, coef: &mut self.coef });
                self.partials(p, &at, chain, false);
            }
            None => self.partials(p, &at, chain, true),
        }
        let n = self.states.len();
        let mut still = std::mem::take(&mut self.still);
        still.clear();
        still.extend((0..n).map(|k| modes.stops[k] != 0 || p.states[k].1.paused(&modes.switches)));
        self.seeds_at(p, &at, &still);
        // Backwards from every rate (and pen) to every signal, four outputs at a time.
        let w = if pens { self.blocks } else { n.div_ceil(4) };
        for b in 0..w {
            let on = std::array::from_fn(|l| match 4 * b + l {
                k if k < n => f64::from(u8::from(!still[k])),
                _ => 1.0,
            });
            match &self.native {
                Some(code) => code.back(p, (chain, b), &self.coef, on, &mut self.adj[b]),
                None => self.run_back(chain, b, on),
            }
        }
        self.blocks_now = w;
        self.still = still;
        self.dense();
    }

    /// Each direction's b and c at `at` (`still`: which states are held still).
    fn seeds_at(&mut self, p: &Program, at: &At, still: &[bool]) {
        let v = at.v;
        for (seeds, b) in self.seeds.iter().zip(&mut self.b) {
            for (s, b) in seeds.iter().zip(b) {
                *b = match &s.how {
                    How::Gains(g) => g.iter().map(|&(j, d)| d * v[j as usize]).sum(),
                    How::Value(block) => (block.value(at) - v[s.signal as usize]) / s.delta,
                };
            }
        }
        for (rates, c) in self.rates.iter().zip(&mut self.c) {
            for (&(k, ref q, delta), c) in rates.iter().zip(c) {
                *c = if still[k] { 0.0 } else { (q.raw_rate(v) - p.states[k].1.raw_rate(v)) / delta };
            }
        }
    }

    /// Chain `chain` run back for block `b` of the outputs (`on`: which of its four are on):
    /// each signal's adjoints from its readers', which come before it, and its direct gains (a
    /// reader that does not follow its input at once has no partial).
    fn run_back(&mut self, chain: usize, b: usize, on: [f64; 4]) {
        let (adj, direct, chain) = (&mut self.adj[b], &self.direct[b], &self.chains[chain]);
        let mut from = 0;
        for &(i, end) in &chain.back {
            let (i, d) = (i as usize, direct[i as usize]);
            let mut a = [d[0] * on[0], d[1] * on[1], d[2] * on[2], d[3] * on[3]];
            for &(j, r) in &chain.readers[from..end as usize] {
                let (c, x) = (self.coef[j as usize], adj[r as usize]);
                for l in 0..4 {
                    a[l] += c * x[l];
                }
            }
            from = end as usize;
            adj[i] = a;
        }
    }

    /// The partials at `at` that chain `chain` takes and are not fixed (`inline`: those of
    /// blocks native code computes too).
    fn partials(&mut self, p: &Program, at: &At, chain: usize, inline: bool) {
        let mut copied = false;
        let c = &self.chains[chain];
        for &i in if inline { &c.ops } else { &c.called } {
            let (r, (dst, op)) = (self.rows[i], &p.ops[i]);
            let (srcs, coef) = (&self.src[r.start..r.start + r.len], &mut self.coef[r.start..r.start + r.len]);
            if !op.partials(at, coef) {
                if !copied {
                    self.scratch.copy_from_slice(at.v);
                    copied = true;
                }
                differenced(&**op, at, at.v[*dst as usize], srcs, coef, &mut self.scratch);
            }
        }
    }

    /// The rates' part of the adjoints laid out dense: the state Jacobian, and ∂ẋₖ/∂p of
    /// every direction, Σᵢ aᵢₖ · bᵢ + cₖ, by rate.
    fn dense(&mut self) {
        let (n, lanes) = (self.states.len(), self.seeds.len());
        for (k, row) in self.jac.chunks_exact_mut(n.max(1)).enumerate().take(n) {
            let adj = &self.adj[k / 4];
            for (j, &sig) in row.iter_mut().zip(&self.states) {
                *j = adj[sig as usize][k % 4];
            }
        }
        for (lane, (seeds, b)) in self.seeds.iter().zip(&self.b).enumerate() {
            // Four rates at a time, as the adjoints lie.
            for (blk, adj) in self.adj.iter().enumerate().take(n.div_ceil(4)) {
                let mut d = [0.0; 4];
                for (seed, &x) in seeds.iter().zip(b) {
                    let a = adj[seed.signal as usize];
                    for l in 0..4 {
                        d[l] += a[l] * x;
                    }
                }
                for (k, d) in (4 * blk..n).zip(d) {
                    self.dp[k * lanes + lane] = d;
                }
            }
            for (&(k, ..), c) in self.rates[lane].iter().zip(&self.c[lane]) {
                self.dp[k * lanes + lane] += c;
            }
        }
    }

    /// Every direction's rates at the point from its states' tangents: `s` and `out` laid out
    /// by state, the directions side by side (`s[l·lanes + lane]`), so that each is a row of
    /// one small product.
    pub fn rates(&self, s: &[f64], out: &mut [f64]) {
        let (n, lanes) = (self.states.len(), self.seeds.len());
        if lanes == 0 {
            return;
        }
        for (k, (o, dp)) in out.chunks_exact_mut(lanes).zip(self.dp.chunks_exact(lanes)).enumerate().take(n) {
            o.copy_from_slice(dp);
            for (&j, x) in self.jac[k * n..k * n + n].iter().zip(s.chunks_exact(lanes)) {
                if j != 0.0 {
                    for (o, x) in o.iter_mut().zip(x) {
                        *o += j * x;
                    }
                }
            }
        }
    }

    /// Direction `lane`'s pens at the point (asked for by [`Linear::at`]), its states' tangents
    /// `s`, into their signals of `dv`.
    pub fn pens(&self, lane: usize, s: &[f64], dv: &mut [f64]) {
        let n = self.states.len();
        for (e, &sig) in self.pens.iter().enumerate() {
            let mut one = [0.0];
            self.along(lane, s, n + e..n + e + 1, &mut one);
            dv[sig as usize] = one[0];
        }
    }

    /// Σₗ a[state l]ₖ · sₗ + Σᵢ aᵢₖ · bᵢ for the outputs k of `ks`, into `out`.
    fn along(&self, lane: usize, s: &[f64], ks: Range<usize>, out: &mut [f64]) {
        for b in ks.start / 4..ks.end.div_ceil(4).min(self.blocks_now) {
            let (adj, mut d) = (&self.adj[b], [0.0; 4]);
            let mut add = |sig: u32, x: f64| {
                let a = adj[sig as usize];
                for l in 0..4 {
                    d[l] += a[l] * x;
                }
            };
            for (&sig, &x) in self.states.iter().zip(s) {
                add(sig, x);
            }
            for (seed, &x) in self.seeds[lane].iter().zip(&self.b[lane]) {
                add(seed.signal, x);
            }
            for (k, d) in (4 * b..4 * b + 4).zip(d).filter(|(k, _)| ks.contains(k)) {
                out[k - ks.start] = d;
            }
        }
    }
}

/// Whether `q` is `p` in shape: the same blocks in the same order, wired alike.
fn shaped(p: &Program, q: &Program) -> bool {
    let srcs = |c: &dyn Component| c.inputs().iter().map(|t| t.src).collect::<Vec<_>>();
    q.ops.len() == p.ops.len()
        && q.states.len() == p.states.len()
        && p.ops
            .iter()
            .zip(&q.ops)
            .all(|((a, x), (b, y))| a == b && x.kind_id() == y.kind_id() && srcs(&**x) == srcs(&**y))
        && p.states.iter().zip(&q.states).all(|((a, x), (b, y))| a == b && srcs(x) == srcs(y))
}

/// A linear block's partials (the same at every point), into `d`.
fn fixed_partials(p: &Program, op: &dyn Component, d: &mut [f64]) {
    let (v, modes, held) = (vec![0.0; p.signals], p.blank_modes(), vec![0.0; p.held_len]);
    let at = At { tp: 0.0, pp: 0.0, v: &v, sw: &modes.switches, held: &held };
    let given = op.partials(&at, d);
    assert!(given || d.is_empty(), "{op:?} says it is linear, so it gives its partials");
}

/// A block's partials by differences of its value `y0` at the signals `v` (`at.v`'s copy, left
/// as it was): each input signal moved in turn; an input read twice carries its whole
/// derivative at its first place.
fn differenced(op: &dyn Component, at: &At, y0: f64, srcs: &[u32], d: &mut [f64], v: &mut [f64]) {
    for (j, &src) in srcs.iter().enumerate() {
        if srcs[..j].contains(&src) {
            d[j] = 0.0;
            continue;
        }
        let u = v[src as usize];
        let h = REL * u.abs().max(1.0);
        v[src as usize] = u + h;
        let y1 = op.value(&At { v, ..*at });
        v[src as usize] = u;
        d[j] = (y1 - y0) / h;
    }
}
