//! Fitting a model to a recording set by simulation (output) error.
//!
//! Residuals are normalised by each channel's full scale; one offset per channel (common to
//! all runs, as a mis-zeroed sensor would be) is a nuisance parameter, solved in closed form
//! at every evaluation. The cost is not smooth (stiction and dead band switch), so a coarse
//! scan of the parameter box comes before Levenberg–Marquardt, which works in box-normalised
//! coordinates with forward differences of a finite step.

use crate::recordings::Measured;
use crate::simulate::{Model, Prediction, SimError};
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{DMatrix, DVector, Dyn, Owned};
use rayon::prelude::*;
use std::collections::BTreeMap;

/// Full scale of each channel, the unit of the normalised residuals.
pub fn full_scale(channel: &str) -> f64 {
    match channel {
        "theta" => 35.0,
        "theta_dot" => 10.0,
        "p_l" => 3000.0,
        "z" => 0.5,
        "y" => 17.0,
        _ => 1.0,
    }
}

/// What a fit found.
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    pub hypotheses: Vec<&'static str>,
    /// Parameter values, physical units, in the model's order.
    pub values: Vec<f64>,
    /// 95 % intervals from the curvature at the optimum.
    pub intervals: Vec<(f64, f64)>,
    pub offsets: BTreeMap<String, f64>,
    /// Sum of squared normalised residuals, and how many there are.
    pub sse: f64,
    pub n: usize,
    /// Parameters counted by the information criterion (model parameters and offsets).
    pub k: usize,
    pub bic: f64,
    /// Normalised RMS error per channel.
    pub nrmse: BTreeMap<String, f64>,
    pub evaluations: usize,
}

/// The residual vector of a prediction, with the per-channel offsets that minimise it.
pub fn residuals(
    runs: &[Measured],
    pred: &[Prediction],
    offsets: Option<&BTreeMap<String, f64>>,
) -> (Vec<f64>, BTreeMap<String, f64>) {
    let mut sums: BTreeMap<String, (f64, usize)> = BTreeMap::new();
    for (r, p) in runs.iter().zip(pred) {
        for (c, meas) in &r.channels {
            let e = sums.entry(c.clone()).or_default();
            for (m, s) in meas.iter().zip(&p[c]) {
                e.0 += m - s;
                e.1 += 1;
            }
        }
    }
    let offs: BTreeMap<String, f64> = match offsets {
        Some(o) => o.clone(),
        None => sums.into_iter().map(|(c, (s, n))| (c, s / n.max(1) as f64)).collect(),
    };
    let mut out = Vec::new();
    for (r, p) in runs.iter().zip(pred) {
        for (c, meas) in &r.channels {
            let (fs, off) = (full_scale(c), offs.get(c).copied().unwrap_or(0.0));
            out.extend(meas.iter().zip(&p[c]).map(|(m, s)| (m - s - off) / fs));
        }
    }
    (out, offs)
}

/// Normalised RMS error per channel.
pub fn nrmse(runs: &[Measured], pred: &[Prediction], offsets: &BTreeMap<String, f64>) -> BTreeMap<String, f64> {
    let mut acc: BTreeMap<String, (f64, usize)> = BTreeMap::new();
    for (r, p) in runs.iter().zip(pred) {
        for (c, meas) in &r.channels {
            let (fs, off) = (full_scale(c), offsets.get(c).copied().unwrap_or(0.0));
            let e = acc.entry(c.clone()).or_default();
            for (m, s) in meas.iter().zip(&p[c]) {
                e.0 += ((m - s - off) / fs).powi(2);
                e.1 += 1;
            }
        }
    }
    acc.into_iter().map(|(c, (s, n))| (c, (s / n.max(1) as f64).sqrt())).collect()
}

/// The least-squares problem LM sees: parameters in [0, 1] per box side.
struct Problem<'a> {
    model: &'a Model,
    runs: &'a [Measured],
    u: DVector<f64>,
    r: Option<DVector<f64>>,
    evaluations: std::sync::atomic::AtomicUsize,
}

impl Problem<'_> {
    fn values(&self, u: &DVector<f64>) -> Vec<f64> {
        self.model.params().iter().zip(u.iter()).map(|((_, p), u)| p.lo + u.clamp(0.0, 1.0) * (p.hi - p.lo)).collect()
    }

    fn eval(&self, u: &DVector<f64>) -> Option<DVector<f64>> {
        self.evaluations.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let pred = self.model.simulate(self.runs, &self.values(u)).ok()?;
        Some(DVector::from_vec(residuals(self.runs, &pred, None).0))
    }
}

/// The finite-difference step in box coordinates: large enough to see past stick–slip.
const STEP: f64 = 0.01;

impl LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, u: &DVector<f64>) {
        self.u = u.map(|x| x.clamp(0.0, 1.0));
        self.r = self.eval(&self.u.clone());
    }

    fn params(&self) -> DVector<f64> {
        self.u.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        self.r.clone()
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let r0 = self.r.as_ref()?;
        let n = self.u.len();
        let cols: Vec<Option<DVector<f64>>> = (0..n)
            .into_par_iter()
            .map(|j| {
                let mut u = self.u.clone();
                let h = if u[j] + STEP <= 1.0 { STEP } else { -STEP };
                u[j] += h;
                self.eval(&u).map(|r| (r - r0) / h)
            })
            .collect();
        let mut jac = DMatrix::zeros(r0.len(), n);
        for (j, c) in cols.into_iter().enumerate() {
            jac.set_column(j, &c?);
        }
        Some(jac)
    }
}

/// Fits `model` to `runs`, starting from `start` (physical units; `None`: a scan of the box).
pub fn fit(model: &Model, runs: &[Measured], start: Option<&[f64]>) -> Result<Fit, SimError> {
    fit_with(model, runs, start, 12)
}

/// As [`fit`], with the Levenberg–Marquardt budget given (iterations per parameter, about):
/// a refit that starts at a nearby optimum needs only a few.
pub fn fit_with(model: &Model, runs: &[Measured], start: Option<&[f64]>, patience: usize) -> Result<Fit, SimError> {
    let params = model.params();
    let to_u =
        |v: &[f64]| DVector::from_iterator(v.len(), params.iter().zip(v).map(|((_, p), v)| (v - p.lo) / (p.hi - p.lo)));
    let mut problem =
        Problem { model, runs, u: DVector::zeros(params.len()), r: None, evaluations: Default::default() };
    if params.is_empty() {
        return finish(model, runs, &[], problem.evaluations.into_inner(), None);
    }
    let u0 = match start {
        Some(v) => to_u(v),
        None => scan(&problem)?,
    };
    problem.set_params(&u0);
    if problem.r.is_none() {
        return Err(SimError::Patch(format!(
            "model {:?} cannot be simulated at its starting point",
            model.hypotheses.iter().map(|h| h.id).collect::<Vec<_>>()
        )));
    }
    let (problem, _report) = LevenbergMarquardt::new().with_patience(patience).with_stepbound(0.5).minimize(problem);
    let values = problem.values(&problem.u);
    let jac = problem.jacobian();
    finish(model, runs, &values, problem.evaluations.into_inner(), jac)
}

/// The best point of a coarse grid over the box (9 points a side for one parameter, 5 for two,
/// a 3-point line search per parameter beyond).
fn scan(problem: &Problem) -> Result<DVector<f64>, SimError> {
    let n = problem.u.len();
    let grid: Vec<DVector<f64>> = match n {
        1 => (0..9).map(|i| DVector::from_element(1, i as f64 / 8.0)).collect(),
        2 => (0..25).map(|i| DVector::from_vec(vec![(i % 5) as f64 / 4.0, (i / 5) as f64 / 4.0])).collect(),
        _ => (0..3usize.pow(n.min(4) as u32))
            .map(|i| DVector::from_iterator(n, (0..n).map(|j| ((i / 3usize.pow(j as u32)) % 3) as f64 / 2.0)))
            .collect(),
    };
    let costs: Vec<f64> =
        grid.par_iter().map(|u| problem.eval(u).map_or(f64::INFINITY, |r| r.norm_squared())).collect();
    let best = costs.iter().enumerate().min_by(|a, b| a.1.total_cmp(b.1)).map(|(i, _)| i).unwrap_or(0);
    Ok(grid[best].clone())
}

fn finish(
    model: &Model,
    runs: &[Measured],
    values: &[f64],
    evaluations: usize,
    jac_u: Option<DMatrix<f64>>,
) -> Result<Fit, SimError> {
    let pred = model.simulate(runs, values)?;
    let (r, offsets) = residuals(runs, &pred, None);
    let n = r.len();
    let sse: f64 = r.iter().map(|x| x * x).sum();
    let k = values.len() + offsets.len();
    let bic = n as f64 * (sse / n as f64).max(1e-300).ln() + k as f64 * (n as f64).ln();
    let params = model.params();
    let intervals = match jac_u {
        Some(j) if !values.is_empty() => {
            // Back to physical units: ∂r/∂p = ∂r/∂u / (hi − lo).
            let scale = DVector::from_iterator(values.len(), params.iter().map(|(_, p)| 1.0 / (p.hi - p.lo)));
            let jp = DMatrix::from_fn(j.nrows(), j.ncols(), |i, c| j[(i, c)] * scale[c]);
            let s2 = sse / (n.saturating_sub(k)).max(1) as f64;
            let cov = (jp.transpose() * &jp).try_inverse().map(|m| m * s2);
            values
                .iter()
                .enumerate()
                .map(|(i, v)| match &cov {
                    Some(c) if c[(i, i)] >= 0.0 => {
                        let half = 1.96 * c[(i, i)].sqrt();
                        (v - half, v + half)
                    }
                    _ => (f64::NAN, f64::NAN),
                })
                .collect()
        }
        _ => vec![(f64::NAN, f64::NAN); values.len()],
    };
    Ok(Fit {
        hypotheses: model.hypotheses.iter().map(|h| h.id).collect(),
        values: values.to_vec(),
        intervals,
        nrmse: nrmse(runs, &pred, &offsets),
        offsets,
        sse,
        n,
        k,
        bic,
        evaluations: evaluations + 1,
    })
}
