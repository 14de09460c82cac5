//! Dead zone, output shifted as in the thesis (eq. 3):
//! `y = u − d₊` for u > d₊, `u + d₋` for u < −d₋, `0` between.
//!
//! The half-widths are a fixed `width` (d₊ = d₋), or the outputs of two pots on the
//! reference, `upper: pot6` and `lower: pot7`, as the diode circuit is biased on the machine.

use super::{Block, Term};
use crate::build::{Ctx, Input};

#[derive(Debug, Clone, PartialEq)]
pub struct DeadZone<S> {
    pub input: S,
    pub width: f64,
    /// Bias inputs (d₊, d₋), when the dead band is set by pots.
    pub bias: Option<(S, S)>,
}

impl DeadZone<Term> {
    #[inline(always)]
    pub fn eval(&self, v: &[f64]) -> f64 {
        let u = self.input.read(v);
        let (up, lo) = match &self.bias {
            Some((a, b)) => (a.read(v).abs(), b.read(v).abs()),
            None => (self.width, self.width),
        };
        if u > up {
            u - up
        } else if u < -lo {
            u + lo
        } else {
            0.0
        }
    }
}

pub fn build(ctx: &mut Ctx) -> Option<Block<Input>> {
    ctx.keys(&["input", "width", "upper", "lower", "description"]);
    let inputs = ctx.inputs(1);
    let (width, bias) = if ctx.field("upper").is_some() || ctx.field("lower").is_some() {
        let (a, b) = (ctx.port("upper"), ctx.port("lower"));
        (0.0, Some((a?, b?)))
    } else {
        let width = ctx.number("width", None)?;
        if !(0.0..1.0).contains(&width) {
            let at = ctx.field("width").cloned();
            ctx.error(
                at.as_ref(),
                format!("a dead-zone half-width of {width} is outside [0, 1)"),
                Some("or bias it with `upper: POT` and `lower: POT`".into()),
            );
            return None;
        }
        (width, None)
    };
    let input = super::function::single(ctx, inputs)?;
    Some(Block::DeadZone(DeadZone { input, width, bias }))
}
