//! Slow noise, as real rigs have it (a Gauss–Markov process of a few tenths of a second beside
//! the white): judged as noise, not as a missing effect, while a residual the model's own
//! signals predict is still not explained (`colour.rs`).

use super::{causes, recordings, rig, run_diagnosis, three};
use patchboard_diagnose::colour::NoiseSource;
use patchboard_diagnose::{Diagnosis, SynthOptions, Verdict};

const PENS: [&str; 3] = ["theta", "theta_dot", "p_l"];

fn slow(seed: u64) -> SynthOptions {
    SynthOptions { noise: 0.003, coloured: 0.015, coloured_time: 0.4, seed, ..rig() }
}

fn coloured_on_every_channel(d: &Diagnosis) {
    for c in PENS {
        let n = &d.noise_estimates[c];
        assert_eq!(n.source, NoiseSource::Coloured, "{c}: {n:?}");
        // The noise judged against is the slow noise's level, not the white part's.
        assert!(n.used > 2.0 * n.white && n.used > 0.008 && n.used < 0.03, "{c}: {n:?}");
        assert_eq!(d.noise[c], n.used);
    }
}

#[test]
fn slow_noise_alone_is_consistent_with_the_patch() {
    let set = recordings(&[], &[], &three(&[1.0, 0.6, 1.0], &PENS), slow(41));
    let d = run_diagnosis(&set);
    assert_eq!(d.verdict, Verdict::Consistent, "{:?}", d.unexplained);
    assert!(d.causes.is_empty() && d.partial.is_none(), "{:?} {:?}", causes(&d), d.partial);
    coloured_on_every_channel(&d);
}

#[test]
fn an_effect_under_slow_noise_is_found_and_the_fit_is_not_called_partial() {
    let set = recordings(&["rate_damping"], &[("rd_c", 8.0e4)], &three(&[1.0, 0.6, 1.0], &PENS), slow(42));
    let d = run_diagnosis(&set);
    assert_eq!(causes(&d), ["rate_damping"]);
    assert!(d.partial.is_none() && d.unexplained.is_none(), "{:?} {:?}", d.partial, d.unexplained);
    let v = super::value(&d, "rate_damping");
    assert!((v - 8.0e4).abs() < 0.15 * 8.0e4, "rd_c = {v}");
    coloured_on_every_channel(&d);
}

/// Under slow noise an effect added must pay the threshold in the evidence a sample is worth
/// (`Search::charge`): pots and minor effects that only soak up the noise stay out, and a
/// second effect that is there still pays.
#[test]
fn two_effects_under_slow_noise_are_both_named_and_nothing_else() {
    let set = recordings(
        &["rate_damping", "piston_leakage"],
        &[("rd_c", 8.0e4), ("pl_cl", 0.008)],
        &three(&[1.0, 0.6, 1.0], &PENS),
        slow(8),
    );
    let d = run_diagnosis(&set);
    let mut found = causes(&d);
    found.sort();
    assert_eq!(found, ["piston_leakage", "rate_damping"], "{:?}", d.verdict);
    assert!(d.minor.is_empty(), "{:?}", d.minor.iter().map(|f| &f.hypothesis.id).collect::<Vec<_>>());
    coloured_on_every_channel(&d);
}
