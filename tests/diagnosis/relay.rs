//! A relay-feedback position servo (`tests/data/relay/`, patched by a newcomer from the docs):
//! a load on a motor with viscous friction, driven ±U by a relay with hysteresis on the error
//! of a filtered angle sensor, cycling about its setpoint every 2.1 s; its angle and the relay's
//! output recorded. The recorded output jumps, and its residual flips at a sample as a switching
//! instant crosses it.

use super::run_on;
use crate::support::{load, root};
use patchboard_diagnose::{synth, Drift, Manifest, Nuisances, Offsets, SynthOptions, Verdict};
use std::collections::BTreeMap;

/// Viscous friction 0.6 of its nominal, hidden in a set of `runs` (1 % noise, 12 bits, offsets
/// per run), diagnosed with the servo's catalogue: its fitted factor and 95 % interval.
fn viscous(runs: &str, noise: f64, seed: u64) -> (f64, (f64, f64)) {
    let dir = root().join("tests/data/relay");
    let patch = dir.join("relay-servo.yaml");
    let manifest = Manifest::load(&dir.join(runs)).unwrap_or_else(|d| panic!("{d}"));
    let hidden = load(&patch, &[dir.join("hypotheses/viscous_friction.yaml")], &[("vf_scale".into(), "0.6".into())]);
    let offsets = BTreeMap::from([("theta".to_string(), 0.3), ("u".to_string(), 0.1)]);
    let rig = SynthOptions { noise, bits: Some(12), offset_spread: offsets, seed, ..SynthOptions::default() };
    let set = synth(&hidden, &manifest, &rig).expect("synth");
    let auto = Nuisances { offsets: Offsets::Auto, drift: Drift::Auto };
    let d = run_on(&load(&patch, &[], &[]), &set, &dir.join("hypotheses"), auto);
    assert_eq!(d.verdict, Verdict::Discrepancy, "{:?}", super::causes(&d));
    assert_eq!(super::causes(&d), ["viscous_friction"]);
    (d.causes[0].values[0], d.causes[0].intervals[0])
}

/// Four runs of 6 s. From the scan's grid point 0.8 a forward chord reads, on the relay's
/// output, only the samples a larger friction would spoil, which match now: no slope at all.
/// Levenberg–Marquardt stopped there (s_b 0.796), and there was no finding. Central
/// chords read the samples mismatched now too, and lead to the truth: 0.6008. (Its 95 %
/// interval, 0.60009 … 0.60148, stops short of 0.6: it counts the relay output's samples as
/// independent, and the mismatched ones at a switching instant are not; docs/diagnosis.md,
/// Limits.)
#[test]
fn a_relay_output_gives_the_fit_a_slope_read_either_side() {
    let (s, _) = viscous("runs-short.yaml", 0.005, 9);
    assert!((s - 0.6).abs() < 0.005, "s_b = {s}");
}

/// Three runs of 45 s, some twenty cycles each: along the friction the misfit has a valley
/// 0.02 wide at the truth, flat elsewhere (the cycle's phase lost), and another effect was
/// named. Scanned over a growing horizon (`horizon.rs`), with central chords, the friction is
/// found.
#[test]
fn twenty_relay_cycles_a_run_are_scanned_over_a_growing_horizon() {
    let (s, (lo, hi)) = viscous("runs-long.yaml", 0.01, 9);
    assert!((s - 0.6).abs() < 0.002 && lo <= 0.6 && 0.6 <= hi, "s_b = {s} ({lo} … {hi})");
}
