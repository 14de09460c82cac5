//! Summer: `y = −Σ gᵢ·uᵢ` (inverting, as real summing amplifiers are). Input gains are per
//! input, usually 1 or 10. An inverter is a summer with one gain-1 input: `y = −u`.
//!
//! Two options of the patch board:
//! - `feedback: POT` — a pot `a` in the feedback path instead of the resistor: `y = −Σ gᵢ·uᵢ / a`
//!   (the "simulation technique" of pot 3: gain 100 from gain-10 inputs). The pot takes the
//!   summer's output as its input.
//! - `limits: [lo, hi]` — a feedback limiter: the output is held within [lo, hi] and never
//!   overloads (the flapper's ±x_max).

use super::{sum, Block, Term};
use crate::build::{Ctx, Input};
use patchboard_patch::Location;

#[derive(Debug, Clone, PartialEq)]
pub struct Summer<S> {
    pub inputs: Vec<S>,
    /// 1, or 1/a with a feedback pot of setting a.
    pub scale: f64,
    pub limits: Option<(f64, f64)>,
    /// The feedback pot's id, resolved when the machine is built.
    pub feedback: Option<(String, Location)>,
}

impl Summer<Term> {
    #[inline(always)]
    pub fn eval(&self, v: &[f64]) -> f64 {
        let y = -self.scale * sum(&self.inputs, v);
        match self.limits {
            Some((lo, hi)) => y.clamp(lo, hi),
            None => y,
        }
    }
}

pub fn build(ctx: &mut Ctx) -> Option<Block<Input>> {
    ctx.keys(&["input", "inputs", "feedback", "limits", "description"]);
    let inputs = ctx.inputs(1);
    let feedback = ctx.field("feedback").map(|n| (n.as_str().unwrap_or_default().to_string(), n.location.clone()));
    let limits = ctx.limits(true)?;
    (!inputs.is_empty()).then_some(Block::Summer(Summer { inputs, scale: 1.0, limits, feedback }))
}

pub fn build_inverter(ctx: &mut Ctx) -> Option<Block<Input>> {
    ctx.keys(&["input", "description"]);
    let inputs = ctx.inputs(1);
    if inputs.len() != 1 || inputs[0].gain != 1.0 {
        if !inputs.is_empty() {
            ctx.error(
                None,
                "an inverter has exactly one input of gain 1",
                Some("use a `summer` for several inputs or other gains".into()),
            );
        }
        return None;
    }
    Some(Block::Summer(Summer { inputs, scale: 1.0, limits: None, feedback: None }))
}
