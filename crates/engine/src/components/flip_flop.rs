//! Set–reset flip-flop: the output turns +1 when `set > 0`, −1 when `reset > 0` (reset wins
//! when both are), and keeps its state otherwise; it starts at `initial` (±1, default −1).
//! Its output is a mode: held through each step and flipped at the located instant an input
//! calls for it. It remembers, so it does not feed through: a loop through it is not
//! algebraic (a relay is a flip-flop set and reset by two thresholds).
//!
//! ```yaml
//! latch: {kind: flip_flop, set: hit_floor, reset: button}
//! ```

use super::Block;
use crate::build::{Ctx, Input};

#[derive(Debug, Clone, PartialEq)]
pub struct FlipFlop<S> {
    pub set: S,
    pub reset: S,
    pub initial: f64,
    /// Index among the program's switches.
    pub slot: u32,
}

/// The next state for set and reset values `s` and `r`, from the present one `now`.
#[inline]
pub fn decide(s: f64, r: f64, now: f64) -> f64 {
    if r > 0.0 {
        -1.0
    } else if s > 0.0 {
        1.0
    } else {
        now
    }
}

pub fn build(ctx: &mut Ctx) -> Option<Block<Input>> {
    ctx.keys(&["set", "reset", "initial", "description"]);
    let set = ctx.port("set");
    let reset = ctx.port("reset");
    let initial = ctx.number("initial", Some(-1.0))?;
    if initial != 1.0 && initial != -1.0 {
        let at = ctx.field("initial").cloned();
        ctx.error(at.as_ref(), format!("a flip-flop starts at +1 or −1, not {initial}"), None);
        return None;
    }
    Some(Block::FlipFlop(FlipFlop { set: set?, reset: reset?, initial, slot: 0 }))
}
