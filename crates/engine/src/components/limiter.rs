//! Limiter (saturation): `y = clamp(u, lo, hi)`; `limit: L` is shorthand for `[−L, L]`.

use super::component::{At, Component, Kind, Look, INPUT};
use crate::build::Ctx;
use crate::jit::{emitter::Emitter, walk::Walk};
use crate::signal::Term;
use cranelift_codegen::ir::Value;

pub const KIND: Kind = Kind {
    name: "limiter",
    summary: "saturation between lo and hi",
    build,
    ports: INPUT,
    look: |_| Look::new("limiter"),
};

#[derive(Debug, Clone, PartialEq)]
pub struct Limiter {
    pub input: Term,
    pub lo: f64,
    pub hi: f64,
}

impl Component for Limiter {
    fn inputs(&self) -> Vec<Term> {
        vec![self.input]
    }
    fn inputs_mut(&mut self) -> Vec<&mut Term> {
        vec![&mut self.input]
    }
    fn value(&self, at: &At) -> f64 {
        self.input.read(at.v).clamp(self.lo, self.hi)
    }
    /// The gain within the limits, nought beyond them.
    fn partials(&self, at: &At, d: &mut [f64]) -> bool {
        d[0] = if (self.lo..=self.hi).contains(&self.input.read(at.v)) { self.input.gain } else { 0.0 };
        true
    }
    fn inline(&self) -> bool {
        true
    }
    fn layout(&self, w: &mut Walk) {
        w.term(&self.input);
        w.push(self.lo);
        w.push(self.hi);
    }
    fn emit(&self, e: &mut Emitter, _: usize) -> Value {
        let u = e.read(&self.input);
        let (lo, hi) = (e.num(), e.num());
        e.clamp(u, lo, hi)
    }
    /// As `partials` takes them.
    fn emit_partials(&self, e: &mut Emitter) -> Option<Vec<Value>> {
        let at = e.mark();
        let u = e.read(&self.input);
        let (lo, hi) = (e.num(), e.num());
        let inside = e.inside(u, lo, hi);
        e.rewind(at);
        let (g, zero) = (e.num(), e.f64(0.0));
        Some(vec![e.select(inside, g, zero)])
    }
}

fn build(ctx: &mut Ctx) -> Option<Box<dyn Component>> {
    ctx.keys(&["input", "limit", "lo", "hi", "description"]);
    let inputs = ctx.inputs(1);
    let (lo, hi) = if ctx.field("limit").is_some() {
        let l = ctx.number("limit", None)?;
        (-l, l)
    } else {
        (ctx.number("lo", None)?, ctx.number("hi", None)?)
    };
    if lo >= hi {
        ctx.error(None, format!("the limits must satisfy lo < hi, not {lo} ≥ {hi}"), None);
        return None;
    }
    let input = super::function::single(ctx, inputs)?;
    Some(Box::new(Limiter { input, lo, hi }))
}
