//! Comparator: `y = +1` when `Σ gᵢ·uᵢ > 0`, else `−1`.
//!
//! Its input sum is a *guard*: the output is a mode, held fixed within a step, and the run
//! locates the instant the sum changes sign (on both methods), so a switch does not depend
//! on the step size.

use super::component::{Component, Decides, Guard, Kind, Look, Switched, INPUT};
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

/// The comparator's guard, its input terms: +1 while Σ gᵢ·uᵢ > 0, else −1.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparator(pub Vec<Term>);

impl Decides for Comparator {
    const REMEMBERS: bool = false;
    fn inputs(&self) -> Vec<Term> {
        self.0.clone()
    }
    fn inputs_mut(&mut self) -> Vec<&mut Term> {
        self.0.iter_mut().collect()
    }
}

impl Guard for Comparator {
    fn decide(&self, v: &[f64], _: f64) -> f64 {
        if sum(&self.0, v) > 0.0 {
            1.0
        } else {
            -1.0
        }
    }
    fn margin(&self, v: &[f64], _: f64) -> Option<f64> {
        Some(sum(&self.0, v))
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
    (!inputs.is_empty()).then(|| Switched::boxed(Comparator(inputs)))
}
