//! Residuals and the nuisances removed from them: what a recording rig adds that no model of
//! the system should explain.
//!
//! A residual is (recorded − simulated) in fractions of the pen's full scale. From it the
//! nuisances are solved in closed form at every evaluation, and counted as parameters:
//! - an offset per channel shared by every run (`common`: a mis-zeroed sensor), or one per run
//!   and channel (`per-run`: transducers re-zeroed between runs), or none;
//! - a linear drift per run and channel, about the run's mean time (so that it is orthogonal
//!   to the offsets and both are solved at once): on, off, or whichever the best explanation
//!   supports by BIC (`auto`: a drifting channel left unmodelled is soaked up by whatever
//!   effect can bend towards it; drift allowed where there is none costs a parameter per run
//!   and channel, which BIC refuses).

use crate::reading::Prediction;
use crate::recordings::Measured;
use std::collections::BTreeMap;

/// Which offsets the recordings are allowed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Offsets {
    None,
    Common,
    PerRun,
    /// Common or per run, whichever the best explanation found supports by BIC: per run
    /// when the transducers were re-zeroed between runs, common when they were not (per-run
    /// offsets would throw away the absolute levels an effect may show in).
    #[default]
    Auto,
}

impl std::str::FromStr for Offsets {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "none" => Ok(Offsets::None),
            "common" => Ok(Offsets::Common),
            "per-run" => Ok(Offsets::PerRun),
            "auto" => Ok(Offsets::Auto),
            _ => Err(format!("unknown offsets `{s}`: use `auto`, `common`, `per-run` or `none`")),
        }
    }
}

impl Offsets {
    pub fn as_str(&self) -> &'static str {
        match self {
            Offsets::None => "none",
            Offsets::Common => "common",
            Offsets::PerRun => "per-run",
            Offsets::Auto => "auto",
        }
    }
}

/// Whether the recordings may drift.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Drift {
    Off,
    On,
    /// On the channels where the best explanation found leaves a trend that pays for its
    /// parameters by BIC, off elsewhere.
    #[default]
    Auto,
    /// On these channels only: bit i for the i-th pen of the scales, in their order (what
    /// `Auto` resolves to; pens past the 128th never drift).
    Channels(u128),
}

impl Drift {
    /// The reading in a word, for report.json (the channels that drift are in `drifts_found`).
    pub fn as_str(&self) -> &'static str {
        match self {
            Drift::Off => "off",
            Drift::On => "on",
            Drift::Auto => "auto",
            Drift::Channels(_) => "where it pays",
        }
    }

    fn on(&self, channel: usize) -> bool {
        match self {
            Drift::On => true,
            Drift::Channels(m) => channel < 128 && m >> channel & 1 == 1,
            Drift::Off | Drift::Auto => false,
        }
    }
}

/// The nuisances a diagnosis allows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Nuisances {
    pub offsets: Offsets,
    pub drift: Drift,
}

impl Nuisances {
    /// In words, for a report: "offsets per run and channel, and a drift per run on the
    /// channels where it pays".
    pub fn describe(&self) -> String {
        let offsets = match self.offsets {
            Offsets::Common => "one offset per channel for every run",
            Offsets::PerRun => "offsets per run and channel",
            Offsets::None => "no offsets",
            Offsets::Auto => "offsets common or per run, whichever pays",
        };
        let drift = match self.drift {
            Drift::On => ", and a drift per run and channel",
            Drift::Off => ", and no drift",
            Drift::Auto | Drift::Channels(_) => ", and a drift per run on the channels where it pays",
        };
        format!("{offsets}{drift}")
    }
}

/// The nuisances found, physical units: offsets (recorded − simulated) and drifts (per s).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Found {
    /// Per channel: one offset (common) or one per run.
    pub offsets: BTreeMap<String, Vec<f64>>,
    pub drifts: BTreeMap<String, Vec<f64>>,
    /// The instant each drift is about (its run's mean sample time, s): the offset is the
    /// reading's there, so at t the reading is off by offset + drift·(t − this).
    pub drift_about: BTreeMap<String, Vec<f64>>,
}

/// Residuals of one evaluation, run by run and channel by channel.
#[derive(Debug, Clone, PartialEq)]
pub struct Residuals {
    /// (run, channel, residual in full scales, nuisances removed).
    pub parts: Vec<(usize, String, Vec<f64>)>,
    pub found: Found,
    /// How many nuisance parameters were solved.
    pub k: usize,
}

impl Residuals {
    pub fn n(&self) -> usize {
        self.parts.iter().map(|(_, _, r)| r.len()).sum()
    }

    pub fn sse(&self) -> f64 {
        self.parts.iter().flat_map(|(_, _, r)| r.iter()).map(|e| e * e).sum()
    }

    /// Every residual in one vector (the order is fixed by the runs and their channels).
    pub fn flat(&self) -> Vec<f64> {
        self.parts.iter().flat_map(|(_, _, r)| r.iter().copied()).collect()
    }

    /// RMS per channel, full scales.
    pub fn nrmse(&self) -> BTreeMap<String, f64> {
        let mut acc: BTreeMap<String, (f64, usize)> = BTreeMap::new();
        for (_, c, r) in &self.parts {
            let e = acc.entry(c.clone()).or_default();
            e.0 += r.iter().map(|x| x * x).sum::<f64>();
            e.1 += r.len();
        }
        acc.into_iter().map(|(c, (s, n))| (c, (s / n.max(1) as f64).sqrt())).collect()
    }

    /// The lag-1 autocorrelation of the residuals, pooled over runs and channels.
    pub fn autocorrelation(&self) -> f64 {
        let (mut num, mut den) = (0.0, 0.0);
        for (_, _, r) in &self.parts {
            for w in r.windows(2) {
                num += w[0] * w[1];
            }
            den += r.iter().map(|x| x * x).sum::<f64>();
        }
        if den > 0.0 {
            (num / den).clamp(-0.99, 0.99)
        } else {
            0.0
        }
    }
}

/// Full scale of a pen's channel, physical units.
pub type Scales = BTreeMap<String, f64>;

/// The residuals of `pred` against `runs`, with the nuisances solved.
pub fn residuals(runs: &[Measured], pred: &[Prediction], scales: &Scales, nuis: Nuisances) -> Residuals {
    solve(parts(runs, pred, scales, |m, s| m - s), scales, nuis)
}

/// How the residuals move with a parameter whose predictions move by `dpred` (per run, per
/// channel, physical units per unit): the nuisances are solved in closed form, linearly in
/// the residuals, so their column of the Jacobian is the same solution of −`dpred`.
pub fn tangent(runs: &[Measured], dpred: &[Prediction], scales: &Scales, nuis: Nuisances) -> Vec<f64> {
    solve(parts(runs, dpred, scales, |_, d| -d), scales, nuis).flat()
}

/// (run, channel, `e(recorded, predicted)` in full scales, time) for every channel recorded
/// and predicted.
type Parts = Vec<(usize, String, Vec<f64>, Vec<f64>)>;

fn parts(runs: &[Measured], pred: &[Prediction], scales: &Scales, e: impl Fn(f64, f64) -> f64) -> Parts {
    let mut parts = Vec::new();
    for (i, (r, p)) in runs.iter().zip(pred).enumerate() {
        for (c, m) in &r.channels {
            let Some(s) = p.get(c) else { continue };
            let fs = scales.get(c).copied().unwrap_or(1.0);
            parts.push((i, c.clone(), m.iter().zip(s).map(|(m, s)| e(*m, *s) / fs).collect(), r.t.clone()));
        }
    }
    parts
}

/// The nuisances solved from `parts` and taken out of them.
fn solve(mut parts: Parts, scales: &Scales, nuis: Nuisances) -> Residuals {
    let mut found = Found::default();
    let mut k = 0;
    match nuis.offsets {
        Offsets::None => {}
        Offsets::Common => {
            let mut means: BTreeMap<String, (f64, usize)> = BTreeMap::new();
            for (_, c, e, _) in &parts {
                let m = means.entry(c.clone()).or_default();
                m.0 += e.iter().sum::<f64>();
                m.1 += e.len();
            }
            for (_, c, e, _) in &mut parts {
                let (s, n) = means[c];
                let o = s / n.max(1) as f64;
                e.iter_mut().for_each(|x| *x -= o);
            }
            for (c, (s, n)) in means {
                let fs = scales.get(&c).copied().unwrap_or(1.0);
                found.offsets.insert(c, vec![s / n.max(1) as f64 * fs]);
                k += 1;
            }
        }
        // Resolved before residuals are taken; per run is the safer reading.
        Offsets::PerRun | Offsets::Auto => {
            for (_, c, e, _) in &mut parts {
                let o = e.iter().sum::<f64>() / e.len().max(1) as f64;
                e.iter_mut().for_each(|x| *x -= o);
                let fs = scales.get(c.as_str()).copied().unwrap_or(1.0);
                found.offsets.entry(c.clone()).or_default().push(o * fs);
                k += 1;
            }
        }
    }
    // `Auto` is resolved before residuals are taken; without a drift is the plainer reading.
    if nuis.drift != Drift::Off {
        for (_, c, e, t) in &mut parts {
            if !nuis.drift.on(scales.keys().position(|k| k == c).unwrap_or(usize::MAX)) {
                continue;
            }
            let tm = t.iter().sum::<f64>() / t.len().max(1) as f64;
            let (num, den) =
                t.iter().zip(e.iter()).fold((0.0, 0.0), |(a, b), (t, e)| (a + (t - tm) * e, b + (t - tm).powi(2)));
            let d = if den > 0.0 { num / den } else { 0.0 };
            e.iter_mut().zip(t.iter()).for_each(|(x, t)| *x -= d * (t - tm));
            let fs = scales.get(c.as_str()).copied().unwrap_or(1.0);
            found.drifts.entry(c.clone()).or_default().push(d * fs);
            found.drift_about.entry(c.clone()).or_default().push(tm);
            k += 1;
        }
    }
    Residuals { parts: parts.into_iter().map(|(i, c, e, _)| (i, c, e)).collect(), found, k }
}

/// The channels on which a drift per run pays for its parameters by BIC, given residuals
/// solved without one (`Drift::Channels`; `Off` when none does): each channel's trend per run
/// is fitted to what is left, and the channels are taken in order of what their trends explain
/// while each lowers the information criterion.
pub fn drift_screen(runs: &[Measured], res: &Residuals, scales: &Scales) -> Drift {
    let n = res.n().max(1) as f64;
    let mut gains: BTreeMap<&str, (f64, usize)> = BTreeMap::new();
    for (i, c, e) in &res.parts {
        let t = &runs[*i].t;
        let tm = t.iter().sum::<f64>() / t.len().max(1) as f64;
        let (num, den) =
            t.iter().zip(e.iter()).fold((0.0, 0.0), |(a, b), (t, e)| (a + (t - tm) * e, b + (t - tm).powi(2)));
        let g = gains.entry(c.as_str()).or_default();
        g.0 += if den > 0.0 { num * num / den } else { 0.0 };
        g.1 += 1;
    }
    let mut order: Vec<(&str, (f64, usize))> = gains.into_iter().collect();
    order.sort_by(|a, b| b.1 .0.total_cmp(&a.1 .0));
    let mut sse = res.sse();
    let mut mask = 0u128;
    for (c, (gain, k)) in order {
        let Some(bit) = scales.keys().position(|s| s == c).filter(|&b| b < 128) else { continue };
        if sse <= 0.0 || gain >= sse {
            break;
        }
        let delta = n * ((sse - gain) / sse).ln() + k as f64 * n.ln();
        if delta >= 0.0 {
            break;
        }
        sse -= gain;
        mask |= 1 << bit;
    }
    if mask == 0 {
        Drift::Off
    } else {
        Drift::Channels(mask)
    }
}

/// The noise of each channel (full scales), from its second differences: the signals are
/// smooth at the sampling rate and white noise is not. The median absolute deviation keeps
/// transients (an order's step) from counting as noise: σ ≈ 1.4826·MAD(Δ²x)/√6.
pub fn noise_level(runs: &[Measured], scales: &Scales) -> BTreeMap<String, f64> {
    let mut d2: BTreeMap<String, Vec<f64>> = BTreeMap::new();
    for r in runs {
        for (c, x) in &r.channels {
            let fs = scales.get(c).copied().unwrap_or(1.0);
            d2.entry(c.clone()).or_default().extend(x.windows(3).map(|w| (w[2] - 2.0 * w[1] + w[0]) / fs));
        }
    }
    d2.into_iter()
        .map(|(c, mut v)| {
            let med = median(&mut v);
            let mut dev: Vec<f64> = v.iter().map(|x| (x - med).abs()).collect();
            (c, 1.4826 * median(&mut dev) / 6f64.sqrt())
        })
        .collect()
}

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}
/// What the recordings are and which nuisances they are allowed.
#[derive(Debug, Clone, Copy)]
pub struct Context<'a> {
    /// The runs fitted (the estimation runs).
    pub runs: &'a [Measured],
    pub scales: &'a Scales,
    pub nuis: Nuisances,
    /// Runs the fit never sees, on which the held-out errors are judged (empty: each run held
    /// out in turn from the others).
    pub validation: &'a [Measured],
    /// The noise (fractions of full scale, mean over channels): what a calibration prior's
    /// residual is weighed against.
    pub sigma: f64,
}

impl Context<'_> {
    pub fn residuals(&self, pred: &[Prediction]) -> Residuals {
        residuals(self.runs, pred, self.scales, self.nuis)
    }

    /// A floor under what run `i`'s residuals add to the sum of squares, from its prediction `pred`
    /// alone: its own with offsets of its own where the set's are shared by every run (which
    /// only the whole set solves: offsets of its own fit it at least as well).
    pub fn run_floor(&self, i: usize, pred: &Prediction) -> f64 {
        let offsets = match self.nuis.offsets {
            Offsets::None => Offsets::None,
            Offsets::Common | Offsets::PerRun | Offsets::Auto => Offsets::PerRun,
        };
        let nuis = Nuisances { offsets, ..self.nuis };
        residuals(std::slice::from_ref(&self.runs[i]), std::slice::from_ref(pred), self.scales, nuis).sse()
    }
}
