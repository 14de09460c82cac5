//! Multiplier: `y = x·y` (quarter-square multiplier with its sign restored).

use super::component::{At, Component, Kind, Look, INPUT};
use crate::build::Ctx;
use crate::jit::{emitter::Emitter, walk::Walk};
use crate::signal::Term;
use cranelift_codegen::ir::{InstBuilder, Value};

pub const KIND: Kind =
    Kind { name: "multiplier", summary: "x·y", build, ports: INPUT, look: |_| Look::new("multiplier") };

#[derive(Debug, Clone, PartialEq)]
pub struct Multiplier {
    pub a: Term,
    pub b: Term,
}

impl Component for Multiplier {
    fn inputs(&self) -> Vec<Term> {
        vec![self.a, self.b]
    }
    fn inputs_mut(&mut self) -> Vec<&mut Term> {
        vec![&mut self.a, &mut self.b]
    }
    fn value(&self, at: &At) -> f64 {
        self.a.read(at.v) * self.b.read(at.v)
    }
    fn partials(&self, at: &At, d: &mut [f64]) -> bool {
        d[0] = self.a.gain * self.b.read(at.v);
        d[1] = self.b.gain * self.a.read(at.v);
        true
    }
    fn inline(&self) -> bool {
        true
    }
    fn layout(&self, w: &mut Walk) {
        w.term(&self.a);
        w.term(&self.b);
    }
    fn emit(&self, e: &mut Emitter, _: usize) -> Value {
        let a = e.read(&self.a);
        let b = e.read(&self.b);
        e.b.ins().fmul(a, b)
    }
    /// ga·(gb·b) and gb·(ga·a), as `partials` takes them.
    fn emit_partials(&self, e: &mut Emitter) -> Option<Vec<Value>> {
        let at = e.mark();
        let ga = e.num();
        let b = e.read(&self.b);
        e.rewind(at);
        let a = e.read(&self.a);
        let gb = e.num();
        Some(vec![e.b.ins().fmul(ga, b), e.b.ins().fmul(gb, a)])
    }
}

fn build(ctx: &mut Ctx) -> Option<Box<dyn Component>> {
    ctx.keys(&["inputs", "description"]);
    two(ctx).map(|(a, b)| Box::new(Multiplier { a, b }) as Box<dyn Component>)
}

/// Exactly two inputs.
pub(crate) fn two(ctx: &mut Ctx) -> Option<(Term, Term)> {
    let inputs = ctx.inputs(2);
    if inputs.len() > 2 {
        let kind = ctx.component.kind.clone();
        ctx.error(None, format!("{} has exactly two inputs, not {}", crate::build::article(&kind), inputs.len()), None);
        return None;
    }
    let mut it = inputs.into_iter();
    Some((it.next()?, it.next()?))
}
