//! Sine/cosine generator: `y = sin(u·Φ)` or `cos(u·Φ)`, where Φ (`full_scale_deg`) is the
//! angle in degrees that one machine unit of input stands for. Its input is watched within
//! ±1 (the lamp lights beyond).
//!
//! Native code calls the C library's own `sin` and `cos` (what `f64::sin` and `f64::cos`
//! call), so both agree to the bit; a sine and a cosine of the same argument are computed by
//! one `sincos` call, as compilers fuse them ([`pairs`]).

use super::component::{At, Component, Kind, Look, Lowering, INPUT};
use crate::build::Ctx;
use crate::jit::{emitter::Emitter, walk::Walk};
use crate::signal::Term;
use cranelift_codegen::ir::types::F64;
use cranelift_codegen::ir::{InstBuilder, StackSlotData, StackSlotKind, Value};

pub const SIN: Kind = Kind {
    name: "sin",
    summary: "sine generator: sin(u·full-scale angle)",
    build: |ctx| build(ctx, false),
    ports: INPUT,
    look: |_| Look::new("sincos").inside("sin"),
};

pub const COS: Kind = Kind {
    name: "cos",
    summary: "cosine generator: cos(u·full-scale angle)",
    build: |ctx| build(ctx, true),
    ports: INPUT,
    look: |_| Look::new("sincos").inside("cos"),
};

#[derive(Debug, Clone, PartialEq)]
pub struct SinCos {
    pub input: Term,
    pub full_scale_deg: f64,
    pub cosine: bool,
}

impl Component for SinCos {
    fn inputs(&self) -> Vec<Term> {
        vec![self.input]
    }
    fn inputs_mut(&mut self) -> Vec<&mut Term> {
        vec![&mut self.input]
    }
    fn lower(&mut self, signal: u32, l: &mut Lowering) {
        l.range(signal, self.input, -1.0, 1.0);
    }
    fn value(&self, at: &At) -> f64 {
        let a = (self.input.read(at.v) * self.full_scale_deg).to_radians();
        if self.cosine {
            a.cos()
        } else {
            a.sin()
        }
    }
    /// The angle's derivative times cos (sin) or −sin (cos).
    fn partials(&self, at: &At, d: &mut [f64]) -> bool {
        let k = self.full_scale_deg.to_radians();
        let a = (self.input.read(at.v) * self.full_scale_deg).to_radians();
        d[0] = self.input.gain * k * if self.cosine { -a.sin() } else { a.cos() };
        true
    }
    fn inline(&self) -> bool {
        true
    }
    fn layout(&self, w: &mut Walk) {
        w.shape(self.cosine);
        w.term(&self.input);
        w.push(self.full_scale_deg);
    }
    fn emit(&self, e: &mut Emitter, index: usize) -> Value {
        let u = e.read(&self.input);
        let fs = e.num();
        if let Some(y) = e.pending[index].take() {
            return y; // computed with its partner
        }
        let a = e.b.ins().fmul(u, fs);
        let k = e.f64(std::f64::consts::PI / 180.0);
        let r = e.b.ins().fmul(a, k);
        match e.fused[index] {
            Some(partner) => {
                let slot = e.b.create_sized_stack_slot(StackSlotData::new(StackSlotKind::ExplicitSlot, 16, 3));
                let ptr = e.ptr;
                let (ps, pc) = (e.b.ins().stack_addr(ptr, slot, 0), e.b.ins().stack_addr(ptr, slot, 8));
                e.b.ins().call(e.sincos, &[r, ps, pc]);
                let (s, c) = (e.b.ins().stack_load(ptr, F64, slot, 0), e.b.ins().stack_load(ptr, F64, slot, 8));
                let (mine, theirs) = if self.cosine { (c, s) } else { (s, c) };
                e.pending[partner] = Some(theirs);
                mine
            }
            None => {
                let f = if self.cosine { e.cos } else { e.sin };
                let call = e.b.ins().call(f, &[r]);
                e.b.inst_results(call)[0]
            }
        }
    }
}

/// The partial of a sine (cosine) generator paired with its cosine (sine) by [`pairs`], as a
/// factor of its partner's output: d sin a/du = g·k·cos a, d cos a/du = −g·k·sin a (k the
/// radians of a unit of input). `None` for any other block.
pub(crate) fn by_partner(op: &dyn Component) -> Option<f64> {
    let b = op.as_any().downcast_ref::<SinCos>()?;
    let k = b.input.gain * b.full_scale_deg.to_radians();
    Some(if b.cosine { -k } else { k })
}

/// Sine and cosine generators of the same argument (the same input, gain and full scale)
/// computed by one `sincos` call: for each op, the op it is paired with. Which ops pair is part
/// of the shape native code is compiled for, since it depends on numbers.
pub(crate) fn pairs(ops: &[(u32, Box<dyn Component>)]) -> Vec<Option<usize>> {
    let mut pair = vec![None; ops.len()];
    if !cfg!(all(target_os = "linux", target_env = "gnu")) {
        return pair;
    }
    let key = |op: &dyn Component| {
        op.as_any()
            .downcast_ref::<SinCos>()
            .map(|b| (b.input.src, b.input.gain.to_bits(), b.full_scale_deg.to_bits(), b.cosine))
    };
    for i in 0..ops.len() {
        let Some((src, g, fs, cosine)) = key(&*ops[i].1) else { continue };
        if pair[i].is_some() {
            continue;
        }
        let partner = (i + 1..ops.len()).find(|&j| pair[j].is_none() && key(&*ops[j].1) == Some((src, g, fs, !cosine)));
        if let Some(j) = partner {
            pair[i] = Some(j);
            pair[j] = Some(i);
        }
    }
    pair
}

fn build(ctx: &mut Ctx, cosine: bool) -> Option<Box<dyn Component>> {
    ctx.keys(&["input", "full_scale_deg", "description"]);
    let inputs = ctx.inputs(1);
    let full_scale_deg = ctx.number("full_scale_deg", None)?;
    let input = super::function::single(ctx, inputs)?;
    Some(Box::new(SinCos { input, full_scale_deg, cosine }))
}
