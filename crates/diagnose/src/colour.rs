//! Noise that is not white: what the residual left by the fitted model says of the noise.
//!
//! The first estimate (`nuisance::noise_level`, from second differences) sees only the noise
//! that is white at the sampling rate. A real rig adds noise that is slow too: a sloshing
//! surface, a wandering supply, a transducer's 1/f. Judged against the white estimate alone,
//! any such residual looks like a missing effect. So the residual of the fitted model is split
//! in two, per channel:
//!
//! - an **autoregressive model** of it, rₜ = Σₖ aₖ·rₜ₋ₖ + eₜ (order 0 … 8 by BIC, runs
//!   pooled), says whether it is coloured at all;
//! - a **test of independence** from the model's own signals (Ljung's cross-correlation test,
//!   generalised): the residual and a basis of what the model predicts (each pen's prediction
//!   and its rate, their signs, the prediction's magnitude and square, each also through lags of
//!   1 %, 3 % and 10 % of the run: the signatures of missing dynamics, frictions, plays and
//!   saturations) are prewhitened by the AR polynomial, and the residual regressed on the
//!   basis. Under noise alone the explained sum of squares over the innovation variance is χ²
//!   with as many degrees of freedom as the basis has independent columns; beyond z = 3.09
//!   (p = 0.001) the predictable part is model error.
//!
//! The noise a verdict is judged against is then the white estimate when the residual is white,
//! and otherwise the RMS of the residual that the model's signals do not predict (never less
//! than the white estimate): slow noise is noise, a residual the model's signals predict is not.
//! Once the test has found a predictable part, its size is the residual's projection on the
//! basis (ordinary least squares), so that it and the rest add up to the residual.
//! Unless the white estimate is well above the whole residual (`FAST`): second differences then
//! read a signal that moves fast against its sampling, and the noise is at most the residual.

use crate::noise_estimate::reads_signal;
pub use crate::noise_estimate::{evidence_scale, NoiseEstimate, NoiseSource};
use crate::nuisance::{Context, Scales};
use crate::reading::Prediction;
use nalgebra::{DMatrix, DVector};
use std::collections::BTreeMap;

/// The highest AR order tried.
pub const MAX_ORDER: usize = 8;
/// The z-score of the independence test beyond which the residual is predictable from the
/// model's signals (one-sided p = 0.001).
pub const PREDICTABLE_Z: f64 = 3.09;
/// The time constants of the lags through which each signal of the basis is also seen, as
/// fractions of the run (the patch's dynamics are a fraction of the run it is recorded over,
/// whatever the sampling rate).
const LAG_TIMES: [f64; 3] = [0.01, 0.03, 0.1];

/// An autoregressive model fitted by least squares over several records.
#[derive(Debug, Clone, PartialEq)]
pub struct Ar {
    pub coeffs: Vec<f64>,
    /// The innovation variance.
    pub innovation: f64,
}

impl Ar {
    /// The order (0 … `max`) that minimises BIC over the pooled records, each about its own
    /// mean (an offset is no persistence) and fitted from sample `max` on so that every order
    /// sees the same samples.
    pub fn fit(records: &[&[f64]], max: usize) -> Ar {
        let records: Vec<Vec<f64>> = records.iter().map(|r| demeaned(r.to_vec())).collect();
        let n: usize = records.iter().map(|r| r.len().saturating_sub(max)).sum();
        let all = mean_square(&records.iter().map(Vec::as_slice).collect::<Vec<_>>());
        if n < 4 * (max + 1) {
            return Ar { coeffs: Vec::new(), innovation: all };
        }
        let mut best = (f64::INFINITY, Ar { coeffs: Vec::new(), innovation: all });
        for p in 0..=max {
            let rows = records.iter().flat_map(|r| (max..r.len()).map(move |t| (r, t)));
            let design: Vec<(Vec<f64>, f64)> = rows.map(|(r, t)| ((1..=p).map(|k| r[t - k]).collect(), r[t])).collect();
            let Some((coeffs, _)) = least_squares(&design, p) else { continue };
            let sse: f64 = design.iter().map(|(x, y)| (y - dot(&coeffs, x)).powi(2)).sum();
            let var = sse / design.len().max(1) as f64;
            if !(var.is_finite() && var > 0.0) {
                continue;
            }
            let bic = n as f64 * var.ln() + p as f64 * (n as f64).ln();
            if bic < best.0 {
                best = (bic, Ar { coeffs, innovation: var });
            }
        }
        best.1
    }

    /// No persistence: whitening leaves a record as it is.
    fn white() -> Ar {
        Ar { coeffs: Vec::new(), innovation: 1.0 }
    }

    /// eₜ = xₜ − Σₖ aₖ·xₜ₋ₖ, from sample p on.
    pub fn whiten(&self, x: &[f64]) -> Vec<f64> {
        let p = self.coeffs.len();
        (p..x.len())
            .map(|t| x[t] - self.coeffs.iter().enumerate().map(|(k, a)| a * x[t - k - 1]).sum::<f64>())
            .collect()
    }
}

/// The noise of every channel of the fitted runs, given the residual the model leaves
/// (`pred`, the model's prediction at the recorded instants) and the white estimates. A long
/// record is judged on every k-th sample (at most `ROWS` a channel), so that the basis stays
/// small in memory; its lags are then in those samples.
pub fn judged_noise(
    ctx: Context,
    pred: &[Prediction],
    white: &BTreeMap<String, f64>,
) -> BTreeMap<String, NoiseEstimate> {
    let res = ctx.residuals(pred);
    let total = res.parts.iter().map(|(_, _, r)| r.len()).max().unwrap_or(0) * pred.len().max(1);
    let every = stride(total);
    let thin = |x: &[f64]| -> Vec<f64> { x.iter().step_by(every).copied().collect() };
    let thinned: Vec<Prediction> = pred.iter().map(|p| p.iter().map(|(c, y)| (c.clone(), thin(y))).collect()).collect();
    let basis: Vec<Vec<Vec<f64>>> = thinned.iter().map(|p| regressors(p, ctx.scales)).collect();
    let mut by_channel: BTreeMap<&str, Vec<(usize, Vec<f64>)>> = BTreeMap::new();
    for (run, c, r) in &res.parts {
        by_channel.entry(c.as_str()).or_default().push((*run, thin(r)));
    }
    by_channel
        .into_iter()
        .map(|(c, parts)| {
            let w = white.get(c).copied().unwrap_or(0.0);
            let runs: Vec<(&[f64], &[Vec<f64>])> =
                parts.iter().map(|(i, r)| (r.as_slice(), basis[*i].as_slice())).collect();
            (c.to_string(), estimate(w, &runs))
        })
        .collect()
}

/// One channel's estimate from its residual in each run, with that run's regressors (as
/// `judged_noise` thins them: at most `ROWS` samples in all).
///
/// The noise model is first the residual's own (as if all of it were noise: a test that is
/// slow to call anything predictable); only when the model's signals predict part of it even
/// so is the noise model fitted again to what they leave, and the test made again under it
/// (Cochrane–Orcutt): an AR model of a residual that holds a model error takes the error for
/// noise and whitens it away, and least squares on the raw regressors would fit slow noise.
pub fn estimate(white: f64, runs: &[(&[f64], &[Vec<f64>])]) -> NoiseEstimate {
    let records: Vec<&[f64]> = runs.iter().map(|(r, _)| *r).collect();
    let residual = mean_square(&records).sqrt();
    // Second differences that read the signal are no floor: the noise is at most the residual.
    let fast = reads_signal(white, residual);
    let floor = if fast { 0.0 } else { white };
    let own = Ar::fit(&records, MAX_ORDER);
    let white_only = NoiseEstimate {
        bounded_by: None,
        white,
        order: own.coeffs.len(),
        ar: own.coeffs.clone(),
        residual,
        predictable: 0.0,
        z: f64::NAN,
        source: if fast { NoiseSource::Residual } else { NoiseSource::White },
        used: if fast { residual } else { white },
        rho: 0.0,
    };
    let finite = runs.iter().all(|(r, b)| r.iter().chain(b.iter().flatten()).all(|v| v.is_finite()));
    if own.coeffs.is_empty() || residual <= floor || !finite {
        return white_only;
    }
    let Some(mut t) = independence(&own, runs) else {
        return NoiseEstimate { source: NoiseSource::Untested, ..white_only };
    };
    let mut noise = own.clone();
    for _ in 0..2 {
        if t.z <= PREDICTABLE_Z {
            break;
        }
        let left = split(runs, &t.predicted);
        let refitted = Ar::fit(&left.iter().map(Vec::as_slice).collect::<Vec<_>>(), MAX_ORDER);
        let Some(again) = independence(&refitted, runs) else { break };
        (noise, t) = (refitted, again);
    }
    let found = t.z > PREDICTABLE_Z;
    // Nothing predictable: the whole residual is the noise, as its own AR model has it.
    let noise = if found { noise } else { own };
    // Found, how much the signals predict is the residual's projection on them (ordinary least
    // squares), so that the two parts add up to it: the prewhitened fit, which the test needs,
    // matches the residual's fast part and may miss its slow one by more than the residual
    // itself, leaving a "rest" above the residual to be taken for noise.
    let predicted = found.then(|| independence(&Ar::white(), runs).map_or(t.predicted, |o| o.predicted));
    let left: Vec<Vec<f64>> = match &predicted {
        Some(p) => split(runs, p),
        None => records.iter().map(|r| r.to_vec()).collect(),
    };
    let unpredictable = mean_square(&left.iter().map(Vec::as_slice).collect::<Vec<_>>()).sqrt();
    let coloured = !noise.coeffs.is_empty();
    NoiseEstimate {
        order: noise.coeffs.len(),
        ar: noise.coeffs,
        predictable: predicted.map_or(0.0, |p| mean_square(&[&p]).sqrt()),
        z: t.z,
        source: if coloured { NoiseSource::Coloured } else { white_only.source },
        used: if coloured { unpredictable.max(floor) } else { white_only.used },
        rho: if coloured { lag1(&left) } else { 0.0 },
        ..white_only
    }
}

/// What the regressors leave of each run's residual (`predicted`: runs concatenated).
fn split(runs: &[(&[f64], &[Vec<f64>])], predicted: &[f64]) -> Vec<Vec<f64>> {
    let mut at = 0;
    runs.iter()
        .map(|(r, _)| {
            let part = r.iter().zip(&predicted[at..]).map(|(r, s)| r - s).collect();
            at += r.len();
            part
        })
        .collect()
}

/// The independence test's outcome.
struct Tested {
    /// The z-score of the explained sum of squares under noise alone.
    z: f64,
    /// The predictable part in the residual's own (unwhitened) terms, runs concatenated.
    predicted: Vec<f64>,
}

/// The independence test: the residual and the regressors prewhitened by `ar`, the residual
/// regressed on them (generalised least squares).
fn independence(ar: &Ar, runs: &[(&[f64], &[Vec<f64>])]) -> Option<Tested> {
    let q = runs.first()?.1.len();
    let p = ar.coeffs.len();
    let fits = |r: &[f64], basis: &[Vec<f64>]| basis.len() == q && basis.iter().all(|b| b.len() == r.len());
    let mut rows: Vec<(Vec<f64>, f64)> = Vec::new();
    for (r, basis) in runs {
        if !fits(r, basis) || r.len() <= p + 2 {
            continue;
        }
        let w = demeaned(ar.whiten(r));
        let cols: Vec<Vec<f64>> = basis.iter().map(|b| demeaned(ar.whiten(b))).collect();
        rows.extend((0..w.len()).map(|t| (cols.iter().map(|c| c[t]).collect(), w[t])));
    }
    let n = rows.len();
    if q == 0 || n < 10 * q {
        return None;
    }
    let (beta, rank) = least_squares(&rows, q)?;
    if rank == 0 || n <= rank {
        return None;
    }
    let total: f64 = rows.iter().map(|(_, y)| y * y).sum();
    let sse: f64 = rows.iter().map(|(x, y)| (y - dot(&beta, x)).powi(2)).sum();
    let s2 = sse / (n - rank) as f64;
    if s2.is_nan() || s2 <= 0.0 {
        return None;
    }
    let chi2 = ((total - sse) / s2).max(0.0);
    // χ² with as many degrees of freedom as the basis has independent columns (a sign that never
    // changes is none); Wilson–Hilferty: (χ²/k)^(1/3) is nearly normal.
    let k = rank as f64;
    let z = ((chi2 / k).cbrt() - (1.0 - 2.0 / (9.0 * k))) / (2.0 / (9.0 * k)).sqrt();
    let beta = &beta;
    let predicted = runs
        .iter()
        .flat_map(|(r, basis)| {
            // A run left out of the regression (its basis does not match) is predicted as nothing.
            let cols: Vec<Vec<f64>> =
                if fits(r, basis) { basis.iter().map(|b| demeaned(b.to_vec())).collect() } else { Vec::new() };
            (0..r.len()).map(move |t| cols.iter().zip(beta).map(|(c, b)| b * c[t]).sum::<f64>())
        })
        .collect();
    Some(Tested { z, predicted })
}

/// The basis of what a model predicts in one run, in full scales: for each pen, its
/// prediction, its rate (first difference), their signs (a friction's, a play's signature),
/// the prediction's magnitude and square (a saturation's, a square law's); each as it is and
/// through first-order lags of the `LAG_TIMES`, as a missing effect reaches the pens
/// through the patch's own dynamics.
pub fn regressors(pred: &Prediction, scales: &Scales) -> Vec<Vec<f64>> {
    let sign = |v: f64| {
        if v > 0.0 {
            1.0
        } else if v < 0.0 {
            -1.0
        } else {
            0.0
        }
    };
    let mut out = Vec::new();
    for (c, y) in pred {
        let fs = scales.get(c).copied().unwrap_or(1.0).max(1e-300);
        let y: Vec<f64> = y.iter().map(|v| v / fs).collect();
        let rate: Vec<f64> = (0..y.len()).map(|t| if t == 0 { 0.0 } else { y[t] - y[t - 1] }).collect();
        let bases = [
            y.clone(),
            rate.clone(),
            y.iter().map(|v| sign(*v)).collect(),
            rate.iter().map(|v| sign(*v)).collect(),
            y.iter().map(|v| v.abs()).collect(),
            y.iter().map(|v| v * v).collect(),
        ];
        for b in bases {
            for f in LAG_TIMES {
                out.push(lagged(&b, f * y.len() as f64));
            }
            out.push(b);
        }
    }
    out
}

/// A first-order lag of `tau` samples: sₜ = sₜ₋₁ + (xₜ − sₜ₋₁)/(1 + τ), from s₀ = x₀.
fn lagged(x: &[f64], tau: f64) -> Vec<f64> {
    let k = 1.0 / (1.0 + tau);
    let mut s = x.first().copied().unwrap_or(0.0);
    x.iter()
        .map(|v| {
            s += k * (v - s);
            s
        })
        .collect()
}

/// Least squares of y on x over the rows (x of width `q`), by the SVD of the normal matrix
/// (regressors may be nearly collinear: lagged copies of one smooth signal), with the rank of
/// the regressors (the degrees of freedom they fit).
fn least_squares(rows: &[(Vec<f64>, f64)], q: usize) -> Option<(Vec<f64>, usize)> {
    if q == 0 {
        return Some((Vec::new(), 0));
    }
    let mut a = DMatrix::<f64>::zeros(q, q);
    let mut b = DVector::<f64>::zeros(q);
    for (x, y) in rows {
        for i in 0..q {
            b[i] += x[i] * y;
            for j in i..q {
                a[(i, j)] += x[i] * x[j];
            }
        }
    }
    for i in 0..q {
        for j in 0..i {
            a[(i, j)] = a[(j, i)];
        }
    }
    if a.iter().chain(b.iter()).any(|v| !v.is_finite()) {
        return None;
    }
    let scale = (0..q).map(|i| a[(i, i)]).fold(0.0f64, f64::max);
    if scale <= 0.0 {
        return None;
    }
    let svd = a.try_svd(true, true, f64::EPSILON, 10_000)?;
    let tol = 1e-10 * scale;
    let rank = svd.singular_values.iter().filter(|s| **s > tol).count();
    let x = svd.solve(&b, tol).ok()?;
    x.iter().all(|v| v.is_finite()).then(|| (x.iter().copied().collect(), rank))
}

/// At most `ROWS` samples of a channel are judged: every k-th of a longer record.
const ROWS: usize = 100_000;

fn stride(n: usize) -> usize {
    n.div_ceil(ROWS).max(1)
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn mean_square(records: &[&[f64]]) -> f64 {
    let n: usize = records.iter().map(|r| r.len()).sum();
    records.iter().flat_map(|r| r.iter()).map(|x| x * x).sum::<f64>() / n.max(1) as f64
}

/// The lag-1 autocorrelation of records pooled (each about its own mean).
fn lag1(records: &[Vec<f64>]) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for r in records {
        let d = demeaned(r.clone());
        num += d.windows(2).map(|w| w[0] * w[1]).sum::<f64>();
        den += d.iter().map(|x| x * x).sum::<f64>();
    }
    if den > 0.0 {
        num / den
    } else {
        0.0
    }
}

fn demeaned(mut x: Vec<f64>) -> Vec<f64> {
    let m = x.iter().sum::<f64>() / x.len().max(1) as f64;
    x.iter_mut().for_each(|v| *v -= m);
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_distr::{Distribution, Normal};

    fn gaussian(n: usize, seed: u64) -> Vec<f64> {
        let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
        let g = Normal::new(0.0, 1.0).expect("a valid normal");
        (0..n).map(|_| g.sample(&mut rng)).collect()
    }

    /// xₜ = 0.9·xₜ₋₁ + eₜ.
    fn ar1(n: usize, a: f64, sd: f64, seed: u64) -> Vec<f64> {
        let e = gaussian(n, seed);
        let mut x = vec![0.0; n];
        for t in 1..n {
            x[t] = a * x[t - 1] + sd * e[t];
        }
        x
    }

    #[test]
    fn an_ar1_process_is_fitted_with_its_coefficient_and_innovation() {
        let x = ar1(20_000, 0.9, 0.1, 3);
        let ar = Ar::fit(&[&x], MAX_ORDER);
        assert!(!ar.coeffs.is_empty());
        assert!((ar.coeffs[0] - 0.9).abs() < 0.03, "{:?}", ar.coeffs);
        assert!((ar.innovation.sqrt() - 0.1).abs() < 0.003, "{}", ar.innovation.sqrt());
    }

    #[test]
    fn white_noise_is_order_zero() {
        let x = gaussian(5_000, 4);
        assert!(Ar::fit(&[&x], MAX_ORDER).coeffs.is_empty());
    }

    /// A smooth signal the "model" predicts, and slow noise it does not.
    fn signal(n: usize) -> Vec<f64> {
        (0..n).map(|t| (t as f64 / 150.0).sin() * 0.5 + if (t / 700) % 2 == 0 { 0.2 } else { -0.2 }).collect()
    }

    fn basis(y: &[f64]) -> Vec<Vec<f64>> {
        let pred = BTreeMap::from([("y".to_string(), y.to_vec())]);
        regressors(&pred, &BTreeMap::from([("y".to_string(), 1.0)]))
    }

    #[test]
    fn slow_noise_independent_of_the_model_is_noise() {
        let n = 6_000;
        let y = signal(n);
        let noise = ar1(n, 0.98, 0.004, 5); // RMS ≈ 0.02
        let b = basis(&y);
        let e = estimate(0.001, &[(&noise, &b)]);
        assert_eq!(e.source, NoiseSource::Coloured);
        assert!(e.z < PREDICTABLE_Z, "z = {}", e.z);
        assert!((e.used - e.residual).abs() < 1e-12 && e.used > 0.01, "{e:?}");
        // ρ of the noise itself (0.98), and the evidence a sample is worth: (1 − ρ)/(1 + ρ).
        assert!((e.rho - 0.98).abs() < 0.01, "{e:?}");
        let scale = evidence_scale(&BTreeMap::from([("y".to_string(), e.clone())]));
        assert!((scale - (1.0 - e.rho) / (1.0 + e.rho)).abs() < 1e-12 && scale < 0.02);
    }

    /// Under slow noise alone the test's z is a standard normal, also when the prediction
    /// keeps one sign (its sign and magnitude are then no regressors of their own).
    #[test]
    fn under_noise_alone_the_test_is_calibrated() {
        let n = 3_000;
        let y: Vec<f64> = signal(n).iter().map(|v| v + 1.0).collect();
        let b = basis(&y);
        let z: Vec<f64> = (0..20).map(|seed| estimate(0.001, &[(&ar1(n, 0.95, 0.005, 100 + seed), &b)]).z).collect();
        let mean = z.iter().sum::<f64>() / z.len() as f64;
        assert!(mean.abs() < 0.8, "mean z {mean}: {z:?}");
        assert!(z.iter().all(|z| *z < PREDICTABLE_Z), "{z:?}");
    }

    #[test]
    fn a_residual_the_model_predicts_is_not_noise() {
        let n = 6_000;
        let y = signal(n);
        let noise = ar1(n, 0.98, 0.004, 6);
        // A missing dry friction: an error that follows the sign of the prediction's rate.
        let r: Vec<f64> = (0..n)
            .map(|t| {
                let rate = if t == 0 { 0.0 } else { y[t] - y[t - 1] };
                0.05 * rate.signum() + noise[t]
            })
            .collect();
        let b = basis(&y);
        let e = estimate(0.001, &[(&r, &b)]);
        assert!(e.z > PREDICTABLE_Z, "z = {}", e.z);
        assert!(e.predictable > 0.04, "{e:?}");
        assert!(e.used < 0.6 * e.residual, "{e:?}");
    }

    /// A model error the basis sees only in part (a dead band's kink through a lag the basis
    /// lacks) over white noise: the parts the estimate reports add up to the residual, and the
    /// noise it judges by is no more than the residual less what the signals predict. (Split
    /// by the prewhitened fit, the second case read a predictable part of 0.065 in a residual
    /// of 0.050, and 0.040 of noise where the noise was 0.01.)
    #[test]
    fn what_the_signals_predict_and_the_rest_add_up_to_the_residual() {
        let n = 6_000;
        let y = signal(n);
        let white = gaussian(n, 8);
        for (gain, tau) in [(0.04, 40.0), (0.1, 5.0), (0.1, 150.0), (0.3, 3000.0)] {
            let kink: Vec<f64> = y.iter().map(|v| (v.abs() - 0.3).max(0.0) * v.signum()).collect();
            let err = lagged(&kink, tau);
            let r: Vec<f64> = (0..n).map(|t| gain * err[t] / 0.4 + 0.01 * white[t]).collect();
            let e = estimate(0.01, &[(&r, &basis(&y))]);
            assert!(e.z > PREDICTABLE_Z && e.source == NoiseSource::Coloured, "τ = {tau}: {e:?}");
            let parts = (e.predictable.powi(2) + e.used.powi(2)).sqrt();
            assert!(e.predictable <= e.residual && e.used <= e.residual, "τ = {tau}: {e:?}");
            assert!((parts - e.residual).abs() < 0.01 * e.residual, "τ = {tau}: {parts} of {e:?}");
        }
    }

    #[test]
    fn a_white_residual_keeps_the_white_estimate() {
        let n = 4_000;
        let y = signal(n);
        let r: Vec<f64> = gaussian(n, 7).iter().map(|v| 0.01 * v).collect();
        let e = estimate(0.01, &[(&r, &basis(&y))]);
        assert_eq!((e.source, e.used), (NoiseSource::White, 0.01));
    }

    #[test]
    fn second_differences_above_the_residual_are_no_floor() {
        // A resonance a few samples a period: second differences read 2 % where the model
        // leaves white noise of 0.2 %; a few per cent above it, they are that noise, fitted.
        let (y, r): (Vec<f64>, Vec<f64>) = (signal(4_000), gaussian(4_000, 7).iter().map(|v| 0.002 * v).collect());
        let e = estimate(0.02, &[(&r, &basis(&y))]);
        assert_eq!(e.source, NoiseSource::Residual, "{e:?}");
        assert!((e.used - e.residual).abs() < 1e-15 && (e.used - 0.002).abs() < 1e-4, "{e:?}");
        let e = estimate(0.00206, &[(&r, &basis(&y))]);
        assert_eq!((e.source, e.used), (NoiseSource::White, 0.00206), "{e:?}");
    }
}
