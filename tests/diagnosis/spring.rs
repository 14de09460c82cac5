//! A second-order system the diagnosis was never tuned on, patched from its physical units as
//! docs/scaling.md does it (`examples/textbook/spring-mass-damper-si.yaml`), with a catalogue
//! of its own (`examples/textbook/spring/hypotheses/`): an effect in the catalogue is named at
//! its value; a spring with play, which the catalogue cannot express, is no plain finding.

use super::run_on;
use crate::support::{load, root};
use patchboard_diagnose::{synth, Diagnosis, Drift, Manifest, Nuisances, Offsets, SynthOptions, Verdict};
use std::path::PathBuf;

fn patch() -> PathBuf {
    root().join("examples/textbook/spring-mass-damper-si.yaml")
}

/// Four runs of force steps with `mods` hidden (set as `sets`), 1 % noise, diagnosed against
/// the patch as written with the spring's catalogue, offsets and drifts left out.
fn diagnosed(mods: &[PathBuf], sets: &[(&str, &str)], seed: u64) -> Diagnosis {
    let rig = SynthOptions { noise: 0.01, seed, ..SynthOptions::default() };
    diagnosed_on(mods, sets, &rig, Nuisances { offsets: Offsets::None, drift: Drift::Off })
}

/// The same runs recorded by the rig `rig`, diagnosed under `nuisances`.
fn diagnosed_on(mods: &[PathBuf], sets: &[(&str, &str)], rig: &SynthOptions, nuisances: Nuisances) -> Diagnosis {
    let manifest = Manifest::load(&root().join("examples/textbook/spring/runs.yaml")).unwrap_or_else(|d| panic!("{d}"));
    let sets: Vec<(String, String)> = sets.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
    let hidden = load(&patch(), mods, &sets);
    let set = synth(&hidden, &manifest, rig).expect("synth");
    run_on(&load(&patch(), &[], &[]), &set, &root().join("examples/textbook/spring/hypotheses"), nuisances)
}

#[test]
fn dry_friction_in_the_catalogue_is_named_at_its_value() {
    let d = diagnosed(&[root().join("examples/textbook/spring/hypotheses/coulomb.yaml")], &[("f_c", "0.25")], 11);
    assert_eq!(d.verdict, Verdict::Discrepancy);
    assert_eq!(super::causes(&d), ["coulomb"]);
    let (lo, hi) = d.causes[0].intervals[0];
    assert!(lo < 0.25 && 0.25 < hi && hi - lo < 0.01, "F_c {} ({lo} … {hi})", d.causes[0].values[0]);
    assert!(d.partial.is_none(), "{:?}", d.partial);
}

/// The play leaves a residual the model's signals predict (z far beyond 3.09): whatever the
/// catalogue fits in its place, the verdict says the fit is partial, or that nothing explains
/// it, and the noise it is judged against is the residual less what those signals predict —
/// the two parts add up to the residual, never more (they once read 5.1 % predictable in a
/// residual of 4.1 %, and 4.8 % of noise where the noise was 1 %).
#[test]
fn a_spring_with_play_outside_the_catalogue_is_no_plain_finding() {
    let d = diagnosed(&[root().join("tests/data/spring/spring_gap.yaml")], &[], 13);
    assert!(d.verdict == Verdict::Unexplained || d.partial.is_some(), "{:?}: {:?}", d.verdict, super::causes(&d));
    for (pen, n) in &d.noise_estimates {
        assert!(n.z > patchboard_diagnose::colour::PREDICTABLE_Z, "{pen}: {n:?}");
        let parts = n.predictable.hypot(n.used);
        assert!((parts - n.residual).abs() < 0.01 * n.residual && n.used < n.residual, "{pen}: {n:?}");
    }
}

/// The spring 20 % stiffer than the patch says (k = 60 N/m: pk's 0.625 should read 0.75). The
/// frequency moves with pk, so the misfit waves along its dial and the screen's linear step
/// lands in the valley nearest the setting (0.67); pk's dial is scanned, and found at 0.75.
#[test]
fn a_stiffer_spring_is_pot_pk_at_its_true_setting() {
    let d = diagnosed(&[], &[("k", "60")], 42);
    assert_eq!(d.verdict, Verdict::Discrepancy, "{:?}", super::causes(&d));
    let f = &d.causes[0];
    assert_eq!(f.hypothesis.id, "pot_pk");
    assert!((f.values[0] - 0.75).abs() < 0.002, "pk {} ({:?})", f.values[0], f.intervals[0]);
    // A group that frees pk and leaves its other pots at their dials is the same change, and
    // is said so: no reason for the dial's error, as a physical effect on it would be.
    assert!(!f.same_groups.is_empty() && f.same_groups == f.same_dials, "{:?} {:?}", f.same_dials, f.same_groups);
    let text = patchboard_diagnose::report::verdict_text(&d, &load(&patch(), &[], &[]));
    assert!(text.contains("the same change") && !text.contains("a reason the dials are off"), "{text}");
}

/// Quadratic damping and a force sensor 10 % low, hidden together. A group of pots (pf, and pc
/// at its dial) mimics the sensor and ranks first; grown from it, the explanation named the
/// group beside the damping. Grown from the best modification as well, and the better by BIC
/// kept, it names the two effects at their values.
#[test]
fn two_effects_hidden_together_are_named_not_a_group_of_pots() {
    let h = root().join("examples/textbook/spring/hypotheses");
    let d = diagnosed(
        &[h.join("quadratic_damping.yaml"), h.join("force_gain.yaml")],
        &[("c2", "0.6"), ("f_gain", "0.9")],
        17,
    );
    let mut named = super::causes(&d);
    named.sort();
    assert_eq!(named, ["force_gain", "quadratic_damping"], "{:?}", d.verdict);
    for (id, truth) in [("quadratic_damping", 0.6), ("force_gain", 0.9)] {
        let f = d.causes.iter().find(|f| f.hypothesis.id == id).unwrap();
        let (lo, hi) = f.intervals[0];
        assert!(lo < truth && truth < hi, "{id}: {} ({lo} … {hi})", f.values[0]);
    }
}

/// Dry friction and a hardening spring hidden together, recorded by a rig that re-zeroes its
/// transducers between runs and quantises to 12 bits, its nuisances left to the diagnosis. A
/// group of three pots (damping, force, stiffness) ranks first; adding the friction to it and
/// the spring put the group's pots back at their dials, and the trial was refused as
/// indistinct from its absence: the verdict named the spring (k₃ 57.1) beside the group (pc 80 %
/// high). The pots at their dials now leave the group (seed 5), and a pot the group leaves
/// behind that no longer pays goes too (seed 7: pk 0.1 % low, k₃ 60.6, once that was kept).
#[test]
fn a_group_of_pots_the_true_effects_leave_at_their_dials_gives_way_to_them() {
    let h = root().join("examples/textbook/spring/hypotheses");
    let mods = [h.join("coulomb.yaml"), h.join("cubic_spring.yaml")];
    let auto = Nuisances { offsets: Offsets::Auto, drift: Drift::Auto };
    for seed in [5, 7] {
        let spread = [("x", 0.02), ("v", 0.02)].map(|(c, sd)| (c.to_string(), sd)).into();
        let rig = SynthOptions { noise: 0.01, offset_spread: spread, bits: Some(12), seed, ..SynthOptions::default() };
        let d = diagnosed_on(&mods, &[("f_c", "0.25"), ("k3", "60")], &rig, auto);
        let mut named = super::causes(&d);
        named.sort();
        assert_eq!(named, ["coulomb", "cubic_spring"], "seed {seed}: {:?}", d.verdict);
        for (id, truth) in [("coulomb", 0.25), ("cubic_spring", 60.0)] {
            let value = d.causes.iter().find(|f| f.hypothesis.id == id).unwrap().values[0];
            assert!((value / truth - 1.0).abs() < 0.01, "seed {seed}: {id} {value}");
        }
    }
}
