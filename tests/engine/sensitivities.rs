//! A run's sensitivities (∂pen/∂p stepped beside the run) against what they are the
//! derivative of: closed forms where there are some, central differences of whole runs
//! elsewhere — on a smooth patch, across a relay's switches, on a stop, and through the
//! steering gear's limiters, dead band, stops and stick–slip comparators. Each both ways a
//! stage's derivative is taken: chained through the blocks' partials, and by each
//! direction's program evaluated there (`Way`).

use crate::support::root;
use patchboard_engine::{BuildOptions, Machine, Method, Recording, RunConfig, SensitivityError, Way};

const WAYS: [Way; 2] = [Way::Chained, Way::Differenced];
use patchboard_patch::{InputValue, Patch};

fn inline(text: &str) -> Machine {
    let patch = Patch::parse(text, std::path::Path::new("inline.yaml")).unwrap_or_else(|d| panic!("{d}"));
    Machine::build(&patch, &BuildOptions::default()).unwrap_or_else(|d| panic!("{d}"))
}

fn load(path: &str) -> Machine {
    let patch = Patch::load(&root().join(path)).unwrap_or_else(|d| panic!("{d}"));
    Machine::build(&patch, &BuildOptions::default()).unwrap_or_else(|d| panic!("{d}"))
}

/// ∂pen/∂`name` by central differences of two whole runs at `name` ± `h`, per pen.
fn central(m: &Machine, cfg: &RunConfig, name: &str, h: f64) -> Vec<Vec<f64>> {
    let p = m.number(name).unwrap();
    let at = |v: f64| {
        let mut q = m.clone();
        q.set(name, InputValue::Number(v)).unwrap();
        q.run(cfg).unwrap().recording
    };
    let (hi, lo) = (at(p + h), at(p - h));
    hi.traces.iter().zip(&lo.traces).map(|(a, b)| a.iter().zip(b).map(|(a, b)| (a - b) / (2.0 * h)).collect()).collect()
}

/// The largest difference between two sets of traces, over the largest magnitude of `want`.
fn relative_gap(got: &Recording, want: &[Vec<f64>]) -> f64 {
    let (mut gap, mut scale) = (0.0f64, 0.0f64);
    for (g, w) in got.traces.iter().zip(want) {
        assert_eq!(g.len(), w.len());
        for (g, w) in g.iter().zip(w) {
            gap = gap.max((g - w).abs());
            scale = scale.max(w.abs());
        }
    }
    assert!(scale > 0.0, "the pens do not move with it");
    gap / scale
}

fn spring() -> Machine {
    load("examples/textbook/spring-mass-damper.yaml")
}

/// At the steps' ends and, read from the interpolants of the state and of the tangent, between
/// them (every 3.7 ms at a step of 1 ms).
#[test]
fn a_smooth_patch_moves_with_its_inputs_as_its_runs_at_either_side_say() {
    for way in WAYS {
        let m = spring();
        for sample in [0.01, 0.0037] {
            let cfg = RunConfig { t_end: 10.0, dt: 1e-3, sample, ..RunConfig::default() };
            let r = m.run_sensitive_by(&cfg, &["omega", "zeta"], way).unwrap();
            for s in &r.sensitivities {
                let want = central(&m, &cfg, &s.name, 1e-5 * m.number(&s.name).unwrap());
                let gap = relative_gap(s.recording.as_ref().unwrap(), &want);
                assert!(gap < 1e-6, "∂/∂{} every {sample} s: {gap:e} of its largest value apart", s.name);
            }
        }
    }
}

/// The run beside its sensitivities takes every step through the general loop, with all its
/// bookkeeping; a run alone takes its plain steps in a loop of their own (`rk4::plain_steps`),
/// each natively in one call. Both are the same run to the bit: through Figure 4's switches
/// and stops; on the time-scaled Lorenz patch, read between its steps, its peaks kept; and
/// overloaded. Natively and interpreted.
#[test]
fn the_run_beside_its_sensitivities_is_the_run_to_the_bit() {
    let cfg = |sample: f64, peaks: bool| RunConfig { t_end: 10.0, dt: 1e-3, sample, peaks, ..RunConfig::default() };
    let cases = [
        ("patches/fig4-baseline.yaml", "speed_ratio", cfg(0.01, false), None),
        ("examples/textbook/lorenz.yaml", "rho", cfg(0.0037, true), None),
        ("examples/textbook/lorenz.yaml", "sigma", cfg(0.01, true), Some(("rho", 45.0))),
    ];
    for (path, wrt, cfg, setting) in cases {
        for interpret in [false, true] {
            let patch = Patch::load(&root().join(path)).unwrap();
            let mut m = Machine::build(&patch, &BuildOptions { interpret, ..BuildOptions::default() }).unwrap();
            if let Some((name, value)) = setting {
                m.set(name, InputValue::Number(value)).unwrap();
            }
            let plain = m.run(&cfg).unwrap();
            let r = m.run_sensitive(&cfg, &[wrt]).unwrap();
            assert_eq!(r.run, plain, "{path}, interpret: {interpret}");
            assert_eq!(r.sensitivities[0].recording.as_ref().unwrap().t, plain.recording.t);
            assert_eq!(setting.is_some(), !plain.overloads.is_empty(), "{path}: overloaded only with ρ = 45");
            assert_eq!(cfg.peaks, !plain.peaks.is_empty());
        }
    }
}

/// ẋ = −rate·r with a relay of hysteresis ±0.8: x is the unit-rate triangle T at rate·t, so
/// ∂x/∂rate = t·T′(rate·t) = t·ẋ/rate exactly, between the corners. Without the jump at each
/// switch the tangent would not turn at the corners with the state.
#[test]
fn across_a_relays_switches_the_tangent_jumps_as_the_corners_move() {
    for way in WAYS {
        let m = inline(
            "inputs: {rate: {default: 0.7}}\ncomponents:\n  r: {kind: relay, input: x, on: 0.8, off: -0.8}\n  k: {kind: pot, input: r, expression: rate}\n  x: {kind: integrator, inputs: [k]}\npens: [{id: x, signal: x}, {id: r, signal: r}]\n",
        );
        let rate = 0.7;
        for sample in [0.01, 0.0037] {
            let cfg = RunConfig { t_end: 20.0, dt: 1e-3, sample, ..RunConfig::default() };
            let r = m.run_sensitive_by(&cfg, &["rate"], way).unwrap();
            let tan = r.sensitivities[0].recording.as_ref().unwrap().column("x").unwrap();
            let (x, relay) = (r.run.recording.column("x").unwrap(), r.run.recording.column("r").unwrap());
            let corners: Vec<f64> = r.run.events.iter().map(|e| e.t).collect();
            assert!(corners.len() >= 4, "{corners:?}");
            let mut checked = 0;
            for (i, &t) in r.run.recording.t.iter().enumerate() {
                if corners.iter().any(|c| (c - t).abs() < 2e-3) {
                    continue;
                }
                let slope = -rate * relay[i]; // ẋ
                let want = t * slope / rate;
                let got = tan[i];
                assert!(
                    (got - want).abs() < 1e-6 * t.max(1.0),
                    "t = {t}: ∂x/∂rate = {got} (want {want}, x = {})",
                    x[i]
                );
                checked += 1;
            }
            assert!(checked as f64 > 0.95 * 20.0 / sample, "{checked} samples away from the corners");
        }
    }
}

/// ẋ = k until the stop at 0.5: x = min(k·t, 0.5), so ∂x/∂k = t until k·t = 0.5, then 0.
#[test]
fn on_a_stop_the_tangent_of_the_stopped_state_is_nought() {
    for way in WAYS {
        let m = inline(
            "inputs: {k: {default: 0.2}}\ncomponents:\n  one: {kind: constant, value: -1}\n  p: {kind: pot, input: one, expression: k}\n  x: {kind: integrator, inputs: [p], limits: [-1, 0.5]}\npens: [{id: x, signal: x}]\n",
        );
        let cfg = RunConfig { t_end: 5.0, dt: 1e-2, sample: 0.05, ..RunConfig::default() };
        let r = m.run_sensitive_by(&cfg, &["k"], way).unwrap();
        let tan = r.sensitivities[0].recording.as_ref().unwrap().column("x").unwrap();
        for (t, d) in r.run.recording.t.iter().zip(&tan) {
            let want = if 0.2 * t < 0.5 { *t } else { 0.0 };
            if (t - 2.5).abs() > 1e-9 {
                assert!((d - want).abs() < 1e-6, "t = {t}: ∂x/∂k = {d}, want {want}");
            }
        }
    }
}

/// The steering gear of Figure 4: the flapper's feedback limiter, the spool's stops, the dead
/// band (whose edge is the valve comparator's switch: a kink on the switching surface), the
/// valve's switches and eq. 9's stick–slip comparators (every change located) all act in the
/// first 12.4 s of the 35° order. Compared with central differences at a step small enough
/// that no switch moves by more than a sliver of a step (measured: 3e-8 … 8e-7 of each largest
/// value). Not beyond 12.5 s: there the stuck rudder creeps within the band and breaks away
/// again a microsecond later, the order of the two turns on the step, and central differences of
/// whole runs no longer converge (2e-2, 0.3, 1.1 apart from the tangent at a step of 1e-6,
/// 1e-7, 1e-8, which itself stays put).
#[test]
fn through_the_steering_gears_switches_and_stops_the_tangents_are_the_runs_differences() {
    for way in WAYS {
        let mut m = load("patches/fig4-baseline.yaml");
        m.set("speed_ratio", InputValue::Number(0.8)).unwrap(); // T_H's pot is at 1 at full speed
        let cfg = RunConfig { t_end: 12.4, dt: 1e-3, sample: 0.01, ..RunConfig::default() };
        let names = ["speed_ratio", "pot1", "pot4", "pot7", "pot24"];
        let r = m.run_sensitive_by(&cfg, &names, way).unwrap();
        assert!(r.run.events.len() > 10, "{} events", r.run.events.len());
        for s in &r.sensitivities {
            let want = central(&m, &cfg, &s.name, 1e-6 * m.number(&s.name).unwrap().abs().max(1.0));
            let gap = relative_gap(s.recording.as_ref().unwrap_or_else(|e| panic!("{}: {e}", s.name)), &want);
            assert!(gap < 1e-6, "∂/∂{}: {gap:e} of its largest value from central differences", s.name);
        }
    }
}

/// ẋ = −k·c with c a comparator on u − 0.5 and u a step from 0 to 1 at t = 1: x = k·t, then
/// k·(2 − t), so ∂x/∂k = t, then 2 − t. The comparator turns because the command jumps, at an
/// instant no parameter moves: no jump of the tangent. An AND of that comparator and another
/// on x − 0.3 turns on with the command (t = 1) and off where x falls through 0.3 (t = 1.4):
/// its own event function, its least input, is read there.
#[test]
fn a_switch_a_command_turns_does_not_move_and_a_gate_follows_its_inputs() {
    for way in WAYS {
        let m = inline(
            "inputs: {k: {default: 0.5}, u: {default: {steps: [[1, 1]]}}}\ncomponents:\n  cmd: {kind: command, input: u}\n  half: {kind: constant, value: -0.5}\n  c: {kind: comparator, inputs: [cmd, half]}\n  p: {kind: pot, input: c, expression: k}\n  x: {kind: integrator, inputs: [p]}\n  x3: {kind: constant, value: -0.3}\n  c2: {kind: comparator, inputs: [x, x3]}\n  g: {kind: and, inputs: [c, c2]}\npens: [{id: x, signal: x}, {id: g, signal: g}]\n",
        );
        let cfg = RunConfig { t_end: 3.0, dt: 1e-2, sample: 0.05, ..RunConfig::default() };
        let r = m.run_sensitive_by(&cfg, &["k"], way).unwrap();
        let rec = r.sensitivities[0].recording.as_ref().unwrap_or_else(|e| panic!("{e}"));
        let tan = rec.column("x").unwrap();
        for (t, d) in r.run.recording.t.iter().zip(&tan) {
            let want = if *t <= 1.0 { *t } else { 2.0 - t };
            assert!((d - want).abs() < 1e-6, "t = {t}: ∂x/∂k = {d}, want {want}");
        }
        assert!(r.run.events.iter().any(|e| e.component == "g"), "{:?}", r.run.events);
    }
}

#[test]
fn what_the_tangents_cannot_follow_is_refused_and_named() {
    let triangle = load("examples/textbook/triangle.yaml");
    let cfg = RunConfig { t_end: 1.0, ..RunConfig::default() };
    match triangle.run_sensitive(&cfg, &["rate"]) {
        Err(SensitivityError::Unsupported(why)) => assert!(why.contains("`peak`"), "{why}"),
        other => panic!("{other:?}"),
    }
    // A switch on an analog control jumps where the run locates nothing.
    let analog = inline(
        "inputs: {k: {default: 0.5}}\ncomponents:\n  one: {kind: constant, value: 1}\n  p: {kind: pot, input: one, expression: k}\n  sw: {kind: switch, control: x, positive: p}\n  x: {kind: integrator, inputs: [p, sw], ic: 0.5}\npens: [{id: x, signal: x}]\n",
    );
    match analog.run_sensitive(&cfg, &["k"]) {
        Err(SensitivityError::Unsupported(why)) => assert!(why.contains("`sw` jumps"), "{why}"),
        other => panic!("{other:?}"),
    }
    let m = spring();
    let dopri = RunConfig { method: Method::Dopri, ..cfg.clone() };
    assert!(matches!(m.run_sensitive(&dopri, &["zeta"]), Err(SensitivityError::Unsupported(_))));
    match m.run_sensitive(&cfg, &["u"]) {
        Err(SensitivityError::Setting { name, .. }) => assert_eq!(name, "u", "a command signal is no number"),
        other => panic!("{other:?}"),
    }
    // The time scale moves with β: no derivative along it, said so, the others still taken.
    let scaled = inline(
        "inputs: {b: {default: 2}, k: {default: 0.5}}\ntime_scale: b\ncomponents:\n  p: {kind: pot, input: x, expression: k}\n  x: {kind: integrator, inputs: [p], ic: -1}\npens: [{id: x, signal: x}]\n",
    );
    let r = scaled.run_sensitive(&cfg, &["b", "k"]).unwrap();
    let why = r.sensitivities[0].recording.as_ref().unwrap_err();
    assert!(why.contains("time scale"), "{why}");
    assert!(r.sensitivities[1].recording.is_ok());
}

/// What the chained stages multiply: each block's partials, its value's slope — central
/// differences of its value, at points away from its kinks.
#[test]
fn every_blocks_partials_are_its_values_slope() {
    use patchboard_engine::components::function::FunctionGenerator;
    use patchboard_engine::components::{limiter::Limiter, At, Component, Function, Summer, Term};
    let table = Function::Table(vec![(-1.0, -0.5), (0.0, 0.0), (0.5, 0.8), (1.0, 1.0)]);
    let functions = [
        Function::Abs,
        Function::Sign,
        Function::SqrtAbs,
        Function::SignedSqrt,
        Function::XAbsX,
        Function::Square,
        table,
        Function::Log { decades: 4.0 },
        Function::Exp { decades: 2.0 },
        Function::Tanh { gain: 2.0 },
    ];
    let input = Term { src: 0, gain: 1.5 };
    let mut blocks: Vec<Box<dyn Component>> =
        functions.into_iter().map(|function| Box::new(FunctionGenerator { input, function }) as _).collect();
    blocks.push(Box::new(Limiter { input, lo: -0.4, hi: 0.6 }));
    blocks.push(Box::new(Summer { inputs: vec![input], scale: 2.0, limits: Some((-0.7, 0.3)), feedback: None }));
    let (sw, held) = ([], []);
    for block in &blocks {
        for u in [-0.61, -0.37, 0.013, 0.21, 0.58] {
            let value = |u: f64| block.value(&At { tp: 0.0, pp: 0.0, v: &[u], sw: &sw, held: &held });
            let h = 1e-7;
            let want = (value(u + h) - value(u - h)) / (2.0 * h);
            let mut got = [f64::NAN];
            assert!(block.partials(&At { tp: 0.0, pp: 0.0, v: &[u], sw: &sw, held: &held }, &mut got), "{block:?}");
            assert!((got[0] - want).abs() < 1e-6 * want.abs().max(1.0), "{block:?} at {u}: {} against {want}", got[0]);
        }
    }
}

/// The chain as native code (each block's partials by a difference of its own code, the run
/// back in registers) and interpreted (the blocks' own partials) take the same derivative:
/// Figure 4's twelve first pots through its switches and stops.
#[test]
fn the_chain_natively_and_interpreted_is_the_same_derivative() {
    let cfg = RunConfig { t_end: 12.4, dt: 1e-3, sample: 0.01, ..RunConfig::default() };
    let names: Vec<String> = (1..=12).map(|k| format!("pot{k}")).collect();
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    let runs = [false, true].map(|interpret| {
        let patch = Patch::load(&root().join("patches/fig4-baseline.yaml")).unwrap();
        let mut m = Machine::build(&patch, &BuildOptions { interpret, ..BuildOptions::default() }).unwrap();
        m.set("speed_ratio", InputValue::Number(0.8)).unwrap();
        m.run_sensitive_by(&cfg, &names, Way::Chained).unwrap()
    });
    let mut moved = 0;
    for (native, interpreted) in runs[0].sensitivities.iter().zip(&runs[1].sensitivities) {
        let (got, want) = (native.recording.as_ref().unwrap(), &interpreted.recording.as_ref().unwrap().traces);
        if want.iter().flatten().all(|d| *d == 0.0) {
            // A pot on a path this order never takes (its switch stays off): nought both ways.
            assert!(got.traces.iter().flatten().all(|d| *d == 0.0), "∂/∂{}", native.name);
            continue;
        }
        let gap = relative_gap(got, want);
        assert!(gap < 1e-6, "∂/∂{}: natively {gap:e} of its largest value from the interpreter's", native.name);
        moved += 1;
    }
    assert!(moved >= 8, "{moved} of the pots move the pens");
}

/// A block native code calls back for (a table) keeps its partials in the interpreter's hands
/// while the rest of the chain runs natively: ẋ = −(f(x) + k), f a table of slope 0.75 below
/// nought, so x falls from 0 towards −k/0.75, against central differences, both ways.
#[test]
fn a_called_back_block_is_chained_by_its_own_partials() {
    let m = inline(
        "inputs: {k: {default: 0.5}}\ncomponents:\n  one: {kind: constant, value: 1}\n  p: {kind: pot, input: one, expression: k}\n  f: {kind: function, function: table, points: [[-2, -1.5], [0, 0], [0.5, 0.4], [2, 1]], input: x}\n  x: {kind: integrator, inputs: [f, p]}\npens: [{id: x, signal: x}, {id: f, signal: f}]\n",
    );
    assert!(m.program().is_native() && !m.program().called_back().is_empty());
    let cfg = RunConfig { t_end: 5.0, dt: 1e-2, sample: 0.05, ..RunConfig::default() };
    let want = central(&m, &cfg, "k", 1e-6);
    for way in WAYS {
        let r = m.run_sensitive_by(&cfg, &["k"], way).unwrap();
        let gap = relative_gap(r.sensitivities[0].recording.as_ref().unwrap(), &want);
        assert!(gap < 1e-6, "{way:?}: {gap:e} of its largest value from central differences");
    }
}

/// A dead zone biased by two signals (as Figure 4's valve band is set by pots 6 and 7) moves
/// with its edges where the output is past them: each input's partial is the value's slope,
/// above, within and below the band, for gains of either sign.
#[test]
fn a_biased_dead_zones_partials_are_its_values_slope() {
    use patchboard_engine::components::dead_zone::DeadZone;
    use patchboard_engine::components::{At, Component, Term};
    let (input, up, lo) = (Term { src: 0, gain: -1.5 }, Term { src: 1, gain: 0.2 }, Term { src: 2, gain: -0.3 });
    let block = DeadZone { input, width: 0.0, bias: Some((up, lo)) };
    let (sw, held) = ([], []);
    let mut sides = [0; 3];
    for u in [-0.61, -0.2, 0.013, 0.21, 0.58] {
        for (a, c) in [(0.5, 0.7), (-0.4, 0.7), (0.5, -0.5), (-0.4, -0.5)] {
            let v = [u, a, c];
            let value = |v: &[f64]| block.value(&At { tp: 0.0, pp: 0.0, v, sw: &sw, held: &held });
            let mut got = [f64::NAN; 3];
            assert!(block.partials(&At { tp: 0.0, pp: 0.0, v: &v, sw: &sw, held: &held }, &mut got));
            for (j, got) in got.iter().enumerate() {
                let h = 1e-7;
                let (mut plus, mut minus) = (v, v);
                plus[j] += h;
                minus[j] -= h;
                let want = (value(&plus) - value(&minus)) / (2.0 * h);
                assert!((got - want).abs() < 1e-6, "∂/∂v{j} at {v:?}: {got} against {want}");
            }
            sides[usize::from(value(&v) > 0.0) + usize::from(value(&v) != 0.0)] += 1;
        }
    }
    assert!(sides.iter().all(|n| *n > 0), "below, within and above the band: {sides:?}");
}
