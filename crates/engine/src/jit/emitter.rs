//! What a block's native code is written with: the SSA values of the signals computed so
//! far, the next number of the laid-out array (±1 left out), the frame's buffers, and the few
//! operations every block needs (read an input, sum, compare, clamp, call back). A block
//! computes exactly what its interpreted value does, in the same order of operations, each
//! number read in the order its `layout` laid it out.

use super::frame::Frame;
use super::walk::Unit;
use crate::signal::Term;
use cranelift_codegen::ir::condcodes::FloatCC;
use cranelift_codegen::ir::types::{F64, I32};
use cranelift_codegen::ir::{FuncRef, InstBuilder, MemFlagsData, Type, Value};
use cranelift_frontend::FunctionBuilder;
use std::mem::offset_of;

pub struct Emitter<'a, 'b> {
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

    /// Where the next number is read from, to come back to (`rewind`).
    pub fn mark(&self) -> i32 {
        self.next
    }

    /// Reads the numbers again from `at` (a `mark`).
    pub fn rewind(&mut self, at: i32) {
        self.next = at;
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

    pub fn lt(&mut self, a: Value, b: Value) -> Value {
        self.b.ins().fcmp(FloatCC::LessThan, a, b)
    }

    /// Whether `lo ≤ y ≤ hi`, as Rust's `(lo..=hi).contains(&y)` says (false for a NaN).
    pub fn inside(&mut self, y: Value, lo: Value, hi: Value) -> Value {
        let above_lo = self.b.ins().fcmp(FloatCC::GreaterThanOrEqual, y, lo);
        let below_hi = self.b.ins().fcmp(FloatCC::LessThanOrEqual, y, hi);
        self.b.ins().band(above_lo, below_hi)
    }

    /// −1 where `u` < 0, else 1: the slope of |u| on the side `abs` takes.
    pub fn unit_sign(&mut self, u: Value) -> Value {
        let zero = self.f64(0.0);
        let neg = self.lt(u, zero);
        let (m, p) = (self.f64(-1.0), self.f64(1.0));
        self.select(neg, m, p)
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

    /// A call back to the interpreter for op `index` (`Component::value`).
    pub fn call_back(&mut self, index: usize) -> Value {
        let i = self.b.ins().iconst(I32, index as i64);
        let call = self.b.ins().call(self.call, &[self.frame, i]);
        self.b.inst_results(call)[0]
    }

    /// A switch's present value.
    pub fn switch(&mut self, slot: u32) -> Value {
        let sw = self.sw;
        self.at(sw, slot)
    }

    /// A held value.
    pub fn held(&mut self, slot: u32) -> Value {
        let held = self.held;
        self.at(held, slot)
    }

    /// A constant.
    pub fn f64(&mut self, x: f64) -> Value {
        self.b.ins().f64const(x)
    }

    /// `c ? a : b`.
    pub fn select(&mut self, c: Value, a: Value, b: Value) -> Value {
        self.b.ins().select(c, a, b)
    }
}
