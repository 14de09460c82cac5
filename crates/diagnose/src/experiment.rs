//! The experiment that separates two explanations, computed rather than written.
//!
//! When two hypotheses explain the recordings equally well, candidate experiments are made
//! from the recorded runs by changing one run input at a time: a numeric input that is a
//! condition of the experiment (it declares a range, or a run of the set sets it) across its
//! declared range (or to 0, half and double when none is declared), a command scaled in size
//! (×½, ×2) or recorded for twice its duration. Each is simulated under both explanations at their fitted
//! values; the one whose predictions differ most against the recorded noise wins. Its
//! separation is √Σ((a − b)/σ)² over the samples a recording at the run's rate would take, per
//! channel offsets removed when the recordings are allowed offsets: the number of standard
//! deviations by which such a recording would tell the two apart.

use crate::manifest::RunValue;
use crate::model::Model;
use crate::nuisance::{Offsets, Scales};
use crate::reading::Prediction;
use crate::recordings::Measured;
use patchboard_patch::{InputValue, TimeFunction};
use rayon::prelude::*;
use serde::Serialize;
use std::collections::BTreeMap;

/// The recommended experiment.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Experiment {
    /// The recorded run it is made from.
    pub run: String,
    /// The inputs of the new run (the changed one and the others as recorded), as the
    /// manifest writes them.
    pub inputs: BTreeMap<String, String>,
    /// What changed, in words.
    pub change: String,
    pub duration: f64,
    pub separation_sigma: f64,
    /// The two explanations' predictions, for a chart.
    #[serde(skip)]
    pub predictions: Vec<Pair>,
}

/// One channel of the two predictions: (channel, t, first, second).
pub type Pair = (String, Vec<f64>, Vec<f64>, Vec<f64>);

struct Candidate {
    run: usize,
    inputs: Vec<(String, InputValue)>,
    change: String,
    instants: Vec<f64>,
}

/// The candidate experiments made from the recorded runs.
fn candidates(runs: &[Measured], model: &Model) -> Vec<Candidate> {
    let mut out = Vec::new();
    let m = model.machine();
    // The model's own numbers (its hypotheses' parameters, the calibration's constants) are
    // what the experiment is to tell apart, not conditions a rig can set: the other model
    // would not even have them.
    let own: Vec<&str> = model
        .hypotheses
        .iter()
        .flat_map(|h| h.params.iter().map(|p| p.input.as_str()))
        .chain(model.calibration().params.iter().map(|c| c.param.input.as_str()))
        .collect();
    for (i, r) in runs.iter().enumerate() {
        let given = r.inputs();
        let value_of = |name: &str| {
            given
                .iter()
                .find(|(n, _)| n == name)
                .map(|(_, v)| v.clone())
                .or_else(|| m.input(name).map(|i| i.value.clone()))
        };
        for input in m.inputs().iter().filter(|i| !own.contains(&i.name.as_str())) {
            let name = &input.name;
            let with = |v: InputValue| {
                let mut inputs: Vec<(String, InputValue)> = given.iter().filter(|(n, _)| n != name).cloned().collect();
                inputs.push((name.clone(), v));
                inputs
            };
            match value_of(name) {
                // A number is a condition of the experiment when it declares its range or a run
                // of the set sets it; else it is a constant of the system (a torque constant
                // set to 0 is no experiment anyone can make).
                Some(InputValue::Number(x0))
                    if input.range.is_some()
                        || runs.iter().any(|r| r.spec.inputs.iter().any(|(n, _, _)| n == name)) =>
                {
                    let values: Vec<f64> = match input.range {
                        Some((lo, hi)) => (0..5).map(|k| lo + (hi - lo) * k as f64 / 4.0).collect(),
                        None => vec![0.0, 0.5 * x0, 2.0 * x0],
                    };
                    for v in values.into_iter().filter(|v| (v - x0).abs() > 1e-9 * x0.abs().max(1.0)) {
                        out.push(Candidate {
                            run: i,
                            inputs: with(InputValue::Number(v)),
                            change: format!("{name} = {} instead of {}", short(v), short(x0)),
                            instants: r.t.clone(),
                        });
                    }
                }
                Some(InputValue::Signal(f)) if given.iter().any(|(n, _)| n == name) => {
                    for k in [0.5, 2.0] {
                        out.push(Candidate {
                            run: i,
                            inputs: with(InputValue::Signal(scaled(&f, k))),
                            change: format!("{name} scaled by {k}"),
                            instants: r.t.clone(),
                        });
                    }
                }
                _ => {}
            }
        }
        // The whole run, recorded for twice its duration.
        let n = r.t.len();
        let step = (r.t_end() - r.t[0]) / (n.max(2) - 1) as f64;
        let longer: Vec<f64> = r.t.iter().copied().chain((1..=n).map(|k| r.t_end() + k as f64 * step)).collect();
        out.push(Candidate { run: i, inputs: given.clone(), change: "twice the duration".into(), instants: longer });
    }
    out
}

fn scaled(f: &TimeFunction, k: f64) -> TimeFunction {
    let s = |p: &[(f64, f64)]| p.iter().map(|&(t, v)| (t, k * v)).collect();
    match f {
        TimeFunction::Constant(v) => TimeFunction::Constant(k * v),
        TimeFunction::Steps(p) => TimeFunction::Steps(s(p)),
        TimeFunction::Ramp(p) => TimeFunction::Ramp(s(p)),
    }
}

fn short(v: f64) -> String {
    let s = format!("{v:.4}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// Recommends the experiment that best separates model `a` (at `va`) from `b` (at `vb`).
#[allow(clippy::too_many_arguments)]
pub fn separate(
    runs: &[Measured],
    a: &Model,
    va: &[f64],
    b: &Model,
    vb: &[f64],
    noise: &BTreeMap<String, f64>,
    scales: &Scales,
    offsets: Offsets,
) -> Option<Experiment> {
    let scored: Vec<(f64, Candidate, Prediction, Prediction)> = candidates(runs, a)
        .into_par_iter()
        .filter_map(|c| {
            let channels: Vec<String> = runs[c.run].channels.keys().cloned().collect();
            let run = Some(runs[c.run].name.as_str());
            let (pa, over_a) = a.predict(run, &c.inputs, &c.instants, &channels, va).ok()?;
            let (pb, over_b) = b.predict(run, &c.inputs, &c.instants, &channels, vb).ok()?;
            if over_a || over_b {
                return None; // not an experiment to make on the machine
            }
            let mut chi2 = 0.0;
            for ch in &channels {
                let (Some(ya), Some(yb)) = (pa.get(ch), pb.get(ch)) else { continue };
                let sigma = noise.get(ch).copied().unwrap_or(0.01).max(1e-3) * scales.get(ch).copied().unwrap_or(1.0);
                let d: Vec<f64> = ya.iter().zip(yb).map(|(x, y)| x - y).collect();
                let shift = if offsets == Offsets::None { 0.0 } else { d.iter().sum::<f64>() / d.len().max(1) as f64 };
                chi2 += d.iter().map(|x| ((x - shift) / sigma).powi(2)).sum::<f64>();
            }
            Some((chi2.sqrt(), c, pa, pb))
        })
        .collect();
    let (sep, c, pa, pb) = scored.into_iter().max_by(|x, y| x.0.total_cmp(&y.0))?;
    let r = &runs[c.run];
    let inputs = c
        .inputs
        .iter()
        .map(|(n, v)| {
            let v = match v {
                InputValue::Number(x) => RunValue::Number(*x),
                InputValue::Signal(f) => RunValue::Signal(f.clone()),
            };
            (n.clone(), crate::recordings::value_yaml(&v))
        })
        .collect();
    let predictions = pa
        .iter()
        .filter_map(|(ch, ya)| Some((ch.clone(), c.instants.clone(), ya.clone(), pb.get(ch)?.clone())))
        .collect();
    Some(Experiment {
        run: r.name.clone(),
        inputs,
        change: c.change,
        duration: c.instants.last().copied().unwrap_or(0.0),
        separation_sigma: sep,
        predictions,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::ModelOptions;
    use crate::{synth, Catalogue, Manifest, SynthOptions};
    use patchboard_patch::Patch;
    use std::path::Path;

    /// An experiment changes a condition a rig can set (the force's size, the duration), never
    /// a number of the explanation it is to test: the rival model has no `f_c` to set (a tie
    /// between a heater's power and a group of pots once asked the pots' model for the
    /// heater's `hp_scale`, and counted the refusal against the pots).
    #[test]
    fn an_experiment_changes_no_number_of_the_explanations() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/textbook");
        let patch = Patch::load(&root.join("spring-mass-damper-si.yaml")).expect("the patch loads");
        let catalogue = Catalogue::load(&root.join("spring/hypotheses")).expect("the catalogue loads");
        let coulomb: Vec<_> = catalogue.hypotheses.iter().filter(|h| h.id == "coulomb").cloned().collect();
        let model = Model::new(&patch, &coulomb, &ModelOptions::default()).expect("it builds");
        let manifest = Manifest::load(&root.join("spring/runs.yaml")).expect("the runs load");
        let set = synth(&patch, &manifest, &SynthOptions::default()).expect("recorded");
        let changes: Vec<String> = candidates(&set.runs, &model).into_iter().map(|c| c.change).collect();
        assert!(changes.iter().any(|c| c.starts_with("F scaled by")), "{changes:?}");
        assert!(!changes.iter().any(|c| c.contains("f_c")), "{changes:?}");
    }
}
