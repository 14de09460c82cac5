//! Set–reset flip-flop: the output turns +1 when `set > 0`, −1 when `reset > 0` (reset wins
//! when both are), and keeps its state otherwise; it starts at `initial` (±1, default −1).
//! Its output is a mode: held through each step and flipped at the located instant an input
//! calls for it. It remembers, so it does not feed through: a loop through it is not
//! algebraic (a relay is a flip-flop set and reset by two thresholds).
//!
//! ```yaml
//! latch: {kind: flip_flop, set: hit_floor, reset: button}
//! ```

use super::component::{Component, Decides, Guard, Kind, Look, Switched};
use crate::build::Ctx;
use crate::jit::{emitter::Emitter, walk::Walk};
use crate::signal::Term;
use cranelift_codegen::ir::Value;

pub const KIND: Kind = Kind {
    name: "flip_flop",
    summary: "set–reset flip-flop: +1 once set > 0, −1 once reset > 0, holds between",
    build,
    ports: &[("set", "S"), ("reset", "R")],
    look: Look::block,
};

#[derive(Debug, Clone, PartialEq)]
pub struct FlipFlop {
    pub set: Term,
    pub reset: Term,
    pub initial: f64,
}

impl Decides for FlipFlop {
    /// It remembers.
    const REMEMBERS: bool = true;
    fn inputs(&self) -> Vec<Term> {
        vec![self.set, self.reset]
    }
    fn inputs_mut(&mut self) -> Vec<&mut Term> {
        vec![&mut self.set, &mut self.reset]
    }
}

impl Guard for FlipFlop {
    fn decide(&self, v: &[f64], now: f64) -> f64 {
        decide(self.set.read(v), self.reset.read(v), now)
    }
    fn initial(&self) -> f64 {
        self.initial
    }
    fn layout(&self, w: &mut Walk) {
        w.term(&self.set);
        w.term(&self.reset);
    }
    fn emit(&self, e: &mut Emitter, now: Value) -> Value {
        let s = e.read(&self.set);
        let r = e.read(&self.reset);
        let zero = e.f64(0.0);
        let set_on = e.gt(s, zero);
        let reset_on = e.gt(r, zero);
        let (one, minus) = (e.f64(1.0), e.f64(-1.0));
        let inner = e.select(set_on, one, now);
        e.select(reset_on, minus, inner)
    }
}

/// The next state for set and reset values `s` and `r`, from the present one `now`.
#[inline]
pub fn decide(s: f64, r: f64, now: f64) -> f64 {
    if r > 0.0 {
        -1.0
    } else if s > 0.0 {
        1.0
    } else {
        now
    }
}

fn build(ctx: &mut Ctx) -> Option<Box<dyn Component>> {
    ctx.keys(&["set", "reset", "initial", "description"]);
    let set = ctx.port("set");
    let reset = ctx.port("reset");
    let initial = ctx.number("initial", Some(-1.0))?;
    if initial != 1.0 && initial != -1.0 {
        let at = ctx.field("initial").cloned();
        ctx.error(at.as_ref(), format!("a flip-flop starts at +1 or −1, not {initial}"), None);
        return None;
    }
    Some(Switched::boxed(FlipFlop { set: set?, reset: reset?, initial }))
}
