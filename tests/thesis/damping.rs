//! The search for the damping level (Figure 10, docs/figures.md "Sweeping a33"): the viscous
//! torque of pot 33 shrinks the slew's first overshoot as a33 grows, cuts the oscillation over
//! the hold by more than half already at a33 = 0.02, and leaves eq. 9's creep at ε = 0.01 °/s
//! in every member; nothing overloads.

use crate::support::{patches, run_patch};
use patchboard_engine::PotMode;

#[test]
fn damping_cuts_the_hold_oscillation_and_leaves_the_creep() {
    let fig10 = [patches().join("mods/fig10-viscous-damping.yaml")];
    let mut peaks = Vec::new();
    let mut ripples = Vec::new();
    for a33 in [0.0, 0.02, 0.12] {
        let run = run_patch(
            &patches().join("fig4-baseline.yaml"),
            &fig10,
            &[("a33".into(), format!("{a33}"))],
            PotMode::Settings,
            20.0,
            5e-4,
        );
        assert!(run.overloads.is_empty(), "a33 = {a33}: {:?}", run.overloads);
        let rec = &run.recording;
        let (rate, theta) = (rec.column("theta_dot").unwrap(), rec.column("theta").unwrap());
        let hold: Vec<f64> = rec.t.iter().zip(&rate).filter(|(t, _)| **t >= 15.0).map(|(_, r)| *r).collect();
        let ripple =
            hold.iter().copied().fold(f64::NEG_INFINITY, f64::max) - hold.iter().copied().fold(f64::INFINITY, f64::min);
        let peak = rate.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let (end_rate, end_theta) = (*rate.last().unwrap(), *theta.last().unwrap());
        println!("a33 = {a33}: θ̇ peak {peak:.3} °/s, hold ripple {ripple:.3} °/s, θ̇ {end_rate:.4} °/s and θ {end_theta:.3}° at 20 s");
        // The creep: the stuck rudder's rate held just about ε = 0.01 °/s, the rudder short of 35°.
        assert!((0.009..0.015).contains(&end_rate), "a33 = {a33}: θ̇ at 20 s {end_rate}");
        assert!((33.6..33.8).contains(&end_theta), "a33 = {a33}: θ at 20 s {end_theta}");
        peaks.push(peak);
        ripples.push(ripple);
    }
    assert!(peaks[0] > peaks[1] && peaks[1] > peaks[2], "the first overshoot shrinks with a33: {peaks:?}");
    assert!(ripples[1] < 0.5 * ripples[0], "a33 = 0.02 cuts the hold oscillation by more than half: {ripples:?}");
}
