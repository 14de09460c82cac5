//! Track-and-hold: `y = u` while `control > 0` (tracking); when the control drops, `y` holds
//! the value of `u` at that instant until it rises again.
//!
//! Whether it tracks is a mode: held through each step, its change located at the instant
//! the control crosses zero (on both methods), so the held value is the input *at* that
//! instant, not at the end of a step.

use super::component::{At, Component, Hold, Kind, Look, Lowering, Positive};
use crate::build::Ctx;
use crate::jit::{emitter::Emitter, walk::Walk};
use crate::signal::Term;
use cranelift_codegen::ir::Value;

pub const KIND: Kind = Kind {
    name: "track_hold",
    summary: "tracks its input while control > 0, holds otherwise",
    build,
    ports: &[("input", ""), ("control", "ctl")],
    look: |_| Look::new("hold").inside("T/H"),
};

#[derive(Debug, Clone, PartialEq)]
pub struct TrackHold {
    pub input: Term,
    pub control: Term,
    /// Index among the program's switches (tracking or holding).
    pub slot: u32,
    /// Index among the program's held values.
    pub hold: u32,
}

impl Component for TrackHold {
    fn inputs(&self) -> Vec<Term> {
        vec![self.input, self.control]
    }
    fn inputs_mut(&mut self) -> Vec<&mut Term> {
        vec![&mut self.input, &mut self.control]
    }
    fn lower(&mut self, signal: u32, l: &mut Lowering) {
        self.slot = l.switch(signal, Box::new(Positive(self.control, None)));
        self.hold = l.next_held();
        l.hold(signal, Hold::Track { input: self.input, switch: self.slot, slot: self.hold }, 1);
    }
    fn value(&self, at: &At) -> f64 {
        if at.sw[self.slot as usize] > 0.0 {
            self.input.read(at.v)
        } else {
            at.held[self.hold as usize]
        }
    }
    fn inline(&self) -> bool {
        true
    }
    fn layout(&self, w: &mut Walk) {
        w.shape((self.slot, self.hold));
        w.term(&self.input);
    }
    fn emit(&self, e: &mut Emitter, _: usize) -> Value {
        let s = e.switch(self.slot);
        let i = e.read(&self.input);
        let h = e.held(self.hold);
        let zero = e.f64(0.0);
        let tracking = e.gt(s, zero);
        e.select(tracking, i, h)
    }
}

fn build(ctx: &mut Ctx) -> Option<Box<dyn Component>> {
    ctx.keys(&["input", "control", "description"]);
    let inputs = ctx.inputs(1);
    let control = ctx.port("control");
    let input = super::function::single(ctx, inputs)?;
    Some(Box::new(TrackHold { input, control: control?, slot: 0, hold: 0 }))
}
