//! Selectors: `max` gives `max gᵢ·uᵢ`, `min` gives `min gᵢ·uᵢ` (the diode "greatest of" and
//! "least of" circuits: a limiter whose limit is another signal).
//!
//! ```yaml
//! higher: {kind: max, inputs: [a, b]}
//! ```

use super::{Block, Term};
use crate::build::{Ctx, Input};

#[derive(Debug, Clone, PartialEq)]
pub struct Select<S> {
    pub inputs: Vec<S>,
    /// `max` when true, else `min`.
    pub max: bool,
}

impl Select<Term> {
    #[inline]
    pub fn eval(&self, v: &[f64]) -> f64 {
        let (first, rest) = self.inputs.split_first().expect("built with an input");
        let mut y = first.read(v);
        for t in rest {
            let u = t.read(v);
            y = if self.max { y.max(u) } else { y.min(u) };
        }
        y
    }
}

fn build(ctx: &mut Ctx, max: bool) -> Option<Block<Input>> {
    ctx.keys(&["input", "inputs", "description"]);
    let inputs = ctx.inputs(2);
    (inputs.len() >= 2).then_some(Block::Select(Select { inputs, max }))
}

pub fn build_max(ctx: &mut Ctx) -> Option<Block<Input>> {
    build(ctx, true)
}

pub fn build_min(ctx: &mut Ctx) -> Option<Block<Input>> {
    build(ctx, false)
}
