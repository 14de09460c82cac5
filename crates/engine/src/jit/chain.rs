//! Native code for a run's chained sensitivities (`linear.rs`), compiled for one run: each
//! block's partials at a point, by the block's own code for them where it writes it
//! (`Component::emit_partials`: the interpreter's closed forms, to the bit), else by a
//! difference of its inline code (its input moved by √ε of itself, as the interpreter's
//! differences move it; a paired sine's and cosine's from each other's output); and the chain
//! run back from the outputs to every signal, four outputs at a time two to a vector, every
//! adjoint in a register and stored only where it is read, and then how every direction's
//! changed gains move those outputs (Σ aᵢ·d·v[src] over the gains it changes). The same
//! derivative as the interpreter's chain, to the differences' ~1e-8 where a block is
//! differenced; a block that is not inline is left to the interpreter (the caller).

use super::compile::{failed, function, module};
use super::emitter::Emitter;
use super::frame::Frame;
use super::{layout, EvalFn};
use crate::program::{Modes, Program};
use cranelift_codegen::ir::types::{F64, F64X2};
use cranelift_codegen::ir::{InstBuilder, MemFlagsData, Value};
use cranelift_module::FuncId;
use std::mem::offset_of;

/// The relative step of a block's difference: √ε.
const REL: f64 = 1.4901161193847656e-8;

/// What one chain is compiled from: the ops whose partials it takes (those not fixed), each
/// signal it runs back through with where its readers end, the readers (the place of the
/// partial in the partials, the reader's signal), and for each block of four outputs it runs
/// back from, the direct gains (four a signal: constants of this run's code); the gains the
/// `lanes` directions change, by direction.
pub(crate) struct ChainPlan<'a> {
    pub ops: &'a [usize],
    pub back: &'a [(u32, u32)],
    pub readers: &'a [(u32, u32)],
    pub direct: &'a [Vec<[f64; 4]>],
    pub gains: &'a [Gain],
    pub lanes: usize,
}

/// A gain a direction changes: the direction (`lane`), the signal of the op that reads with
/// it, the signal it reads, and the gain's change over the direction's step: the op moves
/// by d·v[src] along it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Gain {
    pub lane: u32,
    pub signal: u32,
    pub src: u32,
    pub d: f64,
}

/// Each chain's functions (the partials, the run back from each block of outputs), the
/// numbers they read.
pub(crate) struct ChainCode {
    partials: Vec<EvalFn>,
    back: Vec<Vec<EvalFn>>,
    consts: Vec<f64>,
    /// How many partials the code reads and writes, and for how many directions.
    coefs: usize,
    lanes: usize,
    /// Held for its drop, which frees the code.
    _memory: super::Memory,
}

/// Where one point's partials are read and written: its problem time and pieces, the run's
/// signals, modes and held values there, and the partials (laid out as `rows` gives each op's).
pub(crate) struct ChainCall<'a> {
    pub tp: f64,
    pub pp: f64,
    pub v: &'a [f64],
    pub modes: &'a Modes,
    pub held: &'a [f64],
    pub coef: &'a mut [f64],
}

impl ChainCode {
    /// Compiles `p`'s chains (`rows`: each op's place and count in the partials, `src` their
    /// signals; `read`: the signals whose adjoints are read after it); why not when the host
    /// makes no code.
    pub fn new(
        p: &Program,
        (rows, src): (&[(usize, usize)], &[u32]),
        plans: &[ChainPlan],
        read: &[bool],
    ) -> Result<ChainCode, String> {
        let l = layout::numbers(p);
        let starts: Vec<i32> = l.op_at.iter().map(|&at| at as i32).collect();
        let fused = crate::components::sincos::pairs(&p.ops);
        let (mut module, imports) = module()?;
        let source = (p.signals, &l.numbers[..], &fused[..]);
        let (mut partial_ids, mut back_ids) = (Vec::new(), Vec::new());
        for (c, plan) in plans.iter().enumerate() {
            let body = |e: &mut Emitter, frame: Value| partials(e, frame, p, (rows, src, &starts), plan.ops);
            partial_ids.push(function(&mut module, imports, (&format!("pb_partials_{c}"), false), source, body)?.0);
            let mut ids = Vec::new();
            for (b, direct) in plan.direct.iter().enumerate() {
                let body = |e: &mut Emitter, frame: Value| back(e, frame, (p.signals, read), plan, direct);
                ids.push(function(&mut module, imports, (&format!("pb_back_{c}_{b}"), false), source, body)?.0);
            }
            back_ids.push(ids);
        }
        module.finalize_definitions().map_err(failed)?;
        // SAFETY: each function was defined above with the signature transmuted to, under the
        // host's default calling convention, which is `extern "C"`'s.
        let f = |id: &FuncId| unsafe { std::mem::transmute::<*const u8, EvalFn>(module.get_finalized_function(*id)) };
        let partials = partial_ids.iter().map(f).collect();
        let back = back_ids.iter().map(|ids| ids.iter().map(f).collect()).collect();
        let lanes = plans.first().map_or(0, |c| c.lanes);
        Ok(ChainCode {
            partials,
            back,
            consts: l.numbers,
            coefs: src.len(),
            lanes,
            _memory: super::Memory(Some(module)),
        })
    }

    /// Chain `c`'s partials of its inline ops at the point `at` into `at.coef`.
    pub fn partials(&self, p: &Program, c: usize, at: ChainCall) {
        let mut frame = Frame::new(p, &self.consts);
        (frame.tp, frame.pp) = (at.tp, at.pp);
        frame.v = at.v.as_ptr().cast_mut();
        frame.switches = at.modes.switches.as_ptr();
        frame.stops = at.modes.stops.as_ptr();
        frame.held = at.held.as_ptr();
        frame.coef = at.coef.as_mut_ptr();
        assert!(
            at.v.len() == p.signals
                && at.held.len() == p.held_len
                && at.modes.switches.len() == p.guards.len()
                && at.modes.stops.len() == p.states.len()
                && at.coef.len() == self.coefs,
            "buffers sized for another program"
        );
        // SAFETY: the frame points to buffers sized for the program the code was made for.
        unsafe { (self.partials[c])(&frame) };
    }

    /// Chain `c` run back from block `b` of the outputs: `on`, which of its four are on;
    /// `adj`, the adjoints, four a signal (those read after it); `dp`, how each direction's
    /// changed gains move the four, at the signals `v`.
    pub fn back(&self, p: &Program, (c, b): (usize, usize), (coef, v): (&[f64], &[f64]), on: [f64; 4], out: Back) {
        let Back { adj, dp } = out;
        assert!(
            adj.len() == p.signals && coef.len() == self.coefs && v.len() == p.signals && dp.len() == self.lanes,
            "buffers sized for another program"
        );
        let mut frame = Frame::new(p, &self.consts);
        frame.coef = coef.as_ptr().cast_mut();
        frame.v = v.as_ptr().cast_mut();
        frame.on = on.as_ptr();
        frame.adj = adj.as_mut_ptr().cast();
        frame.dp = dp.as_mut_ptr().cast();
        // SAFETY: as for `partials`; `coef` is laid out as the code was made for.
        unsafe { (self.back[c][b])(&frame) };
    }
}

/// Where a chain run back from a block of four outputs writes: the adjoints (four a signal),
/// and how each direction's changed gains move the four (four a direction).
pub(crate) struct Back<'a> {
    pub adj: &'a mut [[f64; 4]],
    pub dp: &'a mut [[f64; 4]],
}

/// The partials of the inline ops of `ops`: each input signal moved in turn by √ε of itself
/// (an input read twice carries its whole derivative at its first place), the op's code
/// emitted again on it, differenced with its value.
fn partials(
    e: &mut Emitter,
    frame: Value,
    p: &Program,
    (rows, src, starts): (&[(usize, usize)], &[u32], &[i32]),
    ops: &[usize],
) {
    let mf = MemFlagsData::trusted();
    let coef = e.b.ins().load(e.ptr, mf, frame, offset_of!(Frame, coef) as i32);
    let (rel, one, zero) = (e.f64(REL), e.f64(1.0), e.f64(0.0));
    for &i in ops.iter().filter(|&&i| p.ops[i].1.inline()) {
        let ((dst, op), (start, len)) = (&p.ops[i], rows[i]);
        let v = e.v;
        // A sine or cosine paired with its partner has its slope in the partner's output.
        if let (Some(j), Some(k)) = (e.fused[i], crate::components::sincos::by_partner(&**op)) {
            let (partner, k) = (e.at(v, p.ops[j].0), e.f64(k));
            let d = e.b.ins().fmul(k, partner);
            e.b.ins().store(mf, d, coef, 8 * start as i32);
            continue;
        }
        // A block that writes its own partials' code, as its interpreted ones are taken.
        e.rewind(starts[i]);
        if let Some(d) = op.emit_partials(e) {
            debug_assert_eq!(d.len(), len, "{op:?} gives a partial per input");
            for (j, d) in d.into_iter().enumerate() {
                e.b.ins().store(mf, d, coef, 8 * (start + j) as i32);
            }
            continue;
        }
        let y0 = e.at(v, *dst);
        let srcs = &src[start..start + len];
        for (j, &s) in srcs.iter().enumerate() {
            let d = if srcs[..j].contains(&s) {
                zero
            } else {
                let u = e.signal(s);
                let a = e.b.ins().fabs(u);
                let m = e.b.ins().fmax(a, one);
                let h = e.b.ins().fmul(rel, m);
                let moved = e.b.ins().fadd(u, h);
                e.sig[s as usize] = Some(moved);
                e.rewind(starts[i]);
                e.pending.iter_mut().for_each(|y| *y = None);
                let y1 = op.emit(e, i);
                e.sig[s as usize] = None;
                let dy = e.b.ins().fsub(y1, y0);
                e.b.ins().fdiv(dy, h)
            };
            e.b.ins().store(mf, d, coef, 8 * (start + j) as i32);
        }
    }
    e.b.ins().return_(&[]);
}

/// The chain run back for one block of four outputs (their direct gains `direct`): each
/// signal's adjoints, two outputs to a vector, from its direct gains (those on) and its
/// readers', which come before it in `plan.back`; stored where `read`.
fn back(e: &mut Emitter, frame: Value, (signals, read): (usize, &[bool]), plan: &ChainPlan, direct: &[[f64; 4]]) {
    let mf = MemFlagsData::trusted();
    let field = |e: &mut Emitter, off: usize| e.b.ins().load(e.ptr, mf, frame, off as i32);
    let (coef, on, adj) =
        (field(e, offset_of!(Frame, coef)), field(e, offset_of!(Frame, on)), field(e, offset_of!(Frame, adj)));
    let on = [0, 16].map(|at| e.b.ins().load(F64X2, mf, on, at));
    let mut a: Vec<Option<[Value; 2]>> = vec![None; signals];
    let mut from = 0;
    for &(i, end) in plan.back {
        let d = direct[i as usize];
        let mut x: [Option<Value>; 2] = [0, 1].map(|h| {
            (d[2 * h] != 0.0 || d[2 * h + 1] != 0.0).then(|| {
                let lo = e.b.ins().f64const(d[2 * h]);
                let hi = e.b.ins().f64const(d[2 * h + 1]);
                let v = e.b.ins().scalar_to_vector(F64X2, lo);
                let v = e.b.ins().insertlane(v, hi, 1);
                e.b.ins().fmul(v, on[h])
            })
        });
        for &(j, r) in &plan.readers[from..end as usize] {
            let c = e.b.ins().load(F64, mf, coef, 8 * j as i32);
            let c = e.b.ins().splat(F64X2, c);
            let ar = a[r as usize].expect("a reader comes before what it reads");
            for h in 0..2 {
                let t = e.b.ins().fmul(c, ar[h]);
                x[h] = Some(match x[h] {
                    Some(x) => e.b.ins().fadd(x, t),
                    None => t,
                });
            }
        }
        from = end as usize;
        let x = x.map(|x| {
            x.unwrap_or_else(|| {
                let zero = e.b.ins().f64const(0.0);
                e.b.ins().splat(F64X2, zero)
            })
        });
        if read[i as usize] {
            for (h, x) in x.iter().enumerate() {
                e.b.ins().store(mf, *x, adj, 32 * i as i32 + 16 * h as i32);
            }
        }
        a[i as usize] = Some(x);
    }
    gains(e, frame, plan, &a);
    e.b.ins().return_(&[]);
}

/// How each direction's changed gains move the block's four outputs, Σ a[signal]·d·v[src]
/// over its gains (`a`: the adjoints run back to, two outputs to a vector), four a direction.
fn gains(e: &mut Emitter, frame: Value, plan: &ChainPlan, a: &[Option<[Value; 2]>]) {
    let mf = MemFlagsData::trusted();
    let v = e.b.ins().load(e.ptr, mf, frame, offset_of!(Frame, v) as i32);
    let dp = e.b.ins().load(e.ptr, mf, frame, offset_of!(Frame, dp) as i32);
    let mut gains = plan.gains.iter().peekable();
    for lane in 0..plan.lanes {
        let mut acc: [Option<Value>; 2] = [None; 2];
        while let Some(g) = gains.next_if(|g| g.lane as usize == lane) {
            let Some(ar) = a[g.signal as usize] else { continue };
            let u = e.b.ins().load(F64, mf, v, 8 * g.src as i32);
            let d = e.f64(g.d);
            let x = e.b.ins().fmul(u, d);
            let x = e.b.ins().splat(F64X2, x);
            for h in 0..2 {
                let t = e.b.ins().fmul(ar[h], x);
                acc[h] = Some(match acc[h] {
                    Some(s) => e.b.ins().fadd(s, t),
                    None => t,
                });
            }
        }
        for (h, x) in acc.into_iter().enumerate() {
            let x = x.unwrap_or_else(|| {
                let zero = e.f64(0.0);
                e.b.ins().splat(F64X2, zero)
            });
            e.b.ins().store(mf, x, dp, 32 * lane as i32 + 16 * h as i32);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{ChainCall, ChainCode, ChainPlan};
    use crate::components::At;
    use crate::{BuildOptions, Machine};
    use patchboard_patch::Patch;

    /// Every kind that writes its partials' code, beside the interpreter's closed forms.
    const PATCH: &str = "components:
  x: {kind: integrator, inputs: [s], ic: 0.3}
  y: {kind: integrator, inputs: [x], ic: -0.2}
  ref: {kind: constant, value: 1.0}
  pa: {kind: pot, input: ref, setting: 0.2}
  pb: {kind: pot, input: ref, setting: 0.1}
  ni: {kind: inverter, input: y}
  m: {kind: multiplier, inputs: [x, ni]}
  mm: {kind: multiplier, inputs: [x, x]}
  c: {kind: comparator, input: x}
  sw: {kind: switch, control: c, positive: m, negative: y}
  sw1: {kind: switch, control: c, positive: y}
  lim: {kind: limiter, input: y, limit: 0.5}
  ls: {kind: summer, inputs: [x, y*10], limits: [-0.4, 0.6]}
  fb: {kind: summer, inputs: [x*10], feedback: pf, limits: [-0.7, 0.8]}
  pf: {kind: pot, input: fb, setting: 0.5}
  dz: {kind: dead_zone, input: x, width: 0.1}
  dzb: {kind: dead_zone, input: ni, upper: pa, lower: pb}
  fa: {kind: function, function: abs, input: ni}
  fs: {kind: function, function: square, input: y}
  fx: {kind: function, function: x_abs_x, input: x}
  s: {kind: summer, inputs: [sw, sw1, lim, ls, fb, dz, dzb, fa, fs, fx, mm]}
";

    /// Native partials are the interpreter's to the bit, on either side of every kink and
    /// limit, at the kinks themselves, and for negative gains.
    #[test]
    fn native_partials_are_the_interpreters_to_the_bit() {
        let patch = Patch::parse(PATCH, std::path::Path::new("partials.yaml")).unwrap();
        let m = Machine::build(&patch, &BuildOptions::default()).unwrap();
        let p = m.program();
        let at_a_point = |i: &usize| {
            let op = &p.ops[*i].1;
            !op.linear() && op.inline() && !op.inputs().is_empty()
        };
        let ops: Vec<usize> = (0..p.ops.len()).filter(at_a_point).collect();
        assert!(ops.len() >= 12, "{} blocks with partials at a point", ops.len());
        let (mut rows, mut src) = (Vec::new(), Vec::new());
        for (_, op) in &p.ops {
            let inputs = op.inputs();
            rows.push((src.len(), inputs.len()));
            src.extend(inputs.iter().map(|t| t.src));
        }
        let plan = ChainPlan { ops: &ops, back: &[], readers: &[], direct: &[], gains: &[], lanes: 0 };
        let code = ChainCode::new(p, (&rows, &src), &[plan], &vec![false; p.signals]).unwrap();
        let (modes, held) = (p.blank_modes(), vec![0.0; p.held_len]);
        let points = [-1.3, -0.6, -0.2, -0.1, -0.05, 0.0, 0.05, 0.1, 0.2, 0.45, 0.5, 0.9, 1.7];
        let mut checked = 0;
        for k in 0..2 * points.len() {
            // Every signal set from the points in turn, at strides that meet each pair of
            // them (a pot's too, so that a band's edge is met from both sides and at nought).
            let stride = 1 + k / points.len();
            let v: Vec<f64> = (0..p.signals).map(|i| points[(k + stride * i) % points.len()]).collect();
            let mut coef = vec![f64::NAN; src.len()];
            code.partials(p, 0, ChainCall { tp: 0.0, pp: 0.0, v: &v, modes: &modes, held: &held, coef: &mut coef });
            let at = At { tp: 0.0, pp: 0.0, v: &v, sw: &modes.switches, held: &held };
            for &i in &ops {
                let (start, len) = rows[i];
                let mut want = vec![0.0; len];
                assert!(p.ops[i].1.partials(&at, &mut want), "{:?}", p.ops[i].1);
                let got = &coef[start..start + len];
                let same = got.iter().zip(&want).all(|(g, w)| g.to_bits() == w.to_bits());
                assert!(same, "{:?} at {v:?}: natively {got:?}, interpreted {want:?}", p.ops[i].1);
                checked += 1;
            }
        }
        assert!(checked >= 24 * points.len());
    }
}
