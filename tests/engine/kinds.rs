//! The component kinds a textbook programmer reaches for, each against its equation.

use super::components::{check, sweep};
use crate::support::machine;
use approx::assert_abs_diff_eq;
use patchboard_engine::board::Board;
use patchboard_engine::{BuildOptions, Machine, Method, RunConfig};

#[test]
fn log_exp_and_tanh_generators() {
    // log: 1 + log₁₀(u)/d, −1 at and below 10⁻²ᵈ; exp: 10^(d(u − 1)); tanh(k·u).
    check("  out: {kind: function, function: log, decades: 2, input: u}", |u| {
        if u > 0.0 {
            (1.0 + u.log10() / 2.0).max(-1.0)
        } else {
            -1.0
        }
    });
    check("  out: {kind: function, function: exp, decades: 1, input: u}", |u| 10f64.powf(u - 1.0));
    check("  out: {kind: function, function: tanh, gain: 2, input: u}", |u| (2.0 * u).tanh());
    // log and exp of the same decades are inverses: exp(log(u)) = u on [10⁻ᵈ, 1].
    for (u, y) in sweep("  l: {kind: function, function: log, decades: 3, input: u}\n  out: {kind: function, function: exp, decades: 3, input: l}") {
        if u >= 1e-3 {
            assert_abs_diff_eq!(y, u, epsilon = 1e-12);
        }
    }
}

#[test]
fn min_and_max_select() {
    check("  out: {kind: max, inputs: [u, a]}", |u| u.max(0.3));
    check("  out: {kind: min, inputs: [u, a, b*-2]}", |u| u.min(0.3).min(0.4));
}

#[test]
fn logic_gates_on_comparators() {
    // c1: u > 0; c2: −u + 0.3 > 0, i.e. u < 0.3.
    let cmp = "  c1: {kind: comparator, input: u}\n  c2: {kind: comparator, inputs: [-u, a]}\n";
    let logic = |b: bool| if b { 1.0 } else { -1.0 };
    check(&format!("{cmp}  out: {{kind: and, inputs: [c1, c2]}}"), |u| logic(u > 0.0 && u < 0.3));
    check(&format!("{cmp}  out: {{kind: or, inputs: [c1, c2]}}"), |u| logic(u > 0.0 || u < 0.3));
    check(&format!("{cmp}  out: {{kind: not, input: c1}}"), |u| logic(u <= 0.0));
    // A gate on a continuous signal switches at the located crossing: u + 0.3 > 0.
    check("  out: {kind: or, inputs: [u, a*0, a*0]}\n", |u| logic(u > 0.0));
}

#[test]
fn flip_flop_remembers_until_reset() {
    // Set while u > 0.5, reset while u < −0.5 (reset wins): starts +1, reset at once, set
    // when u passes 0.5; a pulse of set in between (0 < u < 0.3) sets it at u = 0 already.
    let body = "  s: {kind: comparator, inputs: [u, a*-1.6667]}\n  r: {kind: comparator, inputs: [-u, a*-1.6667]}\n  out: {kind: flip_flop, set: s, reset: r, initial: 1}";
    check(body, |u| if u > 0.500_01 { 1.0 } else { -1.0 });
    let pulse = "  p1: {kind: comparator, input: u}\n  p2: {kind: comparator, inputs: [-u, a]}\n  s: {kind: and, inputs: [p1, p2]}\n  r: {kind: comparator, inputs: [-u, b*2.5]}\n  out: {kind: flip_flop, set: s, reset: r}";
    check(pulse, |u| if u > 0.0 { 1.0 } else { -1.0 });
}

/// x = cos πt through a backlash of width 0.4: the play operator, whose output reverses
/// with x at t = 1, 2, … after the play of 0.4 is taken up.
fn play(t: f64) -> f64 {
    let x = (std::f64::consts::PI * t).cos();
    if t <= 1.0 {
        (x + 0.2).min(0.8)
    } else if t <= 2.0 {
        (x - 0.2).max(-0.8)
    } else {
        (x + 0.2).min(0.8)
    }
}

#[test]
fn backlash_is_the_play_operator() {
    let yaml = std::fs::read_to_string(crate::support::root().join("examples/oscillator.yaml")).unwrap();
    let yaml = yaml
        .replace("components:\n", "components:\n  out: {kind: backlash, input: x, width: 0.4}\n")
        .replace("pens:\n", "pens:\n  - {id: out, signal: out}\n");
    // The reversals of x fall on step ends at dt = 1 ms (exact), inside a step at 0.7 ms, where
    // the output lags by at most the return of x within that step, π²·dt²/2.
    for (dt, tol) in [(1e-3, 1e-9), (7e-4, std::f64::consts::PI.powi(2) * 7e-4f64.powi(2) / 2.0)] {
        for method in [Method::Rk4, Method::Dopri] {
            let cfg = RunConfig { t_end: 3.0, dt, sample: 0.01, method, max_step: Some(dt), ..RunConfig::default() };
            let run = machine(&yaml).run(&cfg).unwrap();
            let out = run.recording.column("out").unwrap();
            let worst = run.recording.t.iter().zip(&out).map(|(&t, y)| (y - play(t)).abs()).fold(0.0, f64::max);
            println!("backlash, {method} dt = {dt}: largest error {worst:.2e} (bound {tol:.1e})");
            assert!(worst <= tol, "{method} dt = {dt}: {worst:e}");
        }
    }
}

#[test]
fn delay_of_a_cosine() {
    // y(t) = cos π(t − 0.25) after 0.25 s, 0 before; fourth order in the step.
    let yaml = std::fs::read_to_string(crate::support::root().join("examples/oscillator.yaml")).unwrap();
    let yaml = yaml
        .replace("components:\n", "components:\n  out: {kind: delay, input: x, delay: 0.25}\n")
        .replace("pens:\n", "pens:\n  - {id: out, signal: out}\n");
    for method in [Method::Rk4, Method::Dopri] {
        for sample in [0.01, 0.0137] {
            let cfg =
                RunConfig { t_end: 4.0, dt: 1e-3, sample, method, rtol: 1e-10, atol: 1e-12, ..RunConfig::default() };
            let run = machine(&yaml).run(&cfg).unwrap();
            let out = run.recording.column("out").unwrap();
            if sample == 0.01 {
                // Against the run's own x a quarter second (25 samples) before.
                let x = run.recording.column("x").unwrap();
                let own = (25..out.len()).map(|k| (out[k] - x[k - 25]).abs()).fold(0.0, f64::max);
                assert!(own < 1e-9, "{method}: {own:e}");
            }
            let (mut worst, mut at): (f64, f64) = (0.0, 0.0);
            for (&t, y) in run.recording.t.iter().zip(&out) {
                let expect = if t < 0.25 { 0.0 } else { (std::f64::consts::PI * (t - 0.25)).cos() };
                if (y - expect).abs() > worst {
                    (worst, at) = ((y - expect).abs(), t);
                }
            }
            println!("delay, {method}, sample {sample}: largest error {worst:.2e} at t = {at}, {} steps", run.steps);
            assert!(worst < 1e-8, "{method}: {worst:e}");
        }
    }
    let too_long = machine(&yaml).run(&RunConfig { t_end: 1.0, dt: 0.3, ..RunConfig::default() }).unwrap_err();
    assert!(too_long.to_string().contains("longer than the delay of `out`"), "{too_long}");
}

/// An amplifier's lamp lights beyond full scale by more than rounding (a signal held at 1 and
/// read through a delay's polynomial came back as 1 + 2.5·10⁻¹³ in a newcomer's heated tank,
/// and lit it): a summer's output at 1 + 10⁻¹² lights none, at 1 + 10⁻⁶ it lights.
#[test]
fn a_lamp_lights_beyond_full_scale_by_more_than_rounding() {
    for (gain, lit) in [("1.000000000001", false), ("1.000001", true)] {
        let yaml = format!("components:\n  r: {{kind: constant, value: 1}}\n  s: {{kind: summer, inputs: [r*{gain}]}}\n  x: {{kind: integrator, inputs: [s]}}\npens:\n  - {{id: x, signal: x}}\n");
        let run = machine(&yaml).run(&RunConfig { t_end: 0.1, ..RunConfig::default() }).unwrap();
        let names: Vec<&str> = run.overloads.iter().map(|o| o.component.as_str()).collect();
        assert_eq!(names.contains(&"s"), lit, "gain {gain}: {names:?}");
    }
}

#[test]
fn delay_in_a_loop_is_not_algebraic() {
    // ẋ = −x(t − ½), x = 1 before 0: x = 1 − t on [0, ½], then ½ − (t − ½) + (t − ½)²/2.
    let yaml = "components:\n  d: {kind: delay, input: x, delay: 0.5, initial: 1}\n  x: {kind: integrator, inputs: [d], ic: -1}\npens:\n  - {id: x, signal: x}\n";
    for method in [Method::Rk4, Method::Dopri] {
        let run = machine(yaml).run(&RunConfig { t_end: 1.0, method, ..RunConfig::default() }).unwrap();
        let x = run.recording.column("x").unwrap();
        for (&t, x) in run.recording.t.iter().zip(&x) {
            let s = t - 0.5;
            let expect = if t <= 0.5 { 1.0 - t } else { 0.5 - s + s * s / 2.0 };
            assert_abs_diff_eq!(*x, expect, epsilon = 1e-10);
        }
    }
}

/// The noise pen of a run of `t_end` s.
fn noise(spec: &str, t_end: f64, dt: f64, sample: f64, method: Method) -> Vec<f64> {
    let yaml = format!("components:\n  n: {{kind: noise, {spec}}}\npens:\n  - {{id: n, signal: n}}\n");
    let cfg = RunConfig { t_end, dt, sample, method, ..RunConfig::default() };
    machine(&yaml).run(&cfg).unwrap().recording.column("n").unwrap()
}

#[test]
fn noise_is_seeded_band_limited_and_of_its_rms() {
    let spec = "rms: 0.2, bandwidth: 5, seed: 7";
    let a = noise(spec, 200.0, 1e-3, 0.01, Method::Rk4);
    let n = a.len() as f64;
    let mean = a.iter().sum::<f64>() / n;
    let rms = (a.iter().map(|x| x * x).sum::<f64>() / n).sqrt();
    // 2000 knots of Δ = 0.1 s: the rms is known to about 3 %, the mean to about 0.01.
    println!("noise: mean {mean:.4}, rms {rms:.4} (0.2 asked)");
    assert!(mean.abs() < 0.03 && (rms - 0.2).abs() < 0.02, "mean {mean}, rms {rms}");
    // Band-limited: no correlation beyond 4Δ = 0.4 s (40 samples); full correlation at 0.
    let corr = |lag: usize| a.iter().zip(&a[lag..]).map(|(x, y)| x * y).sum::<f64>() / (n - lag as f64) / (rms * rms);
    assert!(corr(40).abs() < 0.1 && corr(1) > 0.95, "{} {}", corr(40), corr(1));
    // Independent of the step, the method and the recorder; another seed, another noise.
    let b = noise(spec, 200.0, 3e-4, 0.01, Method::Dopri);
    let c = noise(spec, 200.0, 1e-3, 0.005, Method::Rk4);
    for k in 0..a.len() {
        assert_abs_diff_eq!(a[k], b[k], epsilon = 1e-12);
        assert_abs_diff_eq!(a[k], c[2 * k], epsilon = 1e-12);
    }
    let d = noise("rms: 0.2, bandwidth: 5, seed: 8", 200.0, 1e-3, 0.01, Method::Rk4);
    assert!(a.iter().zip(&d).filter(|(x, y)| (*x - *y).abs() > 0.05).count() > a.len() / 2);
}

/// A kind is its own file and its line in the registry: the quantizer was added so, and nothing
/// else in the sources names it. It is listed by `patchboard kinds`, builds, runs to its
/// equation, is computed inline by native code to the interpreter's bits, is drawn with its
/// wire, and refuses a bad field at its line.
#[test]
fn a_kind_is_one_file_and_one_line_of_the_registry() {
    let named: Vec<String> = ["patch", "engine", "plot", "diagnose", "cli"]
        .iter()
        .flat_map(|c| sources(&crate::support::root().join("crates").join(c).join("src")))
        .filter(|(_, text)| text.contains("quantizer"))
        .map(|(path, _)| path)
        .collect();
    assert_eq!(named, ["crates/engine/src/components/mod.rs", "crates/engine/src/components/quantizer.rs"]);

    let kinds = std::process::Command::new(env!("CARGO_BIN_EXE_patchboard")).arg("kinds").output().unwrap();
    assert!(String::from_utf8_lossy(&kinds.stdout).lines().any(|l| l.starts_with("quantizer ")));

    check("  out: {kind: quantizer, input: u, step: 0.25}", |u| 0.25 * (u / 0.25).round_ties_even());
    let yaml = "inputs:\n  u: {default: {ramp: [[0, -1], [2, 1]]}}\ncomponents:\n  u: {kind: command, input: u}\n  out: {kind: quantizer, input: u*0.9, step: 0.0078125}\npens:\n  - {id: out, signal: out}\n";
    let patch = patchboard_patch::Patch::parse(yaml, std::path::Path::new("adc.yaml")).unwrap();
    let build = |interpret| Machine::build(&patch, &BuildOptions { interpret, ..BuildOptions::default() }).unwrap();
    let (native, interpreted) = (build(false), build(true));
    // Native code computes it itself (the ramp it reads is called back for).
    assert!(native.program().is_native());
    assert_eq!(native.called_back(), [("u", "command")]);
    let cfg = RunConfig { t_end: 2.0, dt: 1e-3, sample: 1e-3, ..RunConfig::default() };
    let (a, b) = (native.run(&cfg).unwrap().recording, interpreted.run(&cfg).unwrap().recording);
    let bits =
        |r: &patchboard_engine::Recording| r.column("out").unwrap().iter().map(|y| y.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&a), bits(&b));
    assert!(a.column("out").unwrap().iter().all(|y| (y / 0.0078125).fract() == 0.0));

    let board = Board::of(&patch, None);
    assert!(board.wires.iter().any(|w| w.from == "u" && w.to == "out" && w.label.as_deref() == Some("0.9")));
    let part = board.parts.iter().find(|p| p.id == "out").unwrap();
    assert_eq!(
        (part.look.inside.as_deref(), part.look.lines.as_slice()),
        (Some("Q"), &["step 0.0078125".to_string()][..])
    );

    let bad =
        patchboard_patch::Patch::parse(&yaml.replace("0.0078125", "2"), std::path::Path::new("adc.yaml")).unwrap();
    let err = Machine::build(&bad, &BuildOptions::default()).unwrap_err().to_string();
    assert!(err.contains("adc.yaml:5") && err.contains("quantizer step of 2 is outside (0, 1]"), "{err}");
}

/// Every `.rs` file under `dir`, as (path from the repository's root, text).
fn sources(dir: &std::path::Path) -> Vec<(String, String)> {
    let root = crate::support::root();
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|x| x == "rs") {
                let rel = path.strip_prefix(&root).unwrap().to_string_lossy().into_owned();
                out.push((rel, std::fs::read_to_string(&path).unwrap()));
            }
        }
    }
    out.sort();
    out
}
