//! S-surface controller (Applied Sciences 9(16):3285, eq. 12):
//! `o = 2/(1 + exp(−k_e·e − k_v·ė)) − 1`, in (−1, 1): coarse far from the set point, fine
//! near it, like a fuzzy PD controller. The output times δ_max is the rudder order, so with
//! δ_max at full scale `o` is the order in machine units.
//!
//! `error` and `rate` are machine units; `error_scale` and `rate_scale` say what +1 means in
//! the units of k_e and k_v (e.g. 10° and 3 °/s with k_e per degree and k_v per °/s).
//!
//! ```yaml
//! ctl: {kind: s_surface, error: e, rate: r, k_e: 1, k_v: 0.5, error_scale: 10, rate_scale: 3}
//! ```

use super::component::{At, Component, Kind, Look};
use crate::build::Ctx;
use crate::signal::Term;

pub const KIND: Kind = Kind {
    name: "s_surface",
    summary: "S-surface controller: 2/(1 + exp(−k_e·e − k_v·ė)) − 1",
    build,
    ports: &[("error", "e"), ("rate", "ė")],
    look: |_| Look::new("block").inside("S"),
};

#[derive(Debug, Clone, PartialEq)]
pub struct SSurface {
    pub error: Term,
    pub rate: Term,
    /// k_e·error_scale and k_v·rate_scale: gains per machine unit.
    pub ke: f64,
    pub kv: f64,
}

/// The surface itself, in the paper's units.
pub fn surface(k_e: f64, k_v: f64, e: f64, e_dot: f64) -> f64 {
    2.0 / (1.0 + (-k_e * e - k_v * e_dot).exp()) - 1.0
}

impl Component for SSurface {
    fn inputs(&self) -> Vec<Term> {
        vec![self.error, self.rate]
    }
    fn inputs_mut(&mut self) -> Vec<&mut Term> {
        vec![&mut self.error, &mut self.rate]
    }
    /// Its output lies within (−1, 1).
    fn can_overload(&self) -> bool {
        false
    }
    fn value(&self, at: &At) -> f64 {
        surface(self.ke, self.kv, self.error.read(at.v), self.rate.read(at.v))
    }
}

fn build(ctx: &mut Ctx) -> Option<Box<dyn Component>> {
    ctx.keys(&["error", "rate", "k_e", "k_v", "error_scale", "rate_scale", "description"]);
    let error = ctx.port("error");
    let rate = ctx.port("rate");
    let k_e = ctx.number("k_e", None)?;
    let k_v = ctx.number("k_v", None)?;
    let es = ctx.number("error_scale", Some(1.0))?;
    let rs = ctx.number("rate_scale", Some(1.0))?;
    Some(Box::new(SSurface { error: error?, rate: rate?, ke: k_e * es, kv: k_v * rs }))
}
