//! What native code decides besides the evaluation: the modes the signals call for (as
//! `Program::live`) and whether every amplifier is within ±1 (the lamps' common case), from
//! the signals just computed or, when none are, from the signal buffer.

use super::emitter::Emitter;
use crate::program::Program;
use cranelift_codegen::ir::condcodes::{FloatCC, IntCC};
use cranelift_codegen::ir::types::{I32, I8};
use cranelift_codegen::ir::{InstBuilder, Value};

impl Emitter<'_, '_> {
    /// The modes the signals call for (`Program::live`), written to the frame's outputs; the
    /// returned value is 1 when any differs from the present ones.
    pub fn live(&mut self, p: &Program, xs: &[Value]) -> Value {
        let zero = self.b.ins().f64const(0.0);
        let mut differs = self.b.ins().iconst(I32, 0);
        for (k, (_, g)) in p.guards.iter().enumerate() {
            let sw = self.sw;
            let now = self.at(sw, k as u32);
            let s = g.emit(self, now);
            let ne = self.b.ins().fcmp(FloatCC::NotEqual, s, now);
            let ne = self.b.ins().uextend(I32, ne);
            differs = self.b.ins().bor(differs, ne);
            let out = self.out_sw;
            self.b.ins().store(self.mf, s, out, 8 * k as i32);
        }
        for (k, (_, integ)) in p.states.iter().enumerate() {
            let stop = match integ.limits {
                Some(_) => {
                    let s = self.sum(&integ.inputs);
                    let d = self.b.ins().fneg(s);
                    let (lo, hi) = (self.num(), self.num());
                    let y = xs[k];
                    // y ≥ hi and d > 0 → +1; y ≤ lo and d < 0 → −1; else 0 (`Integrator::stop`).
                    let at_hi = self.b.ins().fcmp(FloatCC::GreaterThanOrEqual, y, hi);
                    let push_up = self.gt(d, zero);
                    let up = self.b.ins().band(at_hi, push_up);
                    let at_lo = self.b.ins().fcmp(FloatCC::LessThanOrEqual, y, lo);
                    let push_down = self.b.ins().fcmp(FloatCC::LessThan, d, zero);
                    let down = self.b.ins().band(at_lo, push_down);
                    let (p1, m1, z) =
                        (self.b.ins().iconst(I8, 1), self.b.ins().iconst(I8, -1), self.b.ins().iconst(I8, 0));
                    let inner = self.b.ins().select(down, m1, z);
                    self.b.ins().select(up, p1, inner)
                }
                None => self.b.ins().iconst(I8, 0),
            };
            let now = self.b.ins().sload8(I32, self.mf, self.stops, k as i32);
            let stop32 = self.b.ins().sextend(I32, stop);
            let ne = self.b.ins().icmp(IntCC::NotEqual, stop32, now);
            let ne = self.b.ins().uextend(I32, ne);
            differs = self.b.ins().bor(differs, ne);
            let out = self.out_stops;
            self.b.ins().istore8(self.mf, stop32, out, k as i32);
        }
        differs
    }

    /// 1 when every amplifier's signal is within its lamp (`|v| ≤ LAMP`, which a NaN fails) and
    /// every watched input within its range (`lo ≤ u ≤ hi`, as `Lamps::check_ranges`), else 0.
    pub fn within(&mut self, p: &Program) -> Value {
        let one = self.b.ins().f64const(crate::overload::LAMP);
        let mut level: Vec<Value> = Vec::with_capacity(p.amplifiers.len() + p.ranges.len());
        for &s in &p.amplifiers {
            let y = self.signal(s);
            let a = self.b.ins().fabs(y);
            level.push(self.b.ins().fcmp(FloatCC::LessThanOrEqual, a, one));
        }
        for r in &p.ranges {
            let u = self.read(&r.input);
            let (lo, hi) = (self.num(), self.num());
            let above = self.b.ins().fcmp(FloatCC::GreaterThanOrEqual, u, lo);
            let below = self.b.ins().fcmp(FloatCC::LessThanOrEqual, u, hi);
            level.push(self.b.ins().band(above, below));
        }
        self.all(level)
    }

    /// 1 when every one of the compares `level` holds (none: 1), else 0, as an I32: a tree of
    /// ands, not a chain, so that the compares run side by side.
    pub fn all(&mut self, mut level: Vec<Value>) -> Value {
        while level.len() > 1 {
            level = level.chunks(2).map(|c| if c.len() == 2 { self.b.ins().band(c[0], c[1]) } else { c[0] }).collect();
        }
        match level.first() {
            Some(&ok) => self.b.ins().uextend(I32, ok),
            None => self.b.ins().iconst(I32, 1),
        }
    }
}
