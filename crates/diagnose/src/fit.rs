//! Fitting a model to a recording set by simulation (output) error.
//!
//! Residuals are fractions of each pen's full scale, the nuisances solved in closed form at
//! every evaluation (`nuisance.rs`). The model is posed to the optimiser (`optimise.rs`: a
//! coarse scan of the parameter box, then Levenberg–Marquardt in box coordinates) as a
//! least-squares problem like any other. The 95 % intervals come from the curvature at the optimum, widened by
//! √((1+ρ)/(1−ρ)) for residuals whose lag-1 autocorrelation is ρ: correlated residuals carry
//! less information than their count says. A parameter the recordings do not fix (it trades
//! with others unseen, or nothing fitted depends on it: `identified.rs`) has the interval
//! −∞ … ∞; one not refined (scanned only) has NaN.

use crate::horizon;
use crate::model::{Model, SimError};
use crate::nuisance::{Found, Nuisances, Offsets, Residuals};
use crate::optimise::{self, LeastSquares};
use crate::recordings::Measured;
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;
use std::borrow::Cow;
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
    /// What the recordings fix of the parameters, from `jac` (`identified.rs`).
    pub identified: Option<crate::identified::Identified>,
    pub rows: Vec<usize>,
}

impl Fit {
    /// Without what only the linearised hold-out reads (the Jacobian, each row's run), once it
    /// has been read: on long records at high rates a ranking's Jacobians are gigabytes.
    pub fn lightened(mut self) -> Fit {
        self.jac = None;
        self.rows = Vec::new();
        self
    }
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
    /// From the engine's sensitivities, where it takes them (`jacobian.rs`); how it was taken
    /// is noted for the report.
    fn jacobian(&self, values: &[f64]) -> Option<DMatrix<f64>> {
        let j = self.model.jacobian(self.ctx, values).ok()?;
        self.model.noted(&j);
        j.ok()
    }
    /// Run by run, the heaviest first (the most residuals), each adding at least its sum of
    /// squares with offsets of its own ([`Context::run_floor`]), the calibration prior's from
    /// the start: stopped once that exceeds `bound`.
    fn cost_above(&self, values: &[f64], bound: f64) -> Option<f64> {
        let (model, ctx) = (self.model, self.ctx);
        let mut floor: f64 = model.prior_residuals(values, ctx.sigma).iter().map(|x| x * x).sum();
        let mut order: Vec<usize> = (0..ctx.runs.len()).collect();
        order.sort_by_key(|&i| std::cmp::Reverse(ctx.runs[i].channels.values().map(Vec::len).sum::<usize>()));
        for i in order {
            let pred = model.simulate(std::slice::from_ref(&ctx.runs[i]), values).ok()?;
            floor += ctx.run_floor(i, &pred[0]);
            if floor > bound {
                return Some(floor);
            }
        }
        self.residuals(values).map(|r| r.norm_squared())
    }
    fn jumps(&self) -> bool {
        horizon::jumping(self.ctx.runs)
    }
    fn scanned(&self) -> usize {
        // A patch fitted alone (its calibration) is scanned whole.
        match self.model.hypothesis_params() {
            0 => self.model.params().len(),
            k => k,
        }
    }
}

/// Fits `model`: from `start` (physical units), or a scan of the box when `None`; `patience`
/// bounds Levenberg–Marquardt's evaluations (about that many per parameter).
pub fn fit(model: &Model, ctx: Context, start: Option<&[f64]>, patience: usize) -> Result<Fit, SimError> {
    fitted(model, ctx, start, patience, false)
}

/// [`fit`] from a scan's point (`optimise::minimise_from_scan`): where a recorded channel
/// jumps, central chords look, once Levenberg–Marquardt stops, for a slope the forward one
/// cannot see.
pub fn fit_from_scan(model: &Model, ctx: Context, start: &[f64], patience: usize) -> Result<Fit, SimError> {
    fitted(model, ctx, Some(start), patience, true)
}

fn fitted(
    model: &Model,
    ctx: Context,
    start: Option<&[f64]>,
    patience: usize,
    from_scan: bool,
) -> Result<Fit, SimError> {
    if model.params().is_empty() {
        return finish(model, ctx, &[], None);
    }
    let (posed, start) = (Posed { model, ctx }, started(model, ctx, start));
    let o = match start.as_deref() {
        Some(s) if from_scan => optimise::minimise_from_scan(&posed, &model.neutral(), s, patience),
        s => optimise::minimise(&posed, &model.neutral(), s, patience),
    };
    let Some(o) = o else { return Err(unstarted(model)) };
    finish(model, ctx, &o.values, o.jacobian)
}

/// `start`, or where none is given on records of many cycles, the better of the two scans
/// (`horizon.rs`); `None` leaves the scan to the optimiser.
fn started<'s>(model: &Model, ctx: Context, start: Option<&'s [f64]>) -> Option<Cow<'s, [f64]>> {
    match start {
        Some(s) => Some(Cow::Borrowed(s)),
        None => horizon::cycling(ctx.runs).then(|| Cow::Owned(scan_point(model, ctx, None))),
    }
}

/// The values [`fit`] finds, the same to the bit, without the Jacobian at the optimum (one
/// simulation and one a parameter, or a difference of runs a parameter): for a refit whose
/// values alone are read — a held-out fold, a share's partial model.
pub fn fit_values(model: &Model, ctx: Context, start: Option<&[f64]>, patience: usize) -> Result<Vec<f64>, SimError> {
    if model.params().is_empty() {
        return Ok(model.complete(&[]));
    }
    match optimise::descend(&Posed { model, ctx }, &model.neutral(), started(model, ctx, start).as_deref(), patience) {
        Some(d) => Ok(model.complete(&d.values())),
        None => Err(unstarted(model)),
    }
}

/// The best of [`fit`] from each of `starts` (the least sum of squares, the first of equals),
/// the Jacobian taken at its optimum alone; the last error when none can be fitted.
pub fn fit_best(model: &Model, ctx: Context, starts: &[Vec<f64>], patience: usize) -> Result<Fit, SimError> {
    if model.params().is_empty() {
        return finish(model, ctx, &[], None);
    }
    let posed = Posed { model, ctx };
    let (mut best, mut failed) = (None, None);
    for s in starts {
        let Some(d) = optimise::descend(&posed, &model.neutral(), Some(s), patience) else {
            failed = Some(unstarted(model));
            continue;
        };
        match finish(model, ctx, &d.values(), None) {
            Ok(f) if best.as_ref().is_none_or(|(_, sse)| f.sse < *sse) => best = Some((d, f.sse)),
            Ok(_) => {}
            Err(e) => failed = Some(e),
        }
    }
    let Some((d, _)) = best else {
        return Err(failed.unwrap_or_else(|| SimError::Patch("no start to fit from".into())));
    };
    let o = d.optimum();
    finish(model, ctx, &o.values, o.jacobian)
}

fn unstarted(model: &Model) -> SimError {
    SimError::Patch(format!("model {:?} cannot be simulated at its starting point", ids(model)))
}

/// The best point of the coarse scan (and of `also`, physical units, when given), as a fit
/// with no intervals (a hypothesis that cannot win needs no more).
pub fn scan_only(model: &Model, ctx: Context, also: Option<&[f64]>) -> Result<Fit, SimError> {
    if model.params().is_empty() {
        return finish(model, ctx, &[], None);
    }
    let also = also.map(|v| model.complete(v));
    finish(model, ctx, &scan_point(model, ctx, also.as_deref()), None)
}

/// The best point of the scan of the whole records (and of `also`); where some run holds many
/// cycles, the point a scan over a growing horizon finds instead if it fits the whole records
/// better (`horizon.rs`).
fn scan_point(model: &Model, ctx: Context, also: Option<&[f64]>) -> Vec<f64> {
    let posed = Posed { model, ctx };
    let values = optimise::scan(&posed, &model.neutral(), also);
    let cost = |v: &[f64]| posed.residuals(v).map_or(f64::INFINITY, |r| r.norm_squared());
    match scan_growing(model, ctx, also) {
        Some(v) if cost(&v) < cost(&values) => v,
        _ => values,
    }
}

/// Where some run holds many cycles, the point a scan over a growing horizon finds: the scan
/// on the first part of every run, then Levenberg–Marquardt as the horizon doubles; `None` for
/// a set of few cycles, or where a part cannot be simulated.
fn scan_growing(model: &Model, ctx: Context, also: Option<&[f64]>) -> Option<Vec<f64>> {
    let (mut share, mut values) = (horizon::first_share(ctx.runs)?, None);
    while share < 1.0 {
        let runs: Vec<Measured> = ctx.runs.iter().map(|r| horizon::prefix(r, share)).collect();
        let problem = Posed { model, ctx: Context { runs: &runs, ..ctx } };
        let start = values.unwrap_or_else(|| optimise::scan(&problem, &model.neutral(), also));
        values = Some(optimise::descend_from_scan(&problem, &model.neutral(), &start, 4)?.values());
        share *= 2.0;
    }
    values
}

/// The Gauss–Newton point from the neutral values, physical units: each parameter stepped once
/// (1 % of its range, inwards), the linearised misfit minimised, clamped to the box. It finds
/// a small effect that falls between the scan's grid points, for one simulation a parameter,
/// and an effect that needs the calibration to move with it (a stiffer spring and a lower
/// natural frequency), which the scan, the calibration held, cannot. The step is taken only
/// along the combinations the recordings fix (`identified.rs`: in range units, 95 % within the
/// range): along one they do not (two offsets that act alike), the linear step is as large
/// as it is meaningless and, clamped, would spoil the rest. `r0` is the residual at the
/// neutral values (the patch as it is). `None` when a step fails.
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
        // In range units: the column per whole range.
        cols.push((r1 - r0) * (span / d));
    }
    let svd = DMatrix::from_columns(&cols).svd(true, true);
    let (u, vt) = (svd.u.as_ref()?, svd.v_t.as_ref()?);
    let mut step = DVector::zeros(params.len());
    for (k, &sigma) in svd.singular_values.iter().enumerate() {
        if crate::identified::seen(sigma, ctx.sigma) {
            step -= vt.row(k).transpose() * (u.column(k).dot(r0) / sigma);
        }
    }
    step.iter().all(|s| s.is_finite()).then(|| {
        params
            .iter()
            .zip(&neutral)
            .zip(step.iter())
            .map(|((p, n), s)| (n + s * (p.hi - p.lo)).clamp(p.lo, p.hi))
            .collect()
    })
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
    let identified = jac.as_ref().filter(|_| !values.is_empty()).map(|j| {
        let s = inflate * (sse / n.saturating_sub(k).max(1) as f64).sqrt();
        let widths: Vec<f64> = model.params().iter().map(|p| p.hi - p.lo).collect();
        crate::identified::identify(j, &widths, s)
    });
    let intervals = match &identified {
        Some(id) => values
            .iter()
            .enumerate()
            .map(|(i, v)| match id.cov[(i, i)] {
                _ if !id.fixed[i] => (f64::NEG_INFINITY, f64::INFINITY),
                c if c >= 0.0 && c.is_finite() => (v - 1.96 * c.sqrt(), v + 1.96 * c.sqrt()),
                _ => (f64::NAN, f64::NAN),
            })
            .collect(),
        None => vec![(f64::NAN, f64::NAN); values.len()],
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
        identified,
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
                fit_values(model, Context { runs: &train, ..ctx }, Some(start), 2)?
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
/// Gauss–Newton step, Δᵢ = −(J₋ᵢᵀJ₋ᵢ)⁻¹J₋ᵢᵀr₋ᵢ, each parameter's part cut to stay within its
/// `bounds` as a refit's is, and run i's residuals move by JᵢΔᵢ. No simulation; close to the
/// exact refit near the optimum. Mean over channels of the RMS.
pub fn holdout_linear(fit: &Fit, channels: &[String], ctx: Context, bounds: &[(f64, f64)]) -> f64 {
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
        let rows: Vec<usize> = (0..fit.r.len()).filter(|&k| fit.rows[k] == i).collect();
        for (k, moved) in rows.iter().zip(held_out_linear(fit, j, (i, &rows), bounds).iter()) {
            let e = acc.entry(row_channel[*k].1.clone()).or_default();
            e.0 += moved * moved;
            e.1 += 1;
        }
    }
    mean(&acc.into_iter().map(|(c, (s, n))| (c, (s / n.max(1) as f64).sqrt())).collect())
}

/// Run `i`'s residuals (its `rows`) after the linearised refit without it: the parameters the
/// other runs see stepped by Δᵢ = −(J₋ᵢᵀJ₋ᵢ)⁻¹J₋ᵢᵀr₋ᵢ, then the run's own (per-run initial
/// states, which nothing else sees) by one Gauss–Newton step on its own residuals, each cut to
/// end within `bounds`. Unmoved when a step is singular.
fn held_out_linear(fit: &Fit, j: &DMatrix<f64>, (i, rows): (usize, &[usize]), bounds: &[(f64, f64)]) -> DVector<f64> {
    let keep: Vec<usize> = (0..fit.r.len()).filter(|&k| fit.rows[k] != i).collect();
    let jt = DMatrix::from_fn(keep.len(), j.ncols(), |a, b| j[(keep[a], b)]);
    let rt = DVector::from_iterator(keep.len(), keep.iter().map(|&k| fit.r[k]));
    let seen: Vec<usize> = (0..j.ncols()).filter(|&c| jt.column(c).norm() > 0.0).collect();
    let ji = DMatrix::from_fn(rows.len(), j.ncols(), |a, b| j[(rows[a], b)]);
    let mut ri = DVector::from_iterator(rows.len(), rows.iter().map(|&k| fit.r[k]));
    let step = |jm: &DMatrix<f64>, r: &DVector<f64>, cols: &[usize]| -> Option<DVector<f64>> {
        let js = jm.select_columns(cols);
        let d = (js.transpose() * &js).try_inverse().map(|m| -(m * js.transpose() * r))?;
        Some(within(&fit.values, bounds, cols, d))
    };
    if let Some(d) = step(&jt, &rt, &seen) {
        ri += ji.select_columns(&seen) * d;
    }
    let own: Vec<usize> = (0..j.ncols()).filter(|c| !seen.contains(c) && ji.column(*c).norm() > 0.0).collect();
    if !own.is_empty() {
        if let Some(d) = step(&ji, &ri, &own) {
            ri += ji.select_columns(&own) * d;
        }
    }
    ri
}

/// The step `d` (along the parameters `cols`) from `values` with each parameter's part cut to
/// end within its `bounds` (where they are known), as a refit clamps each.
fn within(values: &[f64], bounds: &[(f64, f64)], cols: &[usize], mut d: DVector<f64>) -> DVector<f64> {
    for (&c, dc) in cols.iter().zip(d.iter_mut()) {
        if let (Some(&v), Some(&(lo, hi))) = (values.get(c), bounds.get(c)) {
            *dc = (v + *dc).clamp(lo.min(v), hi.max(v)) - v;
        }
    }
    d
}

/// The error on the validation runs, which the fit never saw, of `model` at `values` (fitted to
/// the estimation runs): RMS per channel, full scales. Each validation run's offsets are its
/// own when they are per run, the estimation runs' when common; its own initial states (per-run
/// calibration) are read from its own record ([`own_states`]).
pub fn validation_error(model: &Model, ctx: Context, values: &[f64]) -> Result<BTreeMap<String, f64>, SimError> {
    Ok(held_out(model, ctx, ctx.validation, values)?.nrmse())
}

/// The residuals of runs `test`, which the fit to `ctx.runs` never saw, at `values`: each test
/// run's own offsets when they are per run, the fitted runs' when common, and its own initial
/// states fitted to it.
fn held_out(model: &Model, ctx: Context, test: &[Measured], values: &[f64]) -> Result<Residuals, SimError> {
    let common = common_offsets(model, ctx, values)?;
    let (values, _) = own_states_with(model, ctx, test, values, common.as_ref())?;
    held_out_at(model, ctx, test, &values, common.as_ref())
}

/// The offsets the fitted runs share, when offsets are common: what a held-out run is read with.
fn common_offsets(model: &Model, ctx: Context, values: &[f64]) -> Result<Option<Found>, SimError> {
    if ctx.nuis.offsets != Offsets::Common {
        return Ok(None);
    }
    Ok(Some(ctx.residuals(&model.simulate(ctx.runs, values)?).found))
}

fn held_out_at(
    model: &Model,
    ctx: Context,
    test: &[Measured],
    values: &[f64],
    common: Option<&Found>,
) -> Result<Residuals, SimError> {
    let pred = model.simulate(test, values)?;
    let Some(fitted) = common else {
        return Ok(Context { runs: test, ..ctx }.residuals(&pred));
    };
    let mut res = crate::nuisance::residuals(test, &pred, ctx.scales, Nuisances { offsets: Offsets::None, ..ctx.nuis });
    for (_, c, r) in &mut res.parts {
        let fs = ctx.scales.get(c.as_str()).copied().unwrap_or(1.0);
        let o = fitted.offsets.get(c.as_str()).and_then(|v| v.first()).copied().unwrap_or(0.0);
        r.iter_mut().for_each(|x| *x -= o / fs);
    }
    Ok(res)
}

/// Each own state fitted: its index in the parameter vector and its 95 % interval.
pub type OwnIntervals = Vec<(usize, (f64, f64))>;

/// `values` with the own initial states (per-run calibration parameters) of each run of
/// `test` — runs the fit to `ctx.runs` never saw — fitted to that run's record alone, every
/// other parameter held: no other run can tell where a run started, so its own record is read
/// for it, as a benchmark's state-initialisation window is. Also each fitted parameter's index
/// and 95 % interval. A run with no per-run parameters costs nothing.
pub fn own_states(
    model: &Model,
    ctx: Context,
    test: &[Measured],
    values: &[f64],
) -> Result<(Vec<f64>, OwnIntervals), SimError> {
    let common = common_offsets(model, ctx, values)?;
    own_states_with(model, ctx, test, values, common.as_ref())
}

fn own_states_with(
    model: &Model,
    ctx: Context,
    test: &[Measured],
    values: &[f64],
    common: Option<&Found>,
) -> Result<(Vec<f64>, OwnIntervals), SimError> {
    let mut values = model.complete(values);
    let mut intervals = Vec::new();
    let k0 = model.hypothesis_params();
    let (neutral, params) = (model.neutral(), model.params());
    for run in test {
        let free: Vec<usize> = (model.calibration().params.iter().enumerate())
            .filter(|(_, c)| c.run.as_deref() == Some(run.name.as_str()))
            .map(|(i, _)| k0 + i)
            .collect();
        if free.is_empty() {
            continue;
        }
        let own = OwnStates { model, ctx, run: std::slice::from_ref(run), full: values.clone(), free: &free, common };
        // From where the values stand, else from the defaults, else from the box's centre: a
        // start the run cannot be simulated from (an initial level above a fitted rim) is
        // passed over.
        let starts: [Vec<f64>; 3] = [
            free.iter().map(|&i| values[i]).collect(),
            free.iter().map(|&i| neutral[i]).collect(),
            free.iter().map(|&i| 0.5 * (params[i].lo + params[i].hi)).collect(),
        ];
        let Some(start) = starts.iter().find(|s| own.residuals(s).is_some()) else { continue };
        let Some(o) = optimise::minimise(&own, start, Some(start), 20) else { continue };
        for (&i, v) in free.iter().zip(&o.values) {
            values[i] = *v;
        }
        let (Some(j), Some(r)) = (o.jacobian, own.residuals(&o.values)) else { continue };
        let s = (r.norm_squared() / r.len().saturating_sub(free.len()).max(1) as f64).sqrt();
        let widths: Vec<f64> = own.bounds().iter().map(|(lo, hi)| hi - lo).collect();
        let id = crate::identified::identify(&j, &widths, s);
        for (a, (&i, v)) in free.iter().zip(&o.values).enumerate() {
            let half = 1.96 * id.cov[(a, a)].max(0.0).sqrt();
            intervals.push((i, if id.fixed[a] { (v - half, v + half) } else { (f64::NEG_INFINITY, f64::INFINITY) }));
        }
    }
    Ok((values, intervals))
}

/// One held-out run's own initial states as the optimiser sees them: the rest held at `full`.
struct OwnStates<'a> {
    model: &'a Model,
    ctx: Context<'a>,
    run: &'a [Measured],
    full: Vec<f64>,
    free: &'a [usize],
    common: Option<&'a Found>,
}

impl LeastSquares for OwnStates<'_> {
    fn bounds(&self) -> Vec<(f64, f64)> {
        let params = self.model.params();
        self.free.iter().map(|&i| (params[i].lo, params[i].hi)).collect()
    }
    fn residuals(&self, v: &[f64]) -> Option<DVector<f64>> {
        let mut full = self.full.clone();
        for (&i, x) in self.free.iter().zip(v) {
            full[i] = *x;
        }
        let res = held_out_at(self.model, self.ctx, self.run, &full, self.common).ok()?;
        Some(DVector::from_vec(res.flat()))
    }
}
