//! A heated block under an on/off thermostat (`examples/textbook/thermostat.yaml`), a system
//! of minutes, not seconds, with a catalogue of its own (`examples/textbook/thermostat/`).

use super::run_on;
use crate::support::{load, root};
use patchboard_diagnose::{synth, Drift, Manifest, Nuisances, Offsets, SynthOptions, Verdict};
use std::collections::BTreeMap;

/// A quadratic heat loss hidden, read through a thermometer 1 s slower than the patch's, by a
/// rig that re-zeroes it between runs and quantises to 12 bits. The built-in lags were fitted
/// up to 0.5 s whatever the runs: the lag sat on that bound and a heater with a thermal mass
/// of its own took up the rest. Over runs of 400 s they reach 8 s, and the lag is found at its
/// value beside the loss, nothing else named.
#[test]
fn a_slow_thermometer_is_a_lag_of_a_second_not_a_heater_with_a_mass() {
    let dir = root().join("examples/textbook/thermostat");
    let patch = root().join("examples/textbook/thermostat.yaml");
    let manifest = Manifest::load(&dir.join("runs.yaml")).unwrap_or_else(|d| panic!("{d}"));
    let hidden = load(&patch, &[dir.join("hypotheses/square_loss.yaml")], &[("k2".into(), "0.02".into())]);
    let rig = SynthOptions {
        noise: 0.003,
        bits: Some(12),
        lag_on: BTreeMap::from([("Ts".to_string(), 1.0)]),
        offset_spread: BTreeMap::from([("Ts".to_string(), 0.3)]),
        rate: 2.0,
        seed: 3,
        ..SynthOptions::default()
    };
    let set = synth(&hidden, &manifest, &rig).expect("synth");
    let auto = Nuisances { offsets: Offsets::Auto, drift: Drift::Auto };
    let d = run_on(&load(&patch, &[], &[]), &set, &dir.join("hypotheses"), auto);
    let mut named = super::causes(&d);
    named.sort();
    assert_eq!(named, ["recorder_lag", "square_loss"], "{:?}", d.verdict);
    for (id, truth, within) in [("recorder_lag", 1.0, 0.1), ("square_loss", 0.02, 0.02)] {
        let value = d.causes.iter().find(|f| f.hypothesis.id == id).unwrap().values[0];
        assert!((value / truth - 1.0).abs() < within, "{id}: {value}");
    }
}

/// The heater 15 % weak, its on/off state recorded beside the thermometer over 400 s of limit
/// cycles (15 a run). A small error in the cycle's period puts the heater's edges out of step
/// by the end of a run: the misfit along the heater's power has a valley for every period
/// slipped, and the scan of the whole record found s_P at its bound, 0.5; least squares then
/// preferred a fit that stops the cycle (the thermometer pot psx at 0.13 for 0.5), and the
/// verdict was *not explained*. Scanned over a growing horizon (`horizon.rs`: the first 53 s,
/// then 107, 213 s, then the whole), the heater is found. Without it in the catalogue, the fit
/// that stops the cycle tripled the thermometer's error, 1.70 % → 5.11 %, and that residual,
/// independent of the model's signals, was judged coloured noise of 5.11 %; no noise is larger
/// than what some fit leaves (here 1.48 %), and the verdict is *not explained*.
#[test]
fn a_heater_weak_over_many_limit_cycles_is_found_by_a_scan_over_a_growing_horizon() {
    let (dir, patch) = (root().join("examples/textbook/thermostat"), root().join("examples/textbook/thermostat.yaml"));
    let set = weak_heater(None);
    let auto = Nuisances { offsets: Offsets::Auto, drift: Drift::Auto };
    let d = run_on(&load(&patch, &[], &[]), &set, &dir.join("hypotheses"), auto);
    assert_eq!(d.verdict, Verdict::Discrepancy, "{:?}", super::causes(&d));
    let found = &d.causes[0];
    assert_eq!(found.hypothesis.id, "heater_power", "{:?}", super::causes(&d));
    let (value, (lo, hi)) = (found.values[0], found.intervals[0]);
    assert!((value - 0.85).abs() < 0.005 && lo <= 0.85 && 0.85 <= hi, "{value} ({lo} … {hi})");
    // The catalogue without the heater's power.
    let without = tempfile::tempdir().unwrap();
    for f in std::fs::read_dir(dir.join("hypotheses")).unwrap().map(|e| e.unwrap().path()) {
        if f.file_name().is_some_and(|n| n != "heater_power.yaml") {
            std::fs::copy(&f, without.path().join(f.file_name().unwrap())).unwrap();
        }
    }
    let d = run_on(&load(&patch, &[], &[]), &set, without.path(), auto);
    assert_eq!(d.verdict, Verdict::Unexplained, "{:?}", super::causes(&d));
    let ts = &d.noise_estimates["Ts"];
    assert!(ts.bounded_by.as_ref().is_some_and(|(_, left)| *left < 0.5 * ts.residual), "{ts:?}");
}

/// Radiation in T⁴ (kelvins), outside the catalogue: the conduction pot pg, 13 % high, stands
/// in for it. What that leaves the model's own signals predict (0.27 % of full scale, z ≈ 7.6),
/// the rest a slow residual of 0.63 % judged noise, so the verdict was a plain finding; a
/// predictable part of half the white noise (0.20 %) or more now makes it partial.
#[test]
fn radiation_outside_the_catalogue_leaves_the_conduction_pot_a_partial_finding() {
    let dir = root().join("examples/textbook/thermostat");
    let patch = root().join("examples/textbook/thermostat.yaml");
    let manifest = Manifest::load(&dir.join("runs.yaml")).unwrap_or_else(|d| panic!("{d}"));
    let hidden =
        load(&patch, &[root().join("tests/data/thermostat/t4_radiation.yaml")], &[("epsA".into(), "0.15".into())]);
    let rig = SynthOptions {
        noise: 0.003,
        bits: Some(12),
        offset_spread: BTreeMap::from([("Ts".to_string(), 0.3)]),
        rate: 2.0,
        seed: 5,
        ..SynthOptions::default()
    };
    let set = synth(&hidden, &manifest, &rig).expect("synth");
    let auto = Nuisances { offsets: Offsets::Auto, drift: Drift::Auto };
    let d = run_on(&load(&patch, &[], &[]), &set, &dir.join("hypotheses"), auto);
    assert!(d.verdict == Verdict::Unexplained || d.partial.is_some(), "{:?}: {:?}", d.verdict, super::causes(&d));
}

/// A hypothesis whose range reaches values the patch cannot take (a thermometer four times
/// faster needs its pot at 2.5): the fit keeps to the rest of the range, and the report says
/// which values were refused and why, where it once said nothing.
#[test]
fn values_the_patch_refuses_inside_a_range_are_reported() {
    let patch = root().join("examples/textbook/thermostat.yaml");
    let manifest =
        Manifest::load(&root().join("examples/textbook/thermostat/runs.yaml")).unwrap_or_else(|d| panic!("{d}"));
    let rig = SynthOptions { noise: 0.003, rate: 2.0, seed: 1, ..SynthOptions::default() };
    let set = synth(&load(&patch, &[], &[]), &manifest, &rig).expect("synth");
    let none = Nuisances { offsets: Offsets::None, drift: Drift::Off };
    let d = run_on(&load(&patch, &[], &[]), &set, &root().join("tests/data/thermostat/wide"), none);
    let (_, why) = d.refused.iter().find(|(h, _)| h == "sensor_lag").expect("sensor_lag's refusal reported");
    assert!(why.starts_with("at sl_scale = ") && why.contains("`psx`") && why.contains("outside [0, 1]"), "{why}");
}

/// The same heater over the first 50 s of each run (its warm-up alone): the lag on the
/// heater's on/off channel is fitted at its bound (a fiftieth of a run, 1 s), where the
/// linearised leave-one-run-out step, unbounded, left the box by orders of magnitude and the
/// ranking printed a held-out error of 3.96·10⁹ of full scale. A refit stays within the box,
/// and so does its linearisation: every row's error is of the order of the patch's own.
#[test]
fn a_lag_fitted_at_its_bound_is_held_out_within_its_range() {
    let (dir, patch) = (root().join("examples/textbook/thermostat"), root().join("examples/textbook/thermostat.yaml"));
    let set = weak_heater(Some(50.0));
    let auto = Nuisances { offsets: Offsets::Auto, drift: Drift::Auto };
    let d = run_on(&load(&patch, &[], &[]), &set, &dir.join("hypotheses"), auto);
    assert_eq!(super::causes(&d), ["heater_power"]);
    let lag = d.ranking.iter().find(|r| r.hypothesis.id == "lag_heater").expect("ranked");
    let (lo, hi) = (lag.hypothesis.params[0].lo, lag.hypothesis.params[0].hi);
    assert!(lag.fit.values[0] >= hi - 1e-9 * (hi - lo), "at its bound: {:?}", lag.fit.values);
    let patch_as_is = patchboard_diagnose::fit::mean(&d.baseline_holdout);
    for r in &d.ranking {
        assert!(
            r.holdout.is_finite() && r.holdout < 2.0 * patch_as_is,
            "{}: {} ({patch_as_is})",
            r.hypothesis.id,
            r.holdout
        );
    }
}

/// The four runs of `tests/data/thermostat/runs-heater.yaml` (each `duration` s long where
/// given, else 400 s), the heater 15 % weak, its on/off state recorded beside the thermometer,
/// 0.5 % noise, 12 bits, offsets per run on the thermometer, at 2 Hz.
fn weak_heater(duration: Option<f64>) -> patchboard_diagnose::RecordingSet {
    let dir = root().join("examples/textbook/thermostat");
    let patch = root().join("examples/textbook/thermostat.yaml");
    let mut manifest =
        Manifest::load(&root().join("tests/data/thermostat/runs-heater.yaml")).unwrap_or_else(|d| panic!("{d}"));
    for r in manifest.runs.iter_mut().filter(|_| duration.is_some()) {
        r.duration = duration;
    }
    let hidden = load(&patch, &[dir.join("hypotheses/heater_power.yaml")], &[("hp_scale".into(), "0.85".into())]);
    let rig = SynthOptions {
        noise: 0.005,
        bits: Some(12),
        offset_spread: BTreeMap::from([("Ts".to_string(), 0.5)]),
        rate: 2.0,
        seed: 2,
        ..SynthOptions::default()
    };
    synth(&hidden, &manifest, &rig).expect("synth")
}
