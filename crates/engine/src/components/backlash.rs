//! Backlash (play of width b, gear lash): the output follows the input only once the play is
//! taken up, `y = u − b/2` while the input drives it up, `u + b/2` while it drives it down, and
//! stays where it is while the input moves within the play: `y = clamp(y₋, u − b/2, u + b/2)`,
//! starting at `clamp(0, …)`.
//!
//! `y₋` is the output at the instant before each step (held there, as a track-hold holds):
//! exact while the input is monotonic within a step; at a reversal inside a step the output
//! lags by at most the input's return within that step (≈ |ü|·dt²/2).
//!
//! ```yaml
//! gear: {kind: backlash, input: shaft, width: 0.1}
//! ```

use super::{Block, Term};
use crate::build::{Ctx, Input};

#[derive(Debug, Clone, PartialEq)]
pub struct Backlash<S> {
    pub input: S,
    /// b/2.
    pub half: f64,
    /// Index among the held values.
    pub slot: u32,
}

impl Backlash<Term> {
    #[inline]
    pub fn eval(&self, v: &[f64], held: &[f64]) -> f64 {
        let u = self.input.read(v);
        held[self.slot as usize].clamp(u - self.half, u + self.half)
    }
}

pub fn build(ctx: &mut Ctx) -> Option<Block<Input>> {
    ctx.keys(&["input", "width", "description"]);
    let inputs = ctx.inputs(1);
    let width = ctx.number("width", None)?;
    if !(0.0..2.0).contains(&width) {
        let at = ctx.field("width").cloned();
        ctx.error(at.as_ref(), format!("a play of {width} is outside [0, 2) machine units"), None);
        return None;
    }
    let input = super::function::single(ctx, inputs)?;
    Some(Block::Backlash(Backlash { input, half: 0.5 * width, slot: 0 }))
}
