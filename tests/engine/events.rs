//! Every discrete change located: whole patches whose switches decide the answer, against
//! their closed forms, on both methods and at any recorder interval.

use crate::support::root;
use patchboard_engine::{BuildOptions, Machine, Method, Run, RunConfig};
use patchboard_patch::Patch;

fn textbook(name: &str) -> Machine {
    let patch = Patch::load(&root().join("examples/textbook").join(name)).unwrap_or_else(|d| panic!("{d}"));
    Machine::build(&patch, &BuildOptions::default()).unwrap_or_else(|d| panic!("{d}"))
}

/// The relay triangle: x rises at `rate` from 0 to 0.8, then runs between ±0.8, period 3.2/rate.
fn triangle(t: f64, rate: f64) -> f64 {
    let (t0, period) = (0.8 / rate, 3.2 / rate);
    if t <= t0 {
        return rate * t;
    }
    let s = (t - t0) % period;
    if s < period / 2.0 {
        0.8 - rate * s
    } else {
        -0.8 + rate * (s - period / 2.0)
    }
}

#[test]
fn relay_triangle_generator_keeps_its_peak_and_period() {
    let m = textbook("triangle.yaml");
    let rate = 0.7;
    let (t0, period) = (0.8 / rate, 3.2 / rate);
    for method in [Method::Rk4, Method::Dopri] {
        for (dt, sample) in [(1e-3, 0.01), (1e-3, 0.0173), (7e-3, 0.1), (2.3e-3, 0.001)] {
            let cfg = RunConfig { t_end: 20.0, dt, sample, method, ..RunConfig::default() };
            let run = m.run(&cfg).unwrap();
            let rec = &run.recording;
            let (x, peak) = (rec.column("x").unwrap(), rec.column("peak").unwrap());
            let wave = rec.t.iter().zip(&x).map(|(&t, x)| (x - triangle(t, rate)).abs()).fold(0.0, f64::max);
            // The peak reader holds each positive peak from the first reversal on.
            let peaks = rec
                .t
                .iter()
                .zip(&peak)
                .filter(|(&t, _)| t > t0 + 1e-9 && ((t - t0) % period) < period / 2.0 - 1e-9)
                .map(|(_, p)| (p - 0.8).abs())
                .fold(0.0, f64::max);
            let flips: Vec<f64> = run.events.iter().filter(|e| e.component == "r").map(|e| e.t).collect();
            let timing =
                flips.iter().enumerate().map(|(k, t)| (t - (t0 + k as f64 * period / 2.0)).abs()).fold(0.0, f64::max);
            println!("triangle, {method} dt = {dt}, sample {sample}: wave {wave:.1e}, peak {peaks:.1e}, reversals {timing:.1e} s");
            assert_eq!(flips.len(), 9, "{flips:?}");
            assert!(wave < 1e-6 && peaks < 1e-6 && timing < 1e-6, "{method} dt {dt}: {wave:e} {peaks:e} {timing:e}");
        }
    }
}

/// One bounce of the ball of `bouncing-ball.yaml`, in closed form: impact, apex (time and height).
#[derive(Debug, Clone, Copy)]
pub struct Bounce {
    pub impact: f64,
    pub apex_t: f64,
    pub apex_h: f64,
}

/// The exact bounces while they last: flight under g; in contact h'' = −g − k·h − c·h'
/// (k = 400, c = 4), so z = h + g/k is a damped oscillation from z = g/k, z' = −v_in,
/// and the ball leaves when z returns to g/k (found by bisection on the closed form).
pub fn bounces(n: usize) -> Vec<Bounce> {
    let (g, k, c, h0): (f64, f64, f64, f64) = (9.81, 400.0, 4.0, 1.0);
    let (sigma, wd) = (c / 2.0, (k - c * c / 4.0f64).sqrt());
    let mut out = Vec::new();
    let mut impact = (2.0 * h0 / g).sqrt();
    let mut v_in = g * impact;
    while out.len() < n {
        let (a, b) = (g / k, (-v_in + sigma * g / k) / wd);
        let z = |s: f64| (-sigma * s).exp() * (a * (wd * s).cos() + b * (wd * s).sin());
        let dz = |s: f64| {
            (-sigma * s).exp() * ((b * wd - sigma * a) * (wd * s).cos() - (a * wd + sigma * b) * (wd * s).sin())
        };
        // z − g/k: negative right after the impact, back to zero when the ball leaves.
        let (mut lo, mut hi) = (1e-6, 1e-6);
        while z(hi) - a < 0.0 {
            lo = hi;
            hi += 1e-4;
            assert!(hi < 1.0, "the ball came to rest");
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if z(mid) - a < 0.0 {
                lo = mid
            } else {
                hi = mid
            }
        }
        let (exit, v_out) = (impact + hi, dz(hi));
        out.push(Bounce { impact, apex_t: exit + v_out / g, apex_h: v_out * v_out / (2.0 * g) });
        impact = exit + 2.0 * v_out / g;
        v_in = v_out;
    }
    out
}

/// The largest errors of a run against the first four bounces (the fifth comes to rest on the
/// spring): impact times (s) and the first three apex heights (machine units: m of the 1 m
/// full scale), from the comparator's located flips and the apex reader's held values.
pub fn ball_errors(run: &Run) -> (f64, f64) {
    let exact = bounces(4);
    let impacts: Vec<f64> =
        run.events.iter().filter(|e| e.component == "contact" && e.value == 1.0).map(|e| e.t).collect();
    assert!(impacts.len() >= 4, "{impacts:?}");
    let t_err = exact.iter().take(4).zip(&impacts).map(|(b, t)| (b.impact - t).abs()).fold(0.0, f64::max);
    let rec = &run.recording;
    let apex = rec.column("apex").unwrap();
    let mut h_err: f64 = 0.0;
    for w in exact.windows(2).take(3) {
        // Between an apex and the next impact the reader holds that apex.
        let held: Vec<f64> = rec
            .t
            .iter()
            .zip(&apex)
            .filter(|(&t, _)| t > w[0].apex_t + 1e-6 && t < w[1].impact)
            .map(|(_, a)| *a)
            .collect();
        assert!(!held.is_empty());
        h_err = held.iter().map(|a| (a - w[0].apex_h).abs()).fold(h_err, f64::max);
    }
    (t_err, h_err)
}

#[test]
fn bouncing_ball_by_default_matches_its_closed_form() {
    let m = textbook("bouncing-ball.yaml");
    // By default: no method chosen (RK4 stepping to every located event), dt = 1 ms.
    for sample in [0.01, 0.0137, 0.001] {
        let run = m.run(&RunConfig { t_end: 3.0, sample, ..RunConfig::default() }).unwrap();
        let (t_err, h_err) = ball_errors(&run);
        println!(
            "bouncing ball, default (rk4 dt = 1 ms), sample {sample}: impacts {t_err:.2e} s, apexes {h_err:.2e} m"
        );
        assert!(t_err < 1e-4 && h_err < 1e-4, "{t_err:e} {h_err:e}");
        assert!(run.overloads.is_empty(), "{:?}", run.overloads);
    }
    let run = m.run(&RunConfig { t_end: 3.0, method: Method::Dopri, ..RunConfig::default() }).unwrap();
    let (t_err, h_err) = ball_errors(&run);
    println!("bouncing ball, dopri (rtol 1e-8): impacts {t_err:.2e} s, apexes {h_err:.2e} m, {} steps", run.steps);
    assert!(t_err < 1e-6 && h_err < 1e-6, "{t_err:e} {h_err:e}");
}

#[test]
fn bouncing_ball_converges_at_fourth_order_by_default() {
    let m = textbook("bouncing-ball.yaml");
    let dts = [4e-3, 2e-3, 1e-3, 5e-4];
    let errors: Vec<f64> = dts
        .iter()
        .map(|&dt| {
            let run = m.run(&RunConfig { t_end: 3.0, dt, sample: 0.001, ..RunConfig::default() }).unwrap();
            let (t_err, h_err) = ball_errors(&run);
            t_err.max(h_err)
        })
        .collect();
    let orders: Vec<f64> = errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
    println!("bouncing ball, rk4: errors {errors:?} at dt {dts:?}; orders {orders:.2?}");
    // RK4 with every event located and stepped to keeps its fourth order.
    assert!(orders.iter().all(|&p| p > 3.5), "{orders:?}");
}

#[test]
fn a_track_hold_released_by_a_comparator_holds_the_value_at_the_located_instant() {
    // x = 0.1·t (an inverting integrator of −0.1); the comparator's output turns negative when
    // x passes 0.05037, at t = 0.5037 s, and releases the track-hold. It must hold 0.05037 —
    // not x at the start or the end of the step that saw the flip (0.05 or 0.0504 at dt = 4 ms)
    // — on both methods, whatever the step and the recorder interval.
    let yaml = "components:\n  one: {kind: constant, value: -0.1}\n  x: {kind: integrator, inputs: [one]}\n  lvl: {kind: constant, value: 0.05037}\n  c: {kind: comparator, inputs: [lvl, x*-1]}\n  h: {kind: track_hold, input: x, control: c}\npens:\n  - {id: x, signal: x}\n  - {id: h, signal: h}\n";
    let m = crate::support::machine(yaml);
    for method in [Method::Rk4, Method::Dopri] {
        for (dt, sample) in [(4e-3, 0.01), (1e-3, 0.05), (7e-3, 0.003)] {
            let run = m.run(&RunConfig { t_end: 1.0, dt, sample, method, ..RunConfig::default() }).unwrap();
            let rec = &run.recording;
            let flip: Vec<f64> = run.events.iter().filter(|e| e.component == "c").map(|e| e.t).collect();
            assert_eq!(flip.len(), 1, "{flip:?}");
            assert!((flip[0] - 0.5037).abs() < 1e-9, "{method} dt {dt}: the flip at {}", flip[0]);
            let held = rec.t.iter().zip(rec.column("h").unwrap()).filter(|(&t, _)| t > 0.51).map(|(_, h)| h);
            for h in held {
                assert!((h - 0.05037).abs() < 1e-10, "{method} dt {dt} sample {sample}: holds {h}");
            }
        }
    }
}

/// At dt = 0.5 ms the rudder rate, resting at nought, is interpolated across the step in which
/// the spool leaves the dead band by a cubic that dips 10⁻²⁵ below nought just after the step's
/// start: a crossing of the rate's comparator that RK4's own solution never makes. It is
/// sought again on RK4's solution, so the step does not chatter (it did: 64 phantom changes,
/// then the step finished unlocated) and the valve's comparator turns where the spool leaves
/// the band, at 1/30 s (z = 0.05 at ż = 1.5/s).
#[test]
fn a_crossing_only_the_interpolant_makes_is_no_change() {
    let patch = Patch::load(&crate::support::patches().join("fig4-baseline.yaml")).unwrap();
    let m = Machine::build(&patch, &BuildOptions::default()).unwrap();
    let run = m.run(&RunConfig { t_end: 0.04, dt: 5e-4, sample: 0.01, ..RunConfig::default() }).unwrap();
    assert_eq!(run.chattered, None);
    let valve = run.events.iter().find(|e| e.component == "cmp_z").expect("the valve opens");
    assert!((valve.t - 1.0 / 30.0).abs() < 1e-9, "{}", valve.t);
}
