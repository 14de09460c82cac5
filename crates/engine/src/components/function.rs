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

use super::{Block, Term};
use crate::build::{Ctx, Input};

#[derive(Debug, Clone, PartialEq)]
pub enum Function {
    Abs,
    Sign,
    SqrtAbs,
    SignedSqrt,
    XAbsX,
    Square,
    Table(Vec<(f64, f64)>),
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
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct FunctionGenerator<S> {
    pub input: S,
    pub function: Function,
}

impl FunctionGenerator<Term> {
    #[inline(always)]
    pub fn eval(&self, v: &[f64]) -> f64 {
        self.function.apply(self.input.read(v))
    }
}

const NAMES: &[&str] = &["abs", "sign", "sqrt_abs", "signed_sqrt", "x_abs_x", "square", "table"];

pub fn build(ctx: &mut Ctx) -> Option<Block<Input>> {
    ctx.keys(&["input", "function", "points", "description"]);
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
    Some(Block::Function(FunctionGenerator { input, function }))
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
pub(crate) fn single(ctx: &mut Ctx, inputs: Vec<Input>) -> Option<Input> {
    if inputs.len() > 1 {
        let kind = ctx.component.kind.clone();
        ctx.error(
            None,
            format!("a `{kind}` has one input, not {}", inputs.len()),
            Some("sum the signals in a summer first".into()),
        );
        return None;
    }
    inputs.into_iter().next()
}
