//! Electronic switch: `y = positive` while `control > 0`, else `negative` (ground when
//! `negative` is not connected). The control is usually a comparator.

use super::{Block, Term};
use crate::build::{Ctx, Input};

#[derive(Debug, Clone, PartialEq)]
pub struct Switch<S> {
    pub control: S,
    pub positive: S,
    pub negative: Option<S>,
}

impl Switch<Term> {
    #[inline(always)]
    pub fn eval(&self, v: &[f64]) -> f64 {
        if self.control.read(v) > 0.0 {
            self.positive.read(v)
        } else {
            self.negative.map_or(0.0, |n| n.read(v))
        }
    }
}

pub fn build(ctx: &mut Ctx) -> Option<Block<Input>> {
    ctx.keys(&["control", "positive", "negative", "description"]);
    let control = ctx.port("control");
    let positive = ctx.port("positive");
    let negative = if ctx.field("negative").is_some() { Some(ctx.port("negative")?) } else { None };
    Some(Block::Switch(Switch { control: control?, positive: positive?, negative }))
}
