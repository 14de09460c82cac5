//! A model under test: the patch with some hypotheses, built once into a machine and
//! simulated run by run through live settings (no patch is built again), its pens read at
//! the measured instants.
//!
//! A simulation is read at the recorded instants themselves, from the engine's step
//! interpolant (`reading.rs`): no grid, no resampling. The lags of measurement hypotheses act
//! on that reading, after the simulation, so changing only a lag costs no simulation: the
//! readings of the last few parameter sets are kept. Every simulation of the whole set is
//! counted once (one that two threads happened to run at once counts once), so the count does
//! not depend on the threads' timing.

use crate::catalogue::{Effect, Hypothesis, Param};
use crate::reading::{self, Simulated};
use crate::recordings::Measured;
use crate::uncertain::Calibration;
use patchboard_engine::{BuildOptions, Machine, Method, PotMode, RunConfig};
use patchboard_patch::{InputValue, Patch};
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

pub use crate::reading::Prediction;

/// Why a model could not be simulated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    #[error("{0}")]
    Patch(String),
    #[error("run `{run}`: {message}")]
    Run { run: String, message: String },
    /// The diagnosis's options are out of their ranges (every one that is, at once).
    #[error("the diagnosis's options: {0}")]
    Options(String),
}

/// Recent simulations, shared by every model of a diagnosis: (model, run, the bits of the
/// physical parameters) → the run as simulated, and how many numbers they hold in all.
#[derive(Debug, Default)]
pub struct Cache(Mutex<(std::collections::VecDeque<Entry>, usize)>);

type Entry = (Key, Arc<Simulated>);

/// One run as simulated, with the lags that act on its reading.
type Read = (Arc<Simulated>, Vec<(Option<String>, f64)>);

type Key = (String, String, Vec<u64>);

/// Numbers kept: 30 million (240 MB), some hundreds of parameter sets of a dozen runs of a
/// few thousand samples; the oldest go first.
const CACHE: usize = 30_000_000;

impl Cache {
    fn get(&self, k: &Key) -> Option<Arc<Simulated>> {
        let c = self.0.lock().unwrap_or_else(|p| p.into_inner());
        c.0.iter().rev().find(|(c, _)| c == k).map(|(_, g)| Arc::clone(g))
    }

    /// Keeps `g` under `k`; false when another thread had just kept the same simulation (two
    /// that asked for it at once both ran it), which is then not kept twice.
    fn put(&self, k: Key, g: Arc<Simulated>) -> bool {
        let mut c = self.0.lock().unwrap_or_else(|p| p.into_inner());
        let (list, size) = &mut *c;
        if list.iter().rev().any(|(c, _)| *c == k) {
            return false;
        }
        *size += g.size();
        list.push_back((k, g));
        while *size > CACHE && list.len() > 1 {
            if let Some((_, old)) = list.pop_front() {
                *size -= old.size();
            }
        }
        true
    }
}

/// How the Jacobians at the optima were taken: how many from the engine's sensitivities, and
/// why the others were differences of runs (each reason, with how often it was met).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Jacobians {
    pub exact: usize,
    pub differenced: std::collections::BTreeMap<String, usize>,
}

/// How models are built and run.
#[derive(Debug, Clone)]
pub struct ModelOptions {
    pub pots: PotMode,
    /// Runs simulated so far, shared by every model of a diagnosis (divide by the set's
    /// runs for simulations of the set).
    pub count: Arc<AtomicUsize>,
    pub cache: Arc<Cache>,
    /// The calibration parameters every model carries after its hypotheses', and the values
    /// they start from (the calibration found, or the nominal).
    pub calibration: Arc<Calibration>,
    pub calibrated: Option<Arc<Vec<f64>>>,
    /// The Jacobians taken so far, shared like the count.
    pub jacobians: Arc<Mutex<Jacobians>>,
    /// Values the patch refused, shared like the count: the first refusal of each model (its
    /// hypotheses), in words.
    pub refused: Arc<Mutex<BTreeMap<String, String>>>,
}

impl Default for ModelOptions {
    fn default() -> Self {
        ModelOptions {
            pots: PotMode::Settings,
            count: Arc::new(AtomicUsize::new(0)),
            cache: Arc::default(),
            calibration: Arc::default(),
            calibrated: None,
            jacobians: Arc::default(),
            refused: Arc::default(),
        }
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
    calibration: Arc<Calibration>,
    /// Where the calibration parameters start.
    cal_at: Vec<f64>,
    jacobians: Arc<Mutex<Jacobians>>,
    refused: Arc<Mutex<BTreeMap<String, String>>>,
    /// Which number a pot with both a setting and an expression runs with.
    pots: PotMode,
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
            cal_at: opts.calibrated.as_deref().cloned().unwrap_or_else(|| opts.calibration.nominal()),
            calibration: Arc::clone(&opts.calibration),
            jacobians: Arc::clone(&opts.jacobians),
            refused: Arc::clone(&opts.refused),
            pots: opts.pots,
        })
    }

    /// The calibration parameters, after the hypotheses' in the parameter vector.
    pub fn calibration(&self) -> &Calibration {
        &self.calibration
    }

    /// How many parameters the hypotheses have (the calibration's follow).
    pub fn hypothesis_params(&self) -> usize {
        self.hypotheses.iter().map(|h| h.params.len()).sum()
    }

    /// `values` completed to the whole parameter vector: what it lacks at the end (a
    /// hypothesis's own values, given without the calibration) from the model's neutral.
    pub fn complete(&self, values: &[f64]) -> Vec<f64> {
        let mut v = values.to_vec();
        v.extend(self.neutral().into_iter().skip(values.len()));
        v
    }

    /// The calibration's part of `values` (its start where `values` stops short).
    pub fn calibration_values(&self, values: &[f64]) -> Vec<f64> {
        let k = self.hypothesis_params();
        (0..self.cal_at.len()).map(|i| values.get(k + i).copied().unwrap_or(self.cal_at[i])).collect()
    }

    /// Every residual of `values` against the runs fitted: the recordings' (nuisances solved)
    /// and the calibration prior's, in the order a fit lays them out.
    pub fn residuals(&self, ctx: crate::nuisance::Context, values: &[f64]) -> Result<nalgebra::DVector<f64>, SimError> {
        let mut r = ctx.residuals(&self.simulate(ctx.runs, values)?).flat();
        r.extend(self.prior_residuals(values, ctx.sigma));
        Ok(nalgebra::DVector::from_vec(r))
    }

    /// The prior's residuals of the calibration at `values`, each σ·(v − nominal)/sd so that a
    /// prior weighs like a sample of noise σ (fractions of full scale).
    pub fn prior_residuals(&self, values: &[f64], sigma: f64) -> Vec<f64> {
        let cal = self.calibration_values(values);
        self.calibration
            .params
            .iter()
            .zip(cal)
            .filter_map(|(c, v)| c.prior.map(|(n, sd)| sigma * (v - n) / sd))
            .collect()
    }

    pub fn machine(&self) -> &Machine {
        &self.machine
    }

    /// Which number a pot with both a setting and an expression runs with.
    pub fn pot_mode(&self) -> PotMode {
        self.pots
    }

    /// What the information criterion charges for the choice of these hypotheses.
    pub fn prior(&self) -> f64 {
        self.hypotheses.iter().map(|h| h.prior).sum()
    }

    /// The pots whose coefficients the hypotheses move at `values`: (id, at neutral, at
    /// `values`) — what a mod that changes physics does to the dials.
    pub fn pots_moved(&self, values: &[f64]) -> Result<Vec<(String, f64, f64)>, SimError> {
        let at = |v: &[f64]| -> Result<Vec<(String, f64)>, SimError> {
            let (set, _, _) = self.split(v, None);
            let mut m = self.machine.clone();
            m.set_many(set.iter().map(|(n, v)| (n.as_str(), v.clone()))).map_err(|d| SimError::Patch(d.to_string()))?;
            Ok(m.pot_settings())
        };
        // The hypotheses' own change: at neutral against at `values`, the calibration alike.
        let mut neutral = self.neutral();
        let k = self.hypothesis_params();
        neutral.truncate(k);
        neutral.extend(self.calibration_values(values));
        let (before, after) = (at(&neutral)?, at(values)?);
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
            calibration: Arc::clone(&self.calibration),
            cal_at: self.cal_at.clone(),
            jacobians: Arc::clone(&self.jacobians),
            refused: Arc::clone(&self.refused),
            pots: self.pots,
        })
    }

    /// Holds the calibration at `values` (the parameter vector of this model) from now on:
    /// where its neutral point, and every model extended from it, starts.
    pub fn recentre(&mut self, values: &[f64]) {
        self.cal_at = self.calibration_values(values);
    }

    pub fn param_count(&self) -> usize {
        self.hypothesis_params() + self.cal_at.len()
    }

    /// Every parameter in the order of the parameter vector: the hypotheses', then the
    /// calibration's.
    pub fn params(&self) -> Vec<&Param> {
        let hyp = self.hypotheses.iter().flat_map(|h| h.params.iter());
        hyp.chain(self.calibration.params.iter().map(|c| &c.param)).collect()
    }

    /// The neutral values: the patch as it is (the hypotheses at their neutral values, the
    /// calibration where it starts).
    pub fn neutral(&self) -> Vec<f64> {
        let hyp = self.hypotheses.iter().flat_map(|h| h.params.iter()).map(|p| p.neutral);
        hyp.chain(self.cal_at.iter().copied()).collect()
    }

    /// The settings the physical parameters make for run `run` (the calibration's shared
    /// values and that run's own), the lags (channel or all → τ), and the physical parameters'
    /// bits (the cache's key).
    pub(crate) fn split(&self, values: &[f64], run: Option<&str>) -> Split {
        let (mut set, mut lags, mut key) = (Vec::new(), Vec::new(), Vec::new());
        let hyp = self.hypotheses.iter().flat_map(|h| h.params.iter().map(move |p| (h.as_ref(), p)));
        for ((h, p), v) in hyp.zip(values) {
            match &h.effect {
                Effect::Lag(c) => lags.push((c.clone(), *v)),
                Effect::Mod(_) | Effect::Pots(_) => {
                    set.push((p.input.clone(), InputValue::Number(*v)));
                    key.push(v.to_bits());
                }
            }
        }
        for (c, v) in self.calibration.params.iter().zip(self.calibration_values(values)) {
            if c.run.is_none() || c.run.as_deref() == run {
                set.push((c.param.input.clone(), InputValue::Number(v)));
                key.push(v.to_bits());
            }
        }
        (set, lags, key)
    }

    /// One run's channels at `instants`, for inputs given here (an experiment not yet made from
    /// recorded run `run`, whose own calibration it takes): the prediction, and whether an
    /// amplifier overloaded.
    pub fn predict(
        &self,
        run: Option<&str>,
        inputs: &[(String, InputValue)],
        instants: &[f64],
        channels: &[String],
        values: &[f64],
    ) -> Result<(Prediction, bool), SimError> {
        let (settings, lags, _) = self.split(values, run);
        let sim = self.run_at(inputs, &settings, instants, self.lagged(), "experiment")?;
        self.count.fetch_add(1, Ordering::Relaxed);
        let pred = channels.iter().filter_map(|c| Some((c.clone(), sim.read(c, &lags_on(&lags, c))?))).collect();
        Ok((pred, sim.overloaded))
    }

    /// Whether a lag acts on this model's reading (it then reads between the instants too).
    pub(crate) fn lagged(&self) -> bool {
        self.hypotheses.iter().any(|h| h.is_measurement())
    }

    /// Simulates one run (its inputs, the settings) and reads it at the recorded `instants`
    /// (problem time, s, increasing), the step interpolant's values there; `lagged`: between
    /// them too, for a lag to act on the reading.
    pub fn run_at(
        &self,
        inputs: &[(String, InputValue)],
        settings: &[(String, InputValue)],
        instants: &[f64],
        lagged: bool,
        run: &str,
    ) -> Result<Simulated, SimError> {
        let (m, cfg, at) = self.set_up(inputs, settings, instants, lagged, run)?;
        let r = m.run(&cfg).map_err(|e| fail(run, e.to_string()))?;
        check(&r, &cfg, run)?;
        Ok(Simulated::new(&r.recording, Arc::clone(cfg.instants.as_ref().expect("set")), at, !r.overloads.is_empty()))
    }

    /// The machine set for one run (its inputs, the settings), and how it is run to be read at
    /// `instants` (`lagged`: between them too, where each recorded one stands in them).
    pub(crate) fn set_up(
        &self,
        inputs: &[(String, InputValue)],
        settings: &[(String, InputValue)],
        instants: &[f64],
        lagged: bool,
        run: &str,
    ) -> Result<(Machine, RunConfig, Option<Vec<usize>>), SimError> {
        let mut m = self.machine.clone();
        let all = inputs.iter().chain(settings).map(|(n, v)| (n.as_str(), v.clone()));
        m.set_many(all).map_err(|d| {
            self.refusal(settings, &d.to_string());
            fail(run, d.to_string())
        })?;
        let (t, at) = reading::instants(instants, lagged);
        let t_end = t.last().copied().filter(|t| *t > 0.0).unwrap_or(self.dt);
        let cfg = RunConfig {
            t_end,
            dt: self.dt.min(t_end),
            method: self.method,
            instants: Some(t),
            knots: at.is_some(),
            ..RunConfig::default()
        };
        Ok((m, cfg, at))
    }

    /// Notes how a Jacobian at an optimum was taken: exactly, or by differences and why.
    pub(crate) fn noted<T>(&self, j: &Result<T, String>) {
        let mut n = self.jacobians.lock().unwrap_or_else(|p| p.into_inner());
        match j {
            Ok(_) => n.exact += 1,
            Err(why) => *n.differenced.entry(why.clone()).or_default() += 1,
        }
    }

    /// Notes the first values of this model's hypotheses the patch refused, and why.
    fn refusal(&self, settings: &[(String, InputValue)], why: &str) {
        let key = self.hypotheses.iter().map(|h| h.id.as_str()).collect::<Vec<_>>().join(" + ");
        let names: Vec<&str> = self.hypotheses.iter().flat_map(|h| h.params.iter().map(|p| p.input.as_str())).collect();
        let at: Vec<String> = settings
            .iter()
            .filter(|(n, _)| names.contains(&n.as_str()))
            .map(|(n, v)| match v {
                InputValue::Number(x) => format!("{n} = {}", crate::numbers::sig(*x)),
                _ => n.clone(),
            })
            .collect();
        let why = why.lines().next().unwrap_or(why);
        let why = why.strip_prefix("error: ").unwrap_or(why);
        let mut r = self.refused.lock().unwrap_or_else(|p| p.into_inner());
        r.entry(key).or_insert_with(|| format!("at {}: {why}", at.join(", ")));
    }

    /// Counts `n` simulations of one run.
    pub(crate) fn counted(&self, n: usize) {
        self.count.fetch_add(n, Ordering::Relaxed);
    }

    /// Simulates every run (in parallel) and reads the recorded channels at the measured
    /// instants. A run simulated recently with the same physical parameters is not simulated
    /// again (only a lag changed, or a held-out fold asks for it).
    pub fn simulate(&self, runs: &[Measured], values: &[f64]) -> Result<Vec<Prediction>, SimError> {
        let sims: Vec<Read> = runs
            .par_iter()
            .map(|r| {
                let (settings, lags, mut key) = self.split(values, Some(&r.name));
                // A run's first part alone (`horizon.rs`) is another simulation than the whole.
                key.push(r.t.len() as u64);
                let k = (self.signature.clone(), r.name.clone(), key);
                if let Some(g) = self.cache.get(&k) {
                    return Ok((g, lags));
                }
                let g = Arc::new(self.run_at(&r.inputs(), &settings, &r.t, self.lagged(), &r.name)?);
                // Counted once: a simulation two threads ran at once counts as the one the
                // sequence of the diagnosis asked for, so the count is the same from run to run.
                if self.cache.put(k, Arc::clone(&g)) {
                    self.count.fetch_add(1, Ordering::Relaxed);
                }
                Ok((g, lags))
            })
            .collect::<Result<_, SimError>>()?;
        Ok(runs
            .iter()
            .zip(sims.iter())
            .map(|(r, (g, lags))| {
                r.channels.keys().filter_map(|c| Some((c.clone(), g.read(c, &lags_on(lags, c))?))).collect()
            })
            .collect())
    }
}

fn fail(run: &str, message: String) -> SimError {
    SimError::Run { run: run.to_string(), message }
}

/// A run that diverged or stopped short of the last recorded instant is an error.
pub(crate) fn check(r: &patchboard_engine::Run, cfg: &RunConfig, run: &str) -> Result<(), SimError> {
    if let Some(d) = &r.diverged {
        return Err(fail(run, format!("the simulation diverged at t = {:.3} s ({})", d.t, d.component)));
    }
    if r.recording.t.len() != cfg.instants.as_ref().map_or(0, |t| t.len()) {
        return Err(fail(
            run,
            format!("the run stopped at t = {:.3} s, before the last recorded instant", r.simulated),
        ));
    }
    Ok(())
}

/// The lags (τ) that act on channel `c`: those on every channel and those on it.
fn lags_on(lags: &[(Option<String>, f64)], c: &str) -> Vec<f64> {
    lags.iter().filter(|(on, _)| on.as_deref().is_none_or(|o| o == c)).map(|(_, tau)| *tau).collect()
}

/// What a parameter vector does: settings of the machine, lags on the recording, the key.
pub(crate) type Split = (Vec<(String, InputValue)>, Vec<(Option<String>, f64)>, Vec<u64>);

/// A model's identity for the cache: its hypotheses in order (a pot or lag hypothesis adds
/// no structure, but its parameter is a setting and belongs to the key all the same).
fn signature(hs: &[Arc<Hypothesis>]) -> String {
    hs.iter().map(|h| h.id.as_str()).collect::<Vec<_>>().join("+")
}
