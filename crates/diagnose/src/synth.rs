//! `synth`: a recording set made from a patch (with hidden modifications), with the noise,
//! lag, offsets and sampling rate a real recording might have.

use crate::fit::full_scale;
use crate::hypotheses;
use crate::recordings::{Manifest, Measured, RecordingSet};
use crate::simulate::{Model, SimError};
use patchboard_engine::PotMode;
use patchboard_patch::Patch;
use rand::SeedableRng;
use rand_distr::{Distribution, Normal};
use std::collections::BTreeMap;
use std::path::Path;

#[derive(Debug, Clone, PartialEq)]
pub struct SynthOptions {
    /// Gaussian noise, standard deviation as a fraction of each channel's full scale.
    pub noise: f64,
    /// First-order recorder lag on every channel, s.
    pub lag: f64,
    /// A constant added to a channel, physical units.
    pub offsets: BTreeMap<String, f64>,
    /// Sampling rate, Hz.
    pub rate: f64,
    pub seed: u64,
    pub pots: PotMode,
}

impl Default for SynthOptions {
    fn default() -> Self {
        SynthOptions { noise: 0.0, lag: 0.0, offsets: BTreeMap::new(), rate: 100.0, seed: 1, pots: PotMode::Settings }
    }
}

pub fn synth(patch: &Patch, manifest: &Manifest, opts: &SynthOptions) -> Result<RecordingSet, SimError> {
    let lag = hypotheses::find("recorder_lag").expect("in the catalogue");
    let (model, values) = if opts.lag > 0.0 {
        (Model::new(patch, &[lag], Path::new("."), opts.pots)?, vec![opts.lag])
    } else {
        (Model::new(patch, &[], Path::new("."), opts.pots)?, vec![])
    };
    let channels: Vec<String> = if manifest.channels.is_empty() {
        ["theta", "theta_dot", "p_l"].map(String::from).to_vec()
    } else {
        manifest.channels.clone()
    };
    let mut rng = rand::rngs::StdRng::seed_from_u64(opts.seed);
    let mut runs = Vec::new();
    for r in &manifest.runs {
        let duration = r.duration.unwrap_or(10.0);
        let n = (duration * opts.rate).round() as usize;
        let t: Vec<f64> = (0..=n).map(|k| k as f64 / opts.rate).collect();
        let mut pred = model
            .simulate_one(r.speed_ratio, &r.command, &t, &channels, &values)
            .map_err(|message| SimError::Run { run: r.name.clone(), message })?;
        for (c, y) in pred.iter_mut() {
            let off = opts.offsets.get(c).copied().unwrap_or(0.0);
            let sd = opts.noise * full_scale(c);
            let dist = Normal::new(0.0, sd.max(0.0)).map_err(|e| SimError::Patch(e.to_string()))?;
            for v in y.iter_mut() {
                *v += off + if sd > 0.0 { dist.sample(&mut rng) } else { 0.0 };
            }
        }
        runs.push(Measured {
            name: r.name.clone(),
            speed_ratio: r.speed_ratio,
            command: r.command.clone(),
            t,
            channels: pred,
        });
    }
    Ok(RecordingSet { dir: Path::new(".").to_path_buf(), runs })
}
