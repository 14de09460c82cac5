//! Hidden effects named and recovered; nothing hidden, nothing named.

use super::{causes, manifest, recordings, rig, run_diagnosis, three, value};
use crate::support::{load, patches};
use patchboard_diagnose::model::{Model, ModelOptions};
use patchboard_diagnose::{SynthOptions, Verdict};
use patchboard_engine::PotMode;
use rand::{Rng, SeedableRng};
use std::collections::BTreeMap;

#[test]
fn hidden_rate_damping_is_named_and_recovered() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(11);
    let c: f64 = rng.random_range(4.0e4..1.2e5);
    let noise: f64 = rng.random_range(0.005..0.02);
    let set = recordings(
        &["rate_damping"],
        &[("rd_c", c)],
        &three(&[1.0, 0.6, 1.0], &["theta", "theta_dot", "p_l"]),
        SynthOptions { noise, seed: 5, ..rig() },
    );
    let d = run_diagnosis(&set);
    assert_eq!(d.verdict, Verdict::Discrepancy);
    assert_eq!(causes(&d), ["rate_damping"]);
    let fitted = value(&d, "rate_damping");
    assert!((fitted - c).abs() < 0.1 * c, "c = {fitted} against {c} hidden (noise {noise})");
    let (lo, hi) = d.causes[0].intervals[0];
    assert!(lo < fitted && fitted < hi);
    assert!(d.gain > 0.2, "held-out gain {}", d.gain);
    // The Jacobians at the optima: the engine's own where it takes them, and said why not
    // where a lag acts on the reading (the recorder's lag among the hypotheses).
    assert!(d.jacobians.exact > 0, "{:?}", d.jacobians);
    assert!(d.jacobians.differenced.keys().any(|why| why.contains("lags the reading")), "{:?}", d.jacobians);
    // pot_v is computed from each run's speed (speed_ratio²): no dial of the set, never freed.
    let left: Vec<(&String, &Vec<String>)> = d.screen.left_out.iter().collect();
    assert!(matches!(&left[..], [(why, ids)] if **ids == ["pot_v"] && why.contains("speed_ratio")), "{left:?}");
    let frees_pot_v = d.ranking.iter().filter(|r| r.hypothesis.params.iter().any(|p| p.input == "pot_v"));
    assert_eq!(frees_pot_v.count(), 0, "a ranking row frees pot_v");
}

#[test]
fn no_hidden_effect_is_consistent() {
    for (seed, noise) in [(1, 0.005), (2, 0.02)] {
        let set = recordings(
            &[],
            &[],
            &three(&[1.0, 0.6], &["theta", "theta_dot", "p_l"]),
            SynthOptions { noise, seed, ..rig() },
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
        &three(&[1.0, 0.6, 1.0], &["theta", "theta_dot", "p_l"]),
        SynthOptions { noise: 0.01, seed: 7, ..rig() },
    );
    let d = run_diagnosis(&set);
    let found = causes(&d);
    assert!(found.contains(&"rate_damping") && found.contains(&"piston_leakage"), "{found:?}");
    assert!((value(&d, "rate_damping") - 8.0e4).abs() < 8.0e3);
    assert!((value(&d, "piston_leakage") - 0.008).abs() < 0.0008);
}

/// All runs at one ship speed: constant and moving-stream damping tie, and the experiment the
/// diagnosis computes to separate them is another ship speed, separated by more than 3 σ.
#[test]
fn one_ship_speed_ties_and_the_computed_experiment_is_another_speed() {
    let set = recordings(
        &["rate_damping"],
        &[("rd_c", 9.0e4)],
        &three(&[1.0, 1.0], &["theta", "theta_dot", "p_l"]),
        SynthOptions { noise: 0.01, seed: 3, ..rig() },
    );
    let d = run_diagnosis(&set);
    assert_eq!(d.verdict, Verdict::Ambiguous);
    let pair = [causes(&d)[0], d.ambiguous_with[0].as_str()];
    assert!(pair.contains(&"rate_damping") && pair.contains(&"rate_damping_speed"), "{pair:?}");
    let e = d.experiment.as_ref().expect("an experiment");
    println!("experiment: {} with {} ({:.1} σ)", e.run, e.change, e.separation_sigma);
    assert!(e.change.starts_with("speed_ratio = "), "{}", e.change);
    assert!(e.inputs["speed_ratio"] != "1", "{:?}", e.inputs);
    assert!(e.separation_sigma > 3.0, "{}", e.separation_sigma);
}

#[test]
fn offsets_and_recorder_lag_do_not_mislead_it() {
    let offsets: BTreeMap<String, f64> = [("theta".to_string(), 0.8), ("p_l".to_string(), -60.0)].into();
    let m = three(&[1.0, 0.6], &["theta", "theta_dot", "p_l"]);
    // A physical effect seen through offset channels and a lagging recorder.
    let set = recordings(
        &["rate_damping"],
        &[("rd_c", 7.0e4)],
        &m,
        SynthOptions { noise: 0.01, lag: 0.03, offsets: offsets.clone(), seed: 9, ..rig() },
    );
    let d = run_diagnosis(&set);
    assert_eq!(causes(&d)[0], "rate_damping", "{:?}", causes(&d));
    assert!((value(&d, "rate_damping") - 7.0e4).abs() < 7.0e3);
    for o in &d.extended.found.offsets["theta"] {
        assert!((o - 0.8).abs() < 0.1, "{:?}", d.extended.found.offsets);
    }
    // Only a lagging recorder: no physical effect is blamed.
    let set = recordings(&[], &[], &m, SynthOptions { noise: 0.01, lag: 0.08, offsets, seed: 4, ..rig() });
    let d = run_diagnosis(&set);
    assert_eq!(causes(&d), ["recorder_lag"]);
    assert!((value(&d, "recorder_lag") - 0.08).abs() < 0.008);
}

#[test]
fn a_missing_channel_still_works() {
    let set = recordings(
        &["rate_damping"],
        &[("rd_c", 1.0e5)],
        &three(&[1.0, 0.6], &["theta", "p_l"]),
        SynthOptions { noise: 0.01, seed: 8, ..rig() },
    );
    assert_eq!(set.channels(), ["p_l", "theta"]);
    let d = run_diagnosis(&set);
    assert_eq!(causes(&d), ["rate_damping"]);
    assert!((value(&d, "rate_damping") - 1.0e5).abs() < 1.0e4);
}

/// The built-in hypotheses (the recorder's lag, one channel's, one pot's dial and three pots'
/// together) at the value where their effect vanishes leave the patch exactly as it is, on
/// its dials and on its computed pots (the catalogue's files are held to the same in
/// tests/thesis/hypotheses.rs); moving a parameter moves θ̇.
#[test]
fn every_built_in_hypothesis_is_neutral_at_its_neutral_value() {
    use patchboard_diagnose::Hypothesis;
    use std::sync::Arc;
    let base = load(&patches().join("fig4-baseline.yaml"), &[], &[]);
    let set = recordings(&[], &[], &three(&[0.6], &["theta", "theta_dot", "p_l"]), rig());
    let scales: BTreeMap<&str, f64> = [("theta", 35.0), ("theta_dot", 10.0), ("p_l", 3000.0)].into();
    for pots in [PotMode::Settings, PotMode::Computed] {
        let opts = ModelOptions { pots, ..ModelOptions::default() };
        let reference = Model::new(&base, &[], &opts).unwrap();
        let settings = reference.machine().pot_settings();
        let dial = |id: &str| settings.iter().find(|(p, _)| p == id).unwrap().1;
        let reference = reference.simulate(&set.runs, &[]).unwrap();
        let all = [
            Hypothesis::recorder_lag(),
            Hypothesis::channel_lag("theta_dot"),
            Hypothesis::pot("pot4", dial("pot4")),
            Hypothesis::pots(&[("pot10", dial("pot10")), ("pot11", dial("pot11")), ("pot27", dial("pot27"))]),
        ];
        for h in all.map(Arc::new) {
            let model = Model::new(&base, std::slice::from_ref(&h), &opts).unwrap();
            let pred = model.simulate(&set.runs, &model.neutral()).unwrap();
            for (c, y) in &reference[0] {
                let worst = y.iter().zip(&pred[0][c]).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
                assert!(worst < 1e-9 * scales[c.as_str()], "{} ({pots:?}): {c} moves by {worst}", h.id);
            }
            let moved: Vec<f64> =
                h.params.iter().map(|p| p.neutral + 0.3 * (p.hi - p.neutral).max(p.lo - p.neutral)).collect();
            let pred = model.simulate(&set.runs, &moved).unwrap();
            let change = reference[0]["theta_dot"]
                .iter()
                .zip(&pred[0]["theta_dot"])
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(change > 1e-3, "{}: moving its parameter changes nothing", h.id);
        }
    }
}

/// The pilot stage moving the spool at half the rate pot 4 says (an effect no mod of the
/// catalogue has): the pot screen names pot 4 and the value it should have.
#[test]
fn the_spool_at_half_speed_names_pot_4_and_its_value() {
    let set = recordings(
        &["tests/data/hidden/spool_gain.yaml"],
        &[],
        &three(&[1.0, 0.6], &["theta", "theta_dot", "p_l"]),
        SynthOptions { noise: 0.01, seed: 6, ..rig() },
    );
    let d = run_diagnosis(&set);
    assert_eq!(
        causes(&d),
        ["pot_pot4"],
        "{}",
        patchboard_diagnose::report::verdict_text(&d, &load(&patches().join("fig4-baseline.yaml"), &[], &[]))
    );
    let v = value(&d, "pot_pot4");
    assert!((v - 0.075).abs() < 0.0075, "pot 4 wanted at {v}, hidden at 0.075");
    assert!(d.partial.is_none(), "{:?}", d.partial);
}

/// One run: nothing can be held out, so the shares and the gain come from the in-sample error
/// (said so), and the effect is still named, not taken for noise.
#[test]
fn one_run_is_judged_on_its_in_sample_error() {
    let set = recordings(
        &["rate_damping"],
        &[("rd_c", 8.0e4)],
        &manifest(&[("run0", 1.0, 35.0)], &["theta", "theta_dot", "p_l"], 6.0),
        SynthOptions { noise: 0.01, seed: 3, ..rig() },
    );
    let d = run_diagnosis(&set);
    assert!(!d.held_out);
    assert!(causes(&d).contains(&"rate_damping"), "{:?}", causes(&d));
    assert!((value(&d, "rate_damping") - 8.0e4).abs() < 8.0e3);
    assert!(d.gain > 0.2, "gain {}", d.gain);
}
