//! Sample-and-hold: `y(t) = u(tₖ)` for tₖ ≤ t < tₖ₊₁, tₖ = k·period (problem time). Its
//! output does not follow the input within a period, so it breaks algebraic loops: the
//! sampled form of a digital controller.

use super::{Block, Term};
use crate::build::{Ctx, Input};

#[derive(Debug, Clone, PartialEq)]
pub struct SampleHold<S> {
    pub input: S,
    pub period: f64,
    /// Index among the program's held values.
    pub slot: u32,
}

impl SampleHold<Term> {
    #[inline(always)]
    pub fn eval(&self, held: &[f64]) -> f64 {
        held[self.slot as usize]
    }
}

pub fn build(ctx: &mut Ctx) -> Option<Block<Input>> {
    ctx.keys(&["input", "period", "description"]);
    let inputs = ctx.inputs(1);
    let period = ctx.number("period", None)?;
    if period <= 0.0 {
        let at = ctx.field("period").cloned();
        ctx.error(at.as_ref(), "`period` must be positive", None);
        return None;
    }
    let input = super::function::single(ctx, inputs)?;
    Some(Block::SampleHold(SampleHold { input, period, slot: 0 }))
}
