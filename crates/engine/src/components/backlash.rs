//! Backlash (play of width b, gear lash): the output follows the input only once the play is
//! taken up, `y = u − b/2` while the input drives it up, `u + b/2` while it drives it down, and
//! stays where it is while the input moves within the play: `y = clamp(y₋, u − b/2, u + b/2)`,
//! starting at `clamp(0, …)`.
//!
//! `y₋` is the output at the instant before each step (held there, as a track-hold holds):
//! exact while the input is monotonic within a step; at a reversal inside a step the output
//! lags by at most the input's return within that step (≈ |ü|·dt²/2).
//!
//! ```yaml
//! gear: {kind: backlash, input: shaft, width: 0.1}
//! ```

use super::component::{At, Component, Hold, Kind, Look, Lowering, INPUT};
use crate::build::Ctx;
use crate::signal::Term;

pub const KIND: Kind = Kind {
    name: "backlash",
    summary: "backlash, play b: clamp(y, u − b/2, u + b/2)",
    build,
    ports: INPUT,
    look: Look::block,
};

#[derive(Debug, Clone, PartialEq)]
pub struct Backlash {
    pub input: Term,
    /// b/2.
    pub half: f64,
    /// Index among the held values.
    pub slot: u32,
}

impl Component for Backlash {
    fn inputs(&self) -> Vec<Term> {
        vec![self.input]
    }
    fn inputs_mut(&mut self) -> Vec<&mut Term> {
        vec![&mut self.input]
    }
    fn lower(&mut self, signal: u32, l: &mut Lowering) {
        self.slot = l.next_held();
        l.hold(signal, Hold::Backlash { input: self.input, half: self.half, slot: self.slot }, 1);
    }
    fn value(&self, at: &At) -> f64 {
        let u = self.input.read(at.v);
        at.held[self.slot as usize].clamp(u - self.half, u + self.half)
    }
}

fn build(ctx: &mut Ctx) -> Option<Box<dyn Component>> {
    ctx.keys(&["input", "width", "description"]);
    let inputs = ctx.inputs(1);
    let width = ctx.number("width", None)?;
    if !(0.0..2.0).contains(&width) {
        let at = ctx.field("width").cloned();
        ctx.error(at.as_ref(), format!("a play of {width} is outside [0, 2) machine units"), None);
        return None;
    }
    let input = super::function::single(ctx, inputs)?;
    Some(Box::new(Backlash { input, half: 0.5 * width, slot: 0 }))
}
