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

/// The shortest sample period, s: the run lands a step on every sample instant, and below
/// this the instants crowd closer than the located mode changes (10⁻⁹ s) and, far enough
/// below, closer than the floating-point times can tell apart.
pub const MIN_PERIOD: f64 = 1e-9;

pub fn build(ctx: &mut Ctx) -> Option<Block<Input>> {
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
    Some(Block::SampleHold(SampleHold { input, period, slot: 0 }))
}
