//! Sample-and-hold: `y(t) = u(tₖ)` for tₖ ≤ t < tₖ₊₁, tₖ = k·period (problem time). Its
//! output does not follow the input within a period, so it breaks algebraic loops: the
//! sampled form of a digital controller.

use super::component::{At, Component, Hold, Kind, Look, Lowering, INPUT};
use crate::build::Ctx;
use crate::jit::{emitter::Emitter, walk::Walk};
use crate::signal::Term;
use cranelift_codegen::ir::Value;

pub const KIND: Kind = Kind {
    name: "sample_hold",
    summary: "samples its input every `period` seconds and holds it",
    build,
    ports: INPUT,
    look: |c| Look::new("hold").inside("S/H").line(format!("every {} s", Look::text(c, "period").unwrap_or_default())),
};

#[derive(Debug, Clone, PartialEq)]
pub struct SampleHold {
    pub input: Term,
    pub period: f64,
    /// Index among the program's held values.
    pub slot: u32,
}

impl Component for SampleHold {
    fn inputs(&self) -> Vec<Term> {
        vec![self.input]
    }
    fn inputs_mut(&mut self) -> Vec<&mut Term> {
        vec![&mut self.input]
    }
    /// Its output is the sample taken at the last instant.
    fn feeds_through(&self) -> bool {
        false
    }
    fn lower(&mut self, signal: u32, l: &mut Lowering) {
        self.slot = l.next_held();
        l.hold(signal, Hold::Sample { input: self.input, period: self.period, slot: self.slot }, 1);
    }
    fn value(&self, at: &At) -> f64 {
        at.held[self.slot as usize]
    }
    fn inline(&self) -> bool {
        true
    }
    fn layout(&self, w: &mut Walk) {
        w.shape(self.slot);
    }
    fn emit(&self, e: &mut Emitter, _: usize) -> Value {
        e.held(self.slot)
    }
}

/// The shortest sample period, s: the run lands a step on every sample instant, and below
/// this the instants crowd closer than the located mode changes (10⁻⁹ s) and, far enough
/// below, closer than the floating-point times can tell apart.
pub const MIN_PERIOD: f64 = 1e-9;

fn build(ctx: &mut Ctx) -> Option<Box<dyn Component>> {
    ctx.keys(&["input", "period", "description"]);
    let inputs = ctx.inputs(1);
    let period = ctx.number("period", None)?;
    if period < MIN_PERIOD {
        let at = ctx.field("period").cloned();
        let why = if period <= 0.0 { "must be positive" } else { "is shorter than the run can land on" };
        let help = format!("a period of at least {MIN_PERIOD:e} s (the run takes a step at every sample)");
        ctx.error(at.as_ref(), format!("`period` {why}: {} s", crate::recorder::shortest(period)), Some(help));
        return None;
    }
    let input = super::function::single(ctx, inputs)?;
    Some(Box::new(SampleHold { input, period, slot: 0 }))
}
