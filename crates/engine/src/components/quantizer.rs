//! Quantizer (an analog-to-digital converter's steps): `y = q·round(u/q)`, the input to the
//! nearest multiple of the step `q` (`step`, in machine units; a tie to the even multiple, as
//! converters round). What a recording's sensor does to a signal: an n-bit converter over
//! ±1 has q = 2/2ⁿ.
//!
//! ```yaml
//! adc: {kind: quantizer, input: theta, step: 0.0078125}   # 8 bits over ±1
//! ```
//!
//! The whole kind is this file and its line in the registry.

use super::component::{At, Component, Kind, Look, INPUT};
use crate::build::Ctx;
use crate::jit::{emitter::Emitter, walk::Walk};
use crate::signal::Term;
use cranelift_codegen::ir::{InstBuilder, Value};

pub const KIND: Kind = Kind {
    name: "quantizer",
    summary: "converter steps: q·round(u/q), to the nearest multiple of q",
    build,
    ports: INPUT,
    look: |c| Look::new("block").inside("Q").line(format!("step {}", Look::text(c, "step").unwrap_or_default())),
};

#[derive(Debug, Clone, PartialEq)]
pub struct Quantizer {
    pub input: Term,
    pub step: f64,
}

impl Component for Quantizer {
    fn inputs(&self) -> Vec<Term> {
        vec![self.input]
    }
    fn inputs_mut(&mut self) -> Vec<&mut Term> {
        vec![&mut self.input]
    }
    fn value(&self, at: &At) -> f64 {
        self.step * (self.input.read(at.v) / self.step).round_ties_even()
    }
    /// At every half step of the input, not at its sign alone: never located.
    fn jumps_across(&self) -> Option<Vec<Term>> {
        Some(Vec::new())
    }
    fn inline(&self) -> bool {
        true
    }
    fn layout(&self, w: &mut Walk) {
        w.term(&self.input);
        w.push(self.step);
    }
    fn emit(&self, e: &mut Emitter, _: usize) -> Value {
        let u = e.read(&self.input);
        let q = e.num();
        let r = e.b.ins().fdiv(u, q);
        let n = e.b.ins().nearest(r);
        e.b.ins().fmul(q, n)
    }
}

fn build(ctx: &mut Ctx) -> Option<Box<dyn Component>> {
    ctx.keys(&["input", "step", "description"]);
    let inputs = ctx.inputs(1);
    let step = ctx.number("step", None)?;
    if !(step > 0.0 && step <= 1.0) {
        let at = ctx.field("step").cloned();
        ctx.error(
            at.as_ref(),
            format!("a quantizer step of {step} is outside (0, 1] machine units"),
            Some("an n-bit converter over ±1 has a step of 2/2ⁿ, e.g. `step: 0.0078125` for 8 bits".into()),
        );
        return None;
    }
    let input = super::function::single(ctx, inputs)?;
    Some(Box::new(Quantizer { input, step }))
}
