//! Growth: from the best single hypothesis, effects added while one pays (each candidate
//! first scored at the present explanation by a Gauss–Newton step, the best few fitted
//! jointly); what an added effect leaves indistinct from its absence pruned, and what is left
//! paying for nothing dropped; refitted under another reading of the rig.

use crate::catalogue::{Effect, Hypothesis};
use crate::diagnosis::Ranked;
use crate::fit::{fit, Fit};
use crate::model::{Model, SimError};
use crate::nuisance::Context;
use crate::screen::delta_bic;
use crate::stages::{distinct_from_absent, Explanation, Explored, Search, Single};
use nalgebra::DMatrix;
use rayon::prelude::*;
use std::sync::Arc;

/// An explanation with an effect (or a pot of a group) taken out: its effects, and where its
/// fit starts.
type Reduced = (Vec<Arc<Hypothesis>>, Vec<f64>);

impl Search<'_> {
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
    /// growth from it never reaches them. The better is kept ([`Search::better`]).
    pub fn grown(&mut self, ctx: Context, e: &Explored, x: Explanation) -> Result<Explanation, SimError> {
        let group = x.chosen.first().is_some_and(|h| matches!(&h.effect, Effect::Pots(p) if p.len() > 1));
        let x = self.grow(ctx, &e.ranked, x)?;
        if !group {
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
        Ok(self.better(x, other))
    }

    /// What an effect added must pay in BIC: the threshold, in the evidence a sample is worth
    /// under the noise the first explanation left (under slow noise a BIC overstates how well
    /// the recordings tell explanations apart, and growth would chase the noise).
    pub fn charge(&self) -> f64 {
        self.charge_at(self.evidence)
    }

    /// The threshold in the evidence a sample is worth, `evidence`.
    fn charge_at(&self, evidence: f64) -> f64 {
        self.opts.threshold / evidence.clamp(1e-6, 1.0)
    }

    /// What a sample is worth as evidence under the noise `x` leaves (the patch as it is where
    /// it has no effect): `colour::evidence_scale` of the noise judged there.
    pub fn evidence_at(&self, ctx: Context, e: &Explored, x: &Explanation) -> Result<f64, SimError> {
        let pred = if x.chosen.is_empty() {
            self.base_model.simulate(ctx.runs, &e.baseline.values)?
        } else {
            self.model_of(&x.chosen)?.simulate(ctx.runs, &x.fit.values)?
        };
        Ok(crate::colour::evidence_scale(&crate::colour::judged_noise(ctx, &pred, &self.noise)))
    }

    /// Of two explanations, the one with more parameters where its BIC is lower by the
    /// charge (what an effect added must pay), else the other; with as many, the one that
    /// frees more pots likewise; with as many of both, the lower.
    pub fn better(&self, a: Explanation, b: Explanation) -> Explanation {
        let n = |x: &Explanation| x.chosen.iter().map(|h| h.params.len()).sum::<usize>();
        let pots = |x: &Explanation| {
            x.chosen.iter().filter(|h| matches!(h.effect, Effect::Pots(_))).map(|h| h.params.len()).sum::<usize>()
        };
        let t = self.charge();
        // More parameters must pay the threshold; with as many, so must more pots freed (a pot
        // a physical effect scales is the same change, and the effect names its reason).
        let wins = match n(&b).cmp(&n(&a)).then(pots(&b).cmp(&pots(&a))) {
            std::cmp::Ordering::Greater => b.fit.bic < a.fit.bic - t,
            std::cmp::Ordering::Equal => b.fit.bic < a.fit.bic,
            std::cmp::Ordering::Less => b.fit.bic < a.fit.bic + t,
        };
        if wins {
            b
        } else {
            a
        }
    }

    /// Adds the effect that pays most while one pays. Every remaining hypothesis is first
    /// scored at the present explanation (one simulation each: its sensitivity there predicts,
    /// by a Gauss–Newton step, how much it would buy — an effect that explains little alone
    /// may pay once the larger is accounted for); the best few are then fitted jointly.
    pub fn grow(&mut self, ctx: Context, ranked: &[Ranked], mut x: Explanation) -> Result<Explanation, SimError> {
        while !x.chosen.is_empty() && x.chosen.len() < self.opts.strategy.max_effects {
            let scored = self.candidates(ctx, ranked, &x);
            if scored.is_empty() {
                break;
            }
            let trials: Vec<Result<Single, SimError>> =
                scored.into_par_iter().map(|(_, h, m, start)| Ok((h, fit(&m, ctx, Some(&start), 4)?, m))).collect();
            self.tick("combinations");
            let options = self.options(ctx, &x, self.keep(trials))?;
            match options.into_iter().min_by(|a, b| a.fit.bic.total_cmp(&b.fit.bic)) {
                Some(y) if y.fit.bic < x.fit.bic - self.charge() => x = y,
                _ => break,
            }
        }
        self.trimmed(ctx, x)
    }

    /// Each group of pots in `x` rid, one pot at a time, of the pot whose absence costs least
    /// while that costs less than the threshold of BIC (the group's charge for the search
    /// falling with its size): a group chosen before the effects that followed it may keep a
    /// pot that only took up what they now explain (a recorder's lag, a pot or two a few
    /// tenths of a per cent off beside the one that is wrong).
    fn trimmed(&self, ctx: Context, mut x: Explanation) -> Result<Explanation, SimError> {
        let dials = self.dials.free.len();
        loop {
            let mut trials = Vec::new();
            let mut k = 0;
            for (i, h) in x.chosen.iter().enumerate() {
                if matches!(h.effect, Effect::Pots(_)) && h.params.len() > 1 {
                    trials.extend((0..h.params.len()).map(|a| (i, k, a)));
                }
                k += h.params.len();
            }
            let without: Vec<Reduced> = trials
                .into_iter()
                .map(|(i, k, a)| {
                    let h = &x.chosen[i];
                    let pots: Vec<(&str, f64)> = (0..h.params.len())
                        .filter(|&b| b != a)
                        .map(|b| (h.params[b].input.as_str(), h.params[b].neutral))
                        .collect();
                    let mut chosen = x.chosen.clone();
                    chosen[i] = Arc::new(Hypothesis::pots(&pots).among(dials));
                    let mut start = x.fit.values.clone();
                    start.remove(k + a);
                    (chosen, start)
                })
                .collect();
            match self.cheapest_without(ctx, &x, without, self.charge()) {
                Some(y) => x = y,
                None => return Ok(x),
            }
        }
    }

    /// The hypotheses not yet in `x` whose score there says they could pay (half the charge:
    /// the score is a linear guess), the best few, each with its score, joint model and start.
    fn candidates(
        &self,
        ctx: Context,
        ranked: &[Ranked],
        x: &Explanation,
    ) -> Vec<(f64, Arc<Hypothesis>, Model, Vec<f64>)> {
        let rest: Vec<&Ranked> = ranked.iter().filter(|r| !x.chosen.iter().any(|c| c.id == r.hypothesis.id)).collect();
        let mut scored: Vec<(f64, Arc<Hypothesis>, Model, Vec<f64>)> = rest
            .par_iter()
            .filter_map(|c| {
                let mut hs = x.chosen.clone();
                hs.push(Arc::clone(&c.hypothesis));
                let m = self.model_of(&hs).ok()?;
                let (drop, start) = score(&m, ctx, &x.fit, &c.hypothesis)?;
                Some((drop, Arc::clone(&c.hypothesis), m, start))
            })
            .collect();
        scored.sort_by(|a, b| b.0.total_cmp(&a.0));
        let charge = self.charge();
        scored.retain(|(drop, h, _, _)| delta_bic(&x.fit, *drop, h.params.len()) + h.prior < -charge / 2.0);
        scored.truncate(self.opts.strategy.greedy);
        scored
    }

    /// What each trial (a hypothesis fitted jointly with `x`'s) makes of the explanation: `x`
    /// with it, where every effect can be told from its absence or the validation runs support
    /// it; where an effect that pays leaves one chosen before it (or pots of a group that stood
    /// in for it) at its neutral, that one goes rather than the new one, and what is then left
    /// paying for nothing goes too.
    fn options(&self, ctx: Context, x: &Explanation, trials: Vec<Single>) -> Result<Vec<Explanation>, SimError> {
        let now = match &x.model {
            Some(m) => self.out_of_sample(m, &x.fit, ctx),
            None => self.out_of_sample(&self.model_of(&x.chosen)?, &x.fit, ctx),
        };
        let mut options = Vec::new();
        for (h, fit, m) in trials {
            let pays = fit.bic < x.fit.bic - self.charge();
            let mut chosen = x.chosen.clone();
            chosen.push(Arc::clone(&h));
            let validated = |fit: &Fit| self.validated(self.out_of_sample(&m, fit, ctx).unwrap_or(f64::NAN), now);
            if distinct_from_absent(&chosen, &fit) || validated(&fit) {
                options.push(Explanation { chosen, fit, model: Some(m) });
                continue;
            }
            if pays {
                let y = self.prune(ctx, Explanation { chosen, fit, model: Some(m) })?;
                if y.chosen.iter().any(|c| c.id == h.id) {
                    options.push(self.paid_for(ctx, y, Some(&h.id), self.charge())?);
                }
            }
        }
        Ok(options)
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
        self.prune(ctx, x)
    }

    /// Drops from `x`, one at a time, the effect (other than `keep`) whose absence costs least,
    /// while that costs less than `charge` of BIC: what was pruned for an effect added may
    /// leave one chosen before it paying for nothing (a pot of a group that stood in for it).
    fn paid_for(
        &self,
        ctx: Context,
        mut x: Explanation,
        keep: Option<&str>,
        charge: f64,
    ) -> Result<Explanation, SimError> {
        while x.chosen.len() > 1 {
            let starts: Vec<usize> =
                x.chosen.iter().scan(0, |k, h| Some(std::mem::replace(k, *k + h.params.len()))).collect();
            let without: Vec<Reduced> = (0..x.chosen.len())
                .filter(|&i| Some(x.chosen[i].id.as_str()) != keep)
                .map(|i| {
                    let mut chosen = x.chosen.clone();
                    let gone = chosen.remove(i);
                    let mut start = x.fit.values.clone();
                    start.drain(starts[i]..starts[i] + gone.params.len());
                    (chosen, start)
                })
                .collect();
            match self.cheapest_without(ctx, &x, without, charge) {
                Some(y) => x = y,
                None => break,
            }
        }
        Ok(x)
    }

    /// Under coloured noise a BIC overstates how well the recordings tell explanations apart: a
    /// sample is worth `evidence` of an independent one (`colour::evidence_scale`). Each effect
    /// of `x` must then pay the threshold in the evidence it brings, 1/`evidence` times the
    /// threshold of BIC; the one whose absence costs least is dropped while one does not (slow
    /// noise soaked up by a pot or two beside the effect that is there).
    pub fn paid_under(&self, ctx: Context, x: Explanation, evidence: f64) -> Result<Explanation, SimError> {
        if evidence >= 1.0 || x.chosen.len() < 2 {
            return Ok(x);
        }
        self.paid_for(ctx, x, None, self.charge_at(evidence))
    }

    /// Of `x` reduced each way of `without` (its effects, and where the fit starts), refitted
    /// in parallel: the best by BIC where it costs less than `charge` against `x` and is still
    /// distinct from its absence.
    fn cheapest_without(
        &self,
        ctx: Context,
        x: &Explanation,
        without: Vec<Reduced>,
        charge: f64,
    ) -> Option<Explanation> {
        let fitted: Vec<Result<Explanation, SimError>> = without
            .into_par_iter()
            .map(|(chosen, start)| {
                let m = self.model_of(&chosen)?;
                Ok(Explanation { fit: fit(&m, ctx, Some(&start), 4)?, chosen, model: Some(m) })
            })
            .collect();
        self.keep(fitted)
            .into_iter()
            .min_by(|a, b| a.fit.bic.total_cmp(&b.fit.bic))
            .filter(|y| y.fit.bic < x.fit.bic + charge && distinct_from_absent(&y.chosen, &y.fit))
    }

    /// Drops, while the explanation cannot be told from its absence, the first effect with a
    /// parameter whose interval reaches its neutral value — or, for pots freed together, those
    /// pots from the group — and refits the rest.
    pub fn prune(&self, ctx: Context, mut x: Explanation) -> Result<Explanation, SimError> {
        while !distinct_from_absent(&x.chosen, &x.fit) {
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
                    x.chosen[i] = Arc::new(Hypothesis::pots(&pots).among(self.dials.free.len()));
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
