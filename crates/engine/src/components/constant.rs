//! Reference: `y = c`, a fixed machine-unit value, |c| ≤ 1 (the ±1 reference voltage through
//! a pot, in one block).

use super::Block;
use crate::build::{Ctx, Input};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Constant {
    pub value: f64,
}

pub fn build(ctx: &mut Ctx) -> Option<Block<Input>> {
    ctx.keys(&["value", "description"]);
    let value = ctx.number("value", None)?;
    if value.abs() > 1.0 {
        let at = ctx.field("value").cloned();
        ctx.error(
            at.as_ref(),
            format!("a reference of {value} is beyond ±1 machine unit"),
            Some("scale it below 1 and restore the factor with an amplifier gain".into()),
        );
        return None;
    }
    Some(Block::Constant(Constant { value }))
}
