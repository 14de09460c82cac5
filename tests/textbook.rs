//! The classic problems of `examples/textbook/`, each against its closed form or an
//! independent integration of its equations written here (RK4 at a tenth of the patch's step,
//! in physical units), on both methods. Tolerances are in units of each pen's full scale and
//! say what bounds them.

use crate::support::root;
use patchboard_engine::{BuildOptions, Machine, Method, Run, RunConfig};
use patchboard_patch::Patch;
use std::f64::consts::PI;

fn textbook(name: &str) -> Machine {
    let patch = Patch::load(&root().join("examples/textbook").join(name)).unwrap_or_else(|d| panic!("{d}"));
    Machine::build(&patch, &BuildOptions::default()).unwrap_or_else(|d| panic!("{d}"))
}

fn run(m: &Machine, t_end: f64, method: Method) -> Run {
    m.run(&RunConfig { t_end, method, ..RunConfig::default() }).unwrap()
}

/// The largest |pen − f(t)| over a run, in units of the pen's full scale.
fn worst(run: &Run, pen: &str, f: impl Fn(usize, f64) -> f64) -> f64 {
    let rec = &run.recording;
    let i = rec.pen(pen).unwrap();
    let fs = rec.pens[i].full_scale;
    let v = rec.physical(i);
    rec.t.iter().enumerate().map(|(k, &t)| (v[k] - f(k, t)).abs() / fs).fold(0.0, f64::max)
}

/// An independent integration: classical RK4 of ẏ = f(y) at `dt`, sampled every 10 ms.
fn reference(f: impl Fn(&[f64]) -> Vec<f64>, y0: &[f64], t_end: f64, dt: f64) -> Vec<Vec<f64>> {
    let per_sample = (0.01 / dt).round() as usize;
    let steps = (t_end / dt).round() as usize;
    let mut y = y0.to_vec();
    let mut out = vec![y.clone()];
    let add = |y: &[f64], k: &[f64], c: f64| y.iter().zip(k).map(|(a, b)| a + c * b).collect::<Vec<_>>();
    for s in 1..=steps {
        let k1 = f(&y);
        let k2 = f(&add(&y, &k1, dt / 2.0));
        let k3 = f(&add(&y, &k2, dt / 2.0));
        let k4 = f(&add(&y, &k3, dt));
        for i in 0..y.len() {
            y[i] += dt / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
        if s % per_sample == 0 {
            out.push(y.clone());
        }
    }
    out
}

const METHODS: [Method; 2] = [Method::Rk4, Method::Dopri];

/// What each method is held to over these runs (units of full scale): RK4 at dt = 1 ms on
/// these time scales (ω ≤ π rad/s: (ω·dt)⁴ ≈ 10⁻¹¹ per radian) stays below 10⁻⁸ over tens of
/// radians; Dormand–Prince keeps each step within rtol = 10⁻⁸, and a few hundred steps add
/// up to at most 100·rtol.
fn tolerance(method: Method) -> f64 {
    match method {
        Method::Rk4 => 1e-8,
        Method::Dopri => 1e-6,
    }
}

#[test]
fn spring_mass_damper_step_response() {
    let (w, z, u) = (PI, 0.2, 0.5);
    let wd = w * (1.0f64 - z * z).sqrt();
    let x = |t: f64| u * (1.0 - (-z * w * t).exp() * ((wd * t).cos() + z / (1.0f64 - z * z).sqrt() * (wd * t).sin()));
    for method in METHODS {
        let e = worst(&run(&textbook("spring-mass-damper.yaml"), 10.0, method), "x", |_, t| x(t));
        println!("spring–mass–damper, {method}: {e:.1e} of full scale");
        assert!(e < tolerance(method), "{method}: {e:e}");
    }
}

/// The worked example of docs/scaling.md: the physical units in, the physical units out.
#[test]
fn a_mass_on_a_spring_scaled_from_its_physical_units() {
    let (m, c, k, f, t0): (f64, f64, f64, f64, f64) = (2.0, 0.8, 50.0, 10.0, 0.5);
    let (w, z) = ((k / m).sqrt(), c / (2.0 * (k * m).sqrt()));
    let wd = w * (1.0 - z * z).sqrt();
    let x = |t: f64| {
        let s = (t - t0).max(0.0);
        f / k * (1.0 - (-z * w * s).exp() * ((wd * s).cos() + z / (1.0f64 - z * z).sqrt() * (wd * s).sin()))
    };
    let v = |t: f64| {
        let s = (t - t0).max(0.0);
        f / k * w / (1.0f64 - z * z).sqrt() * (-z * w * s).exp() * (wd * s).sin()
    };
    for method in METHODS {
        let r = run(&textbook("spring-mass-damper-si.yaml"), 10.0, method);
        let (ex, ev) = (worst(&r, "x", |_, t| x(t)), worst(&r, "v", |_, t| v(t)));
        println!("mass on a spring, {method}: x {ex:.1e}, ẋ {ev:.1e} of full scale");
        assert!(ex < tolerance(method) && ev < tolerance(method), "{method}: {ex:e}, {ev:e}");
    }
}

/// The heated block with its heater held on (a setpoint above where the run reaches): the
/// block's T = Ta + (P/G)(1 − e^(−t/τ)), τ = C/G = 100 s, and the sensor's first-order lag of
/// it (τ_s = 2 s), through the relay and switch the thermostat drives, on a time scale of 0.1.
#[test]
fn a_heated_block_warms_as_its_closed_form_says() {
    let (ta, rise, tau, tau_s) = (20.0, 80.0, 100.0, 2.0);
    let t = |t: f64| ta + rise * (1.0 - (-t / tau).exp());
    let ts = |t: f64| ta + rise * (1.0 - (tau * (-t / tau).exp() - tau_s * (-t / tau_s).exp()) / (tau - tau_s));
    for method in METHODS {
        let mut m = textbook("thermostat.yaml");
        m.set("sp", patchboard_patch::InputValue::Number(95.0)).unwrap();
        let r = run(&m, 250.0, method);
        let (et, es) = (worst(&r, "T", |_, s| t(s)), worst(&r, "Ts", |_, s| ts(s)));
        println!("heated block, {method}: T {et:.1e}, Ts {es:.1e} of full scale");
        assert!(et < tolerance(method) && es < tolerance(method), "{method}: {et:e}, {es:e}");
        let heater = r.recording.physical(r.recording.pen("heater").unwrap());
        assert!(heater.iter().all(|&h| h == 400.0), "the heater stays on below the setpoint");
    }
}

/// The driven pendulum a newcomer patched from the docs (a 5 N·m step at 0.5 s, from rest; the
/// sine generator on θ's 120° scale) against θ̈ = −(g/L)·sin θ − c·θ̇ + u/(mL²) integrated
/// here from the step on (before it nothing moves).
#[test]
fn a_driven_pendulum_against_an_independent_integration() {
    let f = |y: &[f64]| vec![y[1], -9.81 * y[0].sin() - 0.5 * y[1] + 5.0];
    let r = reference(f, &[0.0, 0.0], 14.5, 1e-4);
    let at = |k: usize, i: usize| if k < 50 { 0.0 } else { r[k - 50][i] };
    for method in METHODS {
        let run = run(&textbook("pendulum-driven.yaml"), 15.0, method);
        let eth = worst(&run, "theta", |k, _| at(k, 0).to_degrees());
        let ew = worst(&run, "theta_dot", |k, _| at(k, 1));
        println!("driven pendulum, {method}: θ {eth:.1e}, θ̇ {ew:.1e} of full scale");
        assert!(eth < tolerance(method) && ew < tolerance(method), "{method}: {eth:e} {ew:e}");
    }
}

/// The quarter car a newcomer patched (a 5 cm road ramp from 0.5 s to 0.55 s under a 300 kg
/// body on a 40 kg wheel) against its equations integrated here, time a state (the road is a
/// ramp in it). The wheel hops at 74 rad/s, 24 times faster than the other problems here, so
/// both integrate at a quarter of a millisecond.
#[test]
fn a_quarter_car_against_an_independent_integration() {
    let road = |t: f64| (0.05 * (t - 0.5) / 0.05).clamp(0.0, 0.05);
    let f = move |y: &[f64]| {
        let (d, rate) = (y[1] - y[3], y[2] - y[4]);
        let force = 20_000.0 * d + 1_500.0 * rate;
        vec![1.0, y[2], -force / 300.0, y[4], (force - 200_000.0 * (y[3] - road(y[0]))) / 40.0]
    };
    let r = reference(f, &[0.0; 5], 4.0, 2.5e-5);
    let m = textbook("quarter-car.yaml");
    for method in METHODS {
        let run = m.run(&RunConfig { t_end: 4.0, dt: 2.5e-4, method, ..RunConfig::default() }).unwrap();
        let zs = worst(&run, "z_s", |k, _| r[k][1]);
        let zu = worst(&run, "z_u", |k, _| r[k][3]);
        let travel = worst(&run, "travel", |k, _| r[k][1] - r[k][3]);
        println!("quarter car, {method}: z_s {zs:.1e}, z_u {zu:.1e}, travel {travel:.1e} of full scale");
        assert!(zs.max(zu).max(travel) < tolerance(method), "{method}: {zs:e} {zu:e} {travel:e}");
    }
}

#[test]
fn van_der_pol_against_an_independent_integration() {
    let f = |y: &[f64]| vec![y[1], (1.0 - y[0] * y[0]) * y[1] - y[0]];
    let r = reference(f, &[2.0, 0.0], 20.0, 1e-4);
    for method in METHODS {
        let run = run(&textbook("van-der-pol.yaml"), 20.0, method);
        let (ex, ev) = (worst(&run, "x", |k, _| r[k][0]), worst(&run, "v", |k, _| r[k][1]));
        println!("Van der Pol, {method}: x {ex:.1e}, ẋ {ev:.1e} of full scale");
        assert!(ex < tolerance(method) && ev < tolerance(method), "{method}: {ex:e} {ev:e}");
    }
}

#[test]
fn lorenz_against_an_independent_integration_while_it_is_predictable() {
    let (s, r, b) = (10.0, 28.0, 8.0 / 3.0);
    let f = |y: &[f64]| vec![s * (y[1] - y[0]), y[0] * (r - y[2]) - y[1], y[0] * y[1] - b * y[2]];
    let reference = reference(f, &[1.0, 1.0, 1.0], 5.0, 1e-4);
    for method in METHODS {
        let run = run(&textbook("lorenz.yaml"), 5.0, method);
        let e = ["x", "y", "z"]
            .iter()
            .enumerate()
            .map(|(i, pen)| worst(&run, pen, |k, _| reference[k][i]))
            .fold(0.0, f64::max);
        println!("Lorenz, {method}, first 5 s: {e:.1e} of full scale");
        // The largest Lyapunov exponent, 0.9/s, amplifies an error about 90 times by 5 s;
        // past ~20 s any two integrations part.
        assert!(e < 100.0 * tolerance(method), "{method}: {e:e}");
    }
}

#[test]
fn predator_prey_keeps_its_invariant() {
    let f = |y: &[f64]| vec![y[0] - y[0] * y[1], y[0] * y[1] - y[1]];
    let r = reference(f, &[1.5, 0.5], 20.0, 1e-4);
    let v = |x: f64, y: f64| x - x.ln() + y - y.ln();
    let v0 = v(1.5, 0.5);
    for method in METHODS {
        let run = run(&textbook("predator-prey.yaml"), 20.0, method);
        let (ex, ey) = (worst(&run, "prey", |k, _| r[k][0]), worst(&run, "predators", |k, _| r[k][1]));
        let rec = &run.recording;
        let (x, y) = (rec.column("prey").unwrap(), rec.column("predators").unwrap());
        let drift = x.iter().zip(&y).map(|(x, y)| (v(*x, *y) - v0).abs()).fold(0.0, f64::max);
        println!("predator–prey, {method}: prey {ex:.1e}, predators {ey:.1e}, V drifts {drift:.1e}");
        let tol = tolerance(method);
        assert!(ex < tol && ey < tol && drift < tol, "{method}: {ex:e} {ey:e} {drift:e}");
    }
}

/// The arithmetic–geometric mean.
fn agm(mut a: f64, mut b: f64) -> f64 {
    while (a - b).abs() > 1e-15 * a {
        (a, b) = (0.5 * (a + b), (a * b).sqrt());
    }
    a
}

#[test]
fn pendulum_swings_with_its_exact_large_amplitude_period() {
    // T = 2π/(ω₀·AGM(1, cos 60°)); it passes the bottom at T/4, 3T/4, …
    let period = 2.0 * PI / (PI * agm(1.0, (PI / 3.0).cos()));
    let f = |y: &[f64]| vec![y[1], -PI * PI * y[0].sin()];
    let r = reference(f, &[2.0 * PI / 3.0, 0.0], 10.0, 1e-4);
    for method in METHODS {
        let run = run(&textbook("pendulum.yaml"), 10.0, method);
        let crossings: Vec<f64> = run.events.iter().filter(|e| e.component == "bottom").map(|e| e.t).collect();
        let timing =
            crossings.iter().enumerate().map(|(k, t)| (t - (k as f64 + 0.5) * period / 2.0).abs()).fold(0.0, f64::max);
        let e = worst(&run, "theta", |k, _| r[k][0].to_degrees());
        println!("pendulum, {method}: T = {period:.9} s, bottom crossings {timing:.1e} s, θ {e:.1e} of full scale");
        assert_eq!(crossings.len(), (10.0 / (period / 2.0) - 0.5).floor() as usize + 1);
        // The crossings (s) against the same bound: Θ moves at 1.7 full scales per second there.
        assert!(timing < tolerance(method) && e < tolerance(method), "{method}: {timing:e} {e:e}");
    }
}

#[test]
fn the_relay_triangle_and_the_bouncing_ball_are_held_to_their_closed_forms() {
    // Their tests are the engine's event tests (tests/engine/events.rs); here, that both run
    // clean on both methods: no lamp, and the ball's first impact at √(2/g).
    for method in METHODS {
        let tri = run(&textbook("triangle.yaml"), 20.0, method);
        assert!(tri.overloads.is_empty() && tri.chattered.is_none());
        let ball = run(&textbook("bouncing-ball.yaml"), 3.0, method);
        let first = ball.events.iter().find(|e| e.component == "contact").unwrap();
        assert!((first.t - (2.0f64 / 9.81).sqrt()).abs() < 1e-9, "{method}: {}", first.t);
        assert!(ball.overloads.is_empty(), "{:?}", ball.overloads);
    }
}

fn patchboard(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_patchboard")).args(args).current_dir(root()).output().unwrap()
}

#[test]
fn repetitive_operation_from_the_command_line() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("lag.csv");
    let out = patchboard(&[
        "run",
        "examples/textbook/lag.yaml",
        "--rep-op",
        "3",
        "--op-time",
        "2",
        "--step",
        "u=0.2,0.5,0.8",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,x#1,x#2,x#3"));
    for line in lines {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        for (k, u) in [0.2, 0.5, 0.8].into_iter().enumerate() {
            assert!((v[k + 1] - u * (1.0 - (-2.0 * v[0]).exp())).abs() < 1e-9, "{line}");
        }
    }
    let bad = patchboard(&["run", "examples/textbook/lag.yaml", "--rep-op", "3", "--op-time", "2", "--step", "u=1,2"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("one value per repetition"));
}

#[test]
fn a_diverged_run_exits_1_and_a_silent_one_says_why() {
    let dir = tempfile::tempdir().unwrap();
    let diverging = dir.path().join("diverging.yaml");
    std::fs::write(
        &diverging,
        "components:\n  x: {kind: integrator, inputs: [x*-10], ic: -1}\npens:\n  - {id: x, signal: x}\n",
    )
    .unwrap();
    let out = patchboard(&["run", diverging.to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}");
    assert!(stdout.contains("diverged at t = 2.76") && stdout.contains("steps taken: 1.000e-3 s"), "{stdout}");
    let silent = dir.path().join("silent.yaml");
    std::fs::write(&silent, "components:\n  z: {kind: integrator, inputs: [z]}\npens:\n  - {id: z, signal: z}\n")
        .unwrap();
    let out = patchboard(&["run", silent.to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success() && stdout.contains("every pen stays at 0: is an IC or an input missing?"), "{stdout}");
}
