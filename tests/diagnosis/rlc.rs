//! A series RLC circuit (`tests/data/rlc/`, patched by a newcomer from the docs), in
//! milliseconds on a time scale of 1000, with a catalogue of its own and a run held out.

use super::run_on;
use crate::support::{load, root};
use patchboard_diagnose::catalogue::Effect;
use patchboard_diagnose::{synth, Drift, Manifest, Nuisances, Offsets, SynthOptions, Verdict};

/// A source resistance of 2 Ω (the series resistance 40 % up) read through a recorder 50 µs
/// slow. A group of three pots (the resistance's, and the source's and the capacitor's 3.5 %
/// low, standing in for the lag) ranked first, and once the lag was added beside it the two
/// extra pots stayed a few tenths of a per cent off their dials: the verdict told the user to
/// read three dials. A pot of a group that no longer pays its way now leaves it, and the
/// resistance is named as the physical effect it is (with the dial it scales).
#[test]
fn a_group_whose_pots_no_longer_pay_gives_way_to_the_resistance() {
    let dir = root().join("tests/data/rlc");
    let patch = dir.join("rlc.yaml");
    let manifest = Manifest::load(&dir.join("runs.yaml")).unwrap_or_else(|d| panic!("{d}"));
    let hidden = load(&patch, &[dir.join("hypotheses/source_res.yaml")], &[("r_s".into(), "2".into())]);
    let rig = SynthOptions { noise: 0.005, lag: 5e-5, rate: 20000.0, seed: 3, ..SynthOptions::default() };
    let set = synth(&hidden, &manifest, &rig).expect("synth");
    let auto = Nuisances { offsets: Offsets::Auto, drift: Drift::Auto };
    let d = run_on(&load(&patch, &[], &[]), &set, &dir.join("hypotheses"), auto);
    let first = &d.causes.first().expect("a cause").hypothesis;
    assert!(["res_scale", "source_res"].contains(&first.id.as_str()), "{:?}", super::causes(&d));
    for f in &d.causes {
        assert!(!matches!(&f.hypothesis.effect, Effect::Pots(p) if p.len() > 2), "{:?}", super::causes(&d));
    }
}

/// A source resistance and the series resistance 40 % up are one change on this circuit: they
/// tie, and no experiment can part them. The report once recommended one whose predictions
/// differ by 0.0 σ; it now says none tried tells them apart.
#[test]
fn two_forms_of_one_change_get_no_experiment_that_cannot_separate_them() {
    let dir = root().join("tests/data/rlc");
    let patch = dir.join("rlc.yaml");
    let manifest = Manifest::load(&dir.join("runs.yaml")).unwrap_or_else(|d| panic!("{d}"));
    let hidden = load(&patch, &[dir.join("hypotheses/source_res.yaml")], &[("r_s".into(), "2".into())]);
    let rig = SynthOptions { noise: 0.005, rate: 20000.0, seed: 3, ..SynthOptions::default() };
    let set = synth(&hidden, &manifest, &rig).expect("synth");
    let none = Nuisances { offsets: Offsets::None, drift: Drift::Off };
    let d = run_on(&load(&patch, &[], &[]), &set, &dir.join("hypotheses"), none);
    assert_eq!(d.verdict, Verdict::Ambiguous, "{:?}", super::causes(&d));
    let e = d.experiment.as_ref().expect("an experiment was sought");
    assert!(e.separation_sigma < 1.0, "{}", e.separation_sigma);
    let text = patchboard_diagnose::report::verdict_text(&d, &load(&patch, &[], &[]));
    assert!(
        text.contains("no experiment tried tells them apart") && !text.contains("to tell them apart, record"),
        "{text}"
    );
}
