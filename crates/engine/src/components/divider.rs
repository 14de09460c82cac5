//! Divider: `y = n / d`. A small denominator drives the output into overload, as on the
//! machine.

use super::{Block, Term};
use crate::build::{Ctx, Input};

#[derive(Debug, Clone, PartialEq)]
pub struct Divider<S> {
    pub numerator: S,
    pub denominator: S,
}

impl Divider<Term> {
    #[inline(always)]
    pub fn eval(&self, v: &[f64]) -> f64 {
        let d = self.denominator.read(v);
        let n = self.numerator.read(v);
        if d == 0.0 {
            // The amplifier saturates hard; keep the number finite so the run can report it.
            n.signum() * 1e6
        } else {
            n / d
        }
    }
}

pub fn build(ctx: &mut Ctx) -> Option<Block<Input>> {
    ctx.keys(&["inputs", "description"]);
    super::multiplier::two(ctx).map(|(numerator, denominator)| Block::Divider(Divider { numerator, denominator }))
}
