//! Logic gates on comparator outputs, in the machine's logic levels (+1 true, −1 false, an
//! input true when its weighted value is positive):
//! `and`: +1 when every input is positive; `or`: +1 when any is; `not`: +1 when its input is
//! not positive.
//!
//! A gate's output is a mode, as a comparator's is: held through each step, decided by its
//! inputs, and changed at the located instant they call for it (a gate on comparators changes
//! at the instant they flip; a gate on a continuous signal switches where it crosses zero).
//!
//! ```yaml
//! both: {kind: and, inputs: [above, rising]}
//! ```

use super::component::{Component, Decides, Guard, Kind, Look, Switched, INPUT};
use crate::build::Ctx;
use crate::jit::{emitter::Emitter, walk::Walk};
use crate::signal::Term;
use cranelift_codegen::ir::{InstBuilder, Value};

pub const AND: Kind = Kind {
    name: "and",
    summary: "logic AND: +1 when every input > 0, else −1",
    build: |ctx| build(ctx, Gate::And),
    ports: INPUT,
    look: Look::block,
};

pub const OR: Kind = Kind {
    name: "or",
    summary: "logic OR: +1 when any input > 0, else −1",
    build: |ctx| build(ctx, Gate::Or),
    ports: INPUT,
    look: Look::block,
};

pub const NOT: Kind = Kind {
    name: "not",
    summary: "logic NOT: +1 when the input ≤ 0, else −1",
    build: |ctx| build(ctx, Gate::Not),
    ports: INPUT,
    look: Look::block,
};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Gate {
    And,
    Or,
    Not,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Logic {
    pub gate: Gate,
    pub inputs: Vec<Term>,
}

impl Decides for Logic {
    const REMEMBERS: bool = false;
    fn inputs(&self) -> Vec<Term> {
        self.inputs.clone()
    }
    fn inputs_mut(&mut self) -> Vec<&mut Term> {
        self.inputs.iter_mut().collect()
    }
}

impl Guard for Logic {
    fn decide(&self, v: &[f64], _: f64) -> f64 {
        decide(self.gate, &self.inputs, v)
    }
    /// The gate's truth as a number positive exactly when it holds: the least input (and),
    /// the greatest (or), the input (not). A gate on comparators' ±1 levels turns only when
    /// they do, and they are the cause.
    fn margin(&self, v: &[f64], _: f64) -> Option<f64> {
        let u = self.inputs.iter().map(|t| t.read(v));
        match self.gate {
            Gate::And => u.reduce(f64::min),
            Gate::Or | Gate::Not => u.reduce(f64::max),
        }
    }
    fn layout(&self, w: &mut Walk) {
        w.shape(self.gate);
        w.terms(&self.inputs);
    }
    /// As [`decide`]: every (and), any (or), none (not) of the inputs > 0.
    fn emit(&self, e: &mut Emitter, _: Value) -> Value {
        let zero = e.f64(0.0);
        let mut truth: Option<Value> = None;
        for t in &self.inputs {
            let u = e.read(t);
            let pos = e.gt(u, zero);
            truth = Some(match (truth, self.gate) {
                (None, _) => pos,
                (Some(a), Gate::And) => e.b.ins().band(a, pos),
                (Some(a), _) => e.b.ins().bor(a, pos),
            });
        }
        let truth = truth.expect("a gate has an input");
        let (one, minus) = (e.f64(1.0), e.f64(-1.0));
        let (yes, no) = if self.gate == Gate::Not { (minus, one) } else { (one, minus) };
        e.select(truth, yes, no)
    }
}

/// The gate's output for its inputs.
#[inline]
pub fn decide(gate: Gate, inputs: &[Term], v: &[f64]) -> f64 {
    let truth = match gate {
        Gate::And => inputs.iter().all(|t| t.read(v) > 0.0),
        Gate::Or => inputs.iter().any(|t| t.read(v) > 0.0),
        Gate::Not => inputs[0].read(v).partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater),
    };
    if truth {
        1.0
    } else {
        -1.0
    }
}

fn build(ctx: &mut Ctx, gate: Gate) -> Option<Box<dyn Component>> {
    ctx.keys(&["input", "inputs", "description"]);
    let inputs = ctx.inputs(1);
    if gate == Gate::Not && inputs.len() > 1 {
        ctx.error(None, format!("a `not` has one input, not {}", inputs.len()), None);
        return None;
    }
    (!inputs.is_empty()).then(|| Switched::boxed(Logic { gate, inputs }))
}
