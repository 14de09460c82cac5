//! Summer: `y = −Σ gᵢ·uᵢ` (inverting, as real summing amplifiers are). Input gains are per
//! input, usually 1 or 10. An inverter is a summer with one gain-1 input: `y = −u`.
//!
//! Two options of the patch board:
//! - `feedback: POT` — a pot `a` in the feedback path instead of the resistor: `y = −Σ gᵢ·uᵢ / a`
//!   (the "simulation technique" of pot 3: gain 100 from gain-10 inputs). The pot takes the
//!   summer's output as its input.
//! - `limits: [lo, hi]` — a feedback limiter: the output is held within [lo, hi] and never
//!   overloads (the flapper's ±x_max).

use super::component::{At, Component, Kind, Look, INPUT};
use crate::build::Ctx;
use crate::jit::{emitter::Emitter, walk::Walk};
use crate::signal::{sum, Term};
use cranelift_codegen::ir::{InstBuilder, Value};
use patchboard_patch::Location;

pub const SUMMER: Kind = Kind {
    name: "summer",
    summary: "inverting summer: −Σ gᵢ·uᵢ (optionally a feedback pot and a feedback limiter)",
    build,
    ports: &[("input", ""), ("inputs", ""), ("feedback", "fb")],
    look: |_| Look::new("summer"),
};

pub const INVERTER: Kind = Kind {
    name: "inverter",
    summary: "inverter: −u",
    build: build_inverter,
    ports: INPUT,
    look: |_| Look::new("inverter"),
};

#[derive(Debug, Clone, PartialEq)]
pub struct Summer {
    pub inputs: Vec<Term>,
    /// 1, or 1/a with a feedback pot of setting a.
    pub scale: f64,
    pub limits: Option<(f64, f64)>,
    /// The feedback pot's id, resolved when the machine is built.
    pub feedback: Option<(String, Location)>,
}

impl Component for Summer {
    fn inputs(&self) -> Vec<Term> {
        self.inputs.clone()
    }
    fn inputs_mut(&mut self) -> Vec<&mut Term> {
        self.inputs.iter_mut().collect()
    }
    /// A feedback limiter holds the output within full scale.
    fn can_overload(&self) -> bool {
        self.limits.is_none()
    }
    /// A unit inverter: its readers read −u.
    fn alias(&self) -> Option<Term> {
        match self.inputs[..] {
            [t] if self.feedback.is_none() && self.limits.is_none() && t.gain.abs() == 1.0 => {
                Some(Term { src: t.src, gain: -t.gain })
            }
            _ => None,
        }
    }
    fn value(&self, at: &At) -> f64 {
        let y = -self.scale * sum(&self.inputs, at.v);
        match self.limits {
            Some((lo, hi)) => y.clamp(lo, hi),
            None => y,
        }
    }
    /// −scale·gᵢ, nought while the feedback limiter holds the output.
    fn partials(&self, at: &At, d: &mut [f64]) -> bool {
        let held = self.limits.is_some_and(|(lo, hi)| !(lo..=hi).contains(&(-self.scale * sum(&self.inputs, at.v))));
        for (d, t) in d.iter_mut().zip(&self.inputs) {
            *d = if held { 0.0 } else { -self.scale * t.gain };
        }
        true
    }
    fn linear(&self) -> bool {
        self.limits.is_none()
    }
    fn inline(&self) -> bool {
        true
    }
    /// −scale·Σ: without a feedback pot scale is 1, the sum's gains negated; with one, the
    /// gains as they are and −scale after them.
    fn layout(&self, w: &mut Walk) {
        w.shape(self.feedback.is_some());
        if self.feedback.is_some() {
            w.terms(&self.inputs);
            w.push(-self.scale);
        } else {
            w.negated_terms(&self.inputs);
        }
        w.shape(self.limits.is_some());
        if let Some((lo, hi)) = self.limits {
            w.push(lo);
            w.push(hi);
        }
    }
    fn emit(&self, e: &mut Emitter, _: usize) -> Value {
        let s = e.sum(&self.inputs);
        let y = if self.feedback.is_some() { e.times(s) } else { s };
        match self.limits {
            Some(_) => {
                let (lo, hi) = (e.num(), e.num());
                e.clamp(y, lo, hi)
            }
            None => y,
        }
    }
    /// As `partials` takes them (a summer without limits is linear, its partials taken once).
    fn emit_partials(&self, e: &mut Emitter) -> Option<Vec<Value>> {
        self.limits?;
        let at = e.mark();
        let s = e.sum(&self.inputs);
        let y = if self.feedback.is_some() { e.times(s) } else { s };
        let (lo, hi) = (e.num(), e.num());
        let inside = e.inside(y, lo, hi);
        e.rewind(at);
        // The laid-out gains are −gᵢ without a feedback pot; gᵢ, then −scale, with one.
        let gains: Vec<Value> = self.inputs.iter().map(|_| e.num()).collect();
        let scale = self.feedback.is_some().then(|| e.num());
        let zero = e.f64(0.0);
        let d = gains.into_iter().map(|g| {
            let d = match scale {
                Some(k) => e.b.ins().fmul(k, g),
                None => g,
            };
            e.select(inside, d, zero)
        });
        Some(d.collect())
    }
}

fn build(ctx: &mut Ctx) -> Option<Box<dyn Component>> {
    ctx.keys(&["input", "inputs", "feedback", "limits", "description"]);
    let inputs = ctx.inputs(1);
    let feedback = ctx.field("feedback").map(|n| (n.as_str().unwrap_or_default().to_string(), n.location.clone()));
    let limits = ctx.limits(true)?;
    (!inputs.is_empty()).then(|| Box::new(Summer { inputs, scale: 1.0, limits, feedback }) as Box<dyn Component>)
}

fn build_inverter(ctx: &mut Ctx) -> Option<Box<dyn Component>> {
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
    Some(Box::new(Summer { inputs, scale: 1.0, limits: None, feedback: None }))
}
