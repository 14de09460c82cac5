//! Mis-set pots, the thesis's own finding. The diagnosis reads recordings with the patch's
//! dials and names the dials to read on the machine: those its explanation frees or moves, and
//! those that act alike on the recordings.

use super::{run_with, three};
use crate::support::{load, patches};
use patchboard_diagnose::{synth, Diagnosis, Manifest, Nuisances, SynthOptions, Verdict};
use patchboard_engine::PotMode;
use std::path::Path;

/// A pot check as a test engineer would run it: orders both ways at two speeds, and small
/// orders that leave the spool part-open (where the flow pots act differently).
fn pot_check() -> Manifest {
    let text = "channels: [theta, theta_dot, p_l]\nruns:\n\
        - {name: zigzag, duration: 16, inputs: {speed_ratio: 1.0, theta0: {steps: [[0.5, 20], [5, -20], [10, 30], [13, 5]]}}}\n\
        - {name: slow, duration: 16, inputs: {speed_ratio: 0.5, theta0: {steps: [[0.5, -15], [5, 25], [10, 0], [13, 35]]}}}\n\
        - {name: small, duration: 12, inputs: {speed_ratio: 1.0, theta0: {steps: [[0.5, 3], [3, -3], [6, 1], [9, -1]]}}}\n";
    Manifest::parse(text, Path::new("pot-check.yaml")).unwrap_or_else(|d| panic!("{d}"))
}

fn fitted(d: &Diagnosis, pot: &str) -> Option<f64> {
    d.effects().flat_map(|f| f.pots.iter()).find(|(id, _, _)| id == pot).map(|(_, _, v)| *v)
}

/// The exact equations (every pot at its expression) read with the dial settings. The dials
/// differ from the expressions by rounding: pot 10 by +0.46 %, pot 11 by −0.18 %, a few others
/// by 0.01–0.08 %. At 0.5 % noise pots 8, 9, 10 and 12 all scale the valve's flow and act
/// alike on these recordings (sensitivities correlated at 0.98 or closer), so which one is off
/// cannot be told; the diagnosis finds the discrepancy and names pot 10 among the dials to read.
#[test]
fn the_exact_equations_read_with_the_dials_name_pot_10() {
    let patch = load(&patches().join("fig4-baseline.yaml"), &[], &[]);
    let opts = SynthOptions { noise: 0.005, rate: 50.0, pots: PotMode::Computed, seed: 1, ..SynthOptions::default() };
    let set = synth(&patch, &pot_check(), &opts).expect("synth");
    let d = run_with(&set, Nuisances::default(), "fig4-baseline.yaml");
    assert_ne!(d.verdict, Verdict::Consistent);
    let suspects = d.suspect_pots();
    println!("dials to read: {suspects:?}; disagreeing with their expressions: {:?}", d.disagreeing);
    assert!(suspects.iter().any(|p| p == "pot10"), "{suspects:?}");
    assert!(d.gain > 0.05, "held-out gain {}", d.gain);
    // Held against its expression, as the thesis held it, pot 10's dial is off: it comes before
    // every suspect whose dial agrees with its expression, and the report says why.
    assert!(d.disagreeing.iter().any(|(p, _, _)| p == "pot10"), "{:?}", d.disagreeing);
    let first_agreeing = suspects.iter().position(|p| !d.disagreeing.iter().any(|(q, _, _)| q == p));
    let pot10 = suspects.iter().position(|p| p == "pot10").unwrap();
    assert!(first_agreeing.is_none_or(|k| pot10 < k), "{suspects:?}");
    let patch = load(&patches().join("fig4-baseline.yaml"), &[], &[]);
    let text = patchboard_diagnose::report::verdict_text(&d, &patch);
    assert!(text.contains("pot10's dial (0.4060) disagrees with its own expression (0.4041)"), "{text}");
    // Pots that act alike are a tie, never "no two explanations tie".
    let set_dir = std::path::Path::new("pots-test");
    let md = patchboard_diagnose::markdown::markdown(
        &d,
        &patchboard_diagnose::RecordingSet { dir: set_dir.into(), ..set },
        &[],
        &patch,
    );
    assert!(!md.contains("No two explanations tie"), "{md}");
}

/// The corrected program's recordings read with Figure 4 as communicated (pots 10 and 11 with
/// K6 alone, pot 11 on a gain of 20): pots 10 and 11 are named first, and the dials they want
/// are the corrected program's (.406, and .606 halved for the gain of 20), within 1 %.
#[test]
fn the_corrected_program_read_as_communicated_names_pots_10_and_11() {
    let patch = load(&patches().join("fig4-baseline.yaml"), &[], &[]);
    let opts = SynthOptions { noise: 0.01, rate: 50.0, seed: 4, ..SynthOptions::default() };
    let set = synth(&patch, &three(&[1.0, 0.6, 1.0], &["theta", "theta_dot", "p_l"]), &opts).expect("synth");
    let d = run_with(&set, Nuisances::default(), "fig4-as-communicated.yaml");
    assert_eq!(d.verdict, Verdict::Discrepancy);
    let suspects = d.suspect_pots();
    assert_eq!(suspects[..2], ["pot10", "pot11"], "{suspects:?}");
    let (p10, p11) = (fitted(&d, "pot10").unwrap(), fitted(&d, "pot11").unwrap());
    println!("pot10 wanted at {p10}, pot11 at {p11}");
    assert!((p10 - 0.406).abs() < 0.01 * 0.406, "pot10 wanted at {p10}");
    assert!((p11 - 0.303).abs() < 0.01 * 0.303, "pot11 wanted at {p11}");
    // What is left is noise: the held-out error comes within 5 % of it.
    let noise = patchboard_diagnose::fit::mean(&d.noise);
    assert!(patchboard_diagnose::fit::mean(&d.extended_holdout) < 1.05 * noise);
}
