//! Course keeping: the S-surface controller, the decision mechanism, and the closed loops.

use crate::support::{machine, root, run_patch};
use patchboard_engine::components::s_surface::surface;
use patchboard_engine::{PotMode, RunConfig};

fn ramp_machine(body: &str, ramp: &str) -> Vec<(f64, f64)> {
    let yaml = format!(
        "inputs:\n  u: {{default: {{ramp: {ramp}}}}}\ncomponents:\n  u: {{kind: command, input: u}}\n  w: {{kind: constant, value: 0.1}}\n{body}\npens:\n  - {{id: u, signal: u}}\n  - {{id: out, signal: out}}\n"
    );
    let run = machine(&yaml).run(&RunConfig { t_end: 4.0, dt: 1e-3, ..RunConfig::default() }).unwrap();
    let r = run.recording;
    r.column("u").unwrap().into_iter().zip(r.column("out").unwrap()).collect()
}

/// o = 2/(1 + exp(−k_e·e − k_v·ė)) − 1, with e and ė scaled from machine units.
#[test]
fn s_surface_controller_follows_its_formula() {
    let rows = ramp_machine(
        "  out: {kind: s_surface, error: u, rate: w, k_e: 1.0, k_v: 0.5, error_scale: 10, rate_scale: 3}",
        "[[0, -1], [4, 1]]",
    );
    for (u, y) in rows {
        let expected = surface(1.0, 0.5, 10.0 * u, 0.3);
        assert!((y - expected).abs() < 1e-12, "o({u}) = {y}, not {expected}");
        assert!(y > -1.0 && y < 1.0);
    }
    // Odd, zero at zero, and the slope at zero is k_e/2.
    assert_eq!(surface(1.0, 0.5, 0.0, 0.0), 0.0);
    assert!((surface(1.0, 0.5, 1e-6, 0.0) / 1e-6 - 0.5).abs() < 1e-6);
    assert!((surface(1.0, 0.5, 3.0, 1.0) + surface(1.0, 0.5, -3.0, -1.0)).abs() < 1e-15);
}

/// The relay starts above `on`, holds through the band, stops below `off`.
#[test]
fn decision_mechanism_starts_above_1_degree_and_stops_within_0_05() {
    let on = 1.0 / 35.0;
    let off = 0.05 / 35.0;
    // |δ_order − δ| rising from 0 to 0.04 and back: starts past 1°, holds, stops below 0.05°.
    let rows =
        ramp_machine(&format!("  out: {{kind: relay, input: u, on: {on}, off: {off}}}"), "[[0, 0], [2, 0.04], [4, 0]]");
    let mut was = -1.0;
    for (k, (u, y)) in rows.iter().enumerate() {
        let t = k as f64 * 0.01;
        let expected = if *u > on {
            1.0
        } else if *u < off {
            -1.0
        } else {
            was
        };
        // The relay decides after each 1 ms step; a sample may see the decision of the step before.
        if (u - on).abs() > 2e-5 && (u - off).abs() > 2e-5 {
            assert_eq!(*y, expected, "t = {t}, u = {u}");
        }
        was = *y;
    }
    assert!(rows.iter().any(|r| r.1 == 1.0) && rows.last().unwrap().1 == -1.0);
    // In the band it remembers: at u = 0.02 (0.7°) it is running on the way down, idle on the way up.
    let at = |t: f64| rows[(t / 0.01).round() as usize];
    assert_eq!(at(1.0).1, -1.0);
    assert_eq!(at(3.0).1, 1.0);
}

/// With the ideal actuator and the paper's gains (k_e = 1/°, k_v = 0.5 s/°), linearised
/// (o ≈ (k_e·e + k_v·ė)/2, δ = −17.5·e − 8.75·ė) around the Nomoto model T·ṙ + r = K(δ + d):
/// T·ë + (1 + 8.75·K)·ė + 17.5·K·e = K·d. A step Δd moves the steady error by Δd/17.5 with
/// overshoot Mp = exp(−ζπ/√(1−ζ²)); the decision mechanism lets the rudder lag the order by up
/// to 1°, i.e. e by 1/17.5°. For d = +2° at 0 and −3° at 60 s the bound is
/// |e| ≤ |e₁ + (e₂ − e₁)(1 + Mp)| + 1/17.5, with e₁ = 2/17.5, e₂ = −3/17.5.
#[test]
fn ideal_actuator_keeps_the_yaw_within_the_derived_bound() {
    let (k, t): (f64, f64) = (0.65 * 7.72 / 76.0, 2.0 * 76.0 / 7.72);
    let wn = (17.5 * k / t).sqrt();
    let zeta = (1.0 + 8.75 * k) / (2.0 * t * wn);
    let mp = (-zeta * std::f64::consts::PI / (1.0 - zeta * zeta).sqrt()).exp();
    let (e1, e2) = (2.0 / 17.5, -3.0 / 17.5);
    let band = 1.0 / 17.5;
    let bound = (e1 * (1.0 + mp)).abs().max((e1 + (e2 - e1) * (1.0 + mp)).abs()) + band;
    println!("ζ = {zeta:.3}, Mp = {mp:.3}, bound = {bound:.3}°");
    let run = run_patch(&root().join("examples/course-keeping/ideal.yaml"), &[], &[], PotMode::Settings, 120.0, 1e-3);
    let psi = run.recording.column("psi").unwrap();
    let worst = psi.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    println!("largest |ψ| = {worst:.4}°");
    // 5 % for what the linearisation leaves out: the S-surface's gain falls by 1.3 % at 0.4°.
    assert!(worst <= 1.05 * bound, "{worst} > {bound}");
    assert!(worst > 0.5 * bound, "the bound is not vacuous: {worst} against {bound}");
    assert!(run.overloads.is_empty());
}

#[test]
fn the_steering_gear_in_the_loop_runs_without_overload() {
    for patch in ["gear.yaml", "gear-damped.yaml"] {
        let run =
            run_patch(&root().join("examples/course-keeping").join(patch), &[], &[], PotMode::Settings, 120.0, 5e-4);
        assert!(run.overloads.is_empty(), "{patch}: {:?}", run.overloads);
        let psi = run.recording.column("psi").unwrap();
        assert!(psi.iter().all(|p| p.abs() < 1.0), "{patch}: the course is kept within 1°");
    }
}

#[test]
fn sampled_controller_runs_and_stays_close_to_the_continuous_one() {
    let dir = root().join("examples/course-keeping");
    let cont = run_patch(&dir.join("ideal.yaml"), &[], &[], PotMode::Settings, 60.0, 1e-3);
    let samp = run_patch(&dir.join("ideal.yaml"), &[dir.join("sampled.yaml")], &[], PotMode::Settings, 60.0, 1e-3);
    let (a, b) = (cont.recording.column("psi").unwrap(), samp.recording.column("psi").unwrap());
    let diff = a.iter().zip(&b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    assert!(diff > 0.0 && diff < 0.05, "sampling at 10 ms changes ψ by {diff}°");
}
