//! The stages of a diagnosis, on one shared state: explore (the patch as it is, the pot
//! screen, every hypothesis scanned, the promising ones refined), grow (effects added while one
//! pays, each candidate first scored at the present explanation), conclude (each effect's share
//! of the held-out gain, ambiguity and its experiment, the verdict).

use crate::catalogue::{choice_prior, Effect, Hypothesis};
use crate::diagnosis::Options;
use crate::diagnosis::Ranked;
use crate::dials::Dials;
use crate::fit::{finish, fit, fit_from_scan, holdout_linear, linear_point, mean, scan_only, Fit};
use crate::model::{Model, ModelOptions, SimError};
use crate::nuisance::Context;
use crate::recordings::RecordingSet;
use crate::screen::{delta_bic, screen, Screen};
use patchboard_patch::Patch;
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

/// A hypothesis with its fit and its model.
pub(crate) type Single = (Arc<Hypothesis>, Fit, Model);

/// The search for an explanation: what every stage shares (the patch, the set, the options,
/// the base model, the noise, the costs so far).
pub(crate) struct Search<'a> {
    pub base: &'a Patch,
    pub set: &'a RecordingSet,
    pub opts: &'a Options<'a>,
    pub mopts: ModelOptions,
    pub base_model: Model,
    pub channels: Vec<String>,
    pub noise: BTreeMap<String, f64>,
    pub costs: Vec<(String, f64)>,
    pub done: AtomicUsize,
    /// Why hypotheses or combinations were left out (the patch refused their values).
    pub skipped: std::sync::Mutex<Vec<String>>,
    /// What a sample is worth as evidence under the noise the first explanation leaves
    /// (`colour::evidence_scale`: 1 under white noise): an effect added pays the threshold in
    /// it ([`Search::charge`]).
    pub evidence: f64,
    /// The pots that are dials of the set, sorted once the calibration is where the search
    /// starts ([`crate::dials::dials`]).
    pub dials: Dials,
}

/// An explanation: its effects, their joint fit and its model.
pub(crate) struct Explanation {
    pub chosen: Vec<Arc<Hypothesis>>,
    pub fit: Fit,
    pub model: Option<Model>,
}

/// Every single hypothesis fitted alone, the best first, with their models.
pub(crate) struct Explored {
    pub baseline: Fit,
    /// The patch as it is on the validation runs (mean RMS over channels), when there are any:
    /// what an effect's out-of-sample gain is measured from.
    pub out_of_sample: Option<f64>,
    pub screened: Screen,
    pub ranked: Vec<Ranked>,
    pub models: Vec<Option<Model>>,
}

/// Whether every parameter's interval excludes the value at which its effect vanishes: an
/// effect indistinguishable from absent is not a cause.
pub(crate) fn distinct_from_absent(hs: &[Arc<Hypothesis>], fit: &Fit) -> bool {
    let params = hs.iter().flat_map(|h| h.params.iter());
    params
        .zip(&fit.intervals)
        .all(|(p, (lo, hi))| lo.is_finite() && hi.is_finite() && !(*lo <= p.neutral && p.neutral <= *hi))
}

impl Search<'_> {
    pub fn sims(&self) -> f64 {
        self.mopts.count.load(Ordering::Relaxed) as f64 / self.set.runs.len().max(1) as f64
    }

    pub fn cost(&mut self, stage: &str) {
        let s = self.sims();
        self.costs.push((stage.to_string(), s));
    }

    pub(crate) fn tick(&self, what: &str) {
        let total = self.opts.catalogue.hypotheses.len() + self.channels.len() + self.opts.pots_fitted + 10;
        (self.opts.progress)(self.done.fetch_add(1, Ordering::Relaxed) + 1, total, what);
    }

    /// The results that could be had; the failures noted (once per message) for the report.
    pub(crate) fn keep<T>(&self, results: Vec<Result<T, SimError>>) -> Vec<T> {
        let mut out = Vec::with_capacity(results.len());
        for r in results {
            match r {
                Ok(t) => out.push(t),
                Err(e) => {
                    let mut s = self.skipped.lock().expect("not poisoned");
                    let m = e.to_string();
                    if !s.contains(&m) {
                        s.push(m);
                    }
                }
            }
        }
        out
    }

    /// How many parameters the hypotheses `hs` have (a model's calibration follows them).
    pub fn hyp_count(&self, hs: &[Arc<Hypothesis>]) -> usize {
        hs.iter().map(|h| h.params.len()).sum()
    }

    /// The patch as it is, fitted: its calibration (when it declares one) from where the
    /// calibration stage left it, else nothing to fit.
    pub fn baseline_fit(&self, ctx: Context) -> Result<Fit, SimError> {
        let start = self.base_model.neutral();
        fit(&self.base_model, ctx, (!start.is_empty()).then_some(&start[..]), 4)
    }

    /// A ranked fit's held-out error (mean over channels): on the validation runs when there
    /// are any (one simulation of them), else leave-one-run-out linearised at the fit.
    pub fn ranked_holdout(&self, m: &Model, f: &Fit, ctx: Context) -> f64 {
        if ctx.validation.is_empty() {
            let bounds: Vec<(f64, f64)> = m.params().iter().map(|p| (p.lo, p.hi)).collect();
            holdout_linear(f, &self.channels, ctx, &bounds)
        } else {
            crate::fit::validation_error(m, ctx, &f.values).map_or(f64::NAN, |e| mean(&e))
        }
    }

    /// A fit's error on the validation runs, when there are any.
    pub fn out_of_sample(&self, m: &Model, f: &Fit, ctx: Context) -> Option<f64> {
        (!ctx.validation.is_empty()).then(|| self.ranked_holdout(m, f, ctx))
    }

    /// Whether a validation error beats a reference's by the practical margin
    /// ([`crate::judge::better_out_of_sample`]): evidence from runs the fit never saw that an
    /// effect is there, even where the in-sample interval (widened for a slow residual) cannot
    /// tell it from absent. False without validation runs.
    pub fn validated(&self, holdout: f64, reference: Option<f64>) -> bool {
        reference.is_some_and(|b| crate::judge::better_out_of_sample(holdout, b, self.opts.minor))
    }

    pub fn model_of(&self, hs: &[Arc<Hypothesis>]) -> Result<Model, SimError> {
        match self.base_model.extend(hs) {
            Some(m) => Ok(m),
            None => Model::new(self.base, hs, &self.mopts),
        }
    }

    /// The patch as it is, the pot screen, every hypothesis scanned, the best refined.
    pub fn explore(&mut self, ctx: Context) -> Result<Explored, SimError> {
        let baseline = self.baseline_fit(ctx)?;
        // Every hypothesis is scanned about the patch's best calibration: the calibration
        // stage's point as the baseline's fit refined it. Held where the baseline has since
        // done better, a hypothesis at its neutral value would score worse than the patch as
        // it is, and so never be refined.
        if !self.mopts.calibration.is_empty() {
            self.base_model.recentre(&baseline.values);
            self.mopts.calibrated = Some(Arc::new(self.base_model.neutral()));
        }
        self.tick("the patch as it is");
        self.dials = crate::dials::dials(&self.base_model, ctx.runs);
        let screened = if self.opts.pots_fitted > 0 {
            screen(&self.base_model, ctx, &baseline, &self.dials)?
        } else {
            Screen::default()
        };
        self.tick("pots screened");
        self.cost("the patch as it is and the pot screen");
        let mut hypotheses: Vec<Arc<Hypothesis>> = self.opts.catalogue.hypotheses.clone();
        let shortest =
            ctx.runs.iter().map(|r| r.t_end() - r.t.first().copied().unwrap_or(0.0)).fold(f64::INFINITY, f64::min);
        let hi = crate::catalogue::lag_limit(shortest);
        hypotheses.push(Arc::new(Hypothesis::recorder_lag().lag_up_to(hi)));
        if self.channels.len() > 1 {
            hypotheses.extend(self.channels.iter().map(|c| Arc::new(Hypothesis::channel_lag(c).lag_up_to(hi))));
        }
        // The pots the screen suspects most, each scanned over its dial with the point where the
        // screen's Gauss–Newton step lands.
        let mut wanted: BTreeMap<String, Vec<f64>> = BTreeMap::new();
        let dials = self.dials.free.len();
        for s in screened.singles.iter().take(self.opts.pots_fitted) {
            let h = Hypothesis::pot(&s.pot, s.setting).among(dials);
            wanted.insert(h.id.clone(), vec![s.wanted]);
            hypotheses.push(Arc::new(h));
        }
        let this = &*self;
        // The screen's linear picture holds when the strongest pot's step buys within 30 % of
        // what it predicts: then pots mis-set together are tried where their joint step lands.
        let linear = screened.singles.first().is_some_and(|s| {
            let h = Hypothesis::pot(&s.pot, s.setting).among(dials);
            let at = this.model_of(&[Arc::new(h)]).and_then(|m| finish(&m, ctx, &[s.wanted], None));
            at.is_ok_and(|f| ((baseline.sse - f.sse) / s.drop - 1.0).abs() < 0.3)
        });
        let scan_at = |h: &Arc<Hypothesis>| -> Result<Single, SimError> {
            let m = this.model_of(std::slice::from_ref(h))?;
            // Every hypothesis is scanned, a pot also where the screen's step lands (even where
            // the linear picture holds: a pot that moves a resonance makes the misfit wave along
            // its dial, and the step lands in the valley nearest the setting — pk of a mass on a
            // spring 20 % high: 0.67 of a true 0.75, a grid point), a modification also where
            // its own linearised step from neutral lands (a small effect falls between points).
            let w: Option<Vec<f64>> = match wanted.get(&h.id) {
                Some(w) => Some(w.iter().zip(&h.params).map(|(w, p)| w.clamp(p.lo, p.hi)).collect()),
                None if matches!(h.effect, Effect::Mod(_)) => linear_point(&m, ctx, &baseline.r),
                None => None,
            };
            Ok((Arc::clone(h), scan_only(&m, ctx, w.as_deref())?, m))
        };
        let mut scanned: Vec<Result<Single, SimError>> = hypotheses.par_iter().map(scan_at).collect();
        // Pots mis-set together, when the screen's linear picture holds.
        if linear {
            scanned.extend(self.pot_groups(ctx, &baseline, &screened, dials));
        }
        // A hypothesis the patch refuses at its scan points (a feedback pot at 0, say) is left
        // out and said so; it does not end the diagnosis.
        let mut scanned: Vec<Single> = self.keep(scanned);
        scanned.sort_by(|a, b| a.1.bic.total_cmp(&b.1.bic));
        self.cost("every hypothesis scanned");
        let singles = self.refine(ctx, &baseline, scanned);
        let mut pairs: Vec<(Ranked, Model)> = self.keep(singles);
        pairs.sort_by(|a, b| a.0.fit.bic.total_cmp(&b.0.fit.bic));
        self.cost("the promising ones fitted");
        let (ranked, models) = pairs.into_iter().map(|(r, m)| (r, Some(m))).unzip();
        let out_of_sample = self.out_of_sample(&self.base_model, &baseline, ctx);
        Ok(Explored { baseline, out_of_sample, screened, ranked, models })
    }

    /// Pots mis-set together: each pair and triple of the screen that adds to what the fewer
    /// pots explain by more than the threshold (with the prior of choosing them), each tried
    /// where the joint step lands.
    fn pot_groups(
        &self,
        ctx: Context,
        baseline: &Fit,
        screened: &Screen,
        dials: usize,
    ) -> Vec<Result<Single, SimError>> {
        let mut groups = Vec::new();
        let mut wanted: BTreeMap<String, Vec<f64>> = BTreeMap::new();
        for (k, candidates) in [(2, &screened.pairs), (3, &screened.triples)] {
            for g in candidates {
                let (prior, fewer) = (choice_prior(dials, k), choice_prior(dials, k - 1));
                if delta_bic(baseline, g.drop, k) + prior
                    < delta_bic(baseline, g.fewer, k - 1) + fewer - self.opts.threshold
                {
                    let h = g.hypothesis().among(dials);
                    wanted.insert(h.id.clone(), g.wanted.clone());
                    groups.push(Arc::new(h));
                }
            }
        }
        let scan_at = |h: &Arc<Hypothesis>| -> Result<Single, SimError> {
            let m = self.model_of(std::slice::from_ref(h))?;
            Ok((Arc::clone(h), finish(&m, ctx, &wanted[&h.id], None)?, m))
        };
        groups.par_iter().map(scan_at).collect()
    }

    /// Only those that could win refined (and measurement hypotheses, whose refinement needs
    /// no simulation): a hypothesis that cannot pay needs no interval. The ranks count within
    /// each family (pots, the rest), so that many pot groups that scan well leave the
    /// catalogue's best their refinement.
    fn refine(&self, ctx: Context, baseline: &Fit, scanned: Vec<Single>) -> Vec<Result<(Ranked, Model), SimError>> {
        let threshold = self.opts.threshold;
        let mut seen = [0usize; 2];
        let ranks: Vec<usize> = scanned
            .iter()
            .map(|(h, _, _)| {
                let f = usize::from(matches!(h.effect, Effect::Pots(_)));
                seen[f] += 1;
                seen[f] - 1
            })
            .collect();
        scanned
            .into_par_iter()
            .zip(ranks)
            .map(|((h, scan, m), rank)| {
                let most = if matches!(h.effect, Effect::Pots(_)) {
                    self.opts.strategy.refined_pots
                } else {
                    self.opts.strategy.refined
                };
                let promising = rank < most && scan.bic < baseline.bic - threshold;
                let f = if promising || h.is_measurement() { fit_from_scan(&m, ctx, &scan.values, 4)? } else { scan };
                self.tick(&format!("fitted {}", h.id));
                let ho = self.ranked_holdout(&m, &f, ctx);
                let fit = f.lightened();
                Ok((Ranked { hypothesis: h, delta_bic: fit.bic - baseline.bic, holdout: ho, fit }, m))
            })
            .collect()
    }

    /// The ranking again under other nuisances: every single scored where it was fitted, the
    /// best few refitted from there.
    pub fn rescore(&mut self, ctx: Context, mut e: Explored) -> Result<Explored, SimError> {
        e.baseline = self.baseline_fit(ctx)?;
        let baseline = e.baseline.bic;
        let threshold = self.opts.threshold;
        let this = &*self;
        let pairs: Vec<Result<(Ranked, Option<Model>), SimError>> = e
            .ranked
            .into_par_iter()
            .zip(e.models.into_par_iter())
            .enumerate()
            .map(|(rank, (r, m))| {
                let m = match m {
                    Some(m) => m,
                    None => this.model_of(std::slice::from_ref(&r.hypothesis))?,
                };
                let refined = r.fit.intervals.iter().any(|(lo, _)| !lo.is_nan());
                let f = if (rank < self.opts.strategy.rescored && refined && r.fit.bic < baseline - threshold)
                    || r.hypothesis.is_measurement()
                {
                    fit(&m, ctx, Some(&r.fit.values), 2)?
                } else {
                    // Where it was fitted, or at its neutral values if that is now worse (it is
                    // then at best the patch as it is, as far as was looked).
                    let at = finish(&m, ctx, &r.fit.values, None)?;
                    if at.sse > e.baseline.sse {
                        finish(&m, ctx, &m.neutral(), None)?
                    } else {
                        at
                    }
                };
                let holdout = this.ranked_holdout(&m, &f, ctx);
                let fit = f.lightened();
                Ok((Ranked { delta_bic: fit.bic - baseline, holdout, fit, hypothesis: r.hypothesis }, Some(m)))
            })
            .collect();
        let mut pairs: Vec<(Ranked, Option<Model>)> = self.keep(pairs);
        pairs.sort_by(|a, b| a.0.fit.bic.total_cmp(&b.0.fit.bic));
        (e.ranked, e.models) = pairs.into_iter().unzip();
        e.out_of_sample = self.out_of_sample(&self.base_model, &e.baseline, ctx);
        self.cost("the ranking scored again under that reading");
        Ok(e)
    }
}
