//! The body of an evaluation: the states in, every block in evaluation order (inline, or a
//! call back), the rates out; the integrators' freedom from their modes.

use super::emitter::Emitter;
use super::frame::Frame;
use crate::program::Program;
use cranelift_codegen::ir::condcodes::{FloatCC, IntCC};
use cranelift_codegen::ir::types::{F64X2, I32};
use cranelift_codegen::ir::{InstBuilder, Value};
use std::mem::offset_of;

impl Emitter<'_, '_> {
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
            let y = if op.inline() { op.emit(self, i) } else { self.call_back(i) };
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
}
