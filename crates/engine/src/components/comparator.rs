//! Comparator: `y = +1` when `Σ gᵢ·uᵢ > 0`, else `−1`.
//!
//! Its input sum is a *guard*: the adaptive method holds the output fixed within a step and
//! locates the instant the sum changes sign, so a switch does not depend on the step size.

use super::{sum, Block, Term};
use crate::build::{Ctx, Input};

#[derive(Debug, Clone, PartialEq)]
pub struct Comparator<S> {
    pub inputs: Vec<S>,
    /// Index among the program's comparators (its mode slot).
    pub slot: u32,
}

impl Comparator<Term> {
    #[inline(always)]
    pub fn decide(&self, v: &[f64]) -> f64 {
        if sum(&self.inputs, v) > 0.0 {
            1.0
        } else {
            -1.0
        }
    }
}

pub fn build(ctx: &mut Ctx) -> Option<Block<Input>> {
    ctx.keys(&["input", "inputs", "description"]);
    let inputs = ctx.inputs(1);
    (!inputs.is_empty()).then_some(Block::Comparator(Comparator { inputs, slot: 0 }))
}
