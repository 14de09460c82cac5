//! The machine's operating modes (IC, OPERATE, HOLD; repetitive operation) and its honest
//! lamps, against closed forms.

use crate::support::machine;
use approx::assert_abs_diff_eq;
use patchboard_engine::{Method, RepOp, RunConfig};

/// IC until t = 1 (a schedule: a command's steps), OPERATE (rising at 0.5/s from −0.2), HOLD
/// once the output passes 0.3 (a comparator on it): −0.2, then −0.2 + 0.5(t − 1) to 0.3 at t = 2.
const SCHEDULE: &str = "components:\n  ic: {kind: command, steps: [[0, 1], [1, -1]]}\n  rate: {kind: constant, value: -0.5}\n  full: {kind: comparator, inputs: [x, rate*0.6]}\n  x: {kind: integrator, inputs: [rate], ic: 0.2, ic_control: ic, hold: full}\npens:\n  - {id: x, signal: x}\n";

#[test]
fn ic_operate_and_hold_by_schedule_and_comparator() {
    for method in [Method::Rk4, Method::Dopri] {
        for sample in [0.01, 0.0173] {
            let cfg = RunConfig { t_end: 3.0, dt: 1e-3, sample, method, ..RunConfig::default() };
            let run = machine(SCHEDULE).run(&cfg).unwrap();
            let x = run.recording.column("x").unwrap();
            for (&t, x) in run.recording.t.iter().zip(&x) {
                let expect = if t < 1.0 { -0.2 } else { (-0.2 + 0.5 * (t - 1.0)).min(0.3) };
                assert_abs_diff_eq!(*x, expect, epsilon = 1e-9);
            }
            let modes: Vec<(&str, f64, f64)> =
                run.events.iter().map(|e| (e.component.as_str(), e.t, e.value)).collect();
            // IC from the start (settled then, not logged), OPERATE at 1, the stop at 2.
            let seen: Vec<(&str, f64)> = modes.iter().map(|m| (m.0, m.2)).collect();
            assert_eq!(seen, [("x:ic", -1.0), ("full", 1.0), ("x:hold", 1.0)], "{modes:?}");
            assert_abs_diff_eq!(modes[0].1, 1.0, epsilon = 1e-9);
            assert_abs_diff_eq!(modes[2].1, 2.0, epsilon = 1e-9);
        }
    }
}

#[test]
fn an_ic_input_is_taken_at_the_instant_operate_begins() {
    // IC from a ramp v = t/2 until t = 1: the output follows −v at every instant (RK4's step
    // ends, where these samples fall), and OPERATE starts from −0.5, taken at the located
    // instant, on both methods.
    let yaml = "components:\n  ic: {kind: command, steps: [[0, 1], [1, -1]]}\n  v: {kind: command, ramp: [[0, 0], [2, 1]]}\n  zero: {kind: constant, value: 0}\n  x: {kind: integrator, inputs: [zero], ic_input: v, ic_control: ic}\npens:\n  - {id: x, signal: x}\n";
    for method in [Method::Rk4, Method::Dopri] {
        let run = machine(yaml).run(&RunConfig { t_end: 2.0, method, ..RunConfig::default() }).unwrap();
        let x = run.recording.column("x").unwrap();
        for (&t, x) in run.recording.t.iter().zip(&x) {
            if t >= 1.0 || method == Method::Rk4 {
                assert_abs_diff_eq!(*x, -(t.min(1.0)) / 2.0, epsilon = 1e-12);
            }
        }
    }
}

#[test]
fn a_comparator_resetting_an_integrator_makes_a_sawtooth() {
    // x rises at 0.5/s; at 0.8 the comparator puts it in IC (0) for an instant: period 1.6 s.
    let yaml = "components:\n  rate: {kind: constant, value: -0.5}\n  top: {kind: comparator, inputs: [x, rate*1.6]}\n  x: {kind: integrator, inputs: [rate], ic_control: top}\npens:\n  - {id: x, signal: x}\n";
    for method in [Method::Rk4, Method::Dopri] {
        for sample in [0.01, 0.0071] {
            let cfg = RunConfig { t_end: 5.0, sample, method, ..RunConfig::default() };
            let run = machine(yaml).run(&cfg).unwrap();
            let x = run.recording.column("x").unwrap();
            for (&t, x) in run.recording.t.iter().zip(&x) {
                let expect = 0.5 * (t % 1.6);
                // Within a nanosecond of a reset a sample may read either side.
                if (t % 1.6).min(1.6 - t % 1.6) > 1e-9 {
                    assert_abs_diff_eq!(*x, expect, epsilon = 1e-9);
                }
            }
            let resets: Vec<f64> =
                run.events.iter().filter(|e| e.component == "x:ic" && e.value == 1.0).map(|e| e.t).collect();
            assert_eq!(resets.len(), 3, "{resets:?}");
            for (k, t) in resets.iter().enumerate() {
                assert_abs_diff_eq!(*t, 1.6 * (k + 1) as f64, epsilon = 1e-9);
            }
        }
    }
}

/// τẋ = u − x, τ = ½, from 0: x = u(1 − e^(−2t)).
const LAG: &str = "inputs:\n  u: {default: 0.2}\ncomponents:\n  u: {kind: command, input: u}\n  x: {kind: integrator, inputs: [u*-2, x*2]}\npens:\n  - {id: x, signal: x, label: x}\n";

#[test]
fn repetitive_operation_of_a_lag_with_a_stepped_input() {
    let m = machine(LAG);
    let steps = vec![("u".to_string(), vec![0.2, 0.5, 0.8])];
    for method in [Method::Rk4, Method::Dopri] {
        let rep = RepOp { repetitions: 3, op_time: 2.0, steps: steps.clone() };
        let cfg = RunConfig { method, rtol: 1e-10, atol: 1e-12, ..RunConfig::default() };
        let run = m.rep_op(&cfg, &rep).unwrap();
        let rec = &run.recording;
        assert_eq!(rec.pens.iter().map(|p| p.id.as_str()).collect::<Vec<_>>(), ["x#1", "x#2", "x#3"]);
        assert_eq!(rec.pens[1].label, "x (u=0.5)");
        assert_eq!(rec.t.len(), 201);
        for (k, u) in [0.2, 0.5, 0.8].into_iter().enumerate() {
            let x = rec.column(&format!("x#{}", k + 1)).unwrap();
            for (&t, x) in rec.t.iter().zip(&x) {
                assert_abs_diff_eq!(*x, u * (1.0 - (-2.0 * t).exp()), epsilon = 1e-9);
            }
        }
    }
    // The machine itself is left as it was; a list of the wrong length is refused.
    assert_eq!(m.input("u").unwrap().value, patchboard_patch::InputValue::Number(0.2));
    let bad = RepOp { repetitions: 2, op_time: 2.0, steps };
    assert!(m.rep_op(&RunConfig::default(), &bad).unwrap_err().to_string().contains("one value per repetition"));
}

#[test]
fn function_generators_driven_outside_their_range_light_a_lamp() {
    // u ramps from −1.5 to 1.5: a sine generator is built for ±1, a table for its points.
    let body = |c: &str| {
        format!("inputs:\n  u: {{default: {{ramp: [[0, -1.5], [3, 1.5]]}}}}\ncomponents:\n  u: {{kind: command, input: u}}\n  half: {{kind: pot, input: u, setting: 0.5}}\n  out: {c}\npens:\n  - {{id: out, signal: out}}\n")
    };
    for (c, first) in [
        ("{kind: sin, input: u, full_scale_deg: 90}", 0.0),
        ("{kind: function, function: table, input: u, points: [[-1, -1], [1, 1]]}", 0.0),
        ("{kind: function, function: exp, input: u}", 0.0),
        ("{kind: function, function: log, decades: 1, input: u}", 0.0),
    ] {
        let run = machine(&body(c)).run(&RunConfig { t_end: 3.0, ..RunConfig::default() }).unwrap();
        let lamp = run.overloads.iter().find(|o| o.component == "out").unwrap_or_else(|| panic!("no lamp for {c}"));
        assert!(lamp.range.is_some() && lamp.first == first, "{c}: {lamp}");
        assert!(lamp.to_string().contains("outside its input range"), "{lamp}");
    }
    // Within range, no lamp.
    let ok = body("{kind: sin, input: half, full_scale_deg: 90}");
    let run = machine(&ok).run(&RunConfig { t_end: 3.0, ..RunConfig::default() }).unwrap();
    assert!(run.overloads.iter().all(|o| o.component != "out"), "{:?}", run.overloads);
}

#[test]
fn a_divider_by_zero_lights_its_lamp() {
    // d = −1 + t crosses zero at t = 1: n/d passes ±1 near it and the lamp lights.
    let yaml = "inputs:\n  d: {default: {ramp: [[0, -1], [2, 1]]}}\ncomponents:\n  d: {kind: command, input: d}\n  n: {kind: constant, value: 0.1}\n  q: {kind: divider, inputs: [n, d]}\npens:\n  - {id: q, signal: q}\n";
    let run = machine(yaml).run(&RunConfig { t_end: 2.0, ..RunConfig::default() }).unwrap();
    let lamp = run.overloads.iter().find(|o| o.component == "q").expect("a lamp");
    assert!((lamp.first - 0.9).abs() < 0.011, "{lamp}");
    // A denominator of exactly 0 (0/0 too) saturates the amplifier, and its lamp lights at once.
    for n in ["0.1", "0", "-0.1"] {
        let yaml = format!("components:\n  d: {{kind: constant, value: 0}}\n  n: {{kind: constant, value: {n}}}\n  q: {{kind: divider, inputs: [n, d]}}\npens:\n  - {{id: q, signal: q}}\n");
        let run = crate::support::machine(&yaml).run(&RunConfig { t_end: 0.1, ..RunConfig::default() }).unwrap();
        assert!(run.overloads.iter().any(|o| o.component == "q" && o.first == 0.0), "{n}/0: {:?}", run.overloads);
    }
}

#[test]
fn time_scale_may_be_an_expression_over_the_inputs() {
    // β = 2·k with k = 5: as `time_scale: 10` (the pots carry 1/β).
    let yaml = "inputs:\n  k: {default: 5}\ntime_scale: 2*k\ncomponents:\n  one: {kind: constant, value: -1}\n  p: {kind: pot, input: one, setting: 0.1}\n  x: {kind: integrator, inputs: [p]}\npens:\n  - {id: x, signal: x}\n";
    let mut m = machine(yaml);
    let x = |m: &patchboard_engine::Machine| {
        *m.run(&RunConfig { t_end: 0.5, ..RunConfig::default() })
            .unwrap()
            .recording
            .column("x")
            .unwrap()
            .last()
            .unwrap()
    };
    assert_abs_diff_eq!(x(&m), 0.5, epsilon = 1e-9);
    m.set("k", patchboard_patch::InputValue::Number(2.5)).unwrap(); // β = 5
    assert_abs_diff_eq!(x(&m), 0.25, epsilon = 1e-9);
    assert!(m.set("k", patchboard_patch::InputValue::Number(-1.0)).unwrap_err().to_string().contains("time_scale"));
}

#[test]
fn a_diverging_run_says_where() {
    // ẋ = 10x from 1: beyond 10¹² by t ≈ 2.8 s.
    let yaml = "components:\n  x: {kind: integrator, inputs: [x*-10], ic: -1}\npens:\n  - {id: x, signal: x}\n";
    let run = machine(yaml).run(&RunConfig { t_end: 5.0, ..RunConfig::default() }).unwrap();
    let d = run.diverged.expect("diverged");
    assert!(run.halted && d.component == "x" && (d.t - 1.2 * 10f64.ln()).abs() < 0.01, "{d:?}");
}
