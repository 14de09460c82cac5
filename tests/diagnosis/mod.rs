//! The diagnosis: hidden effects found, consistent data left alone, ambiguity resolved by a
//! computed experiment, the recording-set format and its errors, recordings as a real rig
//! gives them, mis-set pots, a second system. Each set is made with `synth` (2–3 runs of 6 s
//! at 50 Hz unless a test needs otherwise, seeded noise of 0.5–2 % of full scale) so the
//! suite stays well inside CI's budget.

mod calibration;
mod colour;
mod course;
mod format;
mod found;
mod jacobian;
mod oscillator;
mod pendulum;
mod pots;
mod quarter_car;
mod relay;
mod rig;
mod rlc;
mod servo;
mod spring;
mod tanks;
mod thermostat;

use crate::support::{load, patches};
use patchboard_diagnose::{
    diagnose, synth, Catalogue, Diagnosis, Manifest, Nuisances, Options, RecordingSet, Strategy, SynthOptions,
};
use patchboard_engine::PotMode;
use std::path::{Path, PathBuf};

/// A synth manifest: (name, V/V0, order at 0.5 s) per run, the pens to record, the duration.
pub fn manifest(runs: &[(&str, f64, f64)], channels: &[&str], duration: f64) -> Manifest {
    let runs: String = runs
        .iter()
        .map(|(n, v, o)| format!("  - {{name: {n}, duration: {duration}, inputs: {{speed_ratio: {v}, theta0: {{steps: [[0.5, {o}]]}}}}}}\n"))
        .collect();
    Manifest::parse(&format!("channels: [{}]\nruns:\n{runs}", channels.join(", ")), Path::new("test-runs.yaml"))
        .unwrap_or_else(|d| panic!("{d}"))
}

/// The usual three runs: 35° and −20° at V/V0 = 1, 15° at 0.6 (or speeds as given).
pub fn three(speeds: &[f64], channels: &[&str]) -> Manifest {
    let orders = [35.0, -20.0, 15.0];
    let names = ["run0", "run1", "run2"];
    let runs: Vec<(&str, f64, f64)> = speeds.iter().zip(orders).zip(names).map(|((s, o), n)| (n, *s, o)).collect();
    manifest(&runs, channels, 6.0)
}

/// A recording set from the baseline with the hidden mods (from `patches/hypotheses/`, or a
/// path) and settings.
pub fn recordings(hidden: &[&str], sets: &[(&str, f64)], m: &Manifest, opts: SynthOptions) -> RecordingSet {
    let mods: Vec<PathBuf> = hidden
        .iter()
        .map(|h| {
            if h.contains('/') {
                crate::support::root().join(h)
            } else {
                patches().join("hypotheses").join(format!("{h}.yaml"))
            }
        })
        .collect();
    let sets: Vec<(String, String)> = sets.iter().map(|(k, v)| (k.to_string(), format!("{v}"))).collect();
    let patch = load(&patches().join("fig4-baseline.yaml"), &mods, &sets);
    synth(&patch, m, &opts).expect("synth")
}

/// The rig of most tests: 50 Hz, no noise until a test says.
pub fn rig() -> SynthOptions {
    SynthOptions { rate: 50.0, ..SynthOptions::default() }
}

/// The diagnosis with the project's catalogue and defaults.
pub fn run_diagnosis(set: &RecordingSet) -> Diagnosis {
    run_with(set, Nuisances::default(), "fig4-baseline.yaml")
}

pub fn run_with(set: &RecordingSet, nuisances: Nuisances, patch: &str) -> Diagnosis {
    let base = load(&patches().join(patch), &[], &[]);
    run_on(&base, set, &patches().join("hypotheses"), nuisances)
}

/// The diagnosis of `set` against `base` with the catalogue in `catalogue` and the defaults.
pub fn run_on(base: &patchboard_patch::Patch, set: &RecordingSet, catalogue: &Path, nuisances: Nuisances) -> Diagnosis {
    run_on_catalogue(base, set, Catalogue::load(catalogue).unwrap_or_else(|d| panic!("{d}")), nuisances)
}

/// The same with `catalogue` as given (an empty one: the built-in lags and the pots alone).
pub fn run_on_catalogue(
    base: &patchboard_patch::Patch,
    set: &RecordingSet,
    catalogue: Catalogue,
    nuisances: Nuisances,
) -> Diagnosis {
    let quiet = |_: usize, _: usize, _: &str| {};
    let opts = Options {
        catalogue,
        pots: PotMode::Settings,
        nuisances,
        threshold: Options::THRESHOLD,
        ambiguity: Options::AMBIGUITY,
        minor: Options::MINOR,
        strategy: Strategy::default(),
        pots_fitted: 3,
        progress: &quiet,
    };
    let d = diagnose(base, set, &opts).expect("diagnose");
    println!("{}", patchboard_diagnose::report::verdict_text(&d, base));
    for r in d.ranking.iter().take(6) {
        println!("  {:<24} ΔBIC {:>10.1}  {:?}", r.hypothesis.id, r.delta_bic, r.fit.values);
    }
    for f in d.effects() {
        println!("  effect {:<24} buys {:.3} σ", f.hypothesis.id, f.share);
    }
    println!("  {:.0} simulations of the set", d.simulations);
    d
}

pub fn causes(d: &Diagnosis) -> Vec<&str> {
    d.causes.iter().map(|f| f.hypothesis.id.as_str()).collect()
}

/// The first parameter of a cause (or minor effect).
pub fn value(d: &Diagnosis, id: &str) -> f64 {
    d.effects()
        .find(|f| f.hypothesis.id == id)
        .map(|f| f.values[0])
        .unwrap_or_else(|| panic!("{id} is not among {:?}", causes(d)))
}
