//! A second system, diagnosed end to end: the course-keeping autopilot with the paper's ideal
//! rudder (`examples/course-keeping/ideal.yaml`), its own catalogue
//! (`examples/course-keeping/hypotheses/`: yaw damping, rudder effectiveness, a rudder-rate
//! limit) and runs (`runs.yaml`: a heading change, a gust, a sharper controller, 40 s at
//! 20 Hz). Nothing in the diagnosis knows the system.

use crate::support::{load, root};
use patchboard_diagnose::{synth, Diagnosis, Manifest, SynthOptions, Verdict};
use std::path::PathBuf;

fn dir() -> PathBuf {
    root().join("examples/course-keeping")
}

fn recordings(hidden: Option<(&str, &str, f64)>, opts: SynthOptions) -> patchboard_diagnose::RecordingSet {
    let mods: Vec<PathBuf> = hidden.iter().map(|(h, _, _)| dir().join(format!("hypotheses/{h}.yaml"))).collect();
    let sets: Vec<(String, String)> = hidden.iter().map(|(_, k, v)| (k.to_string(), v.to_string())).collect();
    let patch = load(&dir().join("ideal.yaml"), &mods, &sets);
    let m = Manifest::load(&dir().join("runs.yaml")).unwrap_or_else(|d| panic!("{d}"));
    synth(&patch, &m, &opts).expect("synth")
}

fn run(set: &patchboard_diagnose::RecordingSet) -> Diagnosis {
    let base = load(&dir().join("ideal.yaml"), &[], &[]);
    super::run_on(&base, set, &dir().join("hypotheses"), Default::default())
}

fn rig(seed: u64) -> SynthOptions {
    SynthOptions { noise: 0.005, rate: 20.0, seed, ..SynthOptions::default() }
}

fn causes(d: &Diagnosis) -> Vec<&str> {
    d.causes.iter().map(|f| f.hypothesis.id.as_str()).collect()
}

#[test]
fn a_rudder_slower_than_the_papers_is_named_with_its_rate() {
    let d = run(&recordings(Some(("rudder_rate_limit", "rl_omega", 8.0)), rig(4)));
    assert_eq!(causes(&d), ["rudder_rate_limit"]);
    assert_eq!(d.verdict, Verdict::Discrepancy);
    let f = &d.causes[0];
    assert!((f.values[0] - 8.0).abs() < 0.02, "ω_lim {} °/s, hidden 8", f.values[0]);
    let (lo, hi) = f.intervals[0];
    assert!(hi - lo < 0.05, "a clear limit is pinned: {lo} … {hi}");
    assert!(d.gain > 0.8, "held-out gain {}", d.gain);
}

#[test]
fn a_softer_yaw_damping_is_named_and_the_pot_it_scales_is_no_rival() {
    let d = run(&recordings(Some(("yaw_damping", "yd_scale", 0.6)), rig(5)));
    assert_eq!(causes(&d), ["yaw_damping"]);
    let f = &d.causes[0];
    assert!((f.values[0] - 0.6).abs() < 0.006, "s = {}", f.values[0]);
    // Freeing pot_t fits exactly as well: the same change on the machine, not an ambiguity.
    assert_eq!(f.pots.iter().map(|(id, _, _)| id.as_str()).collect::<Vec<_>>(), ["pot_t"]);
    assert!(f.same_dials.iter().any(|h| h == "pot_pot_t"), "{:?}", f.same_dials);
    assert_eq!(d.verdict, Verdict::Discrepancy, "{:?}", d.ambiguous_with);
}

#[test]
fn the_autopilot_as_patched_is_consistent_with_its_own_recordings() {
    let d = run(&recordings(None, SynthOptions { bits: Some(12), ..rig(6) }));
    assert_eq!(d.verdict, Verdict::Consistent, "{:?}", causes(&d));
    assert!(d.causes.is_empty() && d.minor.is_empty());
}

/// With the paper's sampled controller (sample-holds: values kept from instant to instant) the
/// engine takes no sensitivities, so the pot screen differences every pot and says why; the
/// verdict on the patch's own recordings is the same.
#[test]
fn a_sampled_controller_is_screened_by_differences_and_says_why() {
    let sampled = load(&dir().join("ideal.yaml"), &[dir().join("sampled.yaml")], &[]);
    let m = Manifest::load(&dir().join("runs.yaml")).unwrap_or_else(|d| panic!("{d}"));
    let set = synth(&sampled, &m, &rig(7)).expect("synth");
    let d = super::run_on(&sampled, &set, &dir().join("hypotheses"), Default::default());
    assert_eq!(d.verdict, Verdict::Consistent, "{:?}", causes(&d));
    let [(why, pots)]: [(&String, &Vec<String>); 1] =
        d.screen.differenced.iter().collect::<Vec<_>>().try_into().unwrap();
    assert!(why.contains("keep a value from instant to instant") && why.contains("sampled"), "{why}");
    assert!(pots.len() >= 4 && d.screen.singles.iter().all(|s| pots.contains(&s.pot)), "{pots:?}");
}
