//! The stages of a diagnosis, on one shared state: explore (the patch as it is, the pot
//! screen, every hypothesis scanned, the promising ones refined), grow (effects added while one
//! pays, each candidate first scored at the present explanation), conclude (each effect's share
//! of the held-out gain, ambiguity and its experiment, the verdict).

use crate::catalogue::{choice_prior, Effect, Hypothesis};
use crate::diagnosis::Options;
use crate::diagnosis::Ranked;
use crate::fit::{finish, fit, holdout_linear, linear_point, mean, scan_only, Fit};
use crate::model::{Model, ModelOptions, SimError};
use crate::nuisance::Context;
use crate::recordings::RecordingSet;
use crate::screen::{delta_bic, screen, Screen};
use nalgebra::DMatrix;
use patchboard_patch::Patch;
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

/// A hypothesis with its fit and its model.
type Single = (Arc<Hypothesis>, Fit, Model);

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
fn distinct_from_absent(hs: &[Arc<Hypothesis>], fit: &Fit) -> bool {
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
            holdout_linear(f, &self.channels, ctx)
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
        let screened =
            if self.opts.pots_fitted > 0 { screen(&self.base_model, ctx, &baseline)? } else { Screen::default() };
        self.tick("pots screened");
        self.cost("the patch as it is and the pot screen");
        let mut hypotheses: Vec<Arc<Hypothesis>> = self.opts.catalogue.hypotheses.clone();
        hypotheses.push(Arc::new(Hypothesis::recorder_lag()));
        if self.channels.len() > 1 {
            hypotheses.extend(self.channels.iter().map(|c| Arc::new(Hypothesis::channel_lag(c))));
        }
        // The pots the screen suspects most, each scanned over its dial with the point where the
        // screen's Gauss–Newton step lands.
        let mut wanted: BTreeMap<String, Vec<f64>> = BTreeMap::new();
        let dials = self.base_model.machine().pot_settings().len();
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
                let f = if promising || h.is_measurement() { fit(&m, ctx, Some(&scan.values), 4)? } else { scan };
                self.tick(&format!("fitted {}", h.id));
                let ho = self.ranked_holdout(&m, &f, ctx);
                Ok((Ranked { hypothesis: h, delta_bic: f.bic - baseline.bic, holdout: ho, fit: f }, m))
            })
            .collect()
    }

    /// The explanation to grow from: the best single that pays and is distinct from absent, or
    /// that predicts the validation runs better by the practical margin.
    /// (Its model is built again when needed: the simulations are shared, not the model.)
    pub fn first(&self, e: &Explored) -> Explanation {
        let i = e.ranked.iter().position(|r| {
            distinct_from_absent(&[Arc::clone(&r.hypothesis)], &r.fit) || self.validated(r.holdout, e.out_of_sample)
        });
        match i {
            Some(i) if e.ranked[i].delta_bic < -self.opts.threshold => Explanation {
                chosen: vec![Arc::clone(&e.ranked[i].hypothesis)],
                fit: e.ranked[i].fit.clone(),
                model: None,
            },
            _ => Explanation { chosen: Vec::new(), fit: e.baseline.clone(), model: None },
        }
    }

    /// The explanation `x` grown from the ranking's best and, where that best is a group of pots,
    /// also grown from the best modification that pays: a group may stand in for two physical
    /// effects together (friction and a hardening spring each move the dials a little), and
    /// growth from it never reaches them. The better by BIC is kept.
    pub fn grown(&mut self, ctx: Context, e: &Explored, x: Explanation) -> Result<Explanation, SimError> {
        let x = self.grow(ctx, &e.ranked, x)?;
        if !x.chosen.first().is_some_and(|h| matches!(&h.effect, Effect::Pots(p) if p.len() > 1)) {
            return Ok(x);
        }
        let threshold = self.opts.threshold;
        let effect = e.ranked.iter().find(|r| {
            matches!(r.hypothesis.effect, Effect::Mod(_))
                && r.delta_bic < -threshold
                && distinct_from_absent(&[Arc::clone(&r.hypothesis)], &r.fit)
        });
        let Some(r) = effect else { return Ok(x) };
        let start = Explanation { chosen: vec![Arc::clone(&r.hypothesis)], fit: r.fit.clone(), model: None };
        let other = self.grow(ctx, &e.ranked, start)?;
        Ok(if other.fit.bic < x.fit.bic { other } else { x })
    }

    /// Adds the effect that pays most while one pays. Every remaining hypothesis is first
    /// scored at the present explanation (one simulation each: its sensitivity there predicts,
    /// by a Gauss–Newton step, how much it would buy — an effect that explains little alone
    /// may pay once the larger is accounted for); the best few are then fitted jointly.
    pub fn grow(&mut self, ctx: Context, ranked: &[Ranked], mut x: Explanation) -> Result<Explanation, SimError> {
        while !x.chosen.is_empty() && x.chosen.len() < self.opts.strategy.max_effects {
            let this = &*self;
            let rest: Vec<&Ranked> =
                ranked.iter().filter(|r| !x.chosen.iter().any(|c| c.id == r.hypothesis.id)).collect();
            let mut scored: Vec<(f64, Arc<Hypothesis>, Model, Vec<f64>)> = rest
                .par_iter()
                .filter_map(|c| {
                    let mut hs = x.chosen.clone();
                    hs.push(Arc::clone(&c.hypothesis));
                    let m = this.model_of(&hs).ok()?;
                    let (drop, start) = score(&m, ctx, &x.fit, &c.hypothesis)?;
                    Some((drop, Arc::clone(&c.hypothesis), m, start))
                })
                .collect();
            scored.sort_by(|a, b| b.0.total_cmp(&a.0));
            // Only a candidate its score says could pay (half the threshold: the score is a
            // linear guess) is fitted; when none could, the explanation is complete.
            let threshold = self.opts.threshold;
            scored.retain(|(drop, h, _, _)| delta_bic(&x.fit, *drop, h.params.len()) + h.prior < -threshold / 2.0);
            scored.truncate(self.opts.strategy.greedy);
            if scored.is_empty() {
                break;
            }
            let trials: Vec<Result<Single, SimError>> =
                scored.into_par_iter().map(|(_, h, m, start)| Ok((h, fit(&m, ctx, Some(&start), 4)?, m))).collect();
            self.tick("combinations");
            let now = match &x.model {
                Some(m) => self.out_of_sample(m, &x.fit, ctx),
                None => self.out_of_sample(&self.model_of(&x.chosen)?, &x.fit, ctx),
            };
            let best = self
                .keep(trials)
                .into_iter()
                .filter(|(_, f, m)| {
                    distinct_from_absent(&m.hypotheses, f)
                        || self.validated(self.out_of_sample(m, f, ctx).unwrap_or(f64::NAN), now)
                })
                .min_by(|a, b| a.1.bic.total_cmp(&b.1.bic));
            match best {
                Some((h, f, m)) if f.bic < x.fit.bic - self.opts.threshold => {
                    x.chosen.push(h);
                    x.fit = f;
                    x.model = Some(m);
                }
                _ => break,
            }
        }
        Ok(x)
    }

    /// Refits an explanation under other nuisances (from where it stands), and drops any
    /// effect that no longer pays or can no longer be told from absent.
    pub fn refit(&mut self, ctx: Context, mut x: Explanation) -> Result<Explanation, SimError> {
        if x.chosen.is_empty() {
            x.fit = self.baseline_fit(ctx)?;
            return Ok(x);
        }
        let m = match x.model.take() {
            Some(m) => m,
            None => self.model_of(&x.chosen)?,
        };
        x.fit = fit(&m, ctx, Some(&x.fit.values), 4)?;
        // An explanation the validation runs support stands as it is.
        if !ctx.validation.is_empty() {
            let base = self.out_of_sample(&self.base_model, &self.baseline_fit(ctx)?, ctx);
            if self.validated(self.out_of_sample(&m, &x.fit, ctx).unwrap_or(f64::NAN), base) {
                x.model = Some(m);
                return Ok(x);
            }
        }
        x.model = Some(m);
        while !distinct_from_absent(&x.chosen, &x.fit) {
            // The first effect with a parameter whose interval reaches its neutral value goes —
            // or, for pots freed together, that pot leaves the group — and the rest is refitted.
            let mut k = 0;
            let mut weak = None;
            for (i, h) in x.chosen.iter().enumerate() {
                let n = h.params.len();
                let members: Vec<bool> = h
                    .params
                    .iter()
                    .zip(&x.fit.intervals[k..k + n])
                    .map(|(p, (lo, hi))| !(lo.is_finite() && hi.is_finite()) || (*lo <= p.neutral && p.neutral <= *hi))
                    .collect();
                if members.iter().any(|w| *w) {
                    weak = Some((i, k, members));
                    break;
                }
                k += n;
            }
            let Some((i, k, members)) = weak else { break };
            let h = Arc::clone(&x.chosen[i]);
            let strong: Vec<usize> = (0..members.len()).filter(|&a| !members[a]).collect();
            let mut start = x.fit.values.clone();
            match &h.effect {
                Effect::Pots(_) if !strong.is_empty() => {
                    let pots: Vec<(&str, f64)> =
                        strong.iter().map(|&a| (h.params[a].input.as_str(), h.params[a].neutral)).collect();
                    x.chosen[i] =
                        Arc::new(Hypothesis::pots(&pots).among(self.base_model.machine().pot_settings().len()));
                    let kept: Vec<f64> = strong.iter().map(|&a| start[k + a]).collect();
                    start.splice(k..k + members.len(), kept);
                }
                _ if x.chosen.len() > 1 => {
                    x.chosen.remove(i);
                    start.drain(k..k + members.len());
                }
                _ => {
                    // The only effect is indistinct from its absence: the patch as it is.
                    x.chosen.clear();
                    x.model = None;
                    x.fit = self.baseline_fit(ctx)?;
                    break;
                }
            }
            let m = self.model_of(&x.chosen)?;
            x.fit = fit(&m, ctx, Some(&start), 4)?;
            x.model = Some(m);
        }
        Ok(x)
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
                Ok((Ranked { delta_bic: f.bic - baseline, holdout, fit: f, hypothesis: r.hypothesis }, Some(m)))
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

/// The score of hypothesis `h` added to the model `m` (whose other parameters are `current`'s):
/// the fall of the sum of squares one Gauss–Newton step from `h`'s neutral value predicts,
/// and where that step lands. One simulation per parameter of `h` (none for a lag).
fn score(m: &Model, ctx: Context, current: &Fit, h: &Hypothesis) -> Option<(f64, Vec<f64>)> {
    // The chosen effects' values, the new one's at neutral, then the calibration's.
    let first = m.hypothesis_params() - h.params.len();
    let mut v0 = current.values[..first.min(current.values.len())].to_vec();
    v0.extend(h.params.iter().map(|p| p.neutral));
    v0.extend(current.values.iter().skip(first));
    let r0 = &current.r;
    let mut jac = DMatrix::zeros(r0.len(), h.params.len());
    for (j, p) in h.params.iter().enumerate() {
        let step = 0.01 * (p.hi - p.lo);
        let delta = if p.neutral + step <= p.hi { step } else { -step };
        let mut v = v0.clone();
        v[first + j] += delta;
        let r = m.residuals(ctx, &v).ok()?;
        if r.len() != r0.len() {
            return None;
        }
        jac.set_column(j, &((r - r0) / delta));
    }
    let jtr = jac.transpose() * r0;
    let inv = (jac.transpose() * &jac).try_inverse()?;
    let step = -(&inv * &jtr);
    let drop = jtr.dot(&(inv * &jtr));
    for (j, p) in h.params.iter().enumerate() {
        v0[first + j] = (p.neutral + step[j]).clamp(p.lo, p.hi);
    }
    drop.is_finite().then_some((drop, v0))
}
