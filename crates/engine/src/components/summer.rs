//! Summer: `y = −Σ gᵢ·uᵢ` (inverting, as real summing amplifiers are). Input gains are per
//! input, usually 1 or 10. An inverter is a summer with one gain-1 input: `y = −u`.

use super::Block;
use crate::build::{Ctx, Input};

#[derive(Debug, Clone, PartialEq)]
pub struct Summer<S> {
    pub inputs: Vec<S>,
}

pub fn build(ctx: &mut Ctx) -> Option<Block<Input>> {
    ctx.keys(&["input", "inputs", "description"]);
    let inputs = ctx.inputs(1);
    (!inputs.is_empty()).then_some(Block::Summer(Summer { inputs }))
}

pub fn build_inverter(ctx: &mut Ctx) -> Option<Block<Input>> {
    ctx.keys(&["input", "description"]);
    let inputs = ctx.inputs(1);
    if inputs.len() != 1 || inputs[0].gain != 1.0 {
        if !inputs.is_empty() {
            ctx.error(None, "an inverter has exactly one input of gain 1", Some("use a `summer` for several inputs or other gains".into()));
        }
        return None;
    }
    Some(Block::Summer(Summer { inputs }))
}
