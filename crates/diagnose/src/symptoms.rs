//! Symptoms: where and how the simulation departs from the recordings, in words a steering
//! engineer reads.

use crate::fit::full_scale;
use crate::recordings::Measured;
use crate::simulate::Prediction;
use serde::Serialize;

/// How one channel departs, over all runs.
#[derive(Debug, Clone, Serialize)]
pub struct ChannelSymptoms {
    pub channel: String,
    pub nrmse: f64,
    /// RMS of the residual in each phase, fraction of full scale.
    pub by_phase: Vec<(String, f64)>,
    /// Fraction of the first 20 residual autocorrelations outside ±1.96/√N (white: about 5 %).
    pub autocorrelation_outside: f64,
    /// Correlation of the residual with the command.
    pub command_correlation: f64,
    /// Hold-phase oscillation, recording and simulation: (frequency Hz, peak-to-peak, physical).
    pub oscillation_measured: Option<(f64, f64)>,
    pub oscillation_simulated: Option<(f64, f64)>,
}

/// (frequency Hz, peak-to-peak).
type Oscillation = (f64, f64);

const PHASES: [&str; 4] = ["before the order", "slew", "settling", "hold"];

/// The phase of each sample: before the first order, while far from it, the 3 s after, then.
fn phases(run: &Measured, pred: &Prediction) -> Vec<usize> {
    let t_cmd = run.command.steps.first().map_or(0.0, |s| s.0);
    let theta = run.channels.get("theta").or_else(|| pred.get("theta"));
    let order = |t: f64| {
        let n = run.command.steps.partition_point(|s| s.0 <= t);
        if n == 0 {
            0.0
        } else {
            run.command.steps[n - 1].1
        }
    };
    let mut reached: Option<f64> = None;
    run.t
        .iter()
        .enumerate()
        .map(|(k, &t)| {
            if t < t_cmd {
                return 0;
            }
            let far = theta.is_some_and(|th| (order(t) - th[k]).abs() > 0.1 * order(t).abs().max(1.0));
            if far && reached.is_none() {
                1
            } else {
                let r = *reached.get_or_insert(t);
                if t - r < 3.0 {
                    2
                } else {
                    3
                }
            }
        })
        .collect()
}

/// The strongest oscillation between 0.5 and 10 Hz in a detrended window: (Hz, peak-to-peak).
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
    let mut best = (0.0, 0.0);
    let mut f = 0.5;
    while f <= 10.0 {
        let w = 2.0 * std::f64::consts::PI * f;
        let (c, s) = t.iter().zip(&d).fold((0.0, 0.0), |(c, s), (t, x)| (c + x * (w * t).cos(), s + x * (w * t).sin()));
        let amp = 2.0 * (c * c + s * s).sqrt() / n;
        if amp > best.1 {
            best = (f, amp);
        }
        f += 1.0 / span.max(1.0) / 2.0;
    }
    (best.1 > 0.0).then_some((best.0, 2.0 * best.1))
}

pub fn analyse(
    runs: &[Measured],
    pred: &[Prediction],
    offsets: &std::collections::BTreeMap<String, f64>,
) -> Vec<ChannelSymptoms> {
    let channels: Vec<String> = crate::recordings::CHANNELS
        .iter()
        .map(|(c, _)| c.to_string())
        .filter(|c| runs.iter().any(|r| r.channels.contains_key(c)))
        .collect();
    channels
        .into_iter()
        .map(|c| {
            let fs = full_scale(&c);
            let off = offsets.get(&c).copied().unwrap_or(0.0);
            let mut phase_acc = [(0.0, 0usize); 4];
            let (mut all, mut cmd_prod, mut cmd_sq, mut res_sq) = (Vec::new(), 0.0, 0.0, 0.0);
            let mut acf_outside = (0usize, 0usize);
            let (mut osc_m, mut osc_s): (Option<Oscillation>, Option<Oscillation>) = (None, None);
            for (r, p) in runs.iter().zip(pred) {
                let (Some(m), Some(s)) = (r.channels.get(&c), p.get(&c)) else { continue };
                let res: Vec<f64> = m.iter().zip(s).map(|(m, s)| (m - s - off) / fs).collect();
                let ph = phases(r, p);
                for (k, e) in res.iter().enumerate() {
                    phase_acc[ph[k]].0 += e * e;
                    phase_acc[ph[k]].1 += 1;
                    let n = r.command.steps.partition_point(|st| st.0 <= r.t[k]);
                    let cmd = if n == 0 { 0.0 } else { r.command.steps[n - 1].1 / 35.0 };
                    cmd_prod += e * cmd;
                    cmd_sq += cmd * cmd;
                    res_sq += e * e;
                }
                let mean = res.iter().sum::<f64>() / res.len() as f64;
                let var: f64 = res.iter().map(|e| (e - mean).powi(2)).sum::<f64>().max(1e-300);
                let bound = 1.96 / (res.len() as f64).sqrt();
                for lag in 1..=20usize.min(res.len() / 4) {
                    let rho: f64 = res.windows(lag + 1).map(|w| (w[0] - mean) * (w[lag] - mean)).sum::<f64>() / var;
                    acf_outside.1 += 1;
                    if rho.abs() > bound {
                        acf_outside.0 += 1;
                    }
                }
                let hold: Vec<usize> = (0..r.t.len()).filter(|&k| ph[k] == 3).collect();
                if hold.len() >= 64 {
                    let t: Vec<f64> = hold.iter().map(|&k| r.t[k]).collect();
                    let pick = |x: &[f64]| hold.iter().map(|&k| x[k]).collect::<Vec<f64>>();
                    let larger = |a: Option<(f64, f64)>, b: Option<(f64, f64)>| match (a, b) {
                        (Some(a), Some(b)) => Some(if a.1 >= b.1 { a } else { b }),
                        (a, b) => a.or(b),
                    };
                    osc_m = larger(osc_m, oscillation(&t, &pick(m)));
                    osc_s = larger(osc_s, oscillation(&t, &pick(s)));
                }
                all.extend(res);
            }
            let n = all.len().max(1) as f64;
            ChannelSymptoms {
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

fn unit(c: &str) -> &'static str {
    crate::recordings::CHANNELS.iter().find(|(k, _)| *k == c).map_or("", |(_, u)| u)
}

/// The symptoms in sentences.
pub fn describe(symptoms: &[ChannelSymptoms], noise: &std::collections::BTreeMap<String, f64>) -> Vec<String> {
    let mut out = Vec::new();
    for s in symptoms {
        let floor = noise.get(&s.channel).copied().unwrap_or(0.0);
        let worst = s.by_phase.iter().max_by(|a, b| a.1.total_cmp(&b.1));
        let mut line = format!(
            "{}: the simulation departs from the recording by {:.2} % of full scale (RMS; noise about {:.2} %)",
            s.channel,
            100.0 * s.nrmse,
            100.0 * floor
        );
        if let Some((phase, v)) = worst {
            if s.nrmse > 2.0 * floor {
                line.push_str(&format!(", most during the {phase} ({:.2} %)", 100.0 * v));
            }
        }
        line.push_str(if s.autocorrelation_outside > 0.25 {
            "; the residual is far from white: a structure the model lacks"
        } else {
            "; the residual is close to white noise"
        });
        if s.command_correlation.abs() > 0.3 {
            line.push_str(&format!(", and follows the order (correlation {:.2})", s.command_correlation));
        }
        out.push(line + ".");
        let fs = full_scale(&s.channel);
        match (s.oscillation_measured, s.oscillation_simulated) {
            (m, Some((fq, pp))) if pp > 4.0 * floor * fs && m.is_none_or(|(_, mp)| pp > 2.5 * mp) => out.push(format!(
                "{}: during the hold the simulation oscillates at {fq:.1} Hz ({pp:.3} {} peak-to-peak) where the recording shows {}.",
                s.channel,
                unit(&s.channel),
                m.map_or("nothing".to_string(), |(_, mp)| format!("only {mp:.3} {}", unit(&s.channel)))
            )),
            (Some((fq, pp)), sim) if pp > 4.0 * floor * fs && sim.is_none_or(|(_, sp)| pp > 2.5 * sp) => {
                out.push(format!("{}: the recording oscillates at {fq:.1} Hz ({pp:.3} {} peak-to-peak) during the hold; the simulation does not.", s.channel, unit(&s.channel)))
            }
            _ => {}
        }
    }
    out
}
