//! Comparator: `y = +1` when `Σ gᵢ·uᵢ > 0`, else `−1`.
//!
//! Its input sum is a *guard*: the output is a mode, held fixed within a step, and the run
//! locates the instant the sum changes sign (on both methods), so a switch does not depend
//! on the step size.

use super::component::{At, Component, Guard, Kind, Look, Lowering, INPUT};
use crate::build::Ctx;
use crate::jit::{emitter::Emitter, walk::Walk};
use crate::signal::{sum, Term};
use cranelift_codegen::ir::Value;

pub const KIND: Kind = Kind {
    name: "comparator",
    summary: "+1 when Σ gᵢ·uᵢ > 0, else −1",
    build,
    ports: INPUT,
    look: |_| Look::new("comparator"),
};

#[derive(Debug, Clone, PartialEq)]
pub struct Comparator {
    pub inputs: Vec<Term>,
    /// Index among the program's switches (its mode slot).
    pub slot: u32,
}

impl Component for Comparator {
    fn inputs(&self) -> Vec<Term> {
        self.inputs.clone()
    }
    fn inputs_mut(&mut self) -> Vec<&mut Term> {
        self.inputs.iter_mut().collect()
    }
    /// Its output is a logic level, never an amplifier's.
    fn can_overload(&self) -> bool {
        false
    }
    fn lower(&mut self, signal: u32, l: &mut Lowering) {
        self.slot = l.switch(signal, Box::new(Sign(self.inputs.clone())));
    }
    fn value(&self, at: &At) -> f64 {
        at.sw[self.slot as usize]
    }
    fn inline(&self) -> bool {
        true
    }
    fn layout(&self, w: &mut Walk) {
        w.shape(self.slot);
    }
    fn emit(&self, e: &mut Emitter, _: usize) -> Value {
        e.switch(self.slot)
    }
}

/// The comparator's guard: +1 while Σ gᵢ·uᵢ > 0, else −1.
#[derive(Debug, Clone, PartialEq)]
struct Sign(Vec<Term>);

impl Guard for Sign {
    fn decide(&self, v: &[f64], _: f64) -> f64 {
        if sum(&self.0, v) > 0.0 {
            1.0
        } else {
            -1.0
        }
    }
    fn layout(&self, w: &mut Walk) {
        w.terms(&self.0);
    }
    fn emit(&self, e: &mut Emitter, _: Value) -> Value {
        let s = e.sum(&self.0);
        let zero = e.f64(0.0);
        let pos = e.gt(s, zero);
        let (one, minus) = (e.f64(1.0), e.f64(-1.0));
        e.select(pos, one, minus)
    }
}

fn build(ctx: &mut Ctx) -> Option<Box<dyn Component>> {
    ctx.keys(&["input", "inputs", "description"]);
    let inputs = ctx.inputs(1);
    (!inputs.is_empty()).then(|| Box::new(Comparator { inputs, slot: 0 }) as Box<dyn Component>)
}
