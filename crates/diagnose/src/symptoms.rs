//! Symptoms: where and how the simulation departs from the recordings, in words an engineer
//! reads, for any patch.
//!
//! Each run is cut into phases by its own commands: before the first change of a command,
//! the transient after each change, and the steady rest. Per channel: the error (against the
//! noise), the phase it concentrates in, the whiteness of the residual, its correlation with
//! the command, and an oscillation in the steady phase present in one signal and not the other.

use crate::nuisance::Context;
use crate::nuisance::Scales;
use crate::reading::Prediction;
use crate::recordings::Measured;
use patchboard_patch::{InputValue, TimeFunction};
use serde::Serialize;
use std::collections::BTreeMap;

/// How one channel departs, over all runs.
#[derive(Debug, Clone, Serialize)]
pub struct ChannelSymptoms {
    pub channel: String,
    pub unit: String,
    pub nrmse: f64,
    /// RMS of the residual in each phase, fraction of full scale.
    pub by_phase: Vec<(String, f64)>,
    /// Fraction of the first 20 residual autocorrelations outside ±1.96/√N (white: about 5 %).
    pub autocorrelation_outside: f64,
    /// Correlation of the residual with the first command of each run.
    pub command_correlation: f64,
    /// Steady-phase oscillation, recording and simulation: (frequency Hz, peak-to-peak).
    pub oscillation_measured: Option<(f64, f64)>,
    pub oscillation_simulated: Option<(f64, f64)>,
}

const PHASES: [&str; 3] =
    ["before the first command change", "in the transient after a command change", "in the steady phase"];

/// A run's commands: the breakpoints of its signal inputs, and the first signal, normalised.
fn commands(run: &Measured) -> (Vec<f64>, Option<TimeFunction>) {
    let mut breaks = Vec::new();
    let mut first = None;
    for (_, v) in run.inputs() {
        if let InputValue::Signal(f) = v {
            let b = f.breaks();
            // A recorded column is a command of many points: its breaks are no steps.
            if b.len() <= 64 {
                breaks.extend(b);
            }
            first.get_or_insert(f);
        }
    }
    breaks.sort_by(f64::total_cmp);
    (breaks, first)
}

/// The phase of each sample of a run.
fn phases(run: &Measured, breaks: &[f64]) -> Vec<usize> {
    let window = (0.3 * (run.t_end() - run.t[0])).clamp(0.5, 3.0);
    let first = breaks.first().copied().unwrap_or(f64::NEG_INFINITY); // no change: all steady
    run.t
        .iter()
        .map(|&t| {
            if t < first {
                0
            } else if breaks.iter().any(|&b| t >= b && t < b + window) {
                1
            } else {
                2
            }
        })
        .collect()
}

/// The strongest oscillation between 0.5 and 10 Hz in a detrended window: (Hz, peak-to-peak).
/// Each trial frequency's amplitude is the window's Fourier sum at it; on records sampled
/// faster than two samples to a [`BIN`] (800 Hz), the detrended samples are first averaged
/// over bins of that width (a box of 2.5 ms passes 10 Hz at 0.999 of its amplitude), so that
/// a 20 kHz record costs what one of 400 Hz does.
pub fn oscillation(t: &[f64], x: &[f64]) -> Option<(f64, f64)> {
    if x.len() < 64 {
        return None;
    }
    let n = x.len() as f64;
    let (tm, xm) = (t.iter().sum::<f64>() / n, x.iter().sum::<f64>() / n);
    let stt: f64 = t.iter().map(|t| (t - tm).powi(2)).sum();
    let slope = t.iter().zip(x).map(|(t, x)| (t - tm) * (x - xm)).sum::<f64>() / stt.max(1e-12);
    let d: Vec<f64> = t.iter().zip(x).map(|(t, x)| x - xm - slope * (t - tm)).collect();
    let span = t[t.len() - 1] - t[0];
    let nyquist = 0.5 * (t.len() - 1) as f64 / span.max(1e-9);
    let (tb, db, w) = binned(t, &d, span);
    let total: f64 = w.iter().sum();
    let mut best = (0.0, 0.0);
    let mut f = 0.5;
    while f <= 10.0f64.min(0.8 * nyquist) {
        let om = 2.0 * std::f64::consts::PI * f;
        let (c, s) = tb.iter().zip(&db).zip(&w).fold((0.0, 0.0), |(c, s), ((t, x), w)| {
            let (sin, cos) = (om * t).sin_cos();
            (c + w * x * cos, s + w * x * sin)
        });
        let amp = 2.0 * (c * c + s * s).sqrt() / total;
        if amp > best.1 {
            best = (f, amp);
        }
        f += 1.0 / span.max(1.0) / 2.0;
    }
    (best.1 > 0.0).then_some((best.0, 2.0 * best.1))
}

/// The width of the bins a fast record's samples are averaged over before its oscillation is
/// sought: 2.5 ms, a 40th of the period of the fastest oscillation sought.
pub const BIN: f64 = 2.5e-3;

/// `(t, d)` as the Fourier sums read them: each sample with weight 1, or, where the samples
/// come faster than two to a [`BIN`] on average, each bin's mean instant and value with its
/// count as weight.
fn binned(t: &[f64], d: &[f64], span: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    if span / (t.len() - 1).max(1) as f64 >= BIN / 2.0 {
        return (t.to_vec(), d.to_vec(), vec![1.0; t.len()]);
    }
    let (mut tb, mut db, mut w) = (Vec::new(), Vec::new(), Vec::new());
    let mut close = |(st, sx, count): (f64, f64, f64)| {
        tb.push(st / count);
        db.push(sx / count);
        w.push(count);
    };
    let (t0, mut k, mut acc) = (t[0], None, (0.0, 0.0, 0.0));
    for (t, x) in t.iter().zip(d) {
        let bin = ((t - t0) / BIN).floor() as i64;
        if k.is_some_and(|k| k != bin) {
            close(acc);
            acc = (0.0, 0.0, 0.0);
        }
        k = Some(bin);
        acc = (acc.0 + t, acc.1 + x, acc.2 + 1.0);
    }
    if acc.2 > 0.0 {
        close(acc);
    }
    (tb, db, w)
}

fn larger(a: Option<(f64, f64)>, b: Option<(f64, f64)>) -> Option<(f64, f64)> {
    match (a, b) {
        (Some(a), Some(b)) => Some(if a.1 >= b.1 { a } else { b }),
        (a, b) => a.or(b),
    }
}

pub fn analyse(ctx: Context, pred: &[Prediction], units: &BTreeMap<String, String>) -> Vec<ChannelSymptoms> {
    let res = ctx.residuals(pred);
    let mut channels: Vec<String> = Vec::new();
    for (_, c, _) in &res.parts {
        if !channels.contains(c) {
            channels.push(c.clone());
        }
    }
    channels
        .into_iter()
        .map(|c| {
            let mut phase_acc = [(0.0, 0usize); 3];
            let (mut all, mut cmd_prod, mut cmd_sq, mut res_sq) = (Vec::new(), 0.0, 0.0, 0.0);
            let mut acf_outside = (0usize, 0usize);
            let (mut osc_m, mut osc_s) = (None, None);
            for (i, _, e) in res.parts.iter().filter(|(_, ch, _)| *ch == c) {
                let r = &ctx.runs[*i];
                let (breaks, first) = commands(r);
                let ph = phases(r, &breaks);
                let peak = first.as_ref().map_or(0.0, |f| f.peak()).max(1e-300);
                for (k, x) in e.iter().enumerate() {
                    phase_acc[ph[k]].0 += x * x;
                    phase_acc[ph[k]].1 += 1;
                    let cmd = first.as_ref().map_or(0.0, |f| f.at(r.t[k]) / peak);
                    cmd_prod += x * cmd;
                    cmd_sq += cmd * cmd;
                    res_sq += x * x;
                }
                let mean = e.iter().sum::<f64>() / e.len().max(1) as f64;
                let var: f64 = e.iter().map(|x| (x - mean).powi(2)).sum::<f64>().max(1e-300);
                let bound = 1.96 / (e.len() as f64).sqrt();
                for lag in 1..=20usize.min(e.len() / 4) {
                    let rho: f64 = e.windows(lag + 1).map(|w| (w[0] - mean) * (w[lag] - mean)).sum::<f64>() / var;
                    acf_outside.1 += 1;
                    if rho.abs() > bound {
                        acf_outside.0 += 1;
                    }
                }
                let steady: Vec<usize> = (0..r.t.len()).filter(|&k| ph[k] == 2).collect();
                if steady.len() >= 64 {
                    let t: Vec<f64> = steady.iter().map(|&k| r.t[k]).collect();
                    let pick = |x: &[f64]| steady.iter().map(|&k| x[k]).collect::<Vec<f64>>();
                    osc_m = larger(osc_m, oscillation(&t, &pick(&r.channels[&c])));
                    osc_s = larger(osc_s, oscillation(&t, &pick(&pred[*i][&c])));
                }
                all.extend(e.iter().copied());
            }
            let n = all.len().max(1) as f64;
            ChannelSymptoms {
                unit: units.get(&c).cloned().unwrap_or_default(),
                nrmse: (all.iter().map(|e| e * e).sum::<f64>() / n).sqrt(),
                by_phase: PHASES
                    .iter()
                    .zip(phase_acc)
                    .filter(|(_, (_, k))| *k > 0)
                    .map(|(name, (s, k))| (name.to_string(), (s / k as f64).sqrt()))
                    .collect(),
                autocorrelation_outside: acf_outside.0 as f64 / acf_outside.1.max(1) as f64,
                command_correlation: cmd_prod / (cmd_sq * res_sq).sqrt().max(1e-300),
                oscillation_measured: osc_m,
                oscillation_simulated: osc_s,
                channel: c,
            }
        })
        .collect()
}

/// The symptoms in sentences.
pub fn describe(symptoms: &[ChannelSymptoms], noise: &BTreeMap<String, f64>, scales: &Scales) -> Vec<String> {
    let mut out = Vec::new();
    for s in symptoms {
        let floor = noise.get(&s.channel).copied().unwrap_or(0.0);
        let mut line = format!(
            "{}: the simulation departs from the recording by {:.2} % of full scale (RMS; noise about {:.2} %)",
            s.channel,
            100.0 * s.nrmse,
            100.0 * floor
        );
        if let Some((phase, v)) = s.by_phase.iter().max_by(|a, b| a.1.total_cmp(&b.1)) {
            if s.nrmse > 2.0 * floor {
                line.push_str(&format!(", most {phase} ({:.2} %)", 100.0 * v));
            }
        }
        // A residual correlated from sample to sample is a structure the model lacks only when
        // it stands above the noise: at the noise it may be slow noise (a drift, quantisation).
        line.push_str(match (s.autocorrelation_outside > 0.25, s.nrmse > 1.25 * floor) {
            (true, true) => "; the residual is far from white: a structure the model lacks",
            (true, false) => "; the residual is correlated from sample to sample but within the noise: slow noise, or a small structure",
            (false, _) => "; the residual is close to white noise",
        });
        if s.command_correlation.abs() > 0.3 {
            line.push_str(&format!(", and follows the command (correlation {:.2})", s.command_correlation));
        }
        out.push(line + ".");
        let fs = scales.get(&s.channel).copied().unwrap_or(1.0);
        let u = &s.unit;
        match (s.oscillation_measured, s.oscillation_simulated) {
            (m, Some((fq, pp))) if pp > 4.0 * floor * fs && m.is_none_or(|(_, mp)| pp > 2.5 * mp) => out.push(format!(
                "{}: in the steady phase the simulation oscillates at {fq:.1} Hz ({pp:.3} {u} peak-to-peak) where the recording shows {}.",
                s.channel,
                m.map_or("nothing".to_string(), |(_, mp)| format!("only {mp:.3} {u}"))
            )),
            (Some((fq, pp)), sim) if pp > 4.0 * floor * fs && sim.is_none_or(|(_, sp)| pp > 2.5 * sp) => out.push(format!(
                "{}: the recording oscillates at {fq:.1} Hz ({pp:.3} {u} peak-to-peak) in the steady phase; the simulation {}.",
                s.channel,
                sim.map_or("does not".to_string(), |(sf, sp)| format!("only at {sf:.1} Hz ({sp:.3} {u})"))
            )),
            _ => {}
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::oscillation;

    /// A 3 Hz sine of amplitude 0.2 on a ramp, over 4 s.
    fn sine(rate: f64) -> (Vec<f64>, Vec<f64>) {
        let t: Vec<f64> = (0..(4.0 * rate) as usize).map(|k| k as f64 / rate).collect();
        let x = t.iter().map(|t| 0.05 * t + 0.2 * (2.0 * std::f64::consts::PI * 3.0 * t).sin()).collect();
        (t, x)
    }

    #[test]
    fn an_oscillation_is_found_alike_at_100_hz_and_averaged_over_bins_at_20_khz() {
        for rate in [100.0, 20_000.0] {
            let (t, x) = sine(rate);
            let (f, pp) = oscillation(&t, &x).expect("an oscillation");
            assert!((f - 3.0).abs() < 0.07, "{rate} Hz: {f} Hz, the trial nearest 3 Hz");
            assert!((pp - 0.4).abs() < 0.004, "{rate} Hz: peak-to-peak {pp}");
        }
    }
}
