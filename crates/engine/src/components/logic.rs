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

use super::{Block, Term};
use crate::build::{Ctx, Input};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Gate {
    And,
    Or,
    Not,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Logic<S> {
    pub gate: Gate,
    pub inputs: Vec<S>,
    /// Index among the program's switches.
    pub slot: u32,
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

fn build(ctx: &mut Ctx, gate: Gate) -> Option<Block<Input>> {
    ctx.keys(&["input", "inputs", "description"]);
    let inputs = ctx.inputs(1);
    if gate == Gate::Not && inputs.len() > 1 {
        ctx.error(None, format!("a `not` has one input, not {}", inputs.len()), None);
        return None;
    }
    (!inputs.is_empty()).then_some(Block::Logic(Logic { gate, inputs, slot: 0 }))
}

pub fn build_and(ctx: &mut Ctx) -> Option<Block<Input>> {
    build(ctx, Gate::And)
}

pub fn build_or(ctx: &mut Ctx) -> Option<Block<Input>> {
    build(ctx, Gate::Or)
}

pub fn build_not(ctx: &mut Ctx) -> Option<Block<Input>> {
    build(ctx, Gate::Not)
}
