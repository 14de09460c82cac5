//! Fitting a model to a recording set by simulation (output) error.
//!
//! Residuals are fractions of each pen's full scale, the nuisances solved in closed form at
//! every evaluation (`nuisance.rs`). The model is posed to the optimiser (`optimise.rs`: a
//! coarse scan of the parameter box, then Levenberg–Marquardt in box coordinates) as a
//! least-squares problem like any other. The 95 % intervals come from the curvature at the optimum, widened by
//! √((1+ρ)/(1−ρ)) for residuals whose lag-1 autocorrelation is ρ: correlated residuals carry
//! less information than their count says.

use crate::model::{Model, SimError};
use crate::nuisance::{Found, Nuisances, Offsets, Residuals};
use crate::optimise::{self, LeastSquares};
use crate::recordings::Measured;
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;
use std::collections::BTreeMap;

pub use crate::nuisance::Context;

/// What a fit found.
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    /// The hypotheses fitted, by id, in the model's order.
    pub ids: Vec<String>,
    /// Parameter values, physical units, in the model's order.
    pub values: Vec<f64>,
    /// 95 % intervals.
    pub intervals: Vec<(f64, f64)>,
    pub found: Found,
    pub sse: f64,
    pub n: usize,
    /// Parameters counted by the information criterion (the model's and the nuisances).
    pub k: usize,
    pub bic: f64,
    /// RMS error per channel, full scales.
    pub nrmse: BTreeMap<String, f64>,
    /// The residuals at the optimum and their Jacobian in physical units (one row each), and
    /// the run of each row: what the linearised leave-one-run-out needs.
    pub r: DVector<f64>,
    pub jac: Option<DMatrix<f64>>,
    pub rows: Vec<usize>,
}

/// A model against a recording set, as the optimiser sees it.
struct Posed<'a> {
    model: &'a Model,
    ctx: Context<'a>,
}

impl LeastSquares for Posed<'_> {
    fn bounds(&self) -> Vec<(f64, f64)> {
        self.model.params().iter().map(|p| (p.lo, p.hi)).collect()
    }
    fn residuals(&self, values: &[f64]) -> Option<DVector<f64>> {
        self.model.residuals(self.ctx, values).ok()
    }
}

/// Fits `model`: from `start` (physical units), or a scan of the box when `None`; `patience`
/// bounds Levenberg–Marquardt's evaluations (about that many per parameter).
pub fn fit(model: &Model, ctx: Context, start: Option<&[f64]>, patience: usize) -> Result<Fit, SimError> {
    if model.params().is_empty() {
        return finish(model, ctx, &[], None);
    }
    let Some(o) = optimise::minimise(&Posed { model, ctx }, &model.neutral(), start, patience) else {
        return Err(SimError::Patch(format!("model {:?} cannot be simulated at its starting point", ids(model))));
    };
    finish(model, ctx, &o.values, o.jacobian)
}

/// The best point of the coarse scan (and of `also`, physical units, when given), as a fit
/// with no intervals (a hypothesis that cannot win needs no more).
pub fn scan_only(model: &Model, ctx: Context, also: Option<&[f64]>) -> Result<Fit, SimError> {
    if model.params().is_empty() {
        return finish(model, ctx, &[], None);
    }
    let also = also.map(|v| model.complete(v));
    let values = optimise::scan(&Posed { model, ctx }, &model.neutral(), also.as_deref());
    finish(model, ctx, &values, None)
}

/// The Gauss–Newton point from the neutral values, physical units: each parameter stepped once
/// (1 % of its range, inwards), the linearised misfit minimised, clamped to the box. It finds
/// a small effect that falls between the scan's grid points, for one simulation a parameter.
/// `r0` is the residual at the neutral values (the patch as it is). `None` when a step fails
/// or the linear problem is singular.
pub fn linear_point(model: &Model, ctx: Context, r0: &DVector<f64>) -> Option<Vec<f64>> {
    let params = model.params();
    let neutral = model.neutral();
    let mut cols = Vec::with_capacity(params.len());
    for (j, p) in params.iter().enumerate() {
        let span = p.hi - p.lo;
        let d = if neutral[j] + 0.01 * span <= p.hi { 0.01 * span } else { -0.01 * span };
        let mut v = neutral.clone();
        v[j] += d;
        let r1 = model.residuals(ctx, &v).ok()?;
        if r1.len() != r0.len() || d == 0.0 {
            return None;
        }
        cols.push((r1 - r0) / d);
    }
    let j = DMatrix::from_columns(&cols);
    let step = (j.transpose() * &j).lu().solve(&(-(j.transpose() * r0)))?;
    step.iter()
        .all(|s| s.is_finite())
        .then(|| params.iter().zip(&neutral).zip(step.iter()).map(|((p, n), s)| (n + s).clamp(p.lo, p.hi)).collect())
}

fn ids(model: &Model) -> Vec<String> {
    model.hypotheses.iter().map(|h| h.id.clone()).collect()
}

/// The fit at `values`: residuals, information criterion, intervals.
pub fn finish(model: &Model, ctx: Context, values: &[f64], jac: Option<DMatrix<f64>>) -> Result<Fit, SimError> {
    let values = &model.complete(values)[..];
    let pred = model.simulate(ctx.runs, values)?;
    let res = ctx.residuals(&pred);
    let prior = model.prior_residuals(values, ctx.sigma);
    let n = res.n();
    let sse = res.sse() + prior.iter().map(|x| x * x).sum::<f64>();
    let k = values.len() + res.k;
    let bic = n as f64 * (sse / n.max(1) as f64).max(1e-300).ln() + k as f64 * (n.max(1) as f64).ln() + model.prior();
    let rho = res.autocorrelation().max(0.0);
    let inflate = ((1.0 + rho) / (1.0 - rho)).sqrt();
    let intervals = match &jac {
        Some(j) if !values.is_empty() => {
            let s2 = sse / n.saturating_sub(k).max(1) as f64;
            let cov = (j.transpose() * j).try_inverse().map(|m| m * s2);
            values
                .iter()
                .enumerate()
                .map(|(i, v)| match &cov {
                    Some(c) if c[(i, i)] >= 0.0 && c[(i, i)].is_finite() => {
                        let half = 1.96 * inflate * c[(i, i)].sqrt();
                        (v - half, v + half)
                    }
                    _ => (f64::NAN, f64::NAN),
                })
                .collect()
        }
        _ => vec![(f64::NAN, f64::NAN); values.len()],
    };
    // The prior's rows belong to no run.
    let rows = res
        .parts
        .iter()
        .flat_map(|(run, _, r)| std::iter::repeat_n(*run, r.len()))
        .chain(std::iter::repeat_n(usize::MAX, prior.len()))
        .collect();
    Ok(Fit {
        ids: ids(model),
        values: values.to_vec(),
        intervals,
        nrmse: res.nrmse(),
        found: res.found.clone(),
        r: DVector::from_vec(res.flat().into_iter().chain(prior).collect()),
        jac,
        rows,
        sse,
        n,
        k,
        bic,
    })
}

/// Mean over channels of a per-channel error.
pub fn mean(m: &BTreeMap<String, f64>) -> f64 {
    if m.is_empty() {
        0.0
    } else {
        m.values().sum::<f64>() / m.len() as f64
    }
}

/// Leave-one-run-out, exactly: each run predicted by the model refitted to the others (from
/// the all-runs optimum `start`, a short budget). RMS per channel, full scales.
pub fn holdout(model: &Model, ctx: Context, start: &[f64]) -> Result<BTreeMap<String, f64>, SimError> {
    if !ctx.validation.is_empty() {
        return validation_error(model, ctx, start);
    }
    let runs = ctx.runs;
    if runs.len() < 2 {
        // One run: nothing can be held out; the in-sample error stands in (the report says so).
        return Ok(finish(model, ctx, start, None)?.nrmse);
    }
    // Per held-out run: (channel, sum of squares, samples).
    type Part = Vec<(String, f64, usize)>;
    let parts: Vec<Result<Part, SimError>> = (0..runs.len())
        .into_par_iter()
        .map(|i| {
            let train: Vec<Measured> =
                runs.iter().enumerate().filter(|(j, _)| *j != i).map(|(_, r)| r.clone()).collect();
            let values = if start.is_empty() {
                Vec::new()
            } else {
                fit(model, Context { runs: &train, ..ctx }, Some(start), 2)?.values
            };
            let test = std::slice::from_ref(&runs[i]);
            let res = held_out(model, Context { runs: &train, ..ctx }, test, &values)?;
            Ok(res.parts.iter().map(|(_, c, r)| (c.clone(), r.iter().map(|x| x * x).sum(), r.len())).collect())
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

/// Leave-one-run-out, linearised at the all-runs optimum: the refit without run i is one
/// Gauss–Newton step, Δᵢ = −(J₋ᵢᵀJ₋ᵢ)⁻¹J₋ᵢᵀr₋ᵢ, and run i's residuals move by JᵢΔᵢ. No
/// simulation; close to the exact refit near the optimum. Mean over channels of the RMS.
pub fn holdout_linear(fit: &Fit, channels: &[String], ctx: Context) -> f64 {
    let Some(j) = &fit.jac else { return mean(&fit.nrmse) };
    let runs = ctx.runs.len();
    if runs < 2 || fit.r.len() != j.nrows() {
        return mean(&fit.nrmse);
    }
    // The channel of each row, in the order `residuals` lays them out.
    let mut row_channel = Vec::with_capacity(fit.r.len());
    for (run, r) in ctx.runs.iter().enumerate() {
        for c in r.channels.keys() {
            if channels.contains(c) {
                row_channel.extend(std::iter::repeat_n((run, c.clone()), r.t.len()));
            }
        }
    }
    if row_channel.len() != fit.rows.iter().filter(|&&r| r != usize::MAX).count() {
        return mean(&fit.nrmse);
    }
    let mut acc: BTreeMap<String, (f64, usize)> = BTreeMap::new();
    for i in 0..runs {
        let keep: Vec<usize> = (0..fit.r.len()).filter(|&k| fit.rows[k] != i).collect();
        let jt = DMatrix::from_fn(keep.len(), j.ncols(), |a, b| j[(keep[a], b)]);
        let rt = DVector::from_iterator(keep.len(), keep.iter().map(|&k| fit.r[k]));
        let delta = (jt.transpose() * &jt).try_inverse().map(|m| -(m * jt.transpose() * rt));
        for k in (0..fit.r.len()).filter(|&k| fit.rows[k] == i) {
            let moved = match &delta {
                Some(d) => fit.r[k] + (j.row(k) * d)[0],
                None => fit.r[k],
            };
            let e = acc.entry(row_channel[k].1.clone()).or_default();
            e.0 += moved * moved;
            e.1 += 1;
        }
    }
    mean(&acc.into_iter().map(|(c, (s, n))| (c, (s / n.max(1) as f64).sqrt())).collect())
}

/// The error on the validation runs, which the fit never saw, of `model` at `values` (fitted to
/// the estimation runs): RMS per channel, full scales. Each validation run's offsets are its
/// own when they are per run, the estimation runs' when common.
pub fn validation_error(model: &Model, ctx: Context, values: &[f64]) -> Result<BTreeMap<String, f64>, SimError> {
    Ok(held_out(model, ctx, ctx.validation, values)?.nrmse())
}

/// The residuals of runs `test`, which the fit to `ctx.runs` never saw, at `values`: each test
/// run's own offsets when they are per run, the fitted runs' when common.
fn held_out(model: &Model, ctx: Context, test: &[Measured], values: &[f64]) -> Result<Residuals, SimError> {
    let pred = model.simulate(test, values)?;
    if ctx.nuis.offsets != Offsets::Common {
        return Ok(Context { runs: test, ..ctx }.residuals(&pred));
    }
    let fitted = ctx.residuals(&model.simulate(ctx.runs, values)?);
    let mut res = crate::nuisance::residuals(test, &pred, ctx.scales, Nuisances { offsets: Offsets::None, ..ctx.nuis });
    for (_, c, r) in &mut res.parts {
        let fs = ctx.scales.get(c.as_str()).copied().unwrap_or(1.0);
        let o = fitted.found.offsets.get(c.as_str()).and_then(|v| v.first()).copied().unwrap_or(0.0);
        r.iter_mut().for_each(|x| *x -= o / fs);
    }
    Ok(res)
}
