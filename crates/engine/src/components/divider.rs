//! Divider: `y = n / d`. A small denominator drives the output into overload, as on the
//! machine.

use super::component::{At, Component, Kind, Look, INPUT};
use crate::build::Ctx;
use crate::signal::Term;

pub const KIND: Kind = Kind { name: "divider", summary: "x/y", build, ports: INPUT, look: |_| Look::new("divider") };

#[derive(Debug, Clone, PartialEq)]
pub struct Divider {
    pub numerator: Term,
    pub denominator: Term,
}

impl Component for Divider {
    fn inputs(&self) -> Vec<Term> {
        vec![self.numerator, self.denominator]
    }
    fn inputs_mut(&mut self) -> Vec<&mut Term> {
        vec![&mut self.numerator, &mut self.denominator]
    }
    fn value(&self, at: &At) -> f64 {
        let d = self.denominator.read(at.v);
        let n = self.numerator.read(at.v);
        if d == 0.0 {
            // The amplifier saturates hard; keep the number finite so the run can report it.
            n.signum() * 1e6
        } else {
            n / d
        }
    }
}

fn build(ctx: &mut Ctx) -> Option<Box<dyn Component>> {
    ctx.keys(&["inputs", "description"]);
    super::multiplier::two(ctx)
        .map(|(numerator, denominator)| Box::new(Divider { numerator, denominator }) as Box<dyn Component>)
}
