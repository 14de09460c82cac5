//! Selection: every hypothesis fitted alone and ranked by BIC and leave-one-run-out error;
//! the pots screened; effects added greedily while they pay; each effect's share of the gain
//! weighed against the noise; the verdict, and the experiment when two explanations tie.

use crate::calibration::{calibrate, Calibrated};
use crate::fit::mean;
use crate::manifest::Role;
use crate::model::{Model, ModelOptions, SimError};
use crate::nuisance::Context;
use crate::nuisance::{drift_screen, noise_level, Drift, Nuisances, Offsets, Scales};
use crate::reading::Prediction;
use crate::recordings::{Measured, RecordingSet};
use crate::stages::{Explanation, Explored, Search};
use crate::uncertain::Calibration;
use patchboard_patch::Patch;
use std::sync::atomic::AtomicUsize;
use std::sync::Arc;

pub use crate::diagnosis::{Diagnosis, Finding, Options, Ranked, Verdict};

/// The whole diagnosis of a recording set against a patch.
///
/// The rig's nuisances left to the diagnosis (`auto` offsets or drift) are resolved by BIC:
/// the explanation is first found allowing offsets per run (transducers re-zeroed between
/// runs, the safer reading) and no drift, then refitted under each other reading (offsets
/// common to the runs, a drift per run on the channels whose residuals trend enough to pay
/// for it); when one scores better (per-run offsets
/// that only threw information away, or a drift an effect was bending towards), the ranking
/// is scored again and the explanation grown further under it.
pub fn diagnose(base: &Patch, set: &RecordingSet, opts: &Options) -> Result<Diagnosis, SimError> {
    opts.check().map_err(SimError::Options)?;
    let (est, val): (Vec<Measured>, Vec<Measured>) =
        set.runs.iter().cloned().partition(|r| r.spec.role != Role::Validation);
    if est.is_empty() {
        return Err(SimError::Patch(
            "every run of the set is a validation run: mark at least one `role: estimation` to fit".into(),
        ));
    }
    let names: Vec<String> = set.runs.iter().map(|r| r.name.clone()).collect();
    let mut mopts = ModelOptions {
        pots: opts.pots,
        calibration: Arc::new(Calibration::of(base, &names)),
        ..ModelOptions::default()
    };
    let mut base_model = Model::new(base, &[], &mopts)?;
    let scales: Scales = base_model.machine().pens().map(|p| (p.id.clone(), p.full_scale.abs())).collect();
    let noise = noise_level(&set.runs, &scales);
    let sigma = mean(&noise).max(1e-4);
    // The calibration first: every model then starts from it.
    let calibrated = if mopts.calibration.is_empty() {
        None
    } else {
        let ctx = Context { runs: &est, scales: &scales, nuis: opts.nuisances, validation: &val, sigma };
        let c = calibrate_first(&base_model, ctx)?;
        mopts.calibrated = Some(Arc::new(c.values.clone()));
        base_model = Model::new(base, &[], &mopts)?;
        Some(c)
    };
    let mut w = Search {
        base,
        set,
        opts,
        mopts,
        base_model,
        channels: set.channels(),
        noise,
        costs: Vec::new(),
        done: AtomicUsize::new(0),
        skipped: Default::default(),
        evidence: 1.0,
        dials: Default::default(),
    };
    // The rig's nuisances: when left to the diagnosis (auto), the explanation is found with
    // per-run offsets and no drift; the channels on which it leaves a trend worth its
    // parameters are found from its residuals; it is refitted under each other reading, and
    // the best by BIC kept. If that is another, the ranking is scored again under it and the
    // explanation grown from the better of what was refitted and the new ranking's best.
    let given = opts.nuisances;
    let offsets = match given.offsets {
        Offsets::Auto => vec![Offsets::PerRun, Offsets::Common],
        o => vec![o],
    };
    let plain = if given.drift == Drift::Auto { Drift::Off } else { given.drift };
    let ctx = Context {
        runs: &est,
        scales: &scales,
        nuis: Nuisances { offsets: offsets[0], drift: plain },
        validation: &val,
        sigma,
    };
    let e = w.explore(ctx)?;
    let x = w.first(&e);
    w.evidence = w.evidence_at(ctx, &e, &x)?;
    let x = w.grown(ctx, &e, x)?;
    w.cost("effects added jointly");
    let drifts = match given.drift {
        Drift::Auto => drift_readings(&w, ctx, &x, plain)?,
        _ => vec![plain],
    };
    let readings: Vec<Nuisances> =
        offsets.iter().flat_map(|&o| drifts.iter().map(move |&d| Nuisances { offsets: o, drift: d })).collect();
    let mut best: Option<(Context, Explanation)> = None;
    for nuis in &readings[1..] {
        let other = Context { nuis: *nuis, ..ctx };
        let again = Explanation { chosen: x.chosen.clone(), fit: x.fit.clone(), model: None };
        // Under another reading the effects found may be what soaked up a nuisance: the
        // patch as it is competes too.
        let bare = Explanation { chosen: Vec::new(), fit: w.baseline_fit(other)?, model: None };
        for xo in [w.refit(other, again)?, bare] {
            if xo.fit.bic < best.as_ref().map_or(x.fit.bic, |(_, b)| b.fit.bic) {
                best = Some((other, xo));
            }
        }
    }
    if readings.len() > 1 {
        w.cost("refitted under the other readings of the rig");
    }
    let finish = |mut d: Diagnosis| {
        d.calibrated = calibrated.clone();
        d.validation = val.iter().map(|r| r.name.clone()).collect();
        d.fitted = est.iter().map(|r| r.name.clone()).collect();
        d.scales = scales.clone();
        d
    };
    let Some((other, xo)) = best else {
        return w.conclude(ctx, e, x).map(|(d, _)| finish(d));
    };
    let e = w.rescore(other, e)?;
    let xo = regrow(&mut w, other, &e, xo)?;
    w.cost("effects added jointly under that reading");
    w.conclude(other, e, xo).map(|(d, _)| finish(d))
}

/// The calibration stage (the patch's uncertain constants and unknown initial states, from
/// several starts), under per-run offsets (or the offsets asked for) and no drift.
fn calibrate_first(base_model: &Model, ctx: Context) -> Result<Calibrated, SimError> {
    let offsets = if ctx.nuis.offsets == Offsets::Auto { Offsets::PerRun } else { ctx.nuis.offsets };
    calibrate(base_model, Context { nuis: Nuisances { offsets, drift: Drift::Off }, ..ctx })
}

/// The drifts worth reading beside `plain`: the drifting channels are screened at the
/// explanation and at the patch as it is (an effect that bent towards a drift hides it from
/// the first screen).
fn drift_readings(w: &Search, ctx: Context, x: &Explanation, plain: Drift) -> Result<Vec<Drift>, SimError> {
    let mut drifts = vec![plain];
    let model = if x.chosen.is_empty() { None } else { Some(w.model_of(&x.chosen)?) };
    let at_x = model.as_ref().unwrap_or(&w.base_model).simulate(ctx.runs, &x.fit.values)?;
    let at_base = w.base_model.simulate(ctx.runs, &[])?;
    for pred in [at_x, at_base] {
        let d = drift_screen(ctx.runs, &ctx.residuals(&pred), ctx.scales);
        if !drifts.contains(&d) {
            drifts.push(d);
        }
    }
    Ok(drifts)
}

/// Under the better reading of the rig, the explanation grown again: from the ranking's best
/// under it, and from what was refitted when that is another (the better of the two:
/// `Search::better`).
fn regrow(w: &mut Search, other: Context, e: &Explored, xo: Explanation) -> Result<Explanation, SimError> {
    let fresh = w.first(e);
    let same = |a: &Explanation, b: &Explanation| {
        a.chosen.len() == b.chosen.len() && a.chosen.iter().zip(&b.chosen).all(|(p, q)| p.id == q.id)
    };
    if xo.chosen.is_empty() || same(&xo, &fresh) {
        return w.grown(other, e, fresh);
    }
    let a = w.grow(other, &e.ranked, xo)?;
    let b = w.grown(other, e, fresh)?;
    Ok(w.better(a, b))
}

/// Every run of the set predicted by the patch as it is (calibrated, when it declares a
/// calibration) and by the extended patch at the diagnosis's values: what the charts and the
/// symptoms read.
pub fn predictions(
    base: &Patch,
    set: &RecordingSet,
    d: &Diagnosis,
) -> Result<(Vec<Prediction>, Vec<Prediction>), SimError> {
    let names: Vec<String> = set.runs.iter().map(|r| r.name.clone()).collect();
    let mopts = ModelOptions {
        pots: d.pots,
        calibration: Arc::new(Calibration::of(base, &names)),
        calibrated: d.calibrated.as_ref().map(|c| Arc::new(c.values.clone())),
        ..ModelOptions::default()
    };
    let base_model = Model::new(base, &[], &mopts)?;
    let ext_model = Model::new(base, &d.extended_hypotheses, &mopts)?;
    Ok((base_model.simulate(&set.runs, &d.baseline.values)?, ext_model.simulate(&set.runs, &d.extended.values)?))
}
