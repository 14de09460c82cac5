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
//! accumulation), and the changed gains' Σᵢ aᵢₖ · bᵢ of every direction taken in the same
//! pass (native code: `jit/chain.rs`). Then each direction costs a product with its own
//! tangent alone,
//!
//! ```text
//! dẋₖ = Σₗ a[state l]ₖ · sₗ + Σᵢ aᵢₖ · bᵢ + cₖ,
//! ```
//!
//! and a Jacobian of many columns costs about one pass through the blocks a point.

use crate::components::{At, Component, Integrator};
use crate::jit::{Back, ChainCall, ChainCode, ChainPlan, Gain};
use crate::program::{Modes, Program};

/// The relative step of a difference of one block's value: √ε.
const REL: f64 = 1.4901161193847656e-8;

/// One op's partials: `coef[start..start + len]`, one per input; `fixed` when taken once.
#[derive(Clone, Copy)]
struct Row {
    start: usize,
    len: usize,
    fixed: bool,
}

/// A non-linear op a direction changes (a linear one's change is its gains': [`Gain`]): the
/// direction, the op's signal, the op as set at p + δ, and δ; it moves by the difference of
/// its value as set and as it is, on the same inputs.
struct Seed {
    lane: usize,
    signal: u32,
    block: Box<dyn Component>,
    delta: f64,
}

/// An integrator a direction changes: the direction, the state, it as set at p + δ, and δ.
struct Rate {
    lane: usize,
    k: usize,
    integ: Integrator,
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
    /// The gains the directions change on the signals it runs back through (on any other a
    /// gain moves nothing it reads), by direction.
    gains: Vec<Gain>,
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
    /// How many directions; the gains they change (by direction), their other changed ops
    /// and changed integrators, with those's b and c at the point.
    lanes: usize,
    gains: Vec<Gain>,
    seeds: Vec<Seed>,
    b: Vec<f64>,
    rates: Vec<Rate>,
    c: Vec<f64>,
    /// aᵢₖ at `adj[k / 4][i][k % 4]`: k the rates, then (where pens are asked for) the pens,
    /// four to a block, which the compiler steps at once; `direct` likewise, the gains by
    /// which each output reads a signal itself (an integrator its input, a pen its signal).
    adj: Vec<Vec<[f64; 4]>>,
    direct: Vec<Vec<[f64; 4]>>,
    /// Σᵢ aᵢₖ · bᵢ over the gains each direction changes, at `gained[k / 4][lane][k % 4]`.
    gained: Vec<Vec<[f64; 4]>>,
    blocks: usize,
    /// At the last point, the state Jacobian ∂ẋₖ/∂xₗ's entries that are not nought, (k, l,
    /// ∂ẋₖ/∂xₗ) by k (on a patch most rates read a few states), and each direction's
    /// ∂ẋₖ/∂p at `dp[k·lanes + lane]`: the directions' rates are then one small product;
    /// where pens were asked for, each pen's ∂/∂p with its states held (`pen_dp`, likewise).
    jac: Vec<(u32, u32, f64)>,
    dp: Vec<f64>,
    pen_dp: Vec<f64>,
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
        let (n, blocks, pens_len) = (p.states.len(), (p.states.len() + pens.len()).div_ceil(4), pens.len());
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
            lanes: dirs.len(),
            gains: Vec::new(),
            seeds: Vec::new(),
            b: Vec::new(),
            rates: Vec::new(),
            c: Vec::new(),
            adj: vec![vec![[0.0; 4]; p.signals]; blocks],
            gained: vec![vec![[0.0; 4]; dirs.len()]; blocks],
            direct,
            blocks,
            jac: Vec::with_capacity(p.states.len() * p.states.len()),
            dp: vec![0.0; dirs.len() * p.states.len()],
            pen_dp: vec![0.0; dirs.len() * pens_len],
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
        let why = dirs.iter().enumerate().map(|(lane, &(q, delta))| lin.seed(p, lane, q, delta).err()).collect();
        lin.b = vec![0.0; lin.seeds.len()];
        lin.c = vec![0.0; lin.rates.len()];
        for chain in &mut lin.chains {
            let mut reached = vec![false; p.signals];
            chain.back.iter().for_each(|&(s, _)| reached[s as usize] = true);
            chain.gains = lin.gains.iter().filter(|g| reached[g.signal as usize]).copied().collect();
        }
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
        for &s in self.states.iter().chain(self.seeds.iter().map(|s| &s.signal)) {
            read[s as usize] = true;
        }
        let n = self.states.len().div_ceil(4);
        let plans = [(0, n), (1, self.blocks)].map(|(c, blocks)| {
            let c = &self.chains[c];
            let (direct, gains, lanes) = (&self.direct[..blocks], &c.gains[..], self.lanes);
            ChainPlan { ops: &c.ops, back: &c.back, readers: &c.readers, direct, gains, lanes }
        });
        ChainCode::new(p, (&rows, &self.src), &plans, &read).ok()
    }

    /// The blocks `q` changes from `p`, as direction `lane`'s (the directions in order).
    fn seed(&mut self, p: &Program, lane: usize, q: &Program, delta: f64) -> Result<(), String> {
        if !shaped(p, q) {
            return Err("set so, the patch compiles to another program (other blocks or wiring)".into());
        }
        for (index, ((signal, x), (_, y))) in p.ops.iter().zip(&q.ops).enumerate() {
            if x.same(&**y) {
                continue;
            }
            let r = self.rows[index];
            if r.fixed && r.len > 0 && y.linear() {
                let mut d = vec![0.0; r.len];
                fixed_partials(q, &**y, &mut d);
                let old = &self.coef[r.start..r.start + r.len];
                for (&src, (new, old)) in self.src[r.start..r.start + r.len].iter().zip(d.iter().zip(old)) {
                    let d = (new - old) / delta;
                    if d != 0.0 {
                        self.gains.push(Gain { lane: lane as u32, signal: *signal, src, d });
                    }
                }
            } else {
                self.seeds.push(Seed { lane, signal: *signal, block: y.clone(), delta });
            }
        }
        for (k, ((_, x), (_, y))) in p.states.iter().zip(&q.states).enumerate() {
            if x.inputs != y.inputs {
                self.rates.push(Rate { lane, k, integ: y.clone(), delta });
            }
        }
        Ok(())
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
                Some(code) => {
                    let out = Back { adj: &mut self.adj[b], dp: &mut self.gained[b] };
                    code.back(p, (chain, b), (&self.coef, v), on, out);
                }
                None => self.run_back(chain, b, on, v),
            }
        }
        self.still = still;
        self.dense(pens);
    }

    /// The b of each changed op that is not linear, and each changed integrator's c, at `at`
    /// (`still`: which states are held still).
    fn seeds_at(&mut self, p: &Program, at: &At, still: &[bool]) {
        let v = at.v;
        for (s, b) in self.seeds.iter().zip(&mut self.b) {
            *b = (s.block.value(at) - v[s.signal as usize]) / s.delta;
        }
        for (r, c) in self.rates.iter().zip(&mut self.c) {
            *c = if still[r.k] { 0.0 } else { (r.integ.raw_rate(v) - p.states[r.k].1.raw_rate(v)) / r.delta };
        }
    }

    /// Chain `chain` run back for block `b` of the outputs (`on`: which of its four are on):
    /// each signal's adjoints from its readers', which come before it, and its direct gains (a
    /// reader that does not follow its input at once has no partial); then how each
    /// direction's changed gains move the four, at the signals `v`.
    fn run_back(&mut self, chain: usize, b: usize, on: [f64; 4], v: &[f64]) {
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
        let gained = &mut self.gained[b];
        gained.iter_mut().for_each(|d| *d = [0.0; 4]);
        for g in &chain.gains {
            let (a, x, d) = (adj[g.signal as usize], g.d * v[g.src as usize], &mut gained[g.lane as usize]);
            for l in 0..4 {
                d[l] += a[l] * x;
            }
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

    /// The outputs' part of the adjoints laid out dense: the state Jacobian, and ∂ẋₖ/∂p of
    /// every direction (its changed gains' part, `gained`, then Σᵢ aᵢₖ · bᵢ over its other
    /// changed ops, then cₖ), by rate; where `pens`, each pen's ∂/∂p with its states held.
    fn dense(&mut self, pens: bool) {
        let (n, lanes) = (self.states.len(), self.lanes);
        self.jac.clear();
        for k in 0..n {
            let adj = &self.adj[k / 4];
            for (l, &sig) in self.states.iter().enumerate() {
                let a = adj[sig as usize][k % 4];
                if a != 0.0 {
                    self.jac.push((k as u32, l as u32, a));
                }
            }
        }
        let (seeds, b) = (&self.seeds[..], &self.b[..]);
        held_dp((&self.adj, &self.gained), (seeds, b), 0..n, lanes, &mut self.dp);
        if pens {
            held_dp((&self.adj, &self.gained), (seeds, b), n..n + self.pens.len(), lanes, &mut self.pen_dp);
        }
        for (r, c) in self.rates.iter().zip(&self.c) {
            self.dp[r.k * lanes + r.lane] += c;
        }
    }

    /// Every direction's rates at the point from its states' tangents: `s` and `out` laid out
    /// by state, the directions side by side (`s[l·lanes + lane]`), so that each is a row of
    /// one small product.
    pub fn rates(&self, s: &[f64], out: &mut [f64]) {
        let (n, lanes) = (self.states.len(), self.lanes);
        if lanes == 0 {
            return;
        }
        out[..n * lanes].copy_from_slice(&self.dp[..n * lanes]);
        for &(k, l, a) in &self.jac {
            let (k, l) = (k as usize * lanes, l as usize * lanes);
            for (o, x) in out[k..k + lanes].iter_mut().zip(&s[l..l + lanes]) {
                *o += a * x;
            }
        }
    }

    /// Direction `lane`'s pens at the point (asked for by [`Linear::at`]), its states' tangents
    /// `s`, into their signals of `dv`: Σₗ a[state l] · sₗ and the pen's ∂/∂p.
    pub fn pens(&self, lane: usize, s: &[f64], dv: &mut [f64]) {
        let (n, lanes) = (self.states.len(), self.lanes);
        for (e, &sig) in self.pens.iter().enumerate() {
            let (adj, l) = (&self.adj[(n + e) / 4], (n + e) % 4);
            let along: f64 = self.states.iter().zip(s).map(|(&state, x)| adj[state as usize][l] * x).sum();
            dv[sig as usize] = along + self.pen_dp[e * lanes + lane];
        }
    }
}

/// Numbers four outputs at a time, a block of four for each of many (signals, directions).
type Blocks = [Vec<[f64; 4]>];

/// The outputs `ks`' ∂/∂p with the states held, by output with the directions side by side
/// (`out[(k − ks.start)·lanes + lane]`): the changed gains' part (`gained`), then Σᵢ aᵢₖ · bᵢ
/// over the other changed ops (`seeds`, their b).
fn held_dp(
    (adj, gained): (&Blocks, &Blocks),
    (seeds, b): (&[Seed], &[f64]),
    ks: std::ops::Range<usize>,
    lanes: usize,
    out: &mut [f64],
) {
    for (k, row) in ks.clone().zip(out.chunks_exact_mut(lanes.max(1))) {
        for (d, g) in row.iter_mut().zip(&gained[k / 4]) {
            *d = g[k % 4];
        }
    }
    for (seed, &x) in seeds.iter().zip(b).filter(|(_, x)| **x != 0.0) {
        for (k, row) in ks.clone().zip(out.chunks_exact_mut(lanes.max(1))) {
            row[seed.lane] += adj[k / 4][seed.signal as usize][k % 4] * x;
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
