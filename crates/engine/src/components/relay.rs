//! Relay with hysteresis (a comparator with positive feedback): the output turns +1 when
//! `Σ gᵢ·uᵢ` rises above `on`, −1 when it falls below `off` (off < on), and holds between. It
//! starts at −1. Its output is a mode, held through each step and flipped at the located
//! instant its input crosses a threshold; since the output follows the input only through
//! that mode, a loop through a relay is not algebraic.
//!
//! The conditional decision mechanism of the course-keeping autopilot is one: start the gear
//! when |δ_order − δ| exceeds 1°, stop it when within 0.05°.

use super::component::{Component, Decides, Guard, Kind, Look, Switched, INPUT};
use crate::build::Ctx;
use crate::jit::{emitter::Emitter, walk::Walk};
use crate::signal::{sum, Term};
use cranelift_codegen::ir::condcodes::FloatCC;
use cranelift_codegen::ir::{InstBuilder, Value};

pub const KIND: Kind = Kind {
    name: "relay",
    summary: "relay with hysteresis: +1 above `on`, −1 below `off`, holds between",
    build,
    ports: INPUT,
    look: |_| Look::new("relay"),
};

#[derive(Debug, Clone, PartialEq)]
pub struct Relay {
    pub inputs: Vec<Term>,
    pub on: f64,
    pub off: f64,
}

impl Decides for Relay {
    /// It remembers: its output follows the input only through its mode.
    const REMEMBERS: bool = true;
    fn inputs(&self) -> Vec<Term> {
        self.inputs.clone()
    }
    fn inputs_mut(&mut self) -> Vec<&mut Term> {
        self.inputs.iter_mut().collect()
    }
}

impl Guard for Relay {
    fn decide(&self, v: &[f64], now: f64) -> f64 {
        decide(sum(&self.inputs, v), self.on, self.off, now)
    }
    /// On, it turns off where the sum falls through `off`; off, on where it rises through `on`.
    fn margin(&self, v: &[f64], now: f64) -> Option<f64> {
        Some(sum(&self.inputs, v) - if now > 0.0 { self.off } else { self.on })
    }
    fn layout(&self, w: &mut Walk) {
        w.terms(&self.inputs);
        w.push(self.on);
        w.push(self.off);
    }
    fn emit(&self, e: &mut Emitter, now: Value) -> Value {
        let s = e.sum(&self.inputs);
        let (on, off) = (e.num(), e.num());
        let (one, minus) = (e.f64(1.0), e.f64(-1.0));
        let above = e.gt(s, on);
        let below = e.b.ins().fcmp(FloatCC::LessThan, s, off);
        let inner = e.select(below, minus, now);
        e.select(above, one, inner)
    }
}

/// The next output for input sum `s`, from the present output `now`.
#[inline]
pub fn decide(s: f64, on: f64, off: f64, now: f64) -> f64 {
    if s > on {
        1.0
    } else if s < off {
        -1.0
    } else {
        now
    }
}

fn build(ctx: &mut Ctx) -> Option<Box<dyn Component>> {
    ctx.keys(&["input", "inputs", "on", "off", "description"]);
    let inputs = ctx.inputs(1);
    let on = ctx.number("on", None)?;
    let off = ctx.number("off", None)?;
    if off >= on {
        ctx.error(
            None,
            format!("a relay needs off < on, not off = {off}, on = {on}"),
            Some("e.g. `on: 0.0286, off: 0.0014`".into()),
        );
        return None;
    }
    (!inputs.is_empty()).then(|| Switched::boxed(Relay { inputs, on, off }))
}
