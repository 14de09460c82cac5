//! A second system patched by a newcomer from the docs alone: a quarter-car suspension (a
//! 300 kg body on a 40 kg wheel, `examples/textbook/quarter-car.yaml`, its kinematic and unit
//! pots marked `exact`), recorded from a model independent of patchboard
//! (`tests/data/quarter-car/qcar.py`, plain-Python RK4) through a rig's mess: offsets of
//! every channel run by run, a 10 ms lag on the accelerometer, 0.3 % white noise, 12 bits,
//! 500 Hz; four road inputs, one for validation.

use super::run_on_catalogue;
use crate::support::{load, root};
use patchboard_diagnose::{Catalogue, Diagnosis, Nuisances, RecordingSet, Verdict};

fn diagnosed(set: &str, with_stop: bool) -> Diagnosis {
    let patch = load(&root().join("examples/textbook/quarter-car.yaml"), &[], &[]);
    let dir = root().join("tests/data/quarter-car");
    let set = RecordingSet::load(&dir.join(set)).unwrap_or_else(|d| panic!("{d}"));
    let mut catalogue =
        Catalogue::load(&root().join("examples/textbook/quarter-car/hypotheses")).unwrap_or_else(|d| panic!("{d}"));
    if with_stop {
        let stop = Catalogue::load(&dir.join("stop")).unwrap_or_else(|d| panic!("{d}"));
        catalogue.hypotheses.extend(stop.hypotheses);
    }
    run_on_catalogue(&patch, &set, catalogue, Nuisances::default())
}

fn tau(d: &Diagnosis) -> f64 {
    super::value(d, "lag_a_s")
}

/// A progressive spring (k₃ = 5·10⁶ N/m³) is named within 1 %, beside the accelerometer's lag.
#[test]
fn a_progressive_spring_is_named_beside_the_accelerometers_lag() {
    let d = diagnosed("cubic", false);
    assert_eq!(d.verdict, Verdict::Discrepancy);
    let mut causes = super::causes(&d);
    causes.sort_unstable();
    assert_eq!(causes, ["cubic_spring", "lag_a_s"]);
    let k3 = super::value(&d, "cubic_spring");
    assert!((k3 - 5e6).abs() < 0.01 * 5e6 && (tau(&d) - 0.01).abs() < 0.0005, "k₃ {k3}, τ {}", tau(&d));
    assert!(d.partial.is_none(), "{:?}", d.partial);
}

/// A bump stop, outside the catalogue: what stands in for it is no plain finding.
#[test]
fn a_bump_stop_outside_the_catalogue_is_no_plain_finding() {
    let d = diagnosed("bump", false);
    assert!(d.verdict == Verdict::Unexplained || d.partial.is_some(), "{:?}: {:?}", d.verdict, super::causes(&d));
}

/// The same recordings with the bump stop in the catalogue: its stiffness and clearance.
#[test]
fn a_bump_stop_in_the_catalogue_is_named_at_its_stiffness_and_clearance() {
    let d = diagnosed("bump", true);
    assert!(super::causes(&d).contains(&"bump_stop"), "{:?}", super::causes(&d));
    let f = d.causes.iter().find(|f| f.hypothesis.id == "bump_stop").expect("named");
    let (kb, dlim) = (f.values[0], f.values[1]);
    assert!((kb - 80_000.0).abs() < 0.03 * 80_000.0 && (dlim - 0.03).abs() < 0.001, "k_b {kb}, d_lim {dlim}");
    assert!(d.partial.is_none(), "{:?}", d.partial);
}

/// With nothing hidden, what pays is the accelerometer's lag alone: the measurement's
/// discrepancy, not the patch's.
#[test]
fn the_rigs_own_lag_is_the_measurements_discrepancy_not_the_patchs() {
    let d = diagnosed("none", false);
    assert_eq!(super::causes(&d), ["lag_a_s"]);
    assert!(d.measurement_only() && (tau(&d) - 0.01).abs() < 0.0005, "τ {}", tau(&d));
    let text = patchboard_diagnose::report::verdict_text(
        &d,
        &load(&root().join("examples/textbook/quarter-car.yaml"), &[], &[]),
    );
    assert!(text.starts_with("Discrepancy in the measurement, not the patch: lag_a_s"), "{text}");
}
