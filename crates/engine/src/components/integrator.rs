//! Integrator: `y = −(IC + ∫ Σ gᵢ·uᵢ dt)` in machine time (inverting); `ic` is the voltage on
//! the IC input, so the output starts at `−ic`.
//!
//! A *limited* integrator has hard stops `limits: [lo, hi]` on its output: while the output
//! sits on a stop and the inputs push it further, its derivative is held at zero; it leaves
//! the stop as soon as they reverse (the servovalve spool of the thesis, eq. 2).
//!
//! Its operating modes, as a mode-control panel sets them (each a mode whose change is located):
//! - IC while `ic_control > 0`: `y = −ic` (or `−v` of the signal on `ic_input`, read at every
//!   instant and at the located instant OPERATE begins), `dy/dt = 0`;
//! - HOLD while `hold > 0`: `dy/dt = 0`, the output kept where it is;
//! - OPERATE otherwise. IC wins over HOLD.
//!
//! ```yaml
//! x: {kind: integrator, inputs: [u], ic_input: x0, ic_control: reset, hold: freeze}
//! ```

use super::component::{At, Component, Kind, Look, Lowering, Positive};
use crate::build::Ctx;
use crate::signal::{sum, Term};

pub const KIND: Kind = Kind {
    name: "integrator",
    summary: "inverting integrator, optionally limited, with IC/HOLD mode control: −(IC + ∫Σ gᵢ·uᵢ dt)",
    build,
    ports: &[("input", ""), ("inputs", ""), ("ic_input", "IC"), ("ic_control", "ic"), ("hold", "hold")],
    look: |c| Look::new("integrator").line(format!("IC {}", Look::text(c, "ic").unwrap_or("0".into()))),
};

/// The machine's state: the program integrates it (its rate and stops are the program's own
/// evaluation, in the interpreter and in native code alike), so it is no op.
#[derive(Debug, Clone, PartialEq)]
pub struct Integrator {
    pub inputs: Vec<Term>,
    pub ic: f64,
    pub limits: Option<(f64, f64)>,
    /// The signal whose value is the IC, instead of `ic`.
    pub ic_input: Option<Term>,
    /// IC while this is positive, and its switch slot once compiled.
    pub ic_control: Option<(Term, u32)>,
    /// HOLD while this is positive, and its switch slot once compiled.
    pub hold: Option<(Term, u32)>,
}

impl Component for Integrator {
    fn inputs(&self) -> Vec<Term> {
        let modes = self.ic_control.iter().chain(&self.hold).map(|m| m.0);
        self.inputs.iter().copied().chain(self.ic_input).chain(modes).collect()
    }
    fn inputs_mut(&mut self) -> Vec<&mut Term> {
        let modes = self.ic_control.iter_mut().chain(&mut self.hold).map(|m| &mut m.0);
        self.inputs.iter_mut().chain(&mut self.ic_input).chain(modes).collect()
    }
    /// Its output is its state: it breaks every loop.
    fn feeds_through(&self) -> bool {
        false
    }
    fn value(&self, _: &At) -> f64 {
        unreachable!("integrators are states, not ops")
    }
}

impl Integrator {
    /// Its mode controls' switches (IC, then HOLD), after every block's.
    pub(crate) fn lower_modes(&mut self, signal: u32, l: &mut Lowering) {
        for (mode, name) in [(&mut self.ic_control, "ic"), (&mut self.hold, "hold")] {
            if let Some((control, slot)) = mode {
                *slot = l.switch(signal, Box::new(Positive(*control, Some(name))));
            }
        }
    }

    /// dy/dt before the stops: −Σ gᵢ·uᵢ.
    #[inline(always)]
    pub fn raw_rate(&self, v: &[f64]) -> f64 {
        -sum(&self.inputs, v)
    }

    /// Whether the IC or HOLD mode holds the output still under the switches `sw`.
    #[inline(always)]
    pub fn paused(&self, sw: &[f64]) -> bool {
        let on = |m: &Option<(Term, u32)>| m.as_ref().is_some_and(|(_, s)| sw[*s as usize] > 0.0);
        on(&self.ic_control) || on(&self.hold)
    }

    /// The output IC mode sets, from the signals `v`.
    #[inline]
    pub fn ic_output(&self, v: &[f64]) -> f64 {
        -self.ic_input.map_or(self.ic, |t| t.read(v))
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

fn build(ctx: &mut Ctx) -> Option<Box<dyn Component>> {
    ctx.keys(&["input", "inputs", "ic", "limits", "ic_input", "ic_control", "hold", "description"]);
    let inputs = ctx.inputs(1);
    let ic = ctx.number("ic", Some(0.0))?;
    let limits = ctx.limits(false)?;
    let port = |ctx: &mut Ctx, key: &str| if ctx.field(key).is_some() { ctx.port(key).map(Some) } else { Some(None) };
    let ic_input = port(ctx, "ic_input");
    let ic_control = port(ctx, "ic_control");
    let hold = port(ctx, "hold");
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
    Some(Box::new(Integrator {
        inputs,
        ic,
        limits,
        ic_input: ic_input?,
        ic_control: ic_control?.map(|c| (c, 0)),
        hold: hold?.map(|c| (c, 0)),
    }))
}
