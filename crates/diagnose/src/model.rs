//! A model under test: the patch with some hypotheses, built once into a machine and
//! simulated run by run through live settings (no patch is built again), its pens read at
//! the measured instants.
//!
//! A simulation runs on a uniform grid from t = 0 (whenever the recording starts) and is read
//! at the measured instants by cubic interpolation. The lags of measurement hypotheses act on
//! that grid, after the simulation, so changing only a lag costs no simulation: the grid of
//! the last few parameter sets is kept. Every simulation of the whole set is counted.

use crate::catalogue::{Effect, Hypothesis, Param};
use crate::recordings::Measured;
use patchboard_engine::{BuildOptions, Machine, Method, PotMode, RunConfig};
use patchboard_patch::{InputValue, Patch};
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

/// The predicted channels of one run at its measured instants, the pens' units.
pub type Prediction = BTreeMap<String, Vec<f64>>;

/// Why a model could not be simulated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    #[error("{0}")]
    Patch(String),
    #[error("run `{run}`: {message}")]
    Run { run: String, message: String },
}

/// One run simulated on the grid: the pens' physical values every `h` from 0.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    pub h: f64,
    pub channels: BTreeMap<String, Vec<f64>>,
    /// Whether an amplifier overloaded.
    pub overloaded: bool,
}

/// Recent simulations, shared by every model of a diagnosis: (model, run, the bits of the
/// physical parameters) → the run's grid.
#[derive(Debug, Default)]
pub struct Cache(Mutex<std::collections::VecDeque<(Key, Arc<Grid>)>>);

type Key = (String, String, Vec<u64>);

/// Grids kept: some hundred parameter sets of a dozen runs (a few tens of MB).
const CACHE: usize = 1600;

impl Cache {
    fn get(&self, k: &Key) -> Option<Arc<Grid>> {
        self.0.lock().expect("not poisoned").iter().rev().find(|(c, _)| c == k).map(|(_, g)| Arc::clone(g))
    }

    fn put(&self, k: Key, g: Arc<Grid>) {
        let mut c = self.0.lock().expect("not poisoned");
        if c.len() >= CACHE {
            c.pop_front();
        }
        c.push_back((k, g));
    }
}

/// How models are built and run.
#[derive(Debug, Clone)]
pub struct ModelOptions {
    pub pots: PotMode,
    /// Runs simulated so far, shared by every model of a diagnosis (divide by the set's
    /// runs for simulations of the set).
    pub count: Arc<AtomicUsize>,
    pub cache: Arc<Cache>,
}

impl Default for ModelOptions {
    fn default() -> Self {
        ModelOptions { pots: PotMode::Settings, count: Arc::new(AtomicUsize::new(0)), cache: Arc::default() }
    }
}

/// The patch with a set of hypotheses, ready to be simulated with any parameters.
#[derive(Debug)]
pub struct Model {
    pub hypotheses: Vec<Arc<Hypothesis>>,
    machine: Machine,
    dt: f64,
    method: Method,
    count: Arc<AtomicUsize>,
    cache: Arc<Cache>,
    /// What the model is, for the cache: its hypotheses.
    signature: String,
}

impl Model {
    /// Applies each hypothesis's modification to `base` and builds the machine once.
    pub fn new(base: &Patch, hypotheses: &[Arc<Hypothesis>], opts: &ModelOptions) -> Result<Model, SimError> {
        let mut patch = base.clone();
        for h in hypotheses {
            if let Effect::Mod(m) = &h.effect {
                patch.apply(m).map_err(|d| SimError::Patch(format!("hypothesis `{}`: {d}", h.id)))?;
            }
        }
        let machine = Machine::build(&patch, &BuildOptions { pots: opts.pots, ..BuildOptions::default() })
            .map_err(|d| SimError::Patch(d.to_string()))?;
        let method = match patch.run.method.as_deref() {
            Some(m) => m.parse().map_err(SimError::Patch)?,
            None => Method::Rk4,
        };
        Ok(Model {
            hypotheses: hypotheses.to_vec(),
            machine,
            dt: patch.run.dt.unwrap_or(5e-4),
            method,
            count: Arc::clone(&opts.count),
            cache: Arc::clone(&opts.cache),
            signature: signature(hypotheses),
        })
    }

    pub fn machine(&self) -> &Machine {
        &self.machine
    }

    /// The pots whose coefficients the hypotheses move at `values`: (id, at neutral, at
    /// `values`) — what a mod that changes physics does to the dials.
    pub fn pots_moved(&self, values: &[f64]) -> Result<Vec<(String, f64, f64)>, SimError> {
        let at = |v: &[f64]| -> Result<Vec<(String, f64)>, SimError> {
            let (set, _, _) = self.split(v);
            let mut m = self.machine.clone();
            m.set_many(set.iter().map(|(n, v)| (n.as_str(), v.clone()))).map_err(|d| SimError::Patch(d.to_string()))?;
            Ok(m.pot_settings())
        };
        let (before, after) = (at(&self.neutral())?, at(values)?);
        Ok(before
            .into_iter()
            .zip(after)
            .filter(|((_, a), (_, b))| (a - b).abs() > 1e-12 * a.abs().max(1e-12))
            .map(|((id, a), (_, b))| (id, a, b))
            .collect())
    }

    /// This model with hypotheses added that change no structure (pots, lags): the machine
    /// is reused, not built again. `None` when one of them is a mod.
    pub fn extend(&self, more: &[Arc<Hypothesis>]) -> Option<Model> {
        if more.iter().any(|h| matches!(h.effect, Effect::Mod(_))) {
            return None;
        }
        let mut hypotheses = self.hypotheses.clone();
        hypotheses.extend(more.iter().cloned());
        Some(Model {
            signature: signature(&hypotheses),
            hypotheses,
            machine: self.machine.clone(),
            dt: self.dt,
            method: self.method,
            count: Arc::clone(&self.count),
            cache: Arc::clone(&self.cache),
        })
    }

    pub fn param_count(&self) -> usize {
        self.hypotheses.iter().map(|h| h.params.len()).sum()
    }

    /// (hypothesis, parameter) in the order of the parameter vector.
    pub fn params(&self) -> Vec<(&Hypothesis, &Param)> {
        self.hypotheses.iter().flat_map(|h| h.params.iter().map(move |p| (h.as_ref(), p))).collect()
    }

    /// The neutral values: the patch as it is.
    pub fn neutral(&self) -> Vec<f64> {
        self.params().iter().map(|(_, p)| p.neutral).collect()
    }

    /// The settings the physical parameters make, the lags (channel or all → τ), and the
    /// physical parameters' bits (the cache's key).
    fn split(&self, values: &[f64]) -> Split {
        let (mut set, mut lags, mut key) = (Vec::new(), Vec::new(), Vec::new());
        for ((h, p), v) in self.params().into_iter().zip(values) {
            match &h.effect {
                Effect::Lag(c) => lags.push((c.clone(), *v)),
                Effect::Mod(_) | Effect::Pots(_) => {
                    set.push((p.input.clone(), InputValue::Number(*v)));
                    key.push(v.to_bits());
                }
            }
        }
        (set, lags, key)
    }

    /// One run's channels at `instants`, for inputs given here (an experiment not yet made):
    /// the prediction, and whether an amplifier overloaded.
    pub fn predict(
        &self,
        inputs: &[(String, InputValue)],
        instants: &[f64],
        channels: &[String],
        values: &[f64],
    ) -> Result<(Prediction, bool), SimError> {
        let (settings, lags, _) = self.split(values);
        let t_end = instants.last().copied().unwrap_or(1.0);
        let g = self.grid(inputs, &settings, t_end, "experiment")?;
        self.count.fetch_add(1, Ordering::Relaxed);
        let mut pred = Prediction::new();
        for c in channels {
            let Some(y) = g.channels.get(c) else { continue };
            let mut y = y.clone();
            for (on, tau) in &lags {
                if on.as_deref().is_none_or(|o| o == c) {
                    first_order_lag(&mut y, g.h, *tau);
                }
            }
            pred.insert(c.clone(), instants.iter().map(|&t| cubic(&y, g.h, t)).collect());
        }
        Ok((pred, g.overloaded))
    }

    /// The grid spacing for runs ending at `t_end`.
    fn spacing(t_end: f64) -> f64 {
        0.01f64.min(t_end / 200.0).max(1e-4)
    }

    /// Simulates one run (its inputs, the settings, to `t_end`) on the grid.
    pub fn grid(
        &self,
        inputs: &[(String, InputValue)],
        settings: &[(String, InputValue)],
        t_end: f64,
        run: &str,
    ) -> Result<Grid, SimError> {
        let mut m = self.machine.clone();
        let fail = |message: String| SimError::Run { run: run.to_string(), message };
        let all = inputs.iter().chain(settings).map(|(n, v)| (n.as_str(), v.clone()));
        m.set_many(all).map_err(|d| fail(d.to_string()))?;
        let h = Self::spacing(t_end);
        let n = (t_end / h).ceil() + 2.0;
        let cfg =
            RunConfig { t_end: n * h, dt: self.dt.min(h), sample: h, method: self.method, ..RunConfig::default() };
        let r = m.run(&cfg).map_err(|e| fail(e.to_string()))?;
        if let Some(d) = &r.diverged {
            return Err(fail(format!("the simulation diverged at t = {:.3} s ({})", d.t, d.component)));
        }
        let rec = &r.recording;
        let channels = rec.pens.iter().enumerate().map(|(i, p)| (p.id.clone(), rec.physical(i))).collect();
        Ok(Grid { h, channels, overloaded: !r.overloads.is_empty() })
    }

    /// Simulates every run (in parallel) and reads the recorded channels at the measured
    /// instants. A run simulated recently with the same physical parameters is not simulated
    /// again (only a lag changed, or a held-out fold asks for it).
    pub fn simulate(&self, runs: &[Measured], values: &[f64]) -> Result<Vec<Prediction>, SimError> {
        let (settings, lags, key) = self.split(values);
        let grids: Vec<Arc<Grid>> = runs
            .par_iter()
            .map(|r| {
                let k = (self.signature.clone(), r.name.clone(), key.clone());
                if let Some(g) = self.cache.get(&k) {
                    return Ok(g);
                }
                let g = Arc::new(self.grid(&r.inputs(), &settings, r.t_end(), &r.name)?);
                self.count.fetch_add(1, Ordering::Relaxed);
                self.cache.put(k, Arc::clone(&g));
                Ok(g)
            })
            .collect::<Result<_, SimError>>()?;
        Ok(runs.iter().zip(grids.iter()).map(|(r, g)| read(g, r, &lags)).collect())
    }
}

/// What a parameter vector does: settings of the machine, lags on the recording, the key.
type Split = (Vec<(String, InputValue)>, Vec<(Option<String>, f64)>, Vec<u64>);

/// A model's identity for the cache: its hypotheses in order (a pot or lag hypothesis adds
/// no structure, but its parameter is a setting and belongs to the key all the same).
fn signature(hs: &[Arc<Hypothesis>]) -> String {
    hs.iter().map(|h| h.id.as_str()).collect::<Vec<_>>().join("+")
}

/// A run's channels at its measured instants, each through the lags that act on it.
fn read(g: &Grid, r: &Measured, lags: &[(Option<String>, f64)]) -> Prediction {
    r.channels
        .keys()
        .filter_map(|c| {
            let y = g.channels.get(c)?;
            let mut y = y.clone();
            for (on, tau) in lags {
                if on.as_deref().is_none_or(|o| o == c) {
                    first_order_lag(&mut y, g.h, *tau);
                }
            }
            Some((c.clone(), r.t.iter().map(|&t| cubic(&y, g.h, t)).collect()))
        })
        .collect()
}

/// y ← the response of τ·ẏf + yf = y for y linear between samples `h` apart (exact for it).
pub fn first_order_lag(y: &mut [f64], h: f64, tau: f64) {
    if y.is_empty() || tau <= 0.0 {
        return;
    }
    let a = (-h / tau).exp();
    let b = tau / h * (1.0 - a);
    let mut f = y[0];
    let mut u0 = y[0];
    for v in y.iter_mut() {
        let u1 = *v;
        f = a * f + u1 - a * u0 - (u1 - u0) * b;
        u0 = u1;
        *v = f;
    }
}

/// The Catmull–Rom cubic through the samples `y` (spaced `h` from 0) at time `t`, held flat
/// outside them.
pub fn cubic(y: &[f64], h: f64, t: f64) -> f64 {
    let n = y.len();
    if n == 0 {
        return f64::NAN;
    }
    let x = (t / h).clamp(0.0, (n - 1) as f64);
    let k = (x.floor() as usize).min(n.saturating_sub(2));
    let s = x - k as f64;
    let at = |i: isize| y[i.clamp(0, n as isize - 1) as usize];
    let (p0, p1, p2, p3) = (at(k as isize - 1), at(k as isize), at(k as isize + 1), at(k as isize + 2));
    if n < 2 {
        return p1;
    }
    p1 + 0.5 * s * (p2 - p0 + s * (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3 + s * (3.0 * (p1 - p2) + p3 - p0)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lag_is_exact_for_a_ramp_and_the_cubic_for_a_quadratic() {
        // τ·ẏ + y = t from y(0) = 0: y = t − τ(1 − e^(−t/τ)).
        let (h, tau) = (0.01, 0.05);
        let mut y: Vec<f64> = (0..200).map(|k| k as f64 * h).collect();
        first_order_lag(&mut y, h, tau);
        for (k, v) in y.iter().enumerate() {
            let t = k as f64 * h;
            assert!((v - (t - tau * (1.0 - (-t / tau).exp()))).abs() < 1e-12, "{t}");
        }
        let f = |t: f64| 1.0 + 2.0 * t - t * t;
        let y: Vec<f64> = (0..50).map(|k| f(k as f64 * 0.1)).collect();
        for t in [0.13, 1.77, 3.05] {
            assert!((cubic(&y, 0.1, t) - f(t)).abs() < 1e-12, "{t}");
        }
    }
}
