//! The scaling report: every amplifier's peak |output| over a run, in machine units, and the
//! rescaling an analog programmer would make of it.
//!
//! An amplifier is well scaled when its peak stays within full scale (±1) and uses at least a
//! tenth of it. One that overloads is scaled down, one that idles below 10 % is scaled up, by
//! the factor of the 1-2-5 series that brings its peak nearest half of full scale (never above
//! 0.9): the gains into it (and an integrator's IC) are divided by that factor and what reads
//! it multiplied by it, so the problem's equations stay as they were. Pots and unit inverters
//! are folded into gains, so they are not amplifiers of the program: a pot cannot overload,
//! and a unit inverter's |value| is its input's, which the report says beside it. Nothing here
//! does I/O (the commands print and write it).

use crate::{Input, Machine, Run};
use serde_json::{json, Value};
use std::collections::HashMap;
use std::fmt::Write;

/// What a programmer makes of one amplifier's peak.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Verdict {
    /// Beyond full scale: divide its scale by `factor`.
    Overloads {
        factor: f64,
    },
    /// Below a tenth of full scale: a gain of `factor` more would use it.
    Unused {
        factor: f64,
    },
    Fine,
    /// Never left 0 in this run.
    Idle,
    /// Its output became NaN or went beyond 10⁶: no rescaling mends that.
    Diverged,
}

/// One amplifier's peak and verdict.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub component: String,
    pub kind: String,
    /// Largest |output|, machine units, and when (problem time, s).
    pub peak: f64,
    pub at: f64,
    pub verdict: Verdict,
}

/// A unit inverter folded into the gains it feeds: its |value| is its input's.
#[derive(Debug, Clone, PartialEq)]
pub struct Folded {
    pub component: String,
    pub kind: String,
    /// The amplifier it follows, the gain between (pots and unit gains), and so its peak.
    pub follows: String,
    pub gain: f64,
    pub peak: Option<(f64, f64)>,
}

/// The whole report of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    pub title: String,
    pub simulated: f64,
    pub halted: bool,
    /// Where the solution left every sane range: (t, integrator).
    pub diverged: Option<(f64, String)>,
    pub rows: Vec<Row>,
    pub folded: Vec<Folded>,
    /// Summers held within their limits: they cannot overload.
    pub bounded: Vec<String>,
}

/// The factor of the 1-2-5 series that brings `peak` nearest 0.5 (geometrically) without
/// going above 0.9.
pub fn rescale(peak: f64) -> f64 {
    series(peak).0
}

/// That factor and its inverse, each the exact decimal (`0.2` and `5`, not `4.999…`).
fn series(peak: f64) -> (f64, f64) {
    let decimal = |m: u32, e: i32| format!("{m}e{e}").parse::<f64>().expect("a number");
    let mut best = (1.0, 1.0);
    let mut miss = f64::INFINITY;
    for e in -9..=9 {
        for (m, inverse) in [(1, decimal(1, -e)), (2, decimal(5, -e - 1)), (5, decimal(2, -e - 1))] {
            let f = decimal(m, e);
            let miss_f = (peak * f / 0.5).ln().abs();
            if peak * f <= 0.9 && miss_f < miss {
                (best, miss) = ((f, inverse), miss_f);
            }
        }
    }
    best
}

fn verdict(peak: f64) -> Verdict {
    if peak.is_nan() || peak > 1e6 {
        Verdict::Diverged
    } else if peak > crate::overload::LAMP {
        Verdict::Overloads { factor: series(peak).1 }
    } else if peak == 0.0 {
        Verdict::Idle
    } else if peak < 0.1 {
        Verdict::Unused { factor: rescale(peak) }
    } else {
        Verdict::Fine
    }
}

/// The report of `run` (made with `RunConfig { peaks: true, .. }`) on `machine`.
pub fn report(machine: &Machine, run: &Run, title: &str) -> Report {
    let rows: Vec<Row> = run
        .peaks
        .iter()
        .map(|p| Row {
            component: p.component.clone(),
            kind: p.kind.clone(),
            peak: p.peak,
            at: p.at,
            verdict: verdict(p.peak),
        })
        .collect();
    let peaks: HashMap<&str, (f64, f64)> = rows.iter().map(|r| (r.component.as_str(), (r.peak, r.at))).collect();
    let pots: HashMap<String, f64> = machine.pot_settings().into_iter().collect();
    let patch = machine.patch();
    let mut folded = Vec::new();
    let mut bounded = Vec::new();
    for c in &patch.components {
        if peaks.contains_key(c.id.as_str()) || !matches!(c.kind.as_str(), "summer" | "inverter") {
            continue;
        }
        if c.field("limits").is_some() {
            bounded.push(c.id.clone());
            continue;
        }
        // Follow the wire back through pots and unit inverters to what is computed.
        let (mut from, mut gain) = (c.id.clone(), 1.0);
        for _ in 0..patch.components.len() {
            let Some(next) = patch.component(&from) else { break };
            let Some(input) = single_input(next) else { break };
            let setting = if next.kind == "pot" { pots.get(&next.id).copied().unwrap_or(1.0) } else { 1.0 };
            gain *= input.gain.abs() * setting;
            from = input.source;
            let passes = patch.component(&from).is_some_and(|n| n.kind == "pot" || n.kind == "inverter");
            if peaks.contains_key(from.as_str()) || !passes && !is_folded_summer(patch.component(&from), &peaks) {
                break;
            }
        }
        let peak = peaks.get(from.as_str()).map(|&(p, at)| (gain * p, at));
        folded.push(Folded { component: c.id.clone(), kind: c.kind.clone(), follows: from, gain, peak });
    }
    Report {
        title: title.to_string(),
        simulated: run.simulated,
        halted: run.halted,
        diverged: run.diverged.as_ref().map(|d| (d.t, d.component.clone())),
        rows,
        folded,
        bounded,
    }
}

fn single_input(c: &patchboard_patch::Component) -> Option<Input> {
    let node = match (c.field("input"), c.field("inputs")) {
        (Some(n), None) => n,
        (None, Some(n)) => match n.as_seq() {
            Some([one]) => one,
            Some(_) => return None,
            None => n,
        },
        _ => return None,
    };
    Input::parse(node).ok()
}

fn is_folded_summer(c: Option<&patchboard_patch::Component>, peaks: &HashMap<&str, (f64, f64)>) -> bool {
    c.is_some_and(|c| {
        c.kind == "summer"
            && !peaks.contains_key(c.id.as_str())
            && c.field("limits").is_none()
            && single_input(c).is_some()
    })
}

/// How the gains into a component of `kind` are scaled by `k` ("divide … by", "multiply … by").
fn into(kind: &str, verb: &str, k: &str) -> String {
    match kind {
        "integrator" => format!("{verb} the gains into it and its IC by {k}"),
        "multiplier" => format!("{verb} one of its inputs by {k}"),
        "divider" => format!("{verb} its numerator by {k}"),
        "function" | "sin" | "cos" => format!("{verb} its function's values by {k}"),
        "summer" | "inverter" => format!("{verb} the gains into it by {k}"),
        _ => format!("it passes what feeds it: {verb} that by {k}"),
    }
}

impl Row {
    /// What a programmer would do: "fine", "overloads — halve its scale: …".
    pub fn advice(&self) -> String {
        let n = |f: f64| format!("{}", f);
        match self.verdict {
            Verdict::Fine => "fine".into(),
            Verdict::Idle => "never leaves 0 in this run: nothing to scale it by".into(),
            Verdict::Diverged => {
                "its output left every range (NaN or beyond 10⁶): the program diverged, which no rescaling mends".into()
            }
            Verdict::Overloads { factor: 2.0 } => {
                format!("overloads — halve its scale: {} and double what reads it", into(&self.kind, "divide", "2"))
            }
            Verdict::Overloads { factor } => format!(
                "overloads — scale it down by {0}: {1} and multiply what reads it by {0}",
                n(factor),
                into(&self.kind, "divide", &n(factor))
            ),
            Verdict::Unused { factor } => format!(
                "under 10 % of its range — a gain of {0} more would use it: {1} and divide what reads it by {0}",
                n(factor),
                into(&self.kind, "multiply", &n(factor))
            ),
        }
    }

    fn status(&self) -> &'static str {
        match self.verdict {
            Verdict::Overloads { .. } => "overloads",
            Verdict::Unused { .. } => "under_10_percent",
            Verdict::Fine => "fine",
            Verdict::Idle => "idle",
            Verdict::Diverged => "diverged",
        }
    }

    fn factor(&self) -> Option<f64> {
        match self.verdict {
            Verdict::Overloads { factor } => Some(factor),
            Verdict::Unused { factor } => Some(factor),
            _ => None,
        }
    }
}

impl Report {
    fn count(&self, status: &str) -> usize {
        self.rows.iter().filter(|r| r.status() == status).count()
    }

    /// The report as printed: the overloads first, then the amplifiers under 10 %, then the
    /// rest, each in the patch's order.
    pub fn text(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "scaling: every amplifier's peak |output| over {:.3} s, in machine units (full scale ±1)",
            self.simulated
        );
        if let Some((t, c)) = &self.diverged {
            let _ = writeln!(
                s,
                "  the run diverged at t = {t:.4} s (`{c}`): the peaks below come from that, not from the scaling"
            );
        } else if self.halted {
            let _ = writeln!(s, "  the run halted at t = {:.4} s: the peaks are those up to then", self.simulated);
        }
        let over = self.count("overloads");
        if over >= 3 && 2 * over >= self.rows.len() && self.diverged.is_none() {
            let _ = writeln!(
                s,
                "  {over} of {} amplifiers overload: that reads as an unstable program (a sign or a gain wrong), \
                 not as scaling; rescaling would only hide it",
                self.rows.len()
            );
        }
        let ids = self.rows.iter().map(|r| &r.component).chain(self.folded.iter().map(|f| &f.component));
        let id_w = ids.map(|id| id.chars().count()).max().unwrap_or(0);
        let kinds = self.rows.iter().map(|r| &r.kind).chain(self.folded.iter().map(|f| &f.kind));
        let kind_w = kinds.map(|k| k.chars().count()).max().unwrap_or(0);
        for status in ["diverged", "overloads", "under_10_percent", "fine", "idle"] {
            for r in self.rows.iter().filter(|r| r.status() == status) {
                let _ = writeln!(
                    s,
                    "  {:<id_w$}  {:<kind_w$}  peaks at {:.4} at t = {:>8.4} s: {}",
                    r.component,
                    r.kind,
                    r.peak,
                    r.at,
                    r.advice()
                );
            }
        }
        if !self.folded.is_empty() {
            let _ = writeln!(
                s,
                "  folded into gains, not amplifiers of the program (a unit inverter's |value| is its input's):"
            );
        }
        for f in &self.folded {
            let input = match f.gain {
                1.0 => format!("`{}`", f.follows),
                g => format!("{} × `{}`", fmt_gain(g), f.follows),
            };
            let _ = match f.peak {
                Some((p, at)) => writeln!(
                    s,
                    "  {:<id_w$}  {:<kind_w$}  peaks at {p:.4} at t = {at:>8.4} s: as {input}",
                    f.component, f.kind
                ),
                None => writeln!(s, "  {:<id_w$}  {:<kind_w$}  as {input}", f.component, f.kind),
            };
        }
        if !self.bounded.is_empty() {
            let _ = writeln!(s, "  held within their limits, so they cannot overload: {}", self.bounded.join(", "));
        }
        let _ = writeln!(
            s,
            "  {} amplifiers: {} overload, {} under 10 % of their range, {} fine{}{}",
            self.rows.len(),
            self.count("overloads"),
            self.count("under_10_percent"),
            self.count("fine"),
            match self.count("idle") {
                0 => String::new(),
                n => format!(", {n} idle"),
            },
            match self.count("diverged") {
                0 => String::new(),
                n => format!(", {n} diverged"),
            },
        );
        s
    }

    /// The same report as JSON.
    pub fn json(&self) -> Value {
        let num = |v: f64| if v.is_finite() { json!(v) } else { Value::Null };
        json!({
            "title": self.title,
            "simulated": self.simulated,
            "halted": self.halted,
            "diverged": self.diverged.as_ref().map(|(t, c)| json!({"t": t, "component": c})),
            "amplifiers": self.rows.iter().map(|r| json!({
                "component": r.component,
                "kind": r.kind,
                "peak": num(r.peak),
                "at": r.at,
                "status": r.status(),
                "factor": r.factor(),
                "advice": r.advice(),
            })).collect::<Vec<_>>(),
            "folded": self.folded.iter().map(|f| json!({
                "component": f.component,
                "kind": f.kind,
                "follows": f.follows,
                "gain": f.gain,
                "peak": f.peak.map(|(p, _)| num(p)),
                "at": f.peak.map(|(_, at)| at),
            })).collect::<Vec<_>>(),
            "bounded": self.bounded,
            "counts": {
                "amplifiers": self.rows.len(),
                "overloads": self.count("overloads"),
                "under_10_percent": self.count("under_10_percent"),
                "fine": self.count("fine"),
                "idle": self.count("idle"),
                "diverged": self.count("diverged"),
            },
        })
    }
}

fn fmt_gain(g: f64) -> String {
    format!("{}", (g * 1e4).round() / 1e4)
}
