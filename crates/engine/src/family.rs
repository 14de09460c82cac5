//! A family of settings, as `patchboard sweep --vary` asks for one: each `Vary` a name and
//! the values it takes, several making a grid (the first outermost), each member labelled and
//! given a file stem of safe characters.

use crate::recorder::shortest;

/// More members than this is taken for a mistake in the ranges.
pub const MAX_MEMBERS: usize = 10_000;

/// One `--vary`: a name and the values it takes.
#[derive(Debug, Clone, PartialEq)]
pub struct Vary {
    pub name: String,
    pub values: Vec<f64>,
}

/// Reads `NAME=LO:HI:N` (N values evenly from LO to HI) or `NAME=V1,V2,…`.
pub fn parse_vary(spec: &str) -> Result<Vary, String> {
    let form = "write it as NAME=LO:HI:N (N values from LO to HI) or NAME=V1,V2,…";
    let Some((name, values)) = spec.split_once('=').map(|(n, v)| (n.trim(), v.trim())) else {
        return Err(format!("`{spec}`: {form}"));
    };
    if name.is_empty() {
        return Err(format!("`{spec}` names nothing: {form}"));
    }
    let number = |s: &str| {
        s.trim().parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| format!("`{}` is not a number", s.trim()))
    };
    let values = if values.contains(':') {
        let parts: Vec<&str> = values.split(':').collect();
        let [lo, hi, n] = parts[..] else {
            return Err(format!("`{values}` has {} parts: a range is LO:HI:N, e.g. {name}=0:0.12:7", parts.len()));
        };
        let (lo, hi) = (number(lo)?, number(hi)?);
        let n: usize =
            n.trim().parse().ok().filter(|&n| n >= 2).ok_or_else(|| {
                format!("N = `{}` must be a whole number of at least 2 (the ends are members)", n.trim())
            })?;
        if lo >= hi {
            return Err(format!("LO = {lo} must be below HI = {hi}"));
        }
        if n > MAX_MEMBERS {
            return Err(format!("N = {n} is more than {MAX_MEMBERS} members"));
        }
        // Each value read back from 12 significant digits, so 0.03 is 0.03 and not 0.030000000000000002.
        (0..n)
            .map(|i| if i + 1 == n { hi } else { snap(lo + (hi - lo) * i as f64 / (n - 1) as f64) })
            .collect::<Vec<f64>>()
    } else {
        let v =
            values.split(',').map(number).collect::<Result<Vec<f64>, String>>().map_err(|e| format!("{e}: {form}"))?;
        if v.len() < 2 {
            return Err(format!(
                "`{values}` is one value: a sweep needs two or more (for one, use --set {name}={values})"
            ));
        }
        for (i, x) in v.iter().enumerate() {
            if v[..i].contains(x) {
                return Err(format!("{} is given twice", shortest(*x)));
            }
        }
        v
    };
    Ok(Vary { name: name.to_string(), values })
}

fn snap(v: f64) -> f64 {
    format!("{v:.11e}").parse().unwrap_or(v)
}

/// Every combination of the values, the first `Vary` outermost.
pub fn grid(varies: &[Vary]) -> Vec<Vec<f64>> {
    varies.iter().fold(vec![Vec::new()], |acc, v| {
        acc.iter()
            .flat_map(|head| {
                v.values.iter().map(move |x| {
                    let mut m = head.clone();
                    m.push(*x);
                    m
                })
            })
            .collect()
    })
}

/// `a33=0.04` or `a33=0.04 zeta=0.2`: the member's legend and table label.
pub fn label(varies: &[Vary], values: &[f64]) -> String {
    varies.iter().zip(values).map(|(v, x)| format!("{}={}", v.name, shortest(*x))).collect::<Vec<_>>().join(" ")
}

/// A file name from a member's values, in safe characters only: `a33_0.04__zeta_0.2`.
pub fn file_stem(varies: &[Vary], values: &[f64]) -> String {
    let safe = |s: &str| -> String {
        s.chars().map(|c| if c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '+') { c } else { '_' }).collect()
    };
    varies
        .iter()
        .zip(values)
        .map(|(v, x)| format!("{}_{}", safe(&v.name), safe(&shortest(*x))))
        .collect::<Vec<_>>()
        .join("__")
}
