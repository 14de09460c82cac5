//! Limiter (saturation): `y = clamp(u, lo, hi)`; `limit: L` is shorthand for `[−L, L]`.

use super::{Block, Term};
use crate::build::{Ctx, Input};

#[derive(Debug, Clone, PartialEq)]
pub struct Limiter<S> {
    pub input: S,
    pub lo: f64,
    pub hi: f64,
}

impl Limiter<Term> {
    #[inline(always)]
    pub fn eval(&self, v: &[f64]) -> f64 {
        self.input.read(v).clamp(self.lo, self.hi)
    }
}

pub fn build(ctx: &mut Ctx) -> Option<Block<Input>> {
    ctx.keys(&["input", "limit", "lo", "hi", "description"]);
    let inputs = ctx.inputs(1);
    let (lo, hi) = if ctx.field("limit").is_some() {
        let l = ctx.number("limit", None)?;
        (-l, l)
    } else {
        (ctx.number("lo", None)?, ctx.number("hi", None)?)
    };
    if lo >= hi {
        ctx.error(None, format!("the limits must satisfy lo < hi, not {lo} ≥ {hi}"), None);
        return None;
    }
    let input = super::function::single(ctx, inputs)?;
    Some(Block::Limiter(Limiter { input, lo, hi }))
}
