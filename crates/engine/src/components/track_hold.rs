//! Track-and-hold: `y = u` while `control > 0` (tracking); when the control drops, `y` holds
//! the last tracked value until it rises again.

use super::{Block, Term};
use crate::build::{Ctx, Input};

#[derive(Debug, Clone, PartialEq)]
pub struct TrackHold<S> {
    pub input: S,
    pub control: S,
    /// Index among the program's held values.
    pub slot: u32,
}

impl TrackHold<Term> {
    #[inline(always)]
    pub fn eval(&self, v: &[f64], held: &[f64]) -> f64 {
        if self.control.read(v) > 0.0 {
            self.input.read(v)
        } else {
            held[self.slot as usize]
        }
    }
}

pub fn build(ctx: &mut Ctx) -> Option<Block<Input>> {
    ctx.keys(&["input", "control", "description"]);
    let inputs = ctx.inputs(1);
    let control = ctx.port("control");
    let input = super::function::single(ctx, inputs)?;
    Some(Block::TrackHold(TrackHold { input, control: control?, slot: 0 }))
}
