//! Dead zone of half-width d, output shifted as in the thesis (eq. 3):
//! `y = u − d` for u > d, `u + d` for u < −d, `0` between.

use super::{Block, Term};
use crate::build::{Ctx, Input};

#[derive(Debug, Clone, PartialEq)]
pub struct DeadZone<S> {
    pub input: S,
    pub width: f64,
}

impl DeadZone<Term> {
    #[inline(always)]
    pub fn eval(&self, v: &[f64]) -> f64 {
        let u = self.input.read(v);
        if u > self.width {
            u - self.width
        } else if u < -self.width {
            u + self.width
        } else {
            0.0
        }
    }
}

pub fn build(ctx: &mut Ctx) -> Option<Block<Input>> {
    ctx.keys(&["input", "width", "description"]);
    let inputs = ctx.inputs(1);
    let width = ctx.number("width", None)?;
    if !(0.0..1.0).contains(&width) {
        let at = ctx.field("width").cloned();
        ctx.error(at.as_ref(), format!("a dead-zone half-width of {width} is outside [0, 1)"), None);
        return None;
    }
    let input = super::function::single(ctx, inputs)?;
    Some(Block::DeadZone(DeadZone { input, width }))
}
