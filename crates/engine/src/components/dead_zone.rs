//! Dead zone, output shifted as in the thesis (eq. 3):
//! `y = u − d₊` for u > d₊, `u + d₋` for u < −d₋, `0` between.
//!
//! The half-widths are a fixed `width` (d₊ = d₋), or the outputs of two pots on the
//! reference, `upper: pot6` and `lower: pot7`, as the diode circuit is biased on the machine.

use super::component::{At, Component, Kind, Look};
use crate::build::Ctx;
use crate::jit::{emitter::Emitter, walk::Walk};
use crate::signal::Term;
use cranelift_codegen::ir::condcodes::FloatCC;
use cranelift_codegen::ir::{InstBuilder, Value};

pub const KIND: Kind = Kind {
    name: "dead_zone",
    summary: "dead zone of half-width d: u − d, 0, u + d",
    build,
    ports: &[("input", ""), ("upper", "d+"), ("lower", "d−")],
    look: |_| Look::new("dead_zone"),
};

#[derive(Debug, Clone, PartialEq)]
pub struct DeadZone {
    pub input: Term,
    pub width: f64,
    /// Bias inputs (d₊, d₋), when the dead band is set by pots.
    pub bias: Option<(Term, Term)>,
}

impl Component for DeadZone {
    fn inputs(&self) -> Vec<Term> {
        let mut out = vec![self.input];
        out.extend(self.bias.iter().flat_map(|(a, b)| [*a, *b]));
        out
    }
    fn inputs_mut(&mut self) -> Vec<&mut Term> {
        let mut out = vec![&mut self.input];
        if let Some((a, b)) = &mut self.bias {
            out.push(a);
            out.push(b);
        }
        out
    }
    fn inline(&self) -> bool {
        true
    }
    fn layout(&self, w: &mut Walk) {
        w.term(&self.input);
        w.shape(self.bias.is_some());
        match &self.bias {
            Some((up, lo)) => {
                w.term(up);
                w.term(lo);
            }
            None => w.push(self.width),
        }
    }
    fn emit(&self, e: &mut Emitter, _: usize) -> Value {
        let u = e.read(&self.input);
        let (up, lo) = match &self.bias {
            Some((a, c)) => {
                let a = e.read(a);
                let a = e.b.ins().fabs(a);
                let c = e.read(c);
                let c = e.b.ins().fabs(c);
                (a, c)
            }
            None => {
                let w = e.num();
                (w, w)
            }
        };
        let above = e.gt(u, up);
        let neg_lo = e.b.ins().fneg(lo);
        let below = e.b.ins().fcmp(FloatCC::LessThan, u, neg_lo);
        let minus = e.b.ins().fsub(u, up);
        let plus = e.b.ins().fadd(u, lo);
        let zero = e.f64(0.0);
        let inner = e.select(below, plus, zero);
        e.select(above, minus, inner)
    }
    fn value(&self, at: &At) -> f64 {
        let v = at.v;
        let u = self.input.read(v);
        let (up, lo) = match &self.bias {
            Some((a, b)) => (a.read(v).abs(), b.read(v).abs()),
            None => (self.width, self.width),
        };
        if u > up {
            u - up
        } else if u < -lo {
            u + lo
        } else {
            0.0
        }
    }
    /// The gain beyond the band, nought within it; a band set by signals moves the output
    /// by its edge's slope on the side the output is past (y = u − |d₊| above it, u + |d₋|
    /// below it), the side `abs` takes at nought.
    fn partials(&self, at: &At, d: &mut [f64]) -> bool {
        let v = at.v;
        let u = self.input.read(v);
        let unit = |x: f64| if x < 0.0 { -1.0 } else { 1.0 };
        let Some((a, c)) = self.bias else {
            d[0] = if u.abs() > self.width { self.input.gain } else { 0.0 };
            return true;
        };
        let (ar, cr) = (a.read(v), c.read(v));
        let (above, below) = (u > ar.abs(), u < -cr.abs());
        d[0] = if above || below { self.input.gain } else { 0.0 };
        d[1] = if above { -(a.gain * unit(ar)) } else { 0.0 };
        d[2] = if above || !below { 0.0 } else { c.gain * unit(cr) };
        true
    }
    /// As `partials` takes them.
    fn emit_partials(&self, e: &mut Emitter) -> Option<Vec<Value>> {
        let at = e.mark();
        let u = e.read(&self.input);
        let zero = e.f64(0.0);
        let Some((a, c)) = &self.bias else {
            let w = e.num();
            let m = e.b.ins().fabs(u);
            let out = e.gt(m, w);
            e.rewind(at);
            let g = e.num();
            return Some(vec![e.select(out, g, zero)]);
        };
        let (ar, cr) = (e.read(a), e.read(c));
        let (up, lo) = (e.b.ins().fabs(ar), e.b.ins().fabs(cr));
        let above = e.gt(u, up);
        let neg_lo = e.b.ins().fneg(lo);
        let below = e.lt(u, neg_lo);
        e.rewind(at);
        let (g, ga, gc) = (e.num(), e.num(), e.num());
        let past = e.b.ins().bor(above, below);
        let du = e.select(past, g, zero);
        let sa = e.unit_sign(ar);
        let da = e.b.ins().fmul(ga, sa);
        let da = e.b.ins().fneg(da);
        let da = e.select(above, da, zero);
        let sc = e.unit_sign(cr);
        let dc = e.b.ins().fmul(gc, sc);
        let dc = e.select(below, dc, zero);
        let dc = e.select(above, zero, dc);
        Some(vec![du, da, dc])
    }
}

fn build(ctx: &mut Ctx) -> Option<Box<dyn Component>> {
    ctx.keys(&["input", "width", "upper", "lower", "description"]);
    let inputs = ctx.inputs(1);
    let (width, bias) = if ctx.field("upper").is_some() || ctx.field("lower").is_some() {
        let (a, b) = (ctx.port("upper"), ctx.port("lower"));
        (0.0, Some((a?, b?)))
    } else {
        let width = ctx.number("width", None)?;
        if !(0.0..1.0).contains(&width) {
            let at = ctx.field("width").cloned();
            ctx.error(
                at.as_ref(),
                format!("a dead-zone half-width of {width} is outside [0, 1)"),
                Some("or bias it with `upper: POT` and `lower: POT`".into()),
            );
            return None;
        }
        (width, None)
    };
    let input = super::function::single(ctx, inputs)?;
    Some(Box::new(DeadZone { input, width, bias }))
}
