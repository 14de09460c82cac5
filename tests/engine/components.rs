//! Each component against its equation, driven by a ramp u(t) = −1 + t over 2 s.

use crate::support::machine;
use approx::assert_abs_diff_eq;
use patchboard_engine::{Method, RunConfig};

/// Runs `body` (components reading `u`, a ramp from −1 to +1 over 2 s, and the constants
/// `a` = 0.3, `b` = −0.2) and returns (u, pen `out`) at every 10 ms sample.
pub(super) fn sweep(body: &str) -> Vec<(f64, f64)> {
    sweep_with(body, RunConfig { t_end: 2.0, dt: 1e-3, sample: 0.01, ..RunConfig::default() })
}

/// As [`sweep`], run as `cfg` says.
pub(super) fn sweep_with(body: &str, cfg: RunConfig) -> Vec<(f64, f64)> {
    let yaml = format!(
        "inputs:\n  u: {{default: {{ramp: [[0, -1], [2, 1]]}}}}\ncomponents:\n  u: {{kind: command, input: u}}\n  a: {{kind: constant, value: 0.3}}\n  b: {{kind: constant, value: -0.2}}\n{body}\npens:\n  - {{id: u, signal: u}}\n  - {{id: out, signal: out}}\n"
    );
    let run = machine(&yaml).run(&cfg).expect("run");
    let rec = run.recording;
    rec.column("u").unwrap().into_iter().zip(rec.column("out").unwrap()).collect()
}

pub(super) fn check(body: &str, f: impl Fn(f64) -> f64) {
    for (u, y) in sweep(body) {
        assert_abs_diff_eq!(y, f(u), epsilon = 1e-12);
    }
}

#[test]
fn potentiometer_attenuates() {
    check("  out: {kind: pot, input: u, setting: 0.25}", |u| 0.25 * u);
}

#[test]
fn summer_inverts_with_gains() {
    check("  out: {kind: summer, inputs: [u, a*10, b]}", |u| -(u + 3.0 - 0.2));
}

#[test]
fn inverter_inverts() {
    check("  out: {kind: inverter, input: u}", |u| -u);
}

#[test]
fn summer_with_feedback_pot_and_limiter() {
    check(
        "  out: {kind: summer, inputs: [u], feedback: fb, limits: [-0.5, 0.8]}\n  fb: {kind: pot, input: out, setting: 0.5}",
        |u| (-u / 0.5).clamp(-0.5, 0.8),
    );
}

#[test]
fn multiplier_and_divider() {
    check("  out: {kind: multiplier, inputs: [u, a]}", |u| 0.3 * u);
    check("  out: {kind: divider, inputs: [b, a]}", |_| -0.2 / 0.3);
}

#[test]
fn function_generators() {
    check("  out: {kind: function, function: abs, input: u}", f64::abs);
    check("  out: {kind: function, function: sign, input: u}", |u| {
        if u > 0.0 {
            1.0
        } else if u < 0.0 {
            -1.0
        } else {
            0.0
        }
    });
    check("  out: {kind: function, function: sqrt_abs, input: u}", |u| u.abs().sqrt());
    check("  out: {kind: function, function: signed_sqrt, input: u}", |u| u.signum() * u.abs().sqrt());
    check("  out: {kind: function, function: x_abs_x, input: u}", |u| u * u.abs());
    check("  out: {kind: function, function: square, input: u}", |u| u * u);
    check("  out: {kind: function, function: table, input: u, points: [[-0.5, -0.1], [0, 0], [0.5, 0.4]]}", |u| {
        if u <= -0.5 {
            -0.1
        } else if u <= 0.0 {
            0.2 * u
        } else if u <= 0.5 {
            0.8 * u
        } else {
            0.4
        }
    });
}

#[test]
fn limiter_and_dead_zone() {
    check("  out: {kind: limiter, input: u, lo: -0.3, hi: 0.6}", |u| u.clamp(-0.3, 0.6));
    check("  out: {kind: dead_zone, input: u, width: 0.25}", |u| {
        if u > 0.25 {
            u - 0.25
        } else if u < -0.25 {
            u + 0.25
        } else {
            0.0
        }
    });
    check(
        "  out: {kind: dead_zone, input: u, upper: p1, lower: p2}\n  p1: {kind: pot, input: a, setting: 0.5}\n  p2: {kind: pot, input: a, setting: 1.0}",
        |u| if u > 0.15 { u - 0.15 } else if u < -0.3 { u + 0.3 } else { 0.0 },
    );
}

#[test]
fn comparator_and_switch() {
    check("  out: {kind: comparator, inputs: [u, a]}", |u| if u + 0.3 > 0.0 { 1.0 } else { -1.0 });
    check("  c: {kind: comparator, input: u}\n  out: {kind: switch, control: c, positive: a, negative: b}", |u| {
        if u > 0.0 {
            0.3
        } else {
            -0.2
        }
    });
    check("  c: {kind: comparator, input: u}\n  out: {kind: switch, control: c, positive: a}", |u| {
        if u > 0.0 {
            0.3
        } else {
            0.0
        }
    });
}

#[test]
fn sine_and_cosine_generators() {
    check("  out: {kind: sin, input: u, full_scale_deg: 90}", |u| (u * 90.0f64).to_radians().sin());
    check("  out: {kind: cos, input: u, full_scale_deg: 200}", |u| (u * 200.0f64).to_radians().cos());
}

#[test]
fn track_hold_holds_what_it_last_tracked() {
    // Tracks while u < 0.2 (control = −(u − 0.2) > 0), then holds u at the located instant the
    // control crosses zero: 0.2 exactly (to the location's 10⁻¹² s), on both methods, at any
    // sample interval.
    let body = "  c: {kind: summer, inputs: [u, b]}\n  out: {kind: track_hold, input: u, control: c}";
    for method in [Method::Rk4, Method::Dopri] {
        for (dt, sample) in [(1e-3, 0.01), (7e-4, 0.013), (3e-3, 0.1)] {
            let rows = sweep_with(body, RunConfig { t_end: 2.0, dt, sample, method, ..RunConfig::default() });
            for (u, y) in rows {
                let expect = if u < 0.2 { u } else { 0.2 };
                assert_abs_diff_eq!(y, expect, epsilon = 1e-9);
            }
        }
    }
}

#[test]
fn sample_hold_samples_on_its_period() {
    let rows = sweep("  out: {kind: sample_hold, input: u, period: 0.25}");
    for (k, (_, y)) in rows.iter().enumerate() {
        let t = k as f64 * 0.01;
        let tk = (t / 0.25 + 1e-9).floor() * 0.25;
        assert_abs_diff_eq!(*y, -1.0 + tk, epsilon = 1e-9);
    }
}
