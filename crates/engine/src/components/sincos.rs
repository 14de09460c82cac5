//! Sine/cosine generator: `y = sin(u·Φ)` or `cos(u·Φ)`, where Φ (`full_scale_deg`) is the
//! angle in degrees that one machine unit of input stands for.

use super::{Block, Term};
use crate::build::{Ctx, Input};

#[derive(Debug, Clone, PartialEq)]
pub struct SinCos<S> {
    pub input: S,
    pub full_scale_deg: f64,
    pub cosine: bool,
}

impl SinCos<Term> {
    #[inline(always)]
    pub fn eval(&self, v: &[f64]) -> f64 {
        let a = (self.input.read(v) * self.full_scale_deg).to_radians();
        if self.cosine {
            a.cos()
        } else {
            a.sin()
        }
    }
}

pub fn build_sin(ctx: &mut Ctx) -> Option<Block<Input>> {
    build(ctx, false)
}

pub fn build_cos(ctx: &mut Ctx) -> Option<Block<Input>> {
    build(ctx, true)
}

fn build(ctx: &mut Ctx, cosine: bool) -> Option<Block<Input>> {
    ctx.keys(&["input", "full_scale_deg", "description"]);
    let inputs = ctx.inputs(1);
    let full_scale_deg = ctx.number("full_scale_deg", None)?;
    let input = super::function::single(ctx, inputs)?;
    Some(Block::SinCos(SinCos { input, full_scale_deg, cosine }))
}
