//! Selection: every hypothesis fitted and ranked by BIC and by leave-one-run-out prediction
//! error; effects added greedily while they pay; the verdict.

use crate::fit::{fit, fit_with, Fit};
use crate::hypotheses::{self, Hypothesis, CATALOGUE};
use crate::recordings::{Measured, RecordingSet};
use crate::simulate::{Model, SimError};
use patchboard_engine::PotMode;
use patchboard_patch::Patch;
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::path::PathBuf;

/// How a diagnosis runs.
pub struct Options<'a> {
    /// The directory of the hypothesis modifications.
    pub catalogue: PathBuf,
    pub pots: PotMode,
    /// BIC improvement a hypothesis must bring to count (10: very strong evidence).
    pub threshold: f64,
    /// Hypotheses whose BIC lies within this of the best explain the data as well.
    pub ambiguity: f64,
    /// Called as work is done: (steps done, steps in all, what).
    pub progress: &'a (dyn Fn(usize, usize, &str) + Sync),
}

#[derive(Debug, Clone, PartialEq, Eq, Copy)]
pub enum Verdict {
    Discrepancy,
    Consistent,
    Ambiguous,
}

impl Verdict {
    pub fn as_str(&self) -> &'static str {
        match self {
            Verdict::Discrepancy => "discrepancy",
            Verdict::Consistent => "consistent",
            Verdict::Ambiguous => "ambiguous",
        }
    }
}

/// One line of the ranking.
#[derive(Debug, Clone)]
pub struct Ranked {
    pub hypothesis: &'static Hypothesis,
    pub fit: Fit,
    pub delta_bic: f64,
    /// Mean over channels of the held-out normalised RMS error.
    pub holdout_nrmse: f64,
}

#[derive(Debug, Clone)]
pub struct Diagnosis {
    pub verdict: Verdict,
    /// The chosen effects with their joint fit.
    pub causes: Vec<&'static Hypothesis>,
    pub extended: Fit,
    pub baseline: Fit,
    pub ambiguous_with: Vec<&'static str>,
    pub experiment: Option<String>,
    pub ranking: Vec<Ranked>,
    pub baseline_holdout: BTreeMap<String, f64>,
    pub extended_holdout: BTreeMap<String, f64>,
    /// Fractional reduction of the held-out error (mean over channels).
    pub gain: f64,
    /// Set when the extended model still leaves more than noise: the fit is partial.
    pub partial: Option<String>,
    /// Noise level estimated from the recordings, per channel (fraction of full scale).
    pub noise: BTreeMap<String, f64>,
}

/// Leave-one-run-out: each run predicted by the model fitted to the others (its parameters
/// and its offsets). Each refit starts at the all-runs optimum `start`, so a short
/// Levenberg–Marquardt budget suffices. Returns the normalised RMS error per channel.
pub fn holdout(model: &Model, runs: &[Measured], start: &[f64]) -> Result<BTreeMap<String, f64>, SimError> {
    if runs.len() < 2 {
        return Ok(BTreeMap::new());
    }
    // Per held-out run: (channel, sum of squared normalised errors, samples).
    type Part = Vec<(String, f64, usize)>;
    let parts: Vec<Result<Part, SimError>> = (0..runs.len())
        .into_par_iter()
        .map(|i| {
            let train: Vec<Measured> =
                runs.iter().enumerate().filter(|(j, _)| *j != i).map(|(_, r)| r.clone()).collect();
            let f = fit_with(model, &train, (!start.is_empty()).then_some(start), 3)?;
            let test = std::slice::from_ref(&runs[i]);
            let pred = model.simulate(test, &f.values)?;
            let mut out = Vec::new();
            for (c, meas) in &runs[i].channels {
                let fs = crate::fit::full_scale(c);
                let off = f.offsets.get(c).copied().unwrap_or(0.0);
                let s: f64 = meas.iter().zip(&pred[0][c]).map(|(m, p)| ((m - p - off) / fs).powi(2)).sum();
                out.push((c.clone(), s, meas.len()));
            }
            Ok(out)
        })
        .collect();
    let mut acc: BTreeMap<String, (f64, usize)> = BTreeMap::new();
    for p in parts {
        for (c, s, n) in p? {
            let e = acc.entry(c).or_default();
            e.0 += s;
            e.1 += n;
        }
    }
    Ok(acc.into_iter().map(|(c, (s, n))| (c, (s / n.max(1) as f64).sqrt())).collect())
}

pub fn mean(m: &BTreeMap<String, f64>) -> f64 {
    if m.is_empty() {
        0.0
    } else {
        m.values().sum::<f64>() / m.len() as f64
    }
}

/// The noise of each channel, from the differences of successive samples (the signals are
/// smooth at the recording rate; white noise is not): σ ≈ std(Δx)/√2, in full scales.
pub fn noise_level(set: &RecordingSet) -> BTreeMap<String, f64> {
    let mut acc: BTreeMap<String, (f64, usize)> = BTreeMap::new();
    for r in &set.runs {
        for (c, x) in &r.channels {
            let fs = crate::fit::full_scale(c);
            let e = acc.entry(c.clone()).or_default();
            for w in x.windows(3) {
                // Second differences cancel a ramp too.
                let d = (w[2] - 2.0 * w[1] + w[0]) / fs;
                e.0 += d * d;
                e.1 += 1;
            }
        }
    }
    acc.into_iter().map(|(c, (s, n))| (c, (s / n.max(1) as f64 / 6.0).sqrt())).collect()
}

/// Whether every parameter's 95 % interval excludes the value at which its effect vanishes:
/// an effect indistinguishable from absent is not a cause.
fn distinct_from_absent(hypotheses: &[&'static Hypothesis], fit: &Fit) -> bool {
    let params = hypotheses.iter().flat_map(|h| h.params.iter());
    params
        .zip(&fit.intervals)
        .all(|(p, (lo, hi))| lo.is_finite() && hi.is_finite() && !(*lo <= p.neutral && p.neutral <= *hi))
}

/// The whole diagnosis of a recording set against a patch.
pub fn diagnose(base: &Patch, set: &RecordingSet, opts: &Options) -> Result<Diagnosis, SimError> {
    let runs = &set.runs;
    let total = 2 * CATALOGUE.len() + 6;
    // (a greedy round is one step)
    let done = std::sync::atomic::AtomicUsize::new(0);
    let tick = |what: &str| (opts.progress)(done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1, total, what);
    let model_of = |hs: &[&'static Hypothesis]| Model::new(base, hs, &opts.catalogue, opts.pots);

    let base_model = model_of(&[])?;
    let baseline = fit(&base_model, runs, None)?;
    tick("baseline");
    let singles: Vec<Result<(Ranked, Model), SimError>> = CATALOGUE
        .par_iter()
        .map(|h| {
            let m = model_of(&[h])?;
            let f = fit(&m, runs, None)?;
            tick(&format!("fitted {}", h.id));
            let ho = holdout(&m, runs, &f.values)?;
            tick(&format!("held out {}", h.id));
            Ok((Ranked { hypothesis: h, delta_bic: f.bic - baseline.bic, holdout_nrmse: mean(&ho), fit: f }, m))
        })
        .collect();
    let mut ranked: Vec<(Ranked, Model)> = singles.into_iter().collect::<Result<_, _>>()?;
    ranked.sort_by(|a, b| a.0.fit.bic.total_cmp(&b.0.fit.bic));

    let mut causes: Vec<&'static Hypothesis> = Vec::new();
    let mut current = baseline.clone();
    let mut current_model = base_model.clone();
    if let Some((best, m)) = ranked.iter().find(|(r, _)| distinct_from_absent(&[r.hypothesis], &r.fit)) {
        if best.delta_bic < -opts.threshold {
            causes.push(best.hypothesis);
            current = best.fit.clone();
            current_model = m.clone();
        }
    }
    // Greedy: add the effect that pays most, while one still pays.
    while !causes.is_empty() && causes.len() < 3 {
        // Every remaining effect is tried with those already chosen: one that explains little
        // alone may pay once the larger effect is accounted for.
        let candidates: Vec<&Ranked> =
            ranked.iter().map(|(r, _)| r).filter(|r| !causes.contains(&r.hypothesis)).collect();
        let trials: Vec<Result<(Fit, Model, &'static Hypothesis), SimError>> = candidates
            .par_iter()
            .map(|c| {
                let mut hs = causes.clone();
                hs.push(c.hypothesis);
                let m = model_of(&hs)?;
                let mut start = current.values.clone();
                start.extend(&c.fit.values);
                let f = fit(&m, runs, Some(&start))?;
                Ok((f, m, c.hypothesis))
            })
            .collect();
        tick("combinations");
        let best = trials
            .into_iter()
            .collect::<Result<Vec<_>, _>>()?
            .into_iter()
            .filter(|(f, m, _)| distinct_from_absent(&m.hypotheses, f))
            .min_by(|a, b| a.0.bic.total_cmp(&b.0.bic));
        match best {
            Some((f, m, h)) if f.bic < current.bic - opts.threshold => {
                causes.push(h);
                current = f;
                current_model = m;
            }
            _ => break,
        }
    }

    let mut ambiguous_with = Vec::new();
    if let Some(first) = causes.first() {
        let best_bic =
            ranked.iter().find(|(r, _)| r.hypothesis == *first).map(|(r, _)| r.fit.bic).unwrap_or(f64::INFINITY);
        for (r, _) in &ranked {
            if r.hypothesis != *first
                && !causes.contains(&r.hypothesis)
                && (r.fit.bic - best_bic).abs() < opts.ambiguity
            {
                ambiguous_with.push(r.hypothesis.id);
            }
        }
    }
    let baseline_holdout = holdout(&base_model, runs, &[])?;
    tick("held out the baseline");
    let extended_holdout =
        if causes.is_empty() { baseline_holdout.clone() } else { holdout(&current_model, runs, &current.values)? };
    tick("held out the extended patch");
    let gain =
        if mean(&baseline_holdout) > 0.0 { 1.0 - mean(&extended_holdout) / mean(&baseline_holdout) } else { 0.0 };
    let noise = noise_level(set);
    let left = mean(&current.nrmse);
    let floor =
        mean(&noise.iter().filter(|(c, _)| current.nrmse.contains_key(*c)).map(|(c, v)| (c.clone(), *v)).collect());
    // A right model leaves the noise (in-sample error ≈ noise); a quarter more is structure left over.
    let partial = (!causes.is_empty() && left > 1.25 * floor).then(|| {
        format!(
            "the extended patch still leaves {:.2} % of full scale where the noise is about {:.2} %: the effect is {} only in part, or not exactly in the form the catalogue has",
            100.0 * left,
            100.0 * floor,
            causes.iter().map(|h| h.id).collect::<Vec<_>>().join(" + ")
        )
    });
    let verdict = if causes.is_empty() {
        Verdict::Consistent
    } else if ambiguous_with.is_empty() {
        Verdict::Discrepancy
    } else {
        Verdict::Ambiguous
    };
    let experiment = ambiguous_with.first().map(|other| hypotheses::separating_experiment(causes[0].id, other));
    tick("done");
    Ok(Diagnosis {
        verdict,
        causes,
        extended: current,
        baseline,
        ambiguous_with,
        experiment,
        ranking: ranked.into_iter().map(|(r, _)| r).collect(),
        baseline_holdout,
        extended_holdout,
        gain,
        partial,
        noise,
    })
}
