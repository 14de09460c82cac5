//! Pot expressions: arithmetic over named parameters, as Table II writes them.
//!
//! ```
//! use patchboard_patch::expr::Expr;
//! let e = Expr::parse("K1*theta_max/(100*K2*x_max)").unwrap();
//! let v = e.eval(&|name: &str| match name {
//!     "K1" => Some(0.6), "theta_max" => Some(35.0), "K2" => Some(110.0), "x_max" => Some(0.002),
//!     _ => None,
//! }).unwrap();
//! assert!((v - 0.9545).abs() < 1e-4);
//! ```
//!
//! Grammar: `+ - * / ^`, unary minus, parentheses, numbers (`3.45e5`), names, `pi`, and the
//! functions `sqrt abs sin cos tan exp ln min max` (angles of sin/cos/tan in degrees, as the
//! steering-gear equations use them).

use std::collections::BTreeSet;
use std::fmt;

#[derive(Debug, Clone, PartialEq)]
pub enum Expr {
    Number(f64),
    Name(String),
    Neg(Box<Expr>),
    Binary(Op, Box<Expr>, Box<Expr>),
    Call(Func, Vec<Expr>),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Op {
    Add,
    Sub,
    Mul,
    Div,
    Pow,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Func {
    Sqrt,
    Abs,
    Sin,
    Cos,
    Tan,
    Exp,
    Ln,
    Min,
    Max,
}

impl Func {
    const ALL: [(&'static str, Func, usize); 9] = [
        ("sqrt", Func::Sqrt, 1),
        ("abs", Func::Abs, 1),
        ("sin", Func::Sin, 1),
        ("cos", Func::Cos, 1),
        ("tan", Func::Tan, 1),
        ("exp", Func::Exp, 1),
        ("ln", Func::Ln, 1),
        ("min", Func::Min, 2),
        ("max", Func::Max, 2),
    ];
}

/// A syntax error, with the 0-based character offset where it was found.
#[derive(Debug, Clone, PartialEq)]
pub struct SyntaxError {
    pub offset: usize,
    pub message: String,
}

impl fmt::Display for SyntaxError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} (at character {})", self.message, self.offset + 1)
    }
}

/// Why an expression could not be evaluated.
#[derive(Debug, Clone, PartialEq)]
pub enum EvalError {
    Unknown(String),
    NotFinite,
}

impl fmt::Display for EvalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EvalError::Unknown(n) => write!(f, "unknown parameter `{n}`"),
            EvalError::NotFinite => write!(f, "the value is not a finite number (division by zero?)"),
        }
    }
}

/// The longest expression read, in characters: Table II's longest is under 60.
pub const MAX_LENGTH: usize = 2_000;
/// The deepest nesting of parentheses, calls, signs and powers. The parser and the evaluation
/// recurse once per level, so a limit keeps a hostile expression off the end of the stack.
pub const MAX_DEPTH: usize = 64;

impl Expr {
    pub fn parse(text: &str) -> Result<Expr, SyntaxError> {
        let chars: Vec<char> = text.chars().collect();
        if chars.len() > MAX_LENGTH {
            return Err(SyntaxError {
                offset: MAX_LENGTH,
                message: format!(
                    "the expression is {} characters long, more than the {MAX_LENGTH} an expression may have",
                    chars.len()
                ),
            });
        }
        let mut p = ExprParser { chars: &chars, pos: 0, depth: 0 };
        let e = p.sum()?;
        p.skip_ws();
        if p.pos < chars.len() {
            return Err(p.error(format!("unexpected `{}`", chars[p.pos])));
        }
        Ok(e)
    }

    /// Every parameter name the expression uses.
    pub fn names(&self) -> BTreeSet<&str> {
        let mut out = BTreeSet::new();
        self.collect(&mut out);
        out
    }

    fn collect<'a>(&'a self, out: &mut BTreeSet<&'a str>) {
        match self {
            Expr::Number(_) => {}
            Expr::Name(n) => {
                out.insert(n);
            }
            Expr::Neg(e) => e.collect(out),
            Expr::Binary(_, a, b) => {
                a.collect(out);
                b.collect(out);
            }
            Expr::Call(_, args) => args.iter().for_each(|a| a.collect(out)),
        }
    }

    pub fn eval(&self, lookup: &dyn Fn(&str) -> Option<f64>) -> Result<f64, EvalError> {
        let v = self.eval_inner(lookup)?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(EvalError::NotFinite)
        }
    }

    fn eval_inner(&self, lookup: &dyn Fn(&str) -> Option<f64>) -> Result<f64, EvalError> {
        Ok(match self {
            Expr::Number(v) => *v,
            Expr::Name(n) if n == "pi" => std::f64::consts::PI,
            Expr::Name(n) => lookup(n).ok_or_else(|| EvalError::Unknown(n.clone()))?,
            Expr::Neg(e) => -e.eval_inner(lookup)?,
            Expr::Binary(op, a, b) => {
                let (a, b) = (a.eval_inner(lookup)?, b.eval_inner(lookup)?);
                match op {
                    Op::Add => a + b,
                    Op::Sub => a - b,
                    Op::Mul => a * b,
                    Op::Div => a / b,
                    Op::Pow => a.powf(b),
                }
            }
            Expr::Call(f, args) => {
                let a = args[0].eval_inner(lookup)?;
                let b = || args[1].eval_inner(lookup);
                match f {
                    Func::Sqrt => a.sqrt(),
                    Func::Abs => a.abs(),
                    Func::Sin => a.to_radians().sin(),
                    Func::Cos => a.to_radians().cos(),
                    Func::Tan => a.to_radians().tan(),
                    Func::Exp => a.exp(),
                    Func::Ln => a.ln(),
                    Func::Min => a.min(b()?),
                    Func::Max => a.max(b()?),
                }
            }
        })
    }
}

struct ExprParser<'a> {
    chars: &'a [char],
    pos: usize,
    /// How many parentheses, calls, signs and powers the parser is inside.
    depth: usize,
}

impl ExprParser<'_> {
    fn error(&self, message: String) -> SyntaxError {
        SyntaxError { offset: self.pos, message }
    }

    /// Parses one nested part with `f`, refusing nesting beyond [`MAX_DEPTH`].
    fn nested(&mut self, f: impl FnOnce(&mut Self) -> Result<Expr, SyntaxError>) -> Result<Expr, SyntaxError> {
        if self.depth >= MAX_DEPTH {
            return Err(self.error(format!(
                "the expression nests more than {MAX_DEPTH} levels deep (parentheses, calls, signs, powers)"
            )));
        }
        self.depth += 1;
        let e = f(self);
        self.depth -= 1;
        e
    }

    fn skip_ws(&mut self) {
        while self.chars.get(self.pos).is_some_and(|c| c.is_whitespace()) {
            self.pos += 1;
        }
    }

    fn peek(&mut self) -> Option<char> {
        self.skip_ws();
        self.chars.get(self.pos).copied()
    }

    fn sum(&mut self) -> Result<Expr, SyntaxError> {
        let mut e = self.product()?;
        while let Some(c @ ('+' | '-')) = self.peek() {
            self.pos += 1;
            let op = if c == '+' { Op::Add } else { Op::Sub };
            e = Expr::Binary(op, Box::new(e), Box::new(self.product()?));
        }
        Ok(e)
    }

    fn product(&mut self) -> Result<Expr, SyntaxError> {
        let mut e = self.unary()?;
        while let Some(c @ ('*' | '/' | '·')) = self.peek() {
            self.pos += 1;
            let op = if c == '/' { Op::Div } else { Op::Mul };
            e = Expr::Binary(op, Box::new(e), Box::new(self.unary()?));
        }
        Ok(e)
    }

    fn unary(&mut self) -> Result<Expr, SyntaxError> {
        match self.peek() {
            Some('-') => self.nested(|p| {
                p.pos += 1;
                Ok(Expr::Neg(Box::new(p.unary()?)))
            }),
            Some('+') => self.nested(|p| {
                p.pos += 1;
                p.unary()
            }),
            _ => self.power(),
        }
    }

    fn power(&mut self) -> Result<Expr, SyntaxError> {
        let base = self.primary()?;
        if self.peek() == Some('^') {
            let exp = self.nested(|p| {
                p.pos += 1;
                p.unary()
            })?;
            return Ok(Expr::Binary(Op::Pow, Box::new(base), Box::new(exp)));
        }
        Ok(base)
    }

    fn primary(&mut self) -> Result<Expr, SyntaxError> {
        match self.peek() {
            None => Err(self.error("the expression ends where a value was expected".into())),
            Some('(') => self.nested(|p| {
                p.pos += 1;
                let e = p.sum()?;
                if p.peek() != Some(')') {
                    return Err(p.error("missing `)`".into()));
                }
                p.pos += 1;
                Ok(e)
            }),
            Some(c) if c.is_ascii_digit() || c == '.' => self.number(),
            Some(c) if c.is_alphabetic() || c == '_' => self.name_or_call(),
            Some(c) => Err(self.error(format!("unexpected `{c}` where a value was expected"))),
        }
    }

    fn number(&mut self) -> Result<Expr, SyntaxError> {
        let start = self.pos;
        let at = |p: usize| self.chars.get(p).copied();
        let mut end = start;
        while at(end).is_some_and(|c| c.is_ascii_digit() || c == '.') {
            end += 1;
        }
        if matches!(at(end), Some('e' | 'E')) {
            let mut e = end + 1;
            if matches!(at(e), Some('+' | '-')) {
                e += 1;
            }
            if at(e).is_some_and(|c| c.is_ascii_digit()) {
                end = e;
                while at(end).is_some_and(|c| c.is_ascii_digit()) {
                    end += 1;
                }
            }
        }
        let text: String = self.chars[start..end].iter().collect();
        let v = text.parse::<f64>().map_err(|_| self.error(format!("`{text}` is not a number")))?;
        self.pos = end;
        Ok(Expr::Number(v))
    }

    fn name_or_call(&mut self) -> Result<Expr, SyntaxError> {
        let start = self.pos;
        while self.chars.get(self.pos).is_some_and(|c| c.is_alphanumeric() || *c == '_') {
            self.pos += 1;
        }
        let name: String = self.chars[start..self.pos].iter().collect();
        if self.peek() != Some('(') {
            return Ok(Expr::Name(name));
        }
        let Some(&(_, func, arity)) = Func::ALL.iter().find(|(n, _, _)| *n == name) else {
            self.pos = start;
            let known: Vec<&str> = Func::ALL.iter().map(|(n, _, _)| *n).collect();
            return Err(self.error(format!("unknown function `{name}` (known: {})", known.join(", "))));
        };
        self.pos += 1;
        let mut args = vec![self.nested(Self::sum)?];
        while self.peek() == Some(',') {
            self.pos += 1;
            args.push(self.nested(Self::sum)?);
        }
        if self.peek() != Some(')') {
            return Err(self.error(format!("missing `)` after the arguments of `{name}`")));
        }
        self.pos += 1;
        if args.len() != arity {
            return Err(SyntaxError {
                offset: start,
                message: format!("`{name}` takes {arity} argument(s), not {}", args.len()),
            });
        }
        Ok(Expr::Call(func, args))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eval(s: &str) -> f64 {
        Expr::parse(s).unwrap().eval(&|n| (n == "x").then_some(2.0)).unwrap()
    }

    #[test]
    fn precedence_and_functions() {
        assert_eq!(eval("1 + 2*3"), 7.0);
        assert_eq!(eval("-x^2"), -4.0);
        assert_eq!(eval("2^3^2"), 512.0);
        assert_eq!(eval("(1+2)/3"), 1.0);
        assert_eq!(eval("3.45e5 / 1e5"), 3.45);
        assert!((eval("sqrt(x)*sqrt(2)") - 2.0).abs() < 1e-12);
        assert!((eval("pi/180*57.29577951") - 1.0).abs() < 1e-9);
        assert!((eval("cos(60)") - 0.5).abs() < 1e-12);
        assert_eq!(eval("max(x, 3)"), 3.0);
    }

    #[test]
    fn errors_point_at_the_problem() {
        let e = Expr::parse("K1*(theta_max").unwrap_err();
        assert!(e.message.contains("missing `)`"), "{e}");
        let e = Expr::parse("K1**2").unwrap_err();
        assert_eq!(e.offset, 3);
        let e = Expr::parse("sqr(2)").unwrap_err();
        assert!(e.message.contains("unknown function `sqr`"));
        let e = Expr::parse("").unwrap_err();
        assert!(e.message.contains("ends"));
    }

    #[test]
    fn unknown_names_are_reported() {
        let e = Expr::parse("K1/K99").unwrap();
        assert_eq!(e.names().into_iter().collect::<Vec<_>>(), vec!["K1", "K99"]);
        assert_eq!(e.eval(&|_| Some(1.0)), Ok(1.0));
        assert_eq!(e.eval(&|n| (n == "K1").then_some(1.0)), Err(EvalError::Unknown("K99".into())));
        assert_eq!(Expr::parse("1/0").unwrap().eval(&|_| None), Err(EvalError::NotFinite));
    }

    #[test]
    fn deep_or_long_expressions_are_refused_not_overflowed() {
        let nested = |n: usize| format!("{}1{}", "(".repeat(n), ")".repeat(n));
        assert_eq!(eval(&nested(MAX_DEPTH - 1)), 1.0);
        for text in [nested(500), "-".repeat(1_000) + "1", vec!["2"; 500].join("^"), "sqrt(".repeat(300) + "1"] {
            let e = Expr::parse(&text).unwrap_err();
            assert!(e.message.contains("more than 64 levels deep"), "{e}");
        }
        for text in [nested(10_000), "-".repeat(100_000) + "1", vec!["2"; 100_000].join("^")] {
            assert!(Expr::parse(&text).unwrap_err().message.contains("characters long"));
        }
        let e = Expr::parse(&vec!["1"; 200_000].join("+")).unwrap_err();
        assert!(e.message.contains("399999 characters long"), "{e}");
        assert_eq!(eval(&vec!["1"; MAX_LENGTH / 2].join("+")), (MAX_LENGTH / 2) as f64);
        let e = Expr::parse(&nested(MAX_DEPTH + 1)).unwrap_err();
        assert_eq!(e.offset, MAX_DEPTH, "located at the first parenthesis too many");
    }
}
