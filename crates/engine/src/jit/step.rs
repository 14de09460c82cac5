//! The step's two functions: `pb_step`, one RK4 step put back within its stops and its end,
//! on values in registers (`Program::step_end`); `pb_run`, the plain steps one after another,
//! each a call of `pb_step` (`Program::plain_run`).

use super::emitter::Emitter;
use super::frame::Frame;
use crate::program::{Program, SANE};
use cranelift_codegen::ir::condcodes::{FloatCC, IntCC};
use cranelift_codegen::ir::types::{F64, I32, I64};
use cranelift_codegen::ir::{InstBuilder, MemFlagsData, Value};
use cranelift_frontend::Variable;
use std::mem::offset_of;

/// `pb_step`: from x₀ (`x`) with rates k₁ (`dx`) over the frame's `h` from its `t`, x₁ into the
/// frame's `x1`, put back within its stops (`stops`: each limited state and the place of its
/// lower stop among the numbers), and the step's end at the frame's `tp`: every signal stored,
/// the rates into `f1`, the modes, the lamps' check. Returns (modes differ) | 2·(all within) |
/// 4·(every state sane).
pub(super) fn one_step(
    e: &mut Emitter,
    (p, stops): (&Program, &[(usize, usize)]),
    frame: Value,
    [x, dx]: [Value; 2],
    [all, read_back]: [&[bool]; 2],
) {
    let mf = MemFlagsData::trusted();
    let load = |e: &mut Emitter, off: usize| e.b.ins().load(F64, mf, frame, off as i32);
    // The end's instant, before the stages write theirs.
    let tp = load(e, offset_of!(Frame, tp));
    let [t, h, beta] = [offset_of!(Frame, t), offset_of!(Frame, h), offset_of!(Frame, beta)].map(|off| load(e, off));
    let (x0, k1) = (e.states(p, x), e.states(p, dx));
    let mut x1 = step(e, p, [t, h, beta], &x0, &k1, read_back);
    for &(k, at) in stops {
        let ro = mf.with_readonly().with_can_move();
        let lo = e.b.ins().load(F64, ro, e.consts, 8 * at as i32);
        let hi = e.b.ins().load(F64, ro, e.consts, 8 * (at + 1) as i32);
        x1[k] = e.clamp(x1[k], lo, hi);
    }
    let out = e.b.ins().load(e.ptr, mf, frame, offset_of!(Frame, x1) as i32);
    e.store_pairs(&x1, out);
    let sane = sane(e, &x1);
    let bits = end(e, p, frame, &x1, tp, all);
    let sane = e.b.ins().ishl_imm_u(sane, 2);
    let bits = e.b.ins().bor(bits, sane);
    e.b.ins().return_(&[bits]);
}

/// `pb_run`: up to the frame's `n` plain steps (`Frame::grid`), each a call of `pb_step` (the
/// first at the frame's times), each plain one taken (x₁ and its rates copied to `x` and `dx`)
/// and the next timed from its end as `rk4::plain_steps` times it. Ends at the first step that
/// is not plain or is the n-th, left untaken in `x1`, `f1`, the signals and the modes: returns
/// its bits | 8·(the plain steps taken before it), their smallest and largest `h` in the frame.
/// A step is a call (through the frame's `step`), not code inline: the step's code is compiled
/// once, first, without a loop about it to keep its values live across (a fifth more compile
/// for Figure 4), and this, in the rest's module, after it.
pub(super) fn plain_run(e: &mut Emitter, p: &Program, frame: Value, [x, dx]: [Value; 2]) {
    let mf = MemFlagsData::trusted();
    let load = |e: &mut Emitter, ty, off: usize| e.b.ins().load(ty, mf, frame, off as i32);
    let [n, mask, grid] =
        [offset_of!(Frame, n), offset_of!(Frame, mask), offset_of!(Frame, grid)].map(|o| load(e, I64, o));
    let [h0, beta, tp] =
        [offset_of!(Frame, h0), offset_of!(Frame, beta), offset_of!(Frame, tp)].map(|o| load(e, F64, o));
    let [x1, f1] = [offset_of!(Frame, x1), offset_of!(Frame, f1)].map(|o| load(e, e.ptr, o));
    let var = |e: &mut Emitter, ty, v: Value| {
        let var = e.b.declare_var(ty);
        e.b.def_var(var, v);
        var
    };
    let zero = e.b.ins().iconst(I64, 0);
    let [lo, hi] = [f64::INFINITY, f64::NEG_INFINITY].map(|b| e.b.ins().f64const(b));
    let [j, tp, lo, hi] = [(I64, zero), (F64, tp), (F64, lo), (F64, hi)].map(|(ty, v)| var(e, ty, v));
    // The step's own signature is this function's: the frame in, the bits out.
    let sig = e.b.func.signature.clone();
    let sig = e.b.import_signature(sig);
    let step = load(e, e.ptr, offset_of!(Frame, step));
    let [body, commit, exit] = [(); 3].map(|_| e.b.create_block());
    e.b.ins().jump(body, &[]);

    e.b.switch_to_block(body);
    let call = e.b.ins().call_indirect(sig, step, &[frame]);
    let bits = e.b.inst_results(call)[0];
    let j_ = e.b.use_var(j);
    let next = e.b.ins().iadd_imm_u(j_, 1);
    let more = e.b.ins().icmp(IntCC::UnsignedLessThan, next, n);
    let bits64 = e.b.ins().uextend(I64, bits);
    let masked = e.b.ins().band(bits64, mask);
    let plain = e.b.ins().icmp_imm_u(IntCC::Equal, masked, 6);
    let go_on = e.b.ins().band(more, plain);
    e.b.ins().brif(go_on, commit, &[], exit, &[]);

    e.b.switch_to_block(commit);
    e.b.seal_block(commit);
    take(e, (p, frame), [x, dx, x1, f1], [grid, h0, beta], [j, tp, lo, hi], [j_, next]);
    e.b.ins().jump(body, &[]);
    e.b.seal_block(body);

    e.b.switch_to_block(exit);
    e.b.seal_block(exit);
    for (var, off) in [(lo, offset_of!(Frame, h_min)), (hi, offset_of!(Frame, h_max))] {
        let v = e.b.use_var(var);
        e.b.ins().store(mf, v, frame, off as i32);
    }
    let count = e.b.ins().ireduce(I32, j_);
    let count = e.b.ins().ishl_imm_u(count, 3);
    let bits = e.b.ins().bor(bits, count);
    e.b.ins().return_(&[bits]);
}

/// The step just taken, the `next`-th (`j`: the count before it): its end copied on as the next
/// one's start, the next timed from it, from grid point `grid + j` to `grid + j + 1` as
/// `rk4::plain_steps` times it, and the count, the end's problem time and the smallest and
/// largest step carried on (`vars`).
fn take(
    e: &mut Emitter,
    (p, frame): (&Program, Value),
    [x, dx, x1, f1]: [Value; 4],
    [grid, h0, beta]: [Value; 3],
    vars: [Variable; 4],
    [j, next]: [Value; 2],
) {
    let mf = MemFlagsData::trusted();
    let h = e.b.ins().load(F64, mf, frame, offset_of!(Frame, h) as i32);
    let [lo, hi, tp] = [vars[2], vars[3], vars[1]].map(|v| e.b.use_var(v));
    let (lo, hi) = (e.b.ins().fmin(lo, h), e.b.ins().fmax(hi, h));
    for (from, to) in [(x1, x), (f1, dx)] {
        let values = e.states(p, from);
        e.store_pairs(&values, to);
    }
    let at = |e: &mut Emitter, k: Value| {
        let g = e.b.ins().iadd(grid, k);
        let g = e.b.ins().fcvt_from_uint(F64, g);
        e.b.ins().fmul(g, h0)
    };
    let (t0, t1) = (at(e, j), at(e, next));
    let h1 = e.b.ins().fsub(t1, t0);
    let tp1 = e.b.ins().fdiv(t1, beta);
    let pp1 = piece_of(e, tp, beta);
    let times = [
        (t0, offset_of!(Frame, t)),
        (h1, offset_of!(Frame, h)),
        (tp1, offset_of!(Frame, tp)),
        (pp1, offset_of!(Frame, pp)),
    ];
    for (v, off) in times {
        e.b.ins().store(mf, v, frame, off as i32);
    }
    for (var, v) in vars.into_iter().zip([next, tp1, lo, hi]) {
        e.b.def_var(var, v);
    }
}

/// `Program::piece_of`: the problem time `tp` itself on an unscaled patch, else a hair past it.
fn piece_of(e: &mut Emitter, tp: Value, beta: Value) -> Value {
    let a = e.b.ins().fabs(tp);
    let c = e.b.ins().f64const(4.0 * f64::EPSILON);
    let d = e.b.ins().fmul(a, c);
    let past = e.b.ins().fadd(tp, d);
    let one = e.b.ins().f64const(1.0);
    let unscaled = e.b.ins().fcmp(FloatCC::Equal, beta, one);
    e.b.ins().select(unscaled, tp, past)
}

/// 1 when every state in `xs` is within ±`SANE` (which a NaN is not), else 0.
fn sane(e: &mut Emitter, xs: &[Value]) -> Value {
    let bound = e.b.ins().f64const(SANE);
    let level = xs
        .iter()
        .map(|&x| {
            let a = e.b.ins().fabs(x);
            e.b.ins().fcmp(FloatCC::LessThanOrEqual, a, bound)
        })
        .collect();
    e.all(level)
}

/// At a step's end (problem time `tp`), from its state `xs`: every signal stored, the rates to
/// the frame's `f1`, the modes they call for, the lamps' check; returns (modes differ) | 2·(all
/// within).
fn end(e: &mut Emitter, p: &Program, frame: Value, xs: &[Value], tp: Value, all: &[bool]) -> Value {
    let mf = MemFlagsData::trusted();
    let f1 = e.b.ins().load(e.ptr, mf, frame, offset_of!(Frame, f1) as i32);
    let free = e.free(p);
    e.signals(p, xs, all, Some(tp));
    let rates = e.rates(p, &free);
    e.store_pairs(&rates, f1);
    let differs = e.live(p, xs);
    let ok = e.within(p);
    let ok2 = e.b.ins().ishl_imm_u(ok, 1);
    e.b.ins().bor(differs, ok2)
}

/// A whole RK4 step, as `solver::rk4_step` computes it: from x₀ (`x`) with rates k₁ (`dx`)
/// over `h` from machine time `t` (β the time scale): the values of x₁.
fn step(
    e: &mut Emitter,
    p: &Program,
    [t, h, beta]: [Value; 3],
    x0: &[Value],
    k1: &[Value],
    store: &[bool],
) -> Vec<Value> {
    let free = e.free(p);
    let half = e.b.ins().f64const(0.5);
    let one = e.b.ins().f64const(1.0);
    // The stage `x0 + c·h·k` at `t + c·h` (`t + h` for c = 1), its rates.
    let stage = |e: &mut Emitter, k: &[Value], c: Option<Value>| -> Vec<Value> {
        let ch = match c {
            Some(c) => e.b.ins().fmul(c, h),
            None => e.b.ins().fmul(one, h),
        };
        let xs: Vec<Value> = x0
            .iter()
            .zip(k)
            .map(|(&x, &k)| {
                let d = e.b.ins().fmul(ch, k);
                e.b.ins().fadd(x, d)
            })
            .collect();
        let ts = match c {
            Some(c) => {
                let d = e.b.ins().fmul(c, h);
                e.b.ins().fadd(t, d)
            }
            None => e.b.ins().fadd(t, h),
        };
        let tp = e.b.ins().fdiv(ts, beta);
        e.signals(p, &xs, store, Some(tp));
        e.rates(p, &free)
    };
    let k2 = stage(e, k1, Some(half));
    let k3 = stage(e, &k2, Some(half));
    let k4 = stage(e, &k3, None);
    let six = e.b.ins().f64const(6.0);
    let two = e.b.ins().f64const(2.0);
    let w = e.b.ins().fdiv(h, six);
    (0..x0.len())
        .map(|i| {
            // x + h/6·(k1 + 2·(k2 + k3) + k4)
            let bc = e.b.ins().fadd(k2[i], k3[i]);
            let bc2 = e.b.ins().fmul(two, bc);
            let s = e.b.ins().fadd(k1[i], bc2);
            let s = e.b.ins().fadd(s, k4[i]);
            let d = e.b.ins().fmul(w, s);
            e.b.ins().fadd(x0[i], d)
        })
        .collect()
}
