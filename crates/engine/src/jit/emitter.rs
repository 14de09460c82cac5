//! The emitter of one evaluation: every block, computing exactly what the interpreter's
//! does, in the same order of operations, each number read from the laid-out array in
//! `layout.rs`'s order; the signals and rates as SSA values, stored where asked.

use super::layout::{inline_command, inline_function, Unit};
use super::Frame;
use crate::components::{Block, Function, Term};
use crate::program::Program;
use cranelift_codegen::ir::condcodes::{FloatCC, IntCC};
use cranelift_codegen::ir::types::{F64, F64X2, I32};
use cranelift_codegen::ir::{FuncRef, InstBuilder, MemFlagsData, StackSlotData, StackSlotKind, Type, Value};
use cranelift_frontend::FunctionBuilder;
use std::mem::offset_of;

pub(super) struct Emitter<'a, 'b> {
    pub b: &'a mut FunctionBuilder<'b>,
    pub mf: MemFlagsData,
    pub frame: Value,
    pub v: Value,
    pub sw: Value,
    pub stops: Value,
    pub held: Value,
    pub consts: Value,
    pub pp: Value,
    pub out_sw: Value,
    pub out_stops: Value,
    /// The value of each signal computed so far.
    pub sig: Vec<Option<Value>>,
    /// The next number to read from the laid-out array, and the numbers as compiled (for
    /// the ±1 the code leaves out).
    pub next: i32,
    pub numbers: &'a [f64],
    pub ptr: Type,
    pub sin: FuncRef,
    pub cos: FuncRef,
    pub call: FuncRef,
    pub sincos: FuncRef,
    /// Per op, the sine or cosine generator of the same argument it is computed with.
    pub fused: Vec<Option<usize>>,
    /// The partner's value, once the first of a fused pair is computed.
    pub pending: Vec<Option<Value>>,
}

impl<'a, 'b> Emitter<'a, 'b> {
    pub fn new(
        b: &'a mut FunctionBuilder<'b>,
        frame: Value,
        ptr: Type,
        signals: usize,
        f: [FuncRef; 4],
        numbers: &'a [f64],
        fused: Vec<Option<usize>>,
    ) -> Self {
        let mf = MemFlagsData::trusted();
        let field = |b: &mut FunctionBuilder, ty: Type, off: usize| b.ins().load(ty, mf, frame, off as i32);
        let v = field(b, ptr, offset_of!(Frame, v));
        let sw = field(b, ptr, offset_of!(Frame, switches));
        let stops = field(b, ptr, offset_of!(Frame, stops));
        let held = field(b, ptr, offset_of!(Frame, held));
        let consts = field(b, ptr, offset_of!(Frame, consts));
        let pp = field(b, F64, offset_of!(Frame, pp));
        let out_sw = field(b, ptr, offset_of!(Frame, out_switches));
        let out_stops = field(b, ptr, offset_of!(Frame, out_stops));
        let [sin, cos, call, sincos] = f;
        let pending = vec![None; fused.len()];
        Emitter {
            b,
            mf,
            frame,
            v,
            sw,
            stops,
            held,
            consts,
            pp,
            out_sw,
            out_stops,
            sig: vec![None; signals],
            next: 0,
            numbers,
            ptr,
            sin,
            cos,
            call,
            sincos,
            fused,
            pending,
        }
    }

    pub fn at(&mut self, base: Value, index: u32) -> Value {
        self.b.ins().load(F64, self.mf, base, 8 * index as i32)
    }

    /// The next number of the laid-out array, as a factor: ±1 need no load.
    pub fn factor(&mut self) -> (Unit, Option<Value>) {
        let k = self.next;
        self.next += 1;
        match Unit::of(self.numbers[k as usize]) {
            // The numbers never change during a call: a read-only, movable load, which the
            // code generator may place at its use rather than keep live (or spilled) from
            // the start.
            Unit::Other => {
                let mf = self.mf.with_readonly().with_can_move();
                (Unit::Other, Some(self.b.ins().load(F64, mf, self.consts, 8 * k)))
            }
            u => (u, None),
        }
    }

    /// The next number of the laid-out array, as a value.
    pub fn num(&mut self) -> Value {
        match self.factor() {
            (_, Some(v)) => v,
            (Unit::One, None) => self.b.ins().f64const(1.0),
            (_, None) => self.b.ins().f64const(-1.0),
        }
    }

    /// `a·u` for the next number a, exactly as the multiplication would give it.
    pub fn times(&mut self, u: Value) -> Value {
        match self.factor() {
            (_, Some(a)) => self.b.ins().fmul(a, u),
            (Unit::One, None) => u,
            (_, None) => self.b.ins().fneg(u),
        }
    }

    pub fn signal(&mut self, s: u32) -> Value {
        match self.sig[s as usize] {
            Some(v) => v,
            None => {
                let v = self.v;
                self.at(v, s)
            }
        }
    }

    /// `gain · v[src]`.
    pub fn read(&mut self, t: &Term) -> Value {
        let u = self.signal(t.src);
        self.times(u)
    }

    /// Σ gᵢ·uᵢ, summed from the first term in order (`components::sum`).
    pub fn sum(&mut self, terms: &[Term]) -> Value {
        let Some((first, rest)) = terms.split_first() else { return self.b.ins().f64const(0.0) };
        let mut s = self.read(first);
        for t in rest {
            let u = self.signal(t.src);
            // s + (−u) is s − u exactly: a gain of −1 needs no negation.
            s = match self.factor() {
                (_, Some(g)) => {
                    let r = self.b.ins().fmul(g, u);
                    self.b.ins().fadd(s, r)
                }
                (Unit::One, None) => self.b.ins().fadd(s, u),
                (_, None) => self.b.ins().fsub(s, u),
            };
        }
        s
    }

    pub fn gt(&mut self, a: Value, b: Value) -> Value {
        self.b.ins().fcmp(FloatCC::GreaterThan, a, b)
    }

    /// `y.clamp(lo, hi)` as Rust computes it.
    pub fn clamp(&mut self, y: Value, lo: Value, hi: Value) -> Value {
        let below = self.b.ins().fcmp(FloatCC::LessThan, y, lo);
        let y = self.b.ins().select(below, lo, y);
        let above = self.gt(y, hi);
        self.b.ins().select(above, hi, y)
    }

    pub fn set(&mut self, dst: u32, y: Value, store: bool) {
        self.sig[dst as usize] = Some(y);
        if store {
            let v = self.v;
            self.b.ins().store(self.mf, y, v, 8 * dst as i32);
        }
    }

    /// Every signal from the states `xs` (their values), each stored when `store[s]`; the
    /// numbers are read from the first. `tp`: the instant to hand called-back blocks, when
    /// the frame's is not it.
    pub fn signals(&mut self, p: &Program, xs: &[Value], store: &[bool], tp: Option<Value>) {
        self.next = 0;
        self.sig.iter_mut().for_each(|s| *s = None);
        if let Some(tp) = tp {
            self.b.ins().store(self.mf, tp, self.frame, offset_of!(Frame, tp) as i32);
        }
        for (k, (dst, _)) in p.states.iter().enumerate() {
            self.set(*dst, xs[k], store[*dst as usize]);
        }
        for (i, (dst, op)) in p.ops.iter().enumerate() {
            let y = self.block(i as u32, op);
            self.set(*dst, y, store[*dst as usize]);
        }
    }

    /// The state rates from the signals just computed: −Σ gᵢ·uᵢ, or 0 on a stop (`free[k]`:
    /// the state is off its stops).
    pub fn rates(&mut self, p: &Program, free: &[Value]) -> Vec<Value> {
        let mut rates = Vec::with_capacity(p.states.len());
        for (k, (_, integ)) in p.states.iter().enumerate() {
            let rate = self.sum(&integ.inputs); // negated gains: −Σ gᵢ·uᵢ
            let zero = self.b.ins().f64const(0.0);
            rates.push(self.b.ins().select(free[k], rate, zero));
        }
        rates
    }

    /// Whether each state is off its stops and in OPERATE (neither IC nor HOLD), from the
    /// frame's modes.
    pub fn free(&mut self, p: &Program) -> Vec<Value> {
        p.states
            .iter()
            .enumerate()
            .map(|(k, (_, integ))| {
                let stop = self.b.ins().sload8(I32, self.mf, self.stops, k as i32);
                let mut free = self.b.ins().icmp_imm_s(IntCC::Equal, stop, 0);
                for (_, slot) in integ.ic_control.iter().chain(&integ.hold) {
                    let sw = self.sw;
                    let s = self.at(sw, *slot);
                    let zero = self.b.ins().f64const(0.0);
                    // Not in the mode: !(s > 0).
                    let off = self.b.ins().fcmp(FloatCC::UnorderedOrLessThanOrEqual, s, zero);
                    free = self.b.ins().band(free, off);
                }
                free
            })
            .collect()
    }

    /// The states from the frame's `x`.
    pub fn states(&mut self, p: &Program, base: Value) -> Vec<Value> {
        (0..p.states.len() as u32).map(|k| self.at(base, k)).collect()
    }

    /// Stores `values` at `base` in pairs, so that the step's vector loads of them forward
    /// from whole stores.
    pub fn store_pairs(&mut self, values: &[Value], base: Value) {
        for (j, pair) in values.chunks(2).enumerate() {
            match pair {
                [a, b] => {
                    let v = self.b.ins().scalar_to_vector(F64X2, *a);
                    let v = self.b.ins().insertlane(v, *b, 1);
                    self.b.ins().store(self.mf, v, base, 16 * j as i32);
                }
                [a] => {
                    self.b.ins().store(self.mf, *a, base, 16 * j as i32);
                }
                _ => unreachable!(),
            }
        }
    }

    pub fn block(&mut self, index: u32, op: &Block<Term>) -> Value {
        match op {
            Block::Potentiometer(b) => {
                let a = self.factor();
                let u = self.read(&b.input);
                match a {
                    (_, Some(a)) => self.b.ins().fmul(a, u),
                    (Unit::One, None) => u,
                    (_, None) => self.b.ins().fneg(u),
                }
            }
            Block::Summer(b) => {
                // The layout holds the gains negated (no feedback pot), or −scale after them.
                let s = self.sum(&b.inputs);
                let y = if b.feedback.is_some() { self.times(s) } else { s };
                match b.limits {
                    Some(_) => {
                        let (lo, hi) = (self.num(), self.num());
                        self.clamp(y, lo, hi)
                    }
                    None => y,
                }
            }
            Block::Constant(_) => self.num(),
            Block::Multiplier(b) => {
                let a = self.read(&b.a);
                let c = self.read(&b.b);
                self.b.ins().fmul(a, c)
            }
            Block::Function(b) if inline_function(&b.function) => {
                let u = self.read(&b.input);
                self.function(&b.function, u)
            }
            Block::Limiter(b) => {
                let u = self.read(&b.input);
                let (lo, hi) = (self.num(), self.num());
                self.clamp(u, lo, hi)
            }
            Block::DeadZone(b) => {
                let u = self.read(&b.input);
                let (up, lo) = match &b.bias {
                    Some((a, c)) => {
                        let a = self.read(a);
                        let a = self.b.ins().fabs(a);
                        let c = self.read(c);
                        let c = self.b.ins().fabs(c);
                        (a, c)
                    }
                    None => {
                        let w = self.num();
                        (w, w)
                    }
                };
                let above = self.gt(u, up);
                let neg_lo = self.b.ins().fneg(lo);
                let below = self.b.ins().fcmp(FloatCC::LessThan, u, neg_lo);
                let minus = self.b.ins().fsub(u, up);
                let plus = self.b.ins().fadd(u, lo);
                let zero = self.b.ins().f64const(0.0);
                let inner = self.b.ins().select(below, plus, zero);
                self.b.ins().select(above, minus, inner)
            }
            Block::Comparator(b) => {
                let sw = self.sw;
                self.at(sw, b.slot)
            }
            Block::Relay(b) => {
                let sw = self.sw;
                self.at(sw, b.slot)
            }
            Block::Switch(b) => {
                let c = self.read(&b.control);
                let pos = self.read(&b.positive);
                let neg = match &b.negative {
                    Some(n) => self.read(n),
                    None => self.b.ins().f64const(0.0),
                };
                let zero = self.b.ins().f64const(0.0);
                let on = self.gt(c, zero);
                self.b.ins().select(on, pos, neg)
            }
            Block::SinCos(b) => {
                let u = self.read(&b.input);
                let fs = self.num();
                if let Some(y) = self.pending[index as usize].take() {
                    return y; // computed with its partner
                }
                let a = self.b.ins().fmul(u, fs);
                let k = self.b.ins().f64const(std::f64::consts::PI / 180.0);
                let r = self.b.ins().fmul(a, k);
                match self.fused[index as usize] {
                    Some(partner) => {
                        let slot =
                            self.b.create_sized_stack_slot(StackSlotData::new(StackSlotKind::ExplicitSlot, 16, 3));
                        let ptr = self.ptr;
                        let (ps, pc) = (self.b.ins().stack_addr(ptr, slot, 0), self.b.ins().stack_addr(ptr, slot, 8));
                        self.b.ins().call(self.sincos, &[r, ps, pc]);
                        let (s, c) =
                            (self.b.ins().stack_load(ptr, F64, slot, 0), self.b.ins().stack_load(ptr, F64, slot, 8));
                        let (mine, theirs) = if b.cosine { (c, s) } else { (s, c) };
                        self.pending[partner] = Some(theirs);
                        mine
                    }
                    None => {
                        let f = if b.cosine { self.cos } else { self.sin };
                        let call = self.b.ins().call(f, &[r]);
                        self.b.inst_results(call)[0]
                    }
                }
            }
            Block::TrackHold(b) => {
                let sw = self.sw;
                let s = self.at(sw, b.slot);
                let i = self.read(&b.input);
                let held = self.held;
                let h = self.at(held, b.hold);
                let zero = self.b.ins().f64const(0.0);
                let tracking = self.gt(s, zero);
                self.b.ins().select(tracking, i, h)
            }
            Block::SampleHold(b) => {
                let held = self.held;
                self.at(held, b.slot)
            }
            Block::Command(c) if inline_command(c).is_some() => {
                // The value on the piece that holds at the step's start, as `Command::eval`.
                let v = match inline_command(c) {
                    Some(0) => self.num(),
                    Some(n) => {
                        let mut y = self.b.ins().f64const(0.0);
                        for _ in 0..n {
                            let (t, v) = (self.num(), self.num());
                            let on = self.b.ins().fcmp(FloatCC::LessThanOrEqual, t, self.pp);
                            y = self.b.ins().select(on, v, y);
                        }
                        y
                    }
                    None => unreachable!(),
                };
                let fs = self.num();
                self.b.ins().fdiv(v, fs)
            }
            Block::Logic(b) => {
                let sw = self.sw;
                self.at(sw, b.slot)
            }
            Block::FlipFlop(b) => {
                let sw = self.sw;
                self.at(sw, b.slot)
            }
            Block::Command(_)
            | Block::Divider(_)
            | Block::Function(_)
            | Block::SSurface(_)
            | Block::Delay(_)
            | Block::Backlash(_)
            | Block::Noise(_)
            | Block::Select(_) => {
                let i = self.b.ins().iconst(I32, i64::from(index));
                let call = self.b.ins().call(self.call, &[self.frame, i]);
                self.b.inst_results(call)[0]
            }
            Block::Integrator(_) => unreachable!("integrators are states"),
        }
    }

    /// The inline function generators, as `Function::apply` computes them.
    pub fn function(&mut self, f: &Function, u: Value) -> Value {
        let ins = self.b.ins();
        match f {
            Function::Abs => ins.fabs(u),
            Function::Sign => {
                let (one, minus, zero) =
                    (self.b.ins().f64const(1.0), self.b.ins().f64const(-1.0), self.b.ins().f64const(0.0));
                let pos = self.gt(u, zero);
                let neg = self.b.ins().fcmp(FloatCC::LessThan, u, zero);
                let inner = self.b.ins().select(neg, minus, zero);
                self.b.ins().select(pos, one, inner)
            }
            Function::SqrtAbs => {
                let a = ins.fabs(u);
                self.b.ins().sqrt(a)
            }
            Function::SignedSqrt => {
                let a = ins.fabs(u);
                let r = self.b.ins().sqrt(a);
                self.b.ins().fcopysign(r, u)
            }
            Function::XAbsX => {
                let a = ins.fabs(u);
                self.b.ins().fmul(u, a)
            }
            Function::Square => ins.fmul(u, u),
            Function::Table(_) | Function::Log { .. } | Function::Exp { .. } | Function::Tanh { .. } => {
                unreachable!("called back for")
            }
        }
    }
}
