//! A system the diagnosis was never tuned on, patched by a newcomer from the docs alone: a
//! large-angle pendulum with viscous damping driven by torque steps
//! (`examples/textbook/pendulum-driven.yaml`), recorded from a model independent of patchboard
//! (`tests/data/pendulum/pend.py`, plain-Python RK4) with dry friction at its pivot
//! (Fc = 0.08 N·m, 29–63 % of the damping torque at the runs' speeds) that the patch lacks,
//! white noise of 1° and 0.04 rad/s, three runs for estimation and one for validation.

use super::{run_on, run_on_catalogue};
use crate::support::{load, root};
use patchboard_diagnose::{Catalogue, Diagnosis, Nuisances, RecordingSet, Verdict};

fn diagnosed(set: &str, catalogue: Option<&str>) -> Diagnosis {
    let patch = load(&root().join("examples/textbook/pendulum-driven.yaml"), &[], &[]);
    let set = RecordingSet::load(&root().join("tests/data/pendulum").join(set)).unwrap_or_else(|d| panic!("{d}"));
    match catalogue {
        Some(c) => run_on(&patch, &set, &root().join(c), Nuisances::default()),
        None => run_on_catalogue(&patch, &set, Catalogue::default(), Nuisances::default()),
    }
}

/// With dry friction in the catalogue it is named at its value (fc = Fc/(m·L²) = 0.08 rad/s²),
/// and the validation run is explained to its noise.
#[test]
fn dry_friction_in_the_catalogue_is_named_at_its_value() {
    let d = diagnosed("coulomb", Some("examples/textbook/pendulum-driven/hypotheses"));
    assert_eq!(d.verdict, Verdict::Discrepancy);
    assert_eq!(super::causes(&d), ["coulomb_friction"]);
    let (lo, hi) = d.causes[0].intervals[0];
    assert!(lo < 0.08 && 0.08 < hi && hi - lo < 0.004, "fc {} ({lo} … {hi})", d.causes[0].values[0]);
    assert!(d.partial.is_none(), "{:?}", d.partial);
    let (left, noise) = (patchboard_diagnose::fit::mean(&d.extended_holdout), patchboard_diagnose::fit::mean(&d.noise));
    assert!(left < 1.05 * noise, "validation error {left} against the noise {noise}");
}

/// Without it, the pots can stand in for much of the friction (pc a third high, pu, pg and pv
/// a few per cent off), but what they leave the model's own signals predict (0.7 of the white
/// noise on θ̇, z ≈ 17): the verdict must not be a plain finding of mis-set pots. It named
/// four pots as the cause while the predictable part had to reach three quarters of the noise.
#[test]
fn dry_friction_outside_the_catalogue_is_no_plain_finding_of_pots() {
    let d = diagnosed("coulomb", None);
    assert!(d.verdict == Verdict::Unexplained || d.partial.is_some(), "{:?}: {:?}", d.verdict, super::causes(&d));
    let text = patchboard_diagnose::report::verdict_text(
        &d,
        &load(&root().join("examples/textbook/pendulum-driven.yaml"), &[], &[]),
    );
    assert!(text.starts_with("Not explained") || text.contains(", in part:"), "{text}");
}

/// With nothing missing, the same rig is consistent.
#[test]
fn nothing_missing_is_consistent() {
    let d = diagnosed("none", Some("examples/textbook/pendulum-driven/hypotheses"));
    assert_eq!(d.verdict, Verdict::Consistent, "{:?}", super::causes(&d));
}
