//! What a diagnosis's report is written from besides the diagnosis itself: the curves of the
//! patch as it is and of the extended patch at the recorded instants, the symptoms read from
//! them under the nuisances the diagnosis settled on (not those it was left to choose), and the
//! pens' full scales and units. The command line and the Python package both report from it.

use crate::diagnosis::Diagnosis;
use crate::fit::mean;
use crate::model::{Prediction, SimError};
use crate::nuisance::Context;
use crate::recordings::RecordingSet;
use crate::select::predictions;
use crate::symptoms::{self, ChannelSymptoms};
use patchboard_engine::Machine;
use patchboard_patch::Patch;
use std::collections::BTreeMap;

/// A diagnosis's curves and symptoms, as its report and charts show them.
#[derive(Debug, Clone)]
pub struct Reported {
    /// Each run simulated by the patch as it is and by the extended patch, pens' units.
    pub base: Vec<Prediction>,
    pub extended: Vec<Prediction>,
    /// The symptoms of the patch as it is, and in words.
    pub symptoms: Vec<ChannelSymptoms>,
    pub sentences: Vec<String>,
    /// In words, what the extended patch still leaves.
    pub left: Vec<String>,
    /// Each pen's full scale and unit.
    pub scales: BTreeMap<String, f64>,
    pub units: BTreeMap<String, String>,
}

impl Reported {
    /// The curves and symptoms of diagnosis `d` of `set` against `patch`, built as `machine`.
    pub fn of(patch: &Patch, machine: &Machine, set: &RecordingSet, d: &Diagnosis) -> Result<Reported, SimError> {
        let (base, extended) = predictions(patch, set, d)?;
        let scales: BTreeMap<String, f64> = machine.pens().map(|p| (p.id.clone(), p.full_scale.abs())).collect();
        let units: BTreeMap<String, String> = machine.pens().map(|p| (p.id.clone(), p.unit.clone())).collect();
        let ctx =
            Context { runs: &set.runs, scales: &scales, nuis: d.nuisances, validation: &[], sigma: mean(&d.noise) };
        let symptoms = symptoms::analyse(ctx, &base, &units);
        let sentences = symptoms::describe(&symptoms, &d.noise, &scales);
        let left = symptoms::describe(&symptoms::analyse(ctx, &extended, &units), &d.noise, &scales);
        Ok(Reported { base, extended, symptoms, sentences, left, scales, units })
    }
}
