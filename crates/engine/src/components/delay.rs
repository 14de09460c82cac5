//! Time delay (transport lag): `y(t) = u(t − τ)`, and `initial` (default 0) for t < τ, with τ
//! (`delay`) in seconds of problem time.
//!
//! The machine keeps a history of the input, taken at every instant between steps (and, on
//! the adaptive method, at the quarters of each step from its dense output); over each step
//! the output is the quintic through the six history points nearest the delayed window. The output depends only on the past, so a delay does
//! not feed through and breaks a loop; for that, no step may be longer than τ (rk4: `dt ≤ τ`,
//! checked before the run; Dormand–Prince keeps its steps within τ). Steps land on τ and on
//! every command breakpoint plus τ, where a delayed jump arrives.
//!
//! ```yaml
//! lag: {kind: delay, input: x, delay: 0.5}
//! ```

use super::component::{At, Component, Hold, Kind, Look, Lowering, INPUT};
use crate::build::Ctx;
use crate::signal::Term;

pub const KIND: Kind =
    Kind { name: "delay", summary: "time delay (transport lag): u(t − τ)", build, ports: INPUT, look: Look::block };

#[derive(Debug, Clone, PartialEq)]
pub struct Delay {
    pub input: Term,
    /// τ, problem time, s.
    pub delay: f64,
    pub initial: f64,
    /// Where its held numbers start: the window's centre and the polynomial's coefficients.
    pub slot: u32,
}

/// Points the interpolating polynomial goes through (degree `POINTS − 1`).
pub const POINTS: usize = 6;

/// Numbers held per delay: (t_c, c₀ … c₅), `y = Σ cₖ·(t − τ − t_c)ᵏ`.
pub const HELD: usize = POINTS + 1;

impl Component for Delay {
    fn inputs(&self) -> Vec<Term> {
        vec![self.input]
    }
    fn inputs_mut(&mut self) -> Vec<&mut Term> {
        vec![&mut self.input]
    }
    /// Its output depends only on the past.
    fn feeds_through(&self) -> bool {
        false
    }
    fn lower(&mut self, signal: u32, l: &mut Lowering) {
        self.slot = l.next_held();
        l.hold(signal, Hold::Delay { input: self.input, delay: self.delay, slot: self.slot }, HELD);
    }
    fn value(&self, at: &At) -> f64 {
        self.eval(at.tp, at.pp, at.held)
    }
}

impl Delay {
    /// The output at problem time `tp` within the step begun at `pp`, from the polynomial
    /// laid out for it (steps land on τ: one that begins before τ is wholly before it).
    #[inline]
    pub fn eval(&self, tp: f64, pp: f64, held: &[f64]) -> f64 {
        if before(pp, self.delay) {
            return self.initial;
        }
        let s = tp - self.delay;
        let c = &held[self.slot as usize..self.slot as usize + HELD];
        let d = s - c[0];
        c[1..].iter().rev().fold(0.0, |y, ck| y * d + ck)
    }
}

/// Whether a step begun at problem time `pp` lies before a delay of τ reaches back to 0.
#[inline]
pub fn before(pp: f64, tau: f64) -> bool {
    pp < tau - 1e-12 * tau.max(1.0)
}

/// The polynomial through the points `pts` (time, value; at most `POINTS`), in powers of
/// the time from `tc`, as (t_c, c₀ …): Newton's divided differences, expanded.
pub fn polynomial(pts: &[(f64, f64)], tc: f64) -> [f64; HELD] {
    let n = pts.len().min(POINTS);
    let mut dd: Vec<f64> = pts[..n].iter().map(|p| p.1).collect();
    for j in 1..n {
        for i in (j..n).rev() {
            dd[i] = (dd[i] - dd[i - 1]) / (pts[i].0 - pts[i - j].0);
        }
    }
    // p(x) = dd0 + dd1 (x − x0) + dd2 (x − x0)(x − x1) + …, in powers of d = x − tc, by Horner.
    let mut c = [0.0f64; POINTS];
    for k in (0..n).rev() {
        // c ← c·(d − (x_k − tc)) + dd_k
        let a = pts[k].0 - tc;
        let mut next = [0.0f64; POINTS];
        for i in 0..POINTS {
            next[i] -= a * c[i];
            if i + 1 < POINTS {
                next[i + 1] += c[i];
            }
        }
        next[0] += dd[k];
        c = next;
    }
    let mut out = [0.0; HELD];
    out[0] = tc;
    out[1..].copy_from_slice(&c);
    out
}

fn build(ctx: &mut Ctx) -> Option<Box<dyn Component>> {
    ctx.keys(&["input", "delay", "initial", "description"]);
    let inputs = ctx.inputs(1);
    let delay = ctx.number("delay", None)?;
    let initial = ctx.number("initial", Some(0.0))?;
    if !(delay > 0.0 && delay.is_finite()) {
        let at = ctx.field("delay").cloned();
        ctx.error(at.as_ref(), format!("`delay` must be a positive time, not {delay}"), None);
        return None;
    }
    let input = super::function::single(ctx, inputs)?;
    Some(Box::new(Delay { input, delay, initial, slot: 0 }))
}
