//! Reference: `y = c`, a fixed machine-unit value, |c| ≤ 1 (the ±1 reference voltage through
//! a pot, in one block).

use super::component::{At, Component, Kind, Look};
use crate::build::Ctx;
use crate::jit::{emitter::Emitter, walk::Walk};
use crate::signal::Term;
use cranelift_codegen::ir::Value;

pub const KIND: Kind = Kind {
    name: "constant",
    summary: "reference voltage: a fixed machine-unit value",
    build,
    ports: &[],
    look: |c| Look::new("constant").inside(Look::text(c, "value").unwrap_or_default()),
};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Constant {
    pub value: f64,
}

impl Component for Constant {
    fn inputs(&self) -> Vec<Term> {
        vec![]
    }
    fn inputs_mut(&mut self) -> Vec<&mut Term> {
        vec![]
    }
    fn can_overload(&self) -> bool {
        false
    }
    fn value(&self, _: &At) -> f64 {
        self.value
    }
    fn inline(&self) -> bool {
        true
    }
    fn layout(&self, w: &mut Walk) {
        w.push(self.value);
    }
    fn emit(&self, e: &mut Emitter, _: usize) -> Value {
        e.num()
    }
}

fn build(ctx: &mut Ctx) -> Option<Box<dyn Component>> {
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
    Some(Box::new(Constant { value }))
}
