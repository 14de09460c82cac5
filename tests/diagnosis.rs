//! Hide an effect in a synthetic recording set, require the diagnosis to name it and recover
//! its parameter; hide nothing, require "consistent". Data sets are small (2–3 runs of 6 s at
//! 50 Hz) so the suite stays well inside CI's budget.

use crate::support::{load, patches, root};
use patchboard_diagnose::recordings::{Command, Manifest, ManifestRun};
use patchboard_diagnose::{diagnose, synth, Diagnosis, Options, RecordingSet, SynthOptions, Verdict};
use patchboard_engine::PotMode;
use rand::{Rng, SeedableRng};
use std::collections::BTreeMap;
use std::path::PathBuf;

fn run(name: &str, speed: f64, order: f64) -> ManifestRun {
    ManifestRun {
        name: name.into(),
        file: None,
        speed_ratio: speed,
        command: Command { steps: vec![(0.5, order)] },
        duration: Some(6.0),
    }
}

fn manifest(speeds: &[f64], channels: &[&str]) -> Manifest {
    let orders = [35.0, -20.0, 15.0];
    Manifest {
        units: BTreeMap::new(),
        channels: channels.iter().map(|c| c.to_string()).collect(),
        runs: speeds.iter().zip(orders).enumerate().map(|(i, (s, o))| run(&format!("run{i}"), *s, o)).collect(),
    }
}

/// A recording set from the baseline with the hidden mods and settings.
fn recordings(hidden: &[&str], sets: &[(&str, f64)], m: &Manifest, opts: SynthOptions) -> RecordingSet {
    let mods: Vec<PathBuf> = hidden.iter().map(|h| patches().join("hypotheses").join(format!("{h}.yaml"))).collect();
    let sets: Vec<(String, String)> = sets.iter().map(|(k, v)| (k.to_string(), format!("{v}"))).collect();
    let patch = load(&patches().join("fig4-baseline.yaml"), &mods, &sets);
    synth(&patch, m, &SynthOptions { rate: 50.0, ..opts }).expect("synth")
}

fn run_diagnosis(set: &RecordingSet) -> Diagnosis {
    let base = load(&patches().join("fig4-baseline.yaml"), &[], &[]);
    let quiet = |_: usize, _: usize, _: &str| {};
    let opts = Options {
        catalogue: patches().join("hypotheses"),
        pots: PotMode::Settings,
        threshold: 10.0,
        ambiguity: 6.0,
        progress: &quiet,
    };
    let d = diagnose(&base, set, &opts).expect("diagnose");
    println!("{}", patchboard_diagnose::report::verdict_text(&d));
    d
}

fn causes(d: &Diagnosis) -> Vec<&str> {
    d.causes.iter().map(|h| h.id).collect()
}

fn value(d: &Diagnosis, id: &str) -> f64 {
    let mut k = 0;
    for h in &d.causes {
        if h.id == id {
            return d.extended.values[k];
        }
        k += h.params.len();
    }
    panic!("{id} is not among the causes {:?}", causes(d))
}

#[test]
fn hidden_rate_damping_is_named_and_recovered() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(11);
    let c: f64 = rng.random_range(4.0e4..1.2e5);
    let noise: f64 = rng.random_range(0.005..0.02);
    let set = recordings(
        &["rate_damping"],
        &[("rd_c", c)],
        &manifest(&[1.0, 0.6, 1.0], &["theta", "theta_dot", "p_l"]),
        SynthOptions { noise, seed: 5, ..SynthOptions::default() },
    );
    let d = run_diagnosis(&set);
    assert_eq!(d.verdict, Verdict::Discrepancy);
    assert_eq!(causes(&d), ["rate_damping"]);
    let fitted = value(&d, "rate_damping");
    assert!((fitted - c).abs() < 0.1 * c, "c = {fitted} against {c} hidden (noise {noise})");
    let (lo, hi) = d.extended.intervals[0];
    assert!(lo < fitted && fitted < hi);
    assert!(d.gain > 0.2, "held-out gain {}", d.gain);
}

#[test]
fn no_hidden_effect_is_consistent() {
    for (seed, noise) in [(1, 0.005), (2, 0.02)] {
        let set = recordings(
            &[],
            &[],
            &manifest(&[1.0, 0.6], &["theta", "theta_dot", "p_l"]),
            SynthOptions { noise, seed, ..SynthOptions::default() },
        );
        let d = run_diagnosis(&set);
        assert_eq!(d.verdict, Verdict::Consistent, "seed {seed}: {:?}", causes(&d));
        assert!(d.causes.is_empty());
        assert!(d.gain.abs() < 1e-12);
    }
}

#[test]
fn two_hidden_effects_are_both_named() {
    let set = recordings(
        &["rate_damping", "piston_leakage"],
        &[("rd_c", 8.0e4), ("pl_cl", 0.008)],
        &manifest(&[1.0, 0.6, 1.0], &["theta", "theta_dot", "p_l"]),
        SynthOptions { noise: 0.01, seed: 7, ..SynthOptions::default() },
    );
    let d = run_diagnosis(&set);
    let found = causes(&d);
    assert!(found.contains(&"rate_damping") && found.contains(&"piston_leakage"), "{found:?}");
    assert!((value(&d, "rate_damping") - 8.0e4).abs() < 8.0e3);
    assert!((value(&d, "piston_leakage") - 0.008).abs() < 0.0008);
}

#[test]
fn one_ship_speed_cannot_tell_constant_from_moving_stream_damping() {
    let set = recordings(
        &["rate_damping"],
        &[("rd_c", 9.0e4)],
        &manifest(&[1.0, 1.0], &["theta", "theta_dot", "p_l"]),
        SynthOptions { noise: 0.01, seed: 3, ..SynthOptions::default() },
    );
    let d = run_diagnosis(&set);
    assert_eq!(d.verdict, Verdict::Ambiguous);
    let pair = [causes(&d)[0], d.ambiguous_with[0]];
    assert!(pair.contains(&"rate_damping") && pair.contains(&"rate_damping_speed"), "{pair:?}");
    assert!(d.experiment.as_deref().unwrap().contains("second ship speed"));
}

#[test]
fn offsets_and_recorder_lag_do_not_mislead_it() {
    let offsets: BTreeMap<String, f64> = [("theta".to_string(), 0.8), ("p_l".to_string(), -60.0)].into();
    let m = manifest(&[1.0, 0.6], &["theta", "theta_dot", "p_l"]);
    // A physical effect seen through offset channels and a lagging recorder.
    let set = recordings(
        &["rate_damping"],
        &[("rd_c", 7.0e4)],
        &m,
        SynthOptions { noise: 0.01, lag: 0.03, offsets: offsets.clone(), seed: 9, ..SynthOptions::default() },
    );
    let d = run_diagnosis(&set);
    assert_eq!(causes(&d)[0], "rate_damping", "{:?}", causes(&d));
    assert!((value(&d, "rate_damping") - 7.0e4).abs() < 7.0e3);
    assert!((d.extended.offsets["theta"] - 0.8).abs() < 0.1, "{:?}", d.extended.offsets);
    // Only a lagging recorder: no physical effect is blamed.
    let set =
        recordings(&[], &[], &m, SynthOptions { noise: 0.01, lag: 0.08, offsets, seed: 4, ..SynthOptions::default() });
    let d = run_diagnosis(&set);
    assert_eq!(causes(&d), ["recorder_lag"]);
    assert!((value(&d, "recorder_lag") - 0.08).abs() < 0.008);
}

#[test]
fn a_missing_channel_still_works() {
    let set = recordings(
        &["rate_damping"],
        &[("rd_c", 1.0e5)],
        &manifest(&[1.0, 0.6], &["theta", "p_l"]),
        SynthOptions { noise: 0.01, seed: 8, ..SynthOptions::default() },
    );
    assert!(set.channels() == ["theta", "p_l"]);
    let d = run_diagnosis(&set);
    assert_eq!(causes(&d), ["rate_damping"]);
    assert!((value(&d, "rate_damping") - 1.0e5).abs() < 1.0e4);
}

#[test]
fn bad_recording_sets_are_located_errors() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let write = |name: &str, text: &str| std::fs::write(d.join(name), text).unwrap();
    let manifest = |file: &str, units: &str| {
        format!("units: {{{units}}}\nruns:\n  - name: a\n    file: {file}\n    speed_ratio: 1.0\n    command: {{steps: [[0.5, 35.0]]}}\n")
    };
    let rows: String = (0..20).map(|k| format!("{},{}\n", k as f64 * 0.1, k)).collect();
    let cases = [
        ("good.csv", format!("t,theta\n{rows}"), "t: s, theta: rad", "recordings.yaml:1: channel `theta` is in `rad`"),
        (
            "nan.csv",
            format!("t,theta\n{rows}2.0,NaN\n"),
            "t: s",
            "nan.csv:22: `NaN` in column `theta` is not a finite number",
        ),
        ("back.csv", format!("t,theta\n{rows}1.0,3\n"), "t: s", "back.csv:22: time goes back"),
        ("no_t.csv", format!("time,theta\n{rows}"), "t: s", "no_t.csv:1: no `t` column"),
        ("odd.csv", format!("t,speed\n{rows}"), "t: s", "odd.csv:1: unknown column `speed`"),
    ];
    for (file, csv, units, expected) in cases {
        write(file, &csv);
        write("recordings.yaml", &manifest(file, units));
        let e = RecordingSet::load(d).unwrap_err().to_string();
        assert!(e.contains(expected), "{file}: {e}");
    }
    write("recordings.yaml", "runs:\n  - name: a\n    speed_ratio: 1.0\n    command: {steps: [[0.5, 35.0]]}\n");
    let e = RecordingSet::load(d).unwrap_err().to_string();
    assert!(e.contains("recordings.yaml:2: run `a` names no `file`"), "{e}");
}

#[test]
fn the_command_line_walk_through_writes_the_report() {
    let dir = tempfile::tempdir().unwrap();
    let (data, out) = (dir.path().join("data"), dir.path().join("diag"));
    let bin = env!("CARGO_BIN_EXE_patchboard");
    let synth = std::process::Command::new(bin)
        .args([
            "synth",
            "--patch",
            "patches/fig4-baseline.yaml",
            "--mod",
            "patches/hypotheses/rate_damping.yaml",
            "--set",
            "rd_c=60000",
        ])
        .args([
            "--runs",
            "examples/diagnosis/runs.yaml",
            "--noise",
            "0.01",
            "--rate",
            "50",
            "--seed",
            "2",
            "--out",
            data.to_str().unwrap(),
        ])
        .current_dir(root())
        .output()
        .unwrap();
    assert!(synth.status.success(), "{}", String::from_utf8_lossy(&synth.stderr));
    let diag = std::process::Command::new(bin)
        .args([
            "diagnose",
            "--patch",
            "patches/fig4-baseline.yaml",
            "--data",
            data.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .current_dir(root())
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&diag.stdout);
    assert!(diag.status.success(), "{stdout}\n{}", String::from_utf8_lossy(&diag.stderr));
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["verdict"], "discrepancy");
    assert_eq!(report["causes"][0]["id"], "rate_damping");
    let c = report["causes"][0]["params"]["c"].as_f64().unwrap();
    assert!((c - 6.0e4).abs() < 6.0e3, "{c}");
    for key in ["ambiguous_with", "ranking", "baseline", "extended", "gain"] {
        assert!(!report[key].is_null(), "{key}");
    }
    assert!(report["ranking"][0]["delta_bic"].as_f64().unwrap() < -10.0);
    for f in ["report.md", "extended.yaml", "ranking.png", "run-step35_v100.png"] {
        assert!(out.join(f).exists(), "{f}");
    }
    // The extended patch runs.
    let run = std::process::Command::new(bin)
        .args(["run", out.join("extended.yaml").to_str().unwrap(), "--t-end", "2"])
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
}

/// Every hypothesis, at the value where its effect vanishes, leaves the patch exactly as it is
/// (pots computed, so that a hypothesis re-deriving a pot from its expression agrees).
#[test]
fn every_hypothesis_is_neutral_at_its_neutral_value() {
    use patchboard_diagnose::hypotheses::CATALOGUE;
    use patchboard_diagnose::simulate::Model;
    let base = load(&patches().join("fig4-baseline.yaml"), &[], &[]);
    let m = manifest(&[0.6], &["theta", "theta_dot", "p_l"]);
    let set =
        synth(&base, &m, &SynthOptions { rate: 50.0, pots: PotMode::Computed, ..SynthOptions::default() }).unwrap();
    let reference = Model::new(&base, &[], &patches().join("hypotheses"), PotMode::Computed)
        .unwrap()
        .simulate(&set.runs, &[])
        .unwrap();
    for h in CATALOGUE {
        let model = Model::new(&base, &[h], &patches().join("hypotheses"), PotMode::Computed).unwrap();
        let neutral: Vec<f64> = h.params.iter().map(|p| p.neutral).collect();
        let pred = model.simulate(&set.runs, &neutral).unwrap();
        for (c, y) in &reference[0] {
            let worst = y.iter().zip(&pred[0][c]).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            assert!(worst < 1e-9 * patchboard_diagnose::fit::full_scale(c), "{}: {c} moves by {worst}", h.id);
        }
        let moved: Vec<f64> =
            h.params.iter().map(|p| p.neutral + 0.3 * (p.hi - p.lo)).map(|v| v.min(h.params[0].hi)).collect();
        let pred = model.simulate(&set.runs, &moved).unwrap();
        let change =
            reference[0]["theta_dot"].iter().zip(&pred[0]["theta_dot"]).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(change > 1e-3, "{}: moving its parameter changes nothing", h.id);
    }
}

/// An effect the catalogue does not have (the pilot stage moving the spool at half speed):
/// the nearest effect is named, and the report says the fit is partial.
#[test]
fn an_effect_outside_the_catalogue_gives_a_partial_fit() {
    let mods = [root().join("tests/data/hidden/spool_gain.yaml")];
    let patch = load(&patches().join("fig4-baseline.yaml"), &mods, &[]);
    let set = synth(
        &patch,
        &manifest(&[1.0, 0.6], &["theta", "theta_dot", "p_l"]),
        &SynthOptions { noise: 0.01, rate: 50.0, seed: 6, ..SynthOptions::default() },
    )
    .unwrap();
    let d = run_diagnosis(&set);
    assert_ne!(d.verdict, Verdict::Consistent);
    let partial = d.partial.as_deref().expect("the fit is partial");
    assert!(partial.contains(d.causes[0].id), "{partial}");
}
