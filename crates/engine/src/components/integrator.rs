//! Integrator: `y = −(IC + ∫ Σ gᵢ·uᵢ dt)` in machine time (inverting); `ic` is the voltage on
//! the IC input, so the output starts at `−ic`.
//!
//! A *limited* integrator has hard stops `limits: [lo, hi]` on its output: while the output
//! sits on a stop and the inputs push it further, its derivative is held at zero; it leaves
//! the stop as soon as they reverse (the servovalve spool of the thesis, eq. 2).

use super::{sum, Block, Term};
use crate::build::{Ctx, Input};

#[derive(Debug, Clone, PartialEq)]
pub struct Integrator<S> {
    pub inputs: Vec<S>,
    pub ic: f64,
    pub limits: Option<(f64, f64)>,
}

impl Integrator<Term> {
    /// dy/dt before the stops: −Σ gᵢ·uᵢ.
    #[inline(always)]
    pub fn raw_rate(&self, v: &[f64]) -> f64 {
        -sum(&self.inputs, v)
    }

    /// Which stop the output is on: −1 low, +1 high, 0 free (given the push `d`).
    #[inline]
    pub fn stop(&self, y: f64, d: f64) -> i8 {
        match self.limits {
            Some((_, hi)) if y >= hi && d > 0.0 => 1,
            Some((lo, _)) if y <= lo && d < 0.0 => -1,
            _ => 0,
        }
    }

    /// The output moved back within its stops.
    #[inline]
    pub fn clamp(&self, y: f64) -> f64 {
        match self.limits {
            Some((lo, hi)) => y.clamp(lo, hi),
            None => y,
        }
    }
}

pub fn build(ctx: &mut Ctx) -> Option<Block<Input>> {
    ctx.keys(&["input", "inputs", "ic", "limits", "description"]);
    let inputs = ctx.inputs(1);
    let ic = ctx.number("ic", Some(0.0))?;
    let limits = ctx.limits(false)?;
    if let Some((lo, hi)) = limits {
        if !(lo..=hi).contains(&-ic) {
            ctx.error(
                ctx.field("ic").cloned().as_ref(),
                format!("the initial output {} lies outside the stops [{lo}, {hi}]", -ic),
                None,
            );
            return None;
        }
    }
    if inputs.is_empty() {
        return None;
    }
    Some(Block::Integrator(Integrator { inputs, ic, limits }))
}
