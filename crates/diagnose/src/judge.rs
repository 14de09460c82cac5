//! The verdict held to what the recordings say, not only to what the catalogue offers.
//!
//! An effect found is a cause only when the patch extended with it predicts the held-out runs
//! better by a practical margin (what it buys, √(before² − after²), at least the minor share of
//! the noise): a fall of BIC that worsens the prediction is no finding. When no explanation
//! buys that much, or the best leaves a residual well above the noise whose structure says a
//! systematic effect remains, the verdict is *not explained*: the catalogue lacks the cause,
//! and what it found are named only as candidates, with where the residual concentrates.

use crate::diagnosis::Finding;
use crate::diagnosis::Verdict;
use crate::fit::mean;
use crate::nuisance::Context;
use crate::nuisance::Residuals;
use crate::reading::Prediction;
use crate::symptoms;
use std::collections::BTreeMap;

/// A residual is structured, not noise, when its lag-1 autocorrelation is above this: white
/// noise gives about 0 (±2/√N), a missing effect's slow residual near 1.
pub const STRUCTURED: f64 = 0.5;
/// …and it is well above the noise beyond this multiple of it (in-sample RMS).
pub const ABOVE_NOISE: f64 = 2.0;

pub use crate::diagnosis::Unexplained;

/// The lag-1 autocorrelation and RMS of each channel's residual, runs pooled.
pub fn structure(res: &Residuals) -> BTreeMap<String, (f64, f64)> {
    let mut acc: BTreeMap<String, (f64, f64, f64, usize)> = BTreeMap::new();
    for (_, c, r) in &res.parts {
        let e = acc.entry(c.clone()).or_default();
        let mean = r.iter().sum::<f64>() / r.len().max(1) as f64;
        e.0 += r.windows(2).map(|w| (w[0] - mean) * (w[1] - mean)).sum::<f64>();
        e.1 += r.iter().map(|x| (x - mean).powi(2)).sum::<f64>();
        e.2 += r.iter().map(|x| x * x).sum::<f64>();
        e.3 += r.len();
    }
    acc.into_iter()
        .map(|(c, (num, den, sq, n))| {
            let rho = if den > 0.0 { num / den } else { 0.0 };
            (c, (rho, (sq / n.max(1) as f64).sqrt()))
        })
        .collect()
}

/// What the held-out runs say of the effects: the RMS of the held-out error they remove, in
/// units of the noise (negative when they make it worse).
pub fn bought(before: &BTreeMap<String, f64>, after: &BTreeMap<String, f64>, sigma: f64) -> f64 {
    let (b, a) = (mean(before), mean(after));
    let d = b * b - a * a;
    d.signum() * d.abs().sqrt() / sigma.max(1e-12)
}

/// Whether a validation error `a` beats `b` by the practical margin: what it removes in
/// quadrature, √(b² − a²), at least the minor share of `b` (with the default 0.15, `a` at most
/// 0.989·b). On runs no fit saw, a gain is not what a parameter absorbs of the noise.
pub fn better_out_of_sample(a: f64, b: f64, minor: f64) -> bool {
    a.is_finite() && b.is_finite() && a < b && (b * b - a * a).sqrt() >= minor * b
}

/// The residual's story at the explanation (`pred`): the channel most above its noise, when it
/// is well above and structured.
pub fn residual_left(ctx: Context, pred: &[Prediction], noise: &BTreeMap<String, f64>) -> Option<Unexplained> {
    let res = ctx.residuals(pred);
    let (channel, (rho, left), n) = structure(&res)
        .into_iter()
        .map(|(c, s)| {
            let n = noise.get(&c).copied().unwrap_or(0.0).max(1e-6);
            (c, s, n)
        })
        .max_by(|a, b| (a.1 .1 / a.2).total_cmp(&(b.1 .1 / b.2)))?;
    if !(left > ABOVE_NOISE * n && rho > STRUCTURED) {
        return None;
    }
    let phase = symptoms::analyse(ctx, pred, &BTreeMap::new())
        .into_iter()
        .find(|s| s.channel == channel)
        .and_then(|s| s.by_phase.into_iter().max_by(|a, b| a.1.total_cmp(&b.1)));
    Some(Unexplained {
        channel,
        left,
        noise: n,
        phase,
        autocorrelation: rho,
        candidates: Vec::new(),
        reason: String::new(),
    })
}

/// The verdict: the effects kept as causes, or none and why, given what they buy held out
/// (`bought`, σ), the residual they leave (`left`, when well above the noise and structured)
/// and whether two explanations tie.
pub fn verdict(
    causes: &mut Vec<Finding>,
    bought: f64,
    minor: f64,
    left: Option<Unexplained>,
    at_bound: &[String],
    tie: bool,
    nearest: &[String],
) -> (Verdict, Option<Unexplained>) {
    let mut candidates: Vec<String> = causes.iter().map(|f| f.hypothesis.id.clone()).collect();
    for n in nearest {
        if candidates.len() >= 4 {
            break;
        }
        if !candidates.contains(n) {
            candidates.push(n.clone());
        }
    }
    if !causes.is_empty() && bought < minor {
        // A fall of BIC that does not carry over to the runs held out is no finding.
        causes.clear();
        let reason = format!(
            "the extended patch would predict the held-out runs {} ({:+.2} σ of the noise), so the effects it fits are candidates, not causes",
            if bought < 0.0 { "worse" } else { "no better by a practical margin" },
            bought
        );
        return match left {
            Some(u) => (Verdict::Unexplained, Some(Unexplained { candidates, reason, ..u })),
            None => (Verdict::Consistent, None),
        };
    }
    match left {
        Some(u) => {
            let reason = if causes.is_empty() {
                "no hypothesis of the catalogue takes the structure out of the residual".to_string()
            } else if !at_bound.is_empty() {
                format!(
                    "the best explanation leaves a structured residual well above the noise, and {}: the catalogue's range, or its form, is the likely limit",
                    at_bound.join(", ")
                )
            } else {
                "the best explanation leaves a structured residual well above the noise: a systematic effect remains that the catalogue does not have in this form".to_string()
            };
            causes.clear();
            (Verdict::Unexplained, Some(Unexplained { candidates, reason, ..u }))
        }
        None if causes.is_empty() => (Verdict::Consistent, None),
        None if tie => (Verdict::Ambiguous, None),
        None => (Verdict::Discrepancy, None),
    }
}

/// The ranked explanations that score better by BIC than the verdict's first cause (or, with
/// none, better than the patch as it is by the threshold) and that the verdict does not name,
/// each with the criterion it failed: the verdict follows the ranking or says why not.
pub fn passed_over(
    ranked: &[crate::diagnosis::Ranked],
    named: &[String],
    baseline_holdout: f64,
    threshold: f64,
) -> Vec<(String, String)> {
    let lead = ranked.iter().find(|r| named.first() == Some(&r.hypothesis.id)).map(|r| r.fit.bic);
    ranked
        .iter()
        .filter(|r| !named.contains(&r.hypothesis.id) && r.delta_bic < -threshold)
        .filter(|r| lead.is_none_or(|b| r.fit.bic < b))
        .map(|r| (r.hypothesis.id.clone(), why_not(r, baseline_holdout)))
        .collect()
}

fn why_not(r: &crate::diagnosis::Ranked, baseline_holdout: f64) -> String {
    let sig = crate::numbers::sig;
    let params = r.hypothesis.params.iter().zip(&r.fit.values).zip(&r.fit.intervals);
    for ((p, v), (lo, hi)) in params {
        if lo.is_infinite() && hi.is_infinite() {
            return format!(
                "its {} = {} is not fixed by the recordings (its interval spans its range), and it does not predict the validation runs better: it cannot be told from absent",
                p.symbol,
                sig(*v)
            );
        }
        if !(lo.is_finite() && hi.is_finite()) {
            return "it was only scanned, not refined (only the best of the catalogue and of the pots by their scans are fitted: `refined`, `refined_pots`), so it has no interval"
                .into();
        }
        if *lo <= p.neutral && p.neutral <= *hi {
            return format!(
                "its {} = {} has an interval ({} … {}) that holds the neutral {}: it cannot be told from absent",
                p.symbol,
                sig(*v),
                sig(*lo),
                sig(*hi),
                sig(p.neutral)
            );
        }
        let span = (p.hi - p.lo).abs().max(1e-300);
        if (v - p.lo).abs() <= 1e-3 * span || (p.hi - v).abs() <= 1e-3 * span {
            return format!(
                "its {} = {} sits on the end of its declared range [{}, {}]",
                p.symbol,
                sig(*v),
                sig(p.lo),
                sig(p.hi)
            );
        }
    }
    if r.holdout >= baseline_holdout {
        return format!(
            "it predicts the held-out runs no better than the patch as it is ({:.2} % against {:.2} %)",
            100.0 * r.holdout,
            100.0 * baseline_holdout
        );
    }
    "alone it scores better, but the effects chosen together explain the recordings better, and it adds nothing to them"
        .into()
}

/// An offset or a drift beyond this fraction of full scale is more than a rig plausibly
/// carries: it may be absorbing physics.
pub const PLAUSIBLE: f64 = 0.05;

/// The nuisances found beyond what a rig plausibly carries, in words: offsets above 5 % of a
/// channel's full scale, drifts that move it more than that over their run.
pub fn implausible(
    found: &crate::nuisance::Found,
    runs: &[crate::recordings::Measured],
    scales: &crate::nuisance::Scales,
) -> Vec<String> {
    let sig = crate::numbers::sig;
    // The largest in size of values one a run (or one for every run), and which run's it is.
    let largest = |xs: Vec<f64>| {
        let i = (0..xs.len()).max_by(|&a, &b| xs[a].abs().total_cmp(&xs[b].abs())).unwrap_or(0);
        let run = match runs.get(i) {
            Some(r) if xs.len() == runs.len() && runs.len() > 1 => format!("run {}", r.name),
            _ => String::new(),
        };
        (xs.get(i).copied().unwrap_or(0.0), run)
    };
    let mut out = Vec::new();
    for (c, o) in &found.offsets {
        let fs = scales.get(c).copied().unwrap_or(1.0);
        let (worst, run) = largest(o.clone());
        if worst.abs() > PLAUSIBLE * fs {
            let run = if run.is_empty() { run } else { format!(" in {run}") };
            out.push(format!(
                "an offset of {} on {c}{run} ({:.1} % of full scale)",
                sig(worst),
                100.0 * worst.abs() / fs
            ));
        }
    }
    for (c, d) in &found.drifts {
        let fs = scales.get(c).copied().unwrap_or(1.0);
        let moved = d.iter().zip(runs).map(|(rate, r)| rate * (r.t_end() - r.t.first().copied().unwrap_or(0.0)));
        let (worst, run) = largest(moved.collect());
        if worst.abs() > PLAUSIBLE * fs {
            let run = if run.is_empty() { "the run".to_string() } else { run };
            out.push(format!(
                "a drift on {c} of {} over {run} ({:.1} % of full scale)",
                sig(worst),
                100.0 * worst.abs() / fs
            ));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::manifest::{Role, RunSpec};
    use crate::nuisance::Found;
    use crate::recordings::Measured;
    use patchboard_patch::Location;
    use std::collections::BTreeMap;
    use std::path::{Path, PathBuf};

    fn run(name: &str, seconds: f64) -> Measured {
        let location = Location::file_start(Path::new("recordings.yaml"));
        let spec = RunSpec {
            name: name.into(),
            file: None,
            inputs: Vec::new(),
            duration: None,
            role: Role::Estimation,
            location,
        };
        let t = vec![0.0, seconds];
        Measured {
            name: name.into(),
            spec,
            file: PathBuf::new(),
            t,
            channels: BTreeMap::new(),
            columns: BTreeMap::new(),
        }
    }

    /// Offsets one a run are named by the run of the largest, with its sign; a common one by
    /// none; a drift by how far it moves its run's reading, and that run.
    #[test]
    fn an_implausible_nuisance_is_named_by_its_run_and_sign() {
        let runs = [run("step", 10.0), run("big", 20.0)];
        let scales: crate::nuisance::Scales = [("x".to_string(), 0.5), ("v".to_string(), 2.0)].into();
        let mut found = Found::default();
        found.offsets.insert("x".into(), vec![0.01, -0.04]);
        found.offsets.insert("v".into(), vec![0.2]);
        found.drifts.insert("v".into(), vec![0.001, -0.006]);
        let said = implausible(&found, &runs, &scales);
        assert_eq!(
            said,
            [
                "an offset of 0.2000 on v (10.0 % of full scale)",
                "an offset of -0.04000 on x in run big (8.0 % of full scale)",
                "a drift on v of -0.1200 over run big (6.0 % of full scale)",
            ]
        );
    }
}
