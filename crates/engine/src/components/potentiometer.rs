//! Coefficient potentiometer: `y = a·u`, with the dial setting a ∈ [0, 1].
//!
//! A pot carries its `setting` (the number on the dial) and may carry the `expression` it
//! was computed from (Table II). A run uses the setting unless asked for computed pots; a pot
//! with only an expression is always computed (e.g. `speed_ratio^2`).
//!
//! A modification that changes the physics a coefficient stands for, and not the dial, gives
//! the pot a `scale:` (a number or an expression): a = number × scale, whichever number the
//! run uses. At a scale of exactly 1 the pot is as it was, in either pot mode — what a
//! hypothesis needs to leave a patch unchanged at its neutral value. A dial set from outside
//! (a live setting) is the coefficient itself: it takes no scale.
//!
//! ```yaml
//! pot1: {kind: pot, input: cmd, setting: 0.9546, expression: K1*theta_max/(100*K2*x_max)}
//! pot10: {scale: (K6 + A^2/K12)/(K6*hc_scale + A^2/K12)}   # in a mod: the oil softer by hc_scale
//! pv: {kind: pot, input: V, expression: W/Theta/10, exact: true}  # never a suspect dial
//! ```

use super::component::{shorten, At, Component, Kind, Look, INPUT};
use crate::build::{Ctx, PotMode};
use crate::jit::walk::Unit;
use crate::jit::{emitter::Emitter, walk::Walk};
use crate::signal::Term;
use cranelift_codegen::ir::{InstBuilder, Value};

pub const KIND: Kind =
    Kind { name: "pot", summary: "coefficient potentiometer: a·u, a ∈ [0, 1]", build, ports: INPUT, look };

#[derive(Debug, Clone, PartialEq)]
pub struct Potentiometer {
    pub input: Term,
    pub setting: f64,
}

impl Component for Potentiometer {
    fn inputs(&self) -> Vec<Term> {
        vec![self.input]
    }
    fn inputs_mut(&mut self) -> Vec<&mut Term> {
        vec![&mut self.input]
    }
    /// A pot only attenuates.
    fn can_overload(&self) -> bool {
        false
    }
    fn alias(&self) -> Option<Term> {
        Some(Term { src: self.input.src, gain: self.input.gain * self.setting })
    }
    fn value(&self, at: &At) -> f64 {
        self.setting * self.input.read(at.v)
    }
    fn partials(&self, _: &At, d: &mut [f64]) -> bool {
        d[0] = self.setting * self.input.gain;
        true
    }
    fn linear(&self) -> bool {
        true
    }
    fn inline(&self) -> bool {
        true
    }
    fn layout(&self, w: &mut Walk) {
        w.push(self.setting);
        w.term(&self.input);
    }
    fn emit(&self, e: &mut Emitter, _: usize) -> Value {
        let a = e.factor();
        let u = e.read(&self.input);
        match a {
            (_, Some(a)) => e.b.ins().fmul(a, u),
            (Unit::One, None) => u,
            (_, None) => e.b.ins().fneg(u),
        }
    }
}

/// The pot's number inside (`pot12` → 12) and its dial as `patchboard pots` prints it (four
/// decimals), or the expression it is computed from.
fn look(c: &patchboard_patch::Component) -> Look {
    let number = c.id.strip_prefix("pot").filter(|d| !d.is_empty() && d.chars().all(|c| c.is_ascii_digit()));
    let n = Look::new("pot").inside(number.unwrap_or(""));
    let setting = c.field("setting").and_then(|n| n.as_f64()).map(|v| format!("{v:.4}"));
    match (setting.or_else(|| Look::text(c, "setting")), Look::text(c, "expression")) {
        (Some(s), _) => n.line(s),
        (None, Some(e)) => n.line(shorten(&format!("= {e}"), 18)),
        (None, None) => n,
    }
}

fn build(ctx: &mut Ctx) -> Option<Box<dyn Component>> {
    ctx.keys(&["input", "setting", "expression", "scale", "exact", "published", "note", "description"]);
    // `exact: true`: a number no one can mis-set (a units conversion, a kinematic scale), which
    // a diagnosis never frees as a dial; the run takes no notice of it.
    if let Some(n) = ctx.field("exact").filter(|n| n.as_bool().is_none()).cloned() {
        ctx.error(
            Some(&n),
            format!("`exact` must be true or false, found {}", n.describe()),
            Some("write `exact: true`, or leave it out".into()),
        );
    }
    let inputs = ctx.inputs(1);
    let setting_node = ctx.field("setting").cloned();
    let expr_node = ctx.field("expression").cloned();
    let computed = match &expr_node {
        Some(n) => match n.as_str().map(|s| ctx.expression(s)).unwrap_or_else(|| ctx.value(n)) {
            Ok(v) => Some(v),
            Err(m) => {
                ctx.error(
                    Some(n),
                    m,
                    Some("an expression may use the parameter file's names and the numeric run inputs".into()),
                );
                return None;
            }
        },
        None => None,
    };
    let dial = match &setting_node {
        Some(n) => match n.as_f64() {
            Some(v) => Some(v),
            None => {
                ctx.error(
                    Some(n),
                    format!("`setting` must be a number, found {}", n.describe()),
                    Some("put a formula under `expression:`".into()),
                );
                return None;
            }
        },
        None => None,
    };
    let scale_node = ctx.field("scale").cloned();
    let scale = match &scale_node {
        Some(n) => match n.as_str().map(|s| ctx.expression(s)).unwrap_or_else(|| ctx.value(n)) {
            Ok(v) => v,
            Err(m) => {
                ctx.error(
                    Some(n),
                    m,
                    Some("`scale:` is a number or an expression of parameters and numeric run inputs".into()),
                );
                return None;
            }
        },
        None => 1.0,
    };
    let scaled = scale_node.is_some();
    let (setting, at, what) = match (ctx.dial, dial, computed, ctx.pots) {
        (Some(live), ..) => (live, None, "setting"),
        (None, Some(d), _, PotMode::Settings) | (None, Some(d), None, PotMode::Computed) => (
            d * scale,
            if scaled { scale_node } else { setting_node },
            if scaled { "scaled setting" } else { "setting" },
        ),
        (None, _, Some(c), _) => (
            c * scale,
            if scaled { scale_node } else { expr_node },
            if scaled { "scaled computed setting" } else { "computed setting" },
        ),
        (None, None, None, _) => {
            ctx.error(None, "a pot needs a `setting` (a number in [0, 1]) or an `expression`", None);
            return None;
        }
    };
    if !(0.0..=1.0).contains(&setting) {
        ctx.error(
            at.as_ref(),
            format!("pot {what} {} is outside [0, 1]", (setting * 1e6).round() / 1e6),
            Some("a potentiometer can only attenuate: set it in [0, 1] and move the rest of the gain to an amplifier input (gain 10)".into()),
        );
        return None;
    }
    if inputs.len() > 1 {
        ctx.error(None, "a pot has one input", None);
        return None;
    }
    let input = inputs.into_iter().next()?;
    Some(Box::new(Potentiometer { input, setting }))
}

#[cfg(test)]
mod tests {
    use crate::{BuildOptions, Machine, PotMode};
    use patchboard_patch::{InputValue, Patch};

    const PATCH: &str = "inputs: {f: 1.0, c: 0.3}\ncomponents:\n  p: {kind: pot, input: x, setting: 0.25, expression: c, scale: \"f*c/c\"}\n  x: {kind: integrator, inputs: [p], ic: 1}\npens: [{id: x, signal: x}]\n";

    fn coefficient(m: &Machine) -> f64 {
        m.pot_settings().into_iter().find(|(id, _)| id == "p").unwrap().1
    }

    /// The scale multiplies whichever number the run uses, is exactly neutral at 1, follows
    /// its inputs live, and a live dial is the coefficient itself.
    #[test]
    fn a_scale_multiplies_the_dial_or_the_expression() {
        let patch = Patch::parse(PATCH, std::path::Path::new("scale.yaml")).unwrap();
        for (pots, number) in [(PotMode::Settings, 0.25), (PotMode::Computed, 0.3)] {
            let mut m = Machine::build(&patch, &BuildOptions { pots, ..BuildOptions::default() }).unwrap();
            assert_eq!(coefficient(&m), number);
            m.set("f", InputValue::Number(2.0)).unwrap();
            assert_eq!(coefficient(&m), 2.0 * number);
            assert!(m.set("f", InputValue::Number(5.0)).is_err(), "a scaled pot cannot exceed 1");
            m.set("p", InputValue::Number(0.1)).unwrap();
            assert_eq!(coefficient(&m), 0.1);
        }
    }
}
