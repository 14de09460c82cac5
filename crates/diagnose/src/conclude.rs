//! The last stage of a diagnosis: each effect's share of the held-out gain, ambiguity and
//! its experiment, and the verdict held to the held-out runs and the residual (`judge.rs`).

use crate::catalogue::Effect;
use crate::colour::NoiseEstimate;
use crate::diagnosis::Diagnosis;
use crate::diagnosis::Finding;
use crate::experiment::{separate, Experiment};
use crate::fit::{fit_values, holdout, mean, Fit};
use crate::model::{Model, SimError};
use crate::nuisance::Context;
use crate::stages::{Explanation, Explored, Search};
use std::collections::BTreeMap;
use std::sync::Arc;

impl Search<'_> {
    /// The validation runs' own initial states, read from their records
    /// ([`crate::fit::own_states`]), written into the extended and the baseline values, so that
    /// `extended.yaml` and the charts start each run where the held-out errors did.
    fn own_states(&self, ctx: Context, model: Option<&Model>, x: &mut Fit, base: &mut Fit) -> Result<(), SimError> {
        if ctx.validation.is_empty() {
            return Ok(());
        }
        let own = crate::fit::own_states;
        x.values = own(model.unwrap_or(&self.base_model), ctx, ctx.validation, &x.values)?.0;
        base.values = own(&self.base_model, ctx, ctx.validation, &base.values)?.0;
        Ok(())
    }

    /// Each effect of the explanation in the order it was chosen, with what it buys: the model
    /// with the effects up to it refitted (the last is the explanation itself), its held-out
    /// error, the share of the error it removes in noise units; and the extended patch's
    /// held-out error.
    fn findings(
        &mut self,
        ctx: Context,
        e: &Explored,
        x: &mut Explanation,
        baseline_holdout: &BTreeMap<String, f64>,
        sigma: f64,
    ) -> Result<(Vec<Finding>, BTreeMap<String, f64>), SimError> {
        let mut findings = Vec::new();
        let mut before = mean(baseline_holdout);
        let mut extended_holdout = baseline_holdout.clone();
        let mut offset = 0;
        for k in 0..x.chosen.len() {
            let last = k + 1 == x.chosen.len();
            let n = x.chosen[k].params.len();
            let (m, values) = if last {
                let m = match x.model.take() {
                    Some(m) => m,
                    None => self.model_of(&x.chosen)?,
                };
                (m, x.fit.values.clone())
            } else {
                let m = self.model_of(&x.chosen[..=k])?;
                let mut start = x.fit.values[..offset + n].to_vec();
                start.extend(self.base_model.calibration_values(&x.fit.values[self.hyp_count(&x.chosen)..]));
                let values = fit_values(&m, ctx, Some(&start), 3)?;
                (m, values)
            };
            let ho = holdout(&m, ctx, &values)?;
            let after = mean(&ho);
            let own = x.fit.values[offset..offset + n].to_vec();
            // The dials it moves, at the calibration the joint fit found with it.
            let mut at = own.clone();
            at.extend(self.base_model.calibration_values(&x.fit.values[self.hyp_count(&x.chosen)..]));
            let pots = self.model_of(std::slice::from_ref(&x.chosen[k])).and_then(|m| m.pots_moved(&at))?;
            let alike = match &x.chosen[k].effect {
                Effect::Pots(ids) => ids
                    .iter()
                    .filter_map(|id| e.screened.singles.iter().find(|s| s.pot == *id))
                    .filter(|s| !s.alike.is_empty())
                    .map(|s| (s.pot.clone(), s.alike.clone()))
                    .collect(),
                _ => BTreeMap::new(),
            };
            findings.push(Finding {
                hypothesis: Arc::clone(&x.chosen[k]),
                pots,
                alike,
                values: own,
                intervals: x.fit.intervals[offset..offset + n].to_vec(),
                // The RMS of the held-out error it removes: √(before² − after²), in noise units.
                share: (before * before - after * after).max(0.0).sqrt() / sigma,
                holdout: ho.clone(),
                same_dials: Vec::new(),
                same_groups: Vec::new(),
            });
            offset += n;
            before = after;
            if last {
                extended_holdout = ho;
                x.model = Some(m);
            }
        }
        Ok((findings, extended_holdout))
    }

    /// The ranked explanations that tie with the leading effect `first` (by BIC, weighed as
    /// the evidence it is under the noise found, or by prediction), and the experiment that
    /// separates it from the first of them.
    fn ties(
        &mut self,
        ctx: Context,
        e: &mut Explored,
        x: &Explanation,
        first: &Finding,
        evidence: f64,
        sigma: f64,
    ) -> Result<(Vec<String>, Option<Experiment>), SimError> {
        let mut ambiguous_with = Vec::new();
        let has_validation = !ctx.validation.is_empty();
        let lead = e.ranked.iter().find(|r| r.hypothesis.id == first.hypothesis.id);
        let best = lead.map_or(f64::INFINITY, |r| r.fit.bic);
        let predicts = lead.map_or(f64::INFINITY, |r| r.holdout);
        for r in &e.ranked {
            // A tie by the criterion, or by prediction: held-out errors that agree to a
            // fiftieth of the noise, within a few ambiguity widths of BIC, are one tie.
            // BIC differences count as the evidence they are worth under the noise found.
            let apart = evidence * (r.fit.bic - best).abs();
            let by_bic = apart < self.opts.ambiguity;
            let by_prediction = apart < 3.0 * self.opts.ambiguity
                && (r.holdout - predicts).abs() < 0.02 * sigma
                && r.delta_bic < -self.opts.threshold;
            // Runs no fit saw tell apart what they predict apart, whatever the in-sample BIC.
            let minor = self.opts.minor;
            let told_apart = crate::judge::better_out_of_sample(predicts, r.holdout, minor)
                || crate::judge::better_out_of_sample(r.holdout, predicts, minor);
            // A rival that cannot be told from its absence is the patch as it is: no other
            // explanation (a lag fitted at nought beside a lag the growth chose).
            let other = !x.chosen.iter().any(|c| c.id == r.hypothesis.id)
                && !first.same_dials.contains(&r.hypothesis.id)
                && !r.at_neutral();
            if other && (by_bic || by_prediction) && !(has_validation && told_apart) {
                ambiguous_with.push(r.hypothesis.id.clone());
            }
        }
        // Both ranked (the first cause and its rivals come from the ranking); were one not, no
        // experiment is computed rather than a panic.
        let rank = |id: &str| e.ranked.iter().position(|r| r.hypothesis.id == id);
        let pair = ambiguous_with.first().and_then(|other| Some((rank(&first.hypothesis.id)?, rank(other)?)));
        let Some((ia, ib)) = pair else { return Ok((ambiguous_with, None)) };
        let mut model = |i: usize| match e.models[i].take() {
            Some(m) => Ok(m),
            None => self.model_of(std::slice::from_ref(&e.ranked[i].hypothesis)),
        };
        let (ma, mb) = (model(ia)?, model(ib)?);
        let (va, vb) = (&e.ranked[ia].fit.values, &e.ranked[ib].fit.values);
        let experiment = separate(&self.set.runs, &ma, va, &mb, vb, &self.noise, ctx.scales, ctx.nuis.offsets);
        self.tick("the separating experiment");
        Ok((ambiguous_with, experiment))
    }

    /// Each effect's share of the held-out gain, ambiguity and its experiment, the verdict.
    pub fn conclude(
        &mut self,
        ctx: Context,
        mut e: Explored,
        mut x: Explanation,
    ) -> Result<(Diagnosis, Option<Model>), SimError> {
        let white = self.noise.clone();
        let (mut pred, mut noise_estimates) = self.judge_noise(ctx, &e, &mut x)?;
        // Under coloured noise a BIC overstates how well the recordings tell explanations apart:
        // each effect must pay in the evidence it is worth, and the noise is judged again at
        // what is left.
        let mut evidence = crate::colour::evidence_scale(&noise_estimates);
        let effects = x.chosen.len();
        x = self.paid_under(ctx, x, evidence)?;
        if x.chosen.len() < effects {
            self.noise = white;
            (pred, noise_estimates) = self.judge_noise(ctx, &e, &mut x)?;
            evidence = crate::colour::evidence_scale(&noise_estimates);
        }
        let sigma = mean(&self.noise).max(1e-4);
        let baseline_holdout = holdout(&self.base_model, ctx, &e.baseline.values)?;
        self.tick("held out the patch as it is");
        let (findings, extended_holdout) = self.findings(ctx, &e, &mut x, &baseline_holdout, sigma)?;
        self.tick("held out the extended patch");
        self.cost("held out");
        let (mut causes, mut minor): (Vec<Finding>, Vec<Finding>) =
            findings.into_iter().partition(|f| f.share >= self.opts.minor);
        // The leading effect's rivals on the same dials are the same change (`rivals.rs`).
        if let Some(lead) = if causes.is_empty() { minor.first_mut() } else { causes.first_mut() } {
            (lead.same_dials, lead.same_groups) = self.same_dials(&e, &x, lead)?;
        }
        let (mut ambiguous_with, experiment) = match causes.first().or(minor.first()) {
            Some(first) => self.ties(ctx, &mut e, &x, first, evidence, sigma)?,
            None => (Vec::new(), None),
        };
        self.cost("the separating experiment");
        let gain =
            if mean(&baseline_holdout) > 0.0 { 1.0 - mean(&extended_holdout) / mean(&baseline_holdout) } else { 0.0 };
        let partial = partial(&x, &causes, &self.noise, &noise_estimates);
        // Held to the held-out runs and to the residual left (`judge.rs`).
        let bought = crate::judge::bought(&baseline_holdout, &extended_holdout, sigma);
        let left = crate::judge::residual_left(ctx, &pred, &self.noise);
        let at_bound = at_bound(&causes);
        let nearest: Vec<String> = e.ranked.iter().take(3).map(|r| r.hypothesis.id.clone()).collect();
        let (verdict, unexplained) = crate::judge::verdict(
            &mut causes,
            bought,
            self.opts.minor,
            left,
            &at_bound,
            !ambiguous_with.is_empty(),
            &nearest,
        );
        if unexplained.is_some() || causes.is_empty() {
            ambiguous_with.clear();
        }
        self.tick("done");
        let model = if x.chosen.is_empty() { None } else { x.model.take() };
        let named: Vec<String> = causes
            .iter()
            .chain(&minor)
            .flat_map(|f| std::iter::once(f.hypothesis.id.clone()).chain(f.same_dials.iter().cloned()))
            .chain(ambiguous_with.iter().cloned())
            .chain(unexplained.iter().flat_map(|u| u.candidates.iter().cloned()))
            .collect();
        let passed_over = crate::judge::passed_over(&e.ranked, &named, mean(&baseline_holdout), self.opts.threshold);
        let disagreeing = if self.opts.pots == patchboard_engine::PotMode::Settings {
            crate::screen::disagreeing(self.base, &e.screened, &e.baseline, self.opts.threshold)
        } else {
            Vec::new()
        };
        let implausible = crate::judge::implausible(&x.fit.found, ctx.runs, ctx.scales);
        self.own_states(ctx, model.as_ref(), &mut x.fit, &mut e.baseline)?;
        let d = Diagnosis {
            verdict,
            causes,
            minor,
            extended: x.fit,
            baseline: e.baseline,
            ambiguous_with,
            experiment,
            ranking: std::mem::take(&mut e.ranked),
            screen: e.screened,
            baseline_holdout,
            extended_holdout,
            gain,
            partial,
            unexplained,
            at_bound,
            disagreeing,
            fitted: ctx.runs.iter().map(|r| r.name.clone()).collect(),
            noise: self.noise.clone(),
            noise_estimates,
            nuisances: ctx.nuis,
            simulations: self.sims(),
            jacobians: self.mopts.jacobians.lock().unwrap_or_else(|p| p.into_inner()).clone(),
            costs: self.costs.clone(),
            extended_hypotheses: x.chosen,
            skipped: self.skipped.lock().expect("not poisoned").clone(),
            refused: self.mopts.refused.lock().unwrap_or_else(|p| p.into_inner()).clone().into_iter().collect(),
            threshold: self.opts.threshold,
            minor_share: self.opts.minor,
            dials: self.base_model.machine().pot_settings().into_iter().map(|(id, _)| id).collect(),
            held_out: self.set.runs.len() > 1,
            validation: Vec::new(),
            calibrated: None,
            scales: BTreeMap::new(),
            pots: self.opts.pots,
            passed_over,
            implausible,
        };
        Ok((d, model))
    }
}

impl Search<'_> {
    /// The explanation's prediction of the fitted runs, and the noise judged from the residual
    /// it leaves, white or coloured (`colour.rs`): every share and the verdict are judged
    /// against it from here on.
    fn judge_noise(
        &mut self,
        ctx: Context,
        e: &Explored,
        x: &mut Explanation,
    ) -> Result<(Vec<crate::reading::Prediction>, BTreeMap<String, NoiseEstimate>), SimError> {
        if x.model.is_none() && !x.chosen.is_empty() {
            x.model = Some(self.model_of(&x.chosen)?);
        }
        let pred = match &x.model {
            Some(m) if !x.chosen.is_empty() => m.simulate(ctx.runs, &x.fit.values)?,
            _ => self.base_model.simulate(ctx.runs, &e.baseline.values)?,
        };
        let mut estimates = crate::colour::judged_noise(ctx, &pred, &self.noise);
        // No noise exceeds what some fit leaves: the patch as it is, or a hypothesis alone.
        let fits = std::iter::once(("the patch as it is".to_string(), &e.baseline))
            .chain(e.ranked.iter().map(|r| (r.hypothesis.id.clone(), &r.fit)));
        for (what, fit) in fits {
            for (c, n) in estimates.iter_mut() {
                if let Some(&left) = fit.nrmse.get(c) {
                    n.at_most(&what, left);
                }
            }
        }
        for (c, n) in &estimates {
            self.noise.insert(c.clone(), n.used);
        }
        self.tick("the noise left");
        Ok((pred, estimates))
    }
}

/// The parameters of `causes` fitted on an end of their declared range (and away from their
/// neutral value), as `symbol = value (range lo … hi)`.
fn at_bound(causes: &[Finding]) -> Vec<String> {
    causes
        .iter()
        .flat_map(|f| f.params().map(move |(p, v, _)| (&f.hypothesis, p, v)))
        .filter(|(_, p, v)| p.on_end(*v))
        .map(|(h, p, v)| {
            let (lo, hi) = (crate::numbers::sig(p.lo), crate::numbers::sig(p.hi));
            let range = match h.effect {
                Effect::Pots(_) => "range (a freed pot's: from 0 to three times its setting, at most 1)",
                _ => "declared range",
            };
            format!("{}'s {} = {} sits on the end of its {range} [{lo}, {hi}]", h.id, p.symbol, crate::numbers::sig(v))
        })
        .collect()
}

/// How large a part of the residual the model's signals predict, against the white noise, makes
/// a fit partial ([`partial`]).
const PREDICTED: f64 = 0.5;

/// Why the fit is partial, when it is: a right model leaves the noise (in-sample error ≈
/// noise); a quarter more is structure left over. So is a part of the residual the model's
/// own signals predict (`colour.rs`), once it is half the recording's white noise (a misfit
/// √(1 + 0.5²) = 1.12 times the noise), however slow the rest, which is judged noise: found,
/// that part is model error, not noise that might be slow, and the basis reads only some of
/// it (on a pendulum with dry friction outside its catalogue, four pots standing in for it,
/// 86 % of the residual's excess over the white noise, 0.73 of the white noise itself).
/// The effects named are the causes (those minor are not), or all chosen where none is.
fn partial(
    x: &Explanation,
    causes: &[Finding],
    noise: &BTreeMap<String, f64>,
    estimates: &BTreeMap<String, NoiseEstimate>,
) -> Option<String> {
    let names = || match causes.is_empty() {
        true => x.chosen.iter().map(|h| h.id.as_str()).collect::<Vec<_>>().join(" + "),
        false => causes.iter().map(|f| f.hypothesis.id.as_str()).collect::<Vec<_>>().join(" + "),
    };
    let predicted = estimates
        .iter()
        .filter(|(_, n)| n.predictable > 0.0)
        .max_by(|a, b| (a.1.predictable / a.1.white.max(1e-9)).total_cmp(&(b.1.predictable / b.1.white.max(1e-9))));
    if let Some((c, n)) = predicted.filter(|(_, n)| !x.chosen.is_empty() && n.predictable >= PREDICTED * n.white) {
        return Some(format!(
            "the model's own signals predict {:.2} % of full scale of what the extended patch leaves on {c}, where the recording's white noise is {:.2} %: a structure remains, so the effect is {} only in part, or not exactly in the form the catalogue has, and its intervals, which assume that form, are too narrow",
            100.0 * n.predictable,
            100.0 * n.white,
            names()
        ));
    }
    let left = mean(&x.fit.nrmse);
    let floor =
        mean(&noise.iter().filter(|(c, _)| x.fit.nrmse.contains_key(*c)).map(|(c, v)| (c.clone(), *v)).collect());
    (!x.chosen.is_empty() && left > 1.25 * floor).then(|| {
            format!(
                "the extended patch still leaves {:.2} % of full scale where the noise is about {:.2} %: the effect is {} only in part, or not exactly in the form the catalogue has, and its intervals, which assume that form, are too narrow",
                100.0 * left,
                100.0 * floor,
                names()
            )
        })
}
