//! Electronic switch: `y = positive` while `control > 0`, else `negative` (ground when
//! `negative` is not connected). The control is usually a comparator.

use super::component::{At, Component, Kind, Look};
use crate::build::Ctx;
use crate::jit::{emitter::Emitter, walk::Walk};
use crate::signal::Term;
use cranelift_codegen::ir::Value;

pub const KIND: Kind = Kind {
    name: "switch",
    summary: "electronic switch: `positive` when control > 0, else `negative`",
    build,
    ports: &[("control", "ctl"), ("positive", "+"), ("negative", "−")],
    look: |_| Look::new("switch"),
};

#[derive(Debug, Clone, PartialEq)]
pub struct Switch {
    pub control: Term,
    pub positive: Term,
    pub negative: Option<Term>,
}

impl Component for Switch {
    fn inputs(&self) -> Vec<Term> {
        [Some(self.control), Some(self.positive), self.negative].into_iter().flatten().collect()
    }
    fn inputs_mut(&mut self) -> Vec<&mut Term> {
        [Some(&mut self.control), Some(&mut self.positive), self.negative.as_mut()].into_iter().flatten().collect()
    }
    fn jumps_across(&self) -> Option<Vec<Term>> {
        Some(vec![self.control])
    }
    fn inline(&self) -> bool {
        true
    }
    fn layout(&self, w: &mut Walk) {
        w.term(&self.control);
        w.term(&self.positive);
        w.shape(self.negative.is_some());
        if let Some(n) = &self.negative {
            w.term(n);
        }
    }
    fn emit(&self, e: &mut Emitter, _: usize) -> Value {
        let c = e.read(&self.control);
        let pos = e.read(&self.positive);
        let neg = match &self.negative {
            Some(n) => e.read(n),
            None => e.f64(0.0),
        };
        let zero = e.f64(0.0);
        let on = e.gt(c, zero);
        e.select(on, pos, neg)
    }
    /// As `partials` takes them: the selected input's gain.
    fn emit_partials(&self, e: &mut Emitter) -> Option<Vec<Value>> {
        let c = e.read(&self.control);
        let zero = e.f64(0.0);
        let on = e.gt(c, zero);
        let gp = e.num();
        let mut d = vec![zero, e.select(on, gp, zero)];
        if self.negative.is_some() {
            let gn = e.num();
            d.push(e.select(on, zero, gn));
        }
        Some(d)
    }
    fn value(&self, at: &At) -> f64 {
        let v = at.v;
        if self.control.read(v) > 0.0 {
            self.positive.read(v)
        } else {
            self.negative.map_or(0.0, |n| n.read(v))
        }
    }
    /// The gain of the input the control selects (the control's own: nought, as it switches
    /// where the run locates it).
    fn partials(&self, at: &At, d: &mut [f64]) -> bool {
        let on = self.control.read(at.v) > 0.0;
        d[0] = 0.0;
        d[1] = if on { self.positive.gain } else { 0.0 };
        if let Some(n) = self.negative {
            d[2] = if on { 0.0 } else { n.gain };
        }
        true
    }
}

fn build(ctx: &mut Ctx) -> Option<Box<dyn Component>> {
    ctx.keys(&["control", "positive", "negative", "description"]);
    let control = ctx.port("control");
    let positive = ctx.port("positive");
    let negative = if ctx.field("negative").is_some() { Some(ctx.port("negative")?) } else { None };
    Some(Box::new(Switch { control: control?, positive: positive?, negative }))
}
