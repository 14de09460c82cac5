//! Selectors: `max` gives `max gᵢ·uᵢ`, `min` gives `min gᵢ·uᵢ` (the diode "greatest of" and
//! "least of" circuits: a limiter whose limit is another signal).
//!
//! ```yaml
//! higher: {kind: max, inputs: [a, b]}
//! ```

use super::component::{At, Component, Kind, Look, INPUT};
use crate::build::Ctx;
use crate::signal::Term;

pub const MAX: Kind = Kind {
    name: "max",
    summary: "greatest of: max gᵢ·uᵢ",
    build: |ctx| build(ctx, true),
    ports: INPUT,
    look: Look::block,
};

pub const MIN: Kind = Kind {
    name: "min",
    summary: "least of: min gᵢ·uᵢ",
    build: |ctx| build(ctx, false),
    ports: INPUT,
    look: Look::block,
};

#[derive(Debug, Clone, PartialEq)]
pub struct Select {
    pub inputs: Vec<Term>,
    /// `max` when true, else `min`.
    pub max: bool,
}

impl Component for Select {
    fn inputs(&self) -> Vec<Term> {
        self.inputs.clone()
    }
    fn inputs_mut(&mut self) -> Vec<&mut Term> {
        self.inputs.iter_mut().collect()
    }
    fn value(&self, at: &At) -> f64 {
        let v = at.v;
        let (first, rest) = self.inputs.split_first().expect("built with an input");
        let mut y = first.read(v);
        for t in rest {
            let u = t.read(v);
            y = if self.max { y.max(u) } else { y.min(u) };
        }
        y
    }
}

fn build(ctx: &mut Ctx, max: bool) -> Option<Box<dyn Component>> {
    ctx.keys(&["input", "inputs", "description"]);
    let inputs = ctx.inputs(2);
    (inputs.len() >= 2).then(|| Box::new(Select { inputs, max }) as Box<dyn Component>)
}
