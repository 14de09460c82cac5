//! Function generator: `y = f(u)` for a fixed nonlinearity.
//!
//! | function | y |
//! |---|---|
//! | `abs` | \|u\| |
//! | `sign` | sgn u (0 at 0) |
//! | `sqrt_abs` | √\|u\| |
//! | `signed_sqrt` | sgn u·√\|u\| |
//! | `x_abs_x` | u·\|u\| (the "asymmetric square" of Figure 16) |
//! | `square` | u² |
//! | `table` | straight lines through `points: [[u, y], …]` (a diode function generator), held flat outside |
//! | `log` | 1 + log₁₀(u)/d: `decades` d (default 4) map u ∈ [10⁻ᵈ, 1] onto [0, 1]; −1 for u ≤ 10⁻²ᵈ |
//! | `exp` | 10^(d·(u − 1)), the inverse of `log`: u ∈ [0, 1] onto [10⁻ᵈ, 1] |
//! | `tanh` | tanh(k·u), `gain` k (default 1): a soft limiter within ±1 |
//!
//! Each generator has an input range: beyond it the output is no longer the function on the
//! real module, and the overload lamp lights (`range`): a table outside its first and last
//! points, `log` at or below 10⁻²ᵈ (where its output would pass −1), `exp` beyond ±1.

use super::component::{At, Component, Kind, Look, Lowering, INPUT};
use crate::build::Ctx;
use crate::jit::{emitter::Emitter, walk::Walk};
use crate::signal::Term;
use cranelift_codegen::ir::condcodes::FloatCC;
use cranelift_codegen::ir::{InstBuilder, Value};

pub const KIND: Kind = Kind {
    name: "function",
    summary: "function generator: abs, sign, sqrt_abs, signed_sqrt, x_abs_x, square, table, log, exp, tanh",
    build,
    ports: INPUT,
    look: |c| Look::new("function").line(Look::text(c, "function").unwrap_or_default()),
};

#[derive(Debug, Clone, PartialEq)]
pub enum Function {
    Abs,
    Sign,
    SqrtAbs,
    SignedSqrt,
    XAbsX,
    Square,
    Table(Vec<(f64, f64)>),
    Log { decades: f64 },
    Exp { decades: f64 },
    Tanh { gain: f64 },
}

impl Function {
    #[inline(always)]
    pub fn apply(&self, u: f64) -> f64 {
        match self {
            Function::Abs => u.abs(),
            Function::Sign => {
                if u > 0.0 {
                    1.0
                } else if u < 0.0 {
                    -1.0
                } else {
                    0.0
                }
            }
            Function::SqrtAbs => u.abs().sqrt(),
            Function::SignedSqrt => u.signum() * u.abs().sqrt(),
            Function::XAbsX => u * u.abs(),
            Function::Square => u * u,
            Function::Table(p) => patchboard_patch::signal::piecewise_linear(p, u),
            Function::Log { decades } => {
                if u > 0.0 {
                    (1.0 + u.log10() / decades).max(-1.0)
                } else {
                    -1.0
                }
            }
            Function::Exp { decades } => 10f64.powf(decades * (u - 1.0)),
            Function::Tanh { gain } => (gain * u).tanh(),
        }
    }

    /// dy/du at `u`, the side of a kink `apply` takes there (where the slope is infinite,
    /// √ at nought, `None`).
    pub fn slope(&self, u: f64) -> Option<f64> {
        let root = |u: f64| (u != 0.0).then(|| 0.5 / u.abs().sqrt());
        Some(match self {
            Function::Abs => {
                if u < 0.0 {
                    -1.0
                } else {
                    1.0
                }
            }
            Function::Sign => 0.0,
            Function::SqrtAbs => u.signum() * root(u)?,
            Function::SignedSqrt => root(u)?,
            Function::XAbsX => 2.0 * u.abs(),
            Function::Square => 2.0 * u,
            Function::Table(p) => {
                let n = p.partition_point(|&(xi, _)| xi <= u);
                if n == 0 || n == p.len() {
                    0.0
                } else {
                    (p[n].1 - p[n - 1].1) / (p[n].0 - p[n - 1].0)
                }
            }
            Function::Log { decades } => {
                if u > 0.0 && 1.0 + u.log10() / decades > -1.0 {
                    1.0 / (u * std::f64::consts::LN_10 * decades)
                } else {
                    0.0
                }
            }
            Function::Exp { decades } => decades * std::f64::consts::LN_10 * self.apply(u),
            Function::Tanh { gain } => gain * (1.0 - (gain * u).tanh().powi(2)),
        })
    }

    /// The input range within which the module computes its function, when it has one.
    pub fn range(&self) -> Option<(f64, f64)> {
        match self {
            Function::Table(p) => Some((p[0].0, p[p.len() - 1].0)),
            Function::Log { decades } => Some((10f64.powf(-2.0 * decades), f64::INFINITY)),
            Function::Exp { .. } => Some((-1.0, 1.0)),
            _ => None,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct FunctionGenerator {
    pub input: Term,
    pub function: Function,
}

impl Component for FunctionGenerator {
    fn inputs(&self) -> Vec<Term> {
        vec![self.input]
    }
    fn inputs_mut(&mut self) -> Vec<&mut Term> {
        vec![&mut self.input]
    }
    fn jumps_across(&self) -> Option<Vec<Term>> {
        matches!(self.function, Function::Sign).then(|| vec![self.input])
    }
    fn lower(&mut self, signal: u32, l: &mut Lowering) {
        if let Some((lo, hi)) = self.function.range() {
            l.range(signal, self.input, lo, hi);
        }
    }
    fn value(&self, at: &At) -> f64 {
        self.function.apply(self.input.read(at.v))
    }
    fn partials(&self, at: &At, d: &mut [f64]) -> bool {
        match self.function.slope(self.input.read(at.v)) {
            Some(k) => {
                d[0] = self.input.gain * k;
                true
            }
            None => false,
        }
    }
    /// Native code computes the closed forms; tables, log, exp and tanh are called back for.
    fn inline(&self) -> bool {
        !matches!(
            self.function,
            Function::Table(_) | Function::Log { .. } | Function::Exp { .. } | Function::Tanh { .. }
        )
    }
    fn layout(&self, w: &mut Walk) {
        w.shape(std::mem::discriminant(&self.function));
        w.term(&self.input);
    }
    /// As [`Function::apply`] computes them.
    fn emit(&self, e: &mut Emitter, _: usize) -> Value {
        let u = e.read(&self.input);
        match self.function {
            Function::Abs => e.b.ins().fabs(u),
            Function::Sign => {
                let (one, minus, zero) = (e.f64(1.0), e.f64(-1.0), e.f64(0.0));
                let pos = e.gt(u, zero);
                let neg = e.b.ins().fcmp(FloatCC::LessThan, u, zero);
                let inner = e.select(neg, minus, zero);
                e.select(pos, one, inner)
            }
            Function::SqrtAbs => {
                let a = e.b.ins().fabs(u);
                e.b.ins().sqrt(a)
            }
            Function::SignedSqrt => {
                let a = e.b.ins().fabs(u);
                let r = e.b.ins().sqrt(a);
                e.b.ins().fcopysign(r, u)
            }
            Function::XAbsX => {
                let a = e.b.ins().fabs(u);
                e.b.ins().fmul(u, a)
            }
            Function::Square => e.b.ins().fmul(u, u),
            Function::Table(_) | Function::Log { .. } | Function::Exp { .. } | Function::Tanh { .. } => {
                unreachable!("called back for")
            }
        }
    }
    /// As `partials` takes them, for the closed forms whose slope is defined everywhere; the
    /// roots' (infinite at nought, where `slope` gives none) by differences.
    fn emit_partials(&self, e: &mut Emitter) -> Option<Vec<Value>> {
        let at = e.mark();
        let u = e.read(&self.input);
        e.rewind(at);
        let g = e.num();
        let k = match self.function {
            Function::Abs => e.unit_sign(u),
            Function::Sign => e.f64(0.0),
            Function::XAbsX => {
                let (two, a) = (e.f64(2.0), e.b.ins().fabs(u));
                e.b.ins().fmul(two, a)
            }
            Function::Square => {
                let two = e.f64(2.0);
                e.b.ins().fmul(two, u)
            }
            _ => return None,
        };
        Some(vec![e.b.ins().fmul(g, k)])
    }
}

const NAMES: &[&str] = &["abs", "sign", "sqrt_abs", "signed_sqrt", "x_abs_x", "square", "table", "log", "exp", "tanh"];

fn build(ctx: &mut Ctx) -> Option<Box<dyn Component>> {
    ctx.keys(&["input", "function", "points", "decades", "gain", "description"]);
    let inputs = ctx.inputs(1);
    let at = ctx.field("function").cloned();
    let name = ctx.text("function");
    let function = match name.as_deref() {
        Some("abs") => Function::Abs,
        Some("sign") => Function::Sign,
        Some("sqrt_abs") => Function::SqrtAbs,
        Some("signed_sqrt") => Function::SignedSqrt,
        Some("x_abs_x") => Function::XAbsX,
        Some("square") => Function::Square,
        Some("table") => Function::Table(table(ctx)?),
        Some("log") => Function::Log { decades: positive(ctx, "decades", 4.0)? },
        Some("exp") => Function::Exp { decades: positive(ctx, "decades", 4.0)? },
        Some("tanh") => Function::Tanh { gain: positive(ctx, "gain", 1.0)? },
        other => {
            let help = match other.and_then(|o| patchboard_patch::closest(o, NAMES.iter().copied())) {
                Some(s) => format!("did you mean `{s}`?"),
                None => format!("the functions are: {}", NAMES.join(", ")),
            };
            let what = other
                .map(|o| format!("unknown function `{o}`"))
                .unwrap_or_else(|| "a `function` needs `function:`".into());
            ctx.error(at.as_ref(), what, Some(help));
            return None;
        }
    };
    let input = single(ctx, inputs)?;
    Some(Box::new(FunctionGenerator { input, function }))
}

/// A positive number under `key` (`default` when absent).
fn positive(ctx: &mut Ctx, key: &str, default: f64) -> Option<f64> {
    let v = ctx.number(key, Some(default))?;
    if !(v > 0.0 && v.is_finite()) {
        let at = ctx.field(key).cloned();
        ctx.error(at.as_ref(), format!("`{key}` must be a positive number, not {v}"), None);
        return None;
    }
    Some(v)
}

fn table(ctx: &mut Ctx) -> Option<Vec<(f64, f64)>> {
    let node = ctx.field("points").cloned();
    let Some(node) = node else {
        ctx.error(None, "a `table` function needs `points: [[u, y], …]`", None);
        return None;
    };
    match patchboard_patch::fields::breakpoints(&node, "`points`") {
        Ok(p) if p.len() >= 2 => Some(p),
        Ok(_) => {
            ctx.error(Some(&node), "a table needs at least two points", None);
            None
        }
        Err(d) => {
            ctx.diags.push(d.component(ctx.component.id.clone()));
            None
        }
    }
}

/// Exactly one input.
pub(crate) fn single(ctx: &mut Ctx, inputs: Vec<Term>) -> Option<Term> {
    if inputs.len() > 1 {
        let kind = ctx.component.kind.clone();
        ctx.error(
            None,
            format!("{} has one input, not {}", crate::build::article(&kind), inputs.len()),
            Some("sum the signals in a summer first".into()),
        );
        return None;
    }
    inputs.into_iter().next()
}
