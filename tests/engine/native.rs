//! Native code against the interpreter, and live settings against a fresh build: the same
//! numbers, to the bit, on every patch of the project and on both methods.

use crate::support::{load, patches, root};
use patchboard_engine::{BuildOptions, Machine, Method, PotMode, Run, RunConfig};
use patchboard_patch::{InputValue, Patch, TimeFunction};
use std::path::PathBuf;

fn both(patch: &Patch, pots: PotMode) -> (Machine, Machine) {
    let native = Machine::build(patch, &BuildOptions { pots, interpret: false, ..BuildOptions::default() }).unwrap();
    let interpreted =
        Machine::build(patch, &BuildOptions { pots, interpret: true, ..BuildOptions::default() }).unwrap();
    assert!(!interpreted.program().is_native());
    // The one decision, and its reason: asked for here; native otherwise, with no reason.
    assert_eq!(interpreted.program().interpreted(), Some("the build asked for the interpreter"));
    if std::env::var_os("PATCHBOARD_INTERPRET").is_none() {
        assert!(native.program().is_native() && native.program().interpreted().is_none());
    }
    (native, interpreted)
}

/// Every sample of every pen equal (`==`: the sign of an exact zero may differ, see
/// `jit/layout.rs`), and the same steps and events.
fn same(what: &str, a: &Run, b: &Run) {
    assert_eq!(a.recording.t, b.recording.t, "{what}: sample times");
    for (i, (x, y)) in a.recording.traces.iter().zip(&b.recording.traces).enumerate() {
        let pen = &a.recording.pens[i].id;
        for (k, (p, q)) in x.iter().zip(y).enumerate() {
            assert!(p == q, "{what}: pen {pen} at sample {k}: {p:e} native, {q:e} interpreted");
        }
    }
    assert_eq!((a.steps, a.events.len()), (b.steps, b.events.len()), "{what}: steps and events");
    assert_eq!(a.overloads, b.overloads, "{what}: lamps");
}

/// A patch, the mods on it (relative to `patches/`) and its settings.
type Case = (PathBuf, Vec<&'static str>, Vec<(&'static str, &'static str)>);

#[test]
fn native_code_agrees_with_the_interpreter_to_the_bit() {
    let cases: Vec<Case> = vec![
        (patches().join("fig4-baseline.yaml"), vec![], vec![]),
        (patches().join("fig4-baseline.yaml"), vec!["mods/frictionless.yaml"], vec![("theta0", "10")]),
        (patches().join("fig4-baseline.yaml"), vec!["mods/fig10-viscous-damping.yaml"], vec![("a33", "0.005")]),
        (patches().join("fig4-baseline.yaml"), vec!["mods/fig16-still-water-drag.yaml"], vec![("speed_ratio", "0.6")]),
        (patches().join("fig4-as-communicated.yaml"), vec![], vec![]),
        (root().join("examples/oscillator.yaml"), vec![], vec![]),
        (root().join("examples/course-keeping/gear.yaml"), vec![], vec![]),
        (root().join("examples/course-keeping/ideal.yaml"), vec!["../examples/course-keeping/sampled.yaml"], vec![]),
    ];
    let mut cases = cases;
    for entry in std::fs::read_dir(root().join("examples/textbook")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "yaml") {
            cases.push((path, vec![], vec![]));
        }
    }
    for (path, mods, sets) in cases {
        let mods: Vec<PathBuf> = mods.iter().map(|m| patches().join(m)).collect();
        let sets: Vec<(String, String)> = sets.iter().map(|(a, b)| (a.to_string(), b.to_string())).collect();
        let patch = load(&path, &mods, &sets);
        for pots in [PotMode::Settings, PotMode::Computed] {
            let (native, interpreted) = both(&patch, pots);
            assert!(native.program().is_native(), "{}: this host runs native code", path.display());
            for method in [Method::Rk4, Method::Dopri] {
                let cfg = RunConfig { t_end: 3.0, dt: 5e-4, method, ..RunConfig::default() };
                let what = format!("{} {:?} {pots:?} {method}", path.display(), mods);
                same(&what, &native.run(&cfg).unwrap(), &interpreted.run(&cfg).unwrap());
            }
        }
    }
}

/// Every kind native code calls back for or decides itself, in one patch: the delay, backlash,
/// noise, selectors, gates, flip-flop, log/exp/tanh and the integrators' IC and HOLD modes.
const EVERY_NEW_KIND: &str = "components:
  n: {kind: noise, rms: 0.2, bandwidth: 3, seed: 4}
  c1: {kind: comparator, inputs: [x, n]}
  c2: {kind: comparator, input: y}
  both: {kind: and, inputs: [c1, c2]}
  any: {kind: or, inputs: [c1, -c2]}
  no: {kind: not, input: any}
  ff: {kind: flip_flop, set: both, reset: no, initial: 1}
  d: {kind: delay, input: x, delay: 0.3}
  b: {kind: backlash, input: d, width: 0.2}
  hi: {kind: max, inputs: [b, n]}
  lo: {kind: min, inputs: [hi, y*0.5]}
  l: {kind: function, function: log, input: hi}
  e: {kind: function, function: exp, decades: 2, input: lo}
  th: {kind: function, function: tanh, gain: 3, input: y}
  wrap: {kind: sin, input: n*10, full_scale_deg: 90}
  reset: {kind: comparator, inputs: [z, n*-1, lo*0.1]}
  z: {kind: integrator, inputs: [th, e*0.1], ic_input: n, ic_control: reset, hold: ff}
  y: {kind: integrator, inputs: [x*3], ic: 0.5}
  x: {kind: integrator, inputs: [y*-3, d, l*0.01]}
pens:
  - {id: z, signal: z}
  - {id: x, signal: x}
  - {id: ff, signal: ff}
  - {id: e, signal: e}
";

#[test]
fn native_code_agrees_on_the_new_kinds() {
    let patch = Patch::parse(EVERY_NEW_KIND, &root().join("every-kind.yaml")).unwrap();
    let (native, interpreted) = both(&patch, PotMode::Settings);
    assert!(native.program().is_native());
    for method in [Method::Rk4, Method::Dopri] {
        let cfg = RunConfig { t_end: 6.0, dt: 1e-3, method, ..RunConfig::default() };
        let (a, b) = (native.run(&cfg).unwrap(), interpreted.run(&cfg).unwrap());
        assert!(a.events.len() > 10, "{method}: the modes change: {}", a.events.len());
        assert!(a.overloads.iter().any(|o| o.component == "wrap" && o.range.is_some()), "{:?}", a.overloads);
        same(&format!("every new kind, {method}"), &a, &b);
    }
}

/// A live setting gives what building the patch with that value gives, natively and
/// interpreted, without new native code when the shape stays.
#[test]
fn live_settings_match_a_fresh_build() {
    let base = load(&patches().join("fig4-baseline.yaml"), &[patches().join("hypotheses/rate_damping.yaml")], &[]);
    let cfg = RunConfig { t_end: 4.0, dt: 5e-4, ..RunConfig::default() };
    let order = TimeFunction::Steps(vec![(0.5, -20.0), (3.0, 5.0)]);
    for interpret in [false, true] {
        let options = BuildOptions { pots: PotMode::Settings, interpret, ..BuildOptions::default() };
        let mut live = Machine::build(&base, &options).unwrap();
        live.set_many([
            ("rd_c", InputValue::Number(9.0e4)),
            ("speed_ratio", InputValue::Number(0.6)),
            ("theta0", InputValue::Signal(order.clone())),
            ("pot10", InputValue::Number(0.4041)),
            ("K6", InputValue::Number(0.02)),
        ])
        .unwrap();
        let mut fresh = base.clone();
        fresh.set("rd_c", "9.0e4").unwrap();
        fresh.set("speed_ratio", "0.6").unwrap();
        fresh.set("theta0", "{steps: [[0.5, -20.0], [3.0, 5.0]]}").unwrap();
        fresh.set("K6", "0.02").unwrap();
        fresh.component_mut("pot10").unwrap().set_field(
            patchboard_patch::yaml::parse("setting", &std::sync::Arc::new(PathBuf::from("k"))).unwrap(),
            patchboard_patch::yaml::parse("0.4041", &std::sync::Arc::new(PathBuf::from("v"))).unwrap(),
        );
        let fresh = Machine::build(&fresh, &options).unwrap();
        same(&format!("live settings (interpret: {interpret})"), &live.run(&cfg).unwrap(), &fresh.run(&cfg).unwrap());
        assert_eq!(live.program().is_native(), !interpret);
        // Refused settings leave the machine as it was, and say why.
        let before = live.run(&cfg).unwrap();
        let e = live
            .set_many([("speed_ratio", InputValue::Number(1.5)), ("spead_ratio", InputValue::Number(1.0))])
            .unwrap_err()
            .to_string();
        assert!(e.contains("pot_v") && e.contains("outside [0, 1]"), "{e}");
        assert!(e.contains("did you mean `speed_ratio`?"), "{e}");
        same("after a refused setting", &live.run(&cfg).unwrap(), &before);
    }
}

/// A parameter set live moves every parameter derived from it, as `--set` does.
#[test]
fn a_live_parameter_moves_its_dependents() {
    let patch = load(&patches().join("fig4-baseline.yaml"), &[], &[]);
    let mut m = Machine::build(&patch, &BuildOptions::default()).unwrap();
    let s_a = m.parameter("S_a").unwrap();
    m.set("W", InputValue::Number(30000.0)).unwrap();
    assert_eq!(m.parameter("S_a"), Some(s_a + 5000.0));
    let with_pots = |m: &Machine| m.pot_settings().into_iter().find(|(id, _)| id == "pot19").unwrap().1;
    let computed = Machine::build(&patch, &BuildOptions { pots: PotMode::Computed, ..BuildOptions::default() });
    let mut computed = computed.unwrap();
    let before = with_pots(&computed);
    computed.set("W", InputValue::Number(30000.0)).unwrap();
    assert!((with_pots(&computed) - 30000.0 / (s_a + 5000.0)).abs() < 1e-15, "pot19 = W/S_a follows W");
    assert!(with_pots(&computed) != before);
}

/// Native code compiled in the background (`BuildOptions::background`, as the command line
/// builds): the run starts interpreted and changes over to native code once it is made,
/// wherever in the run that falls, and the recording is the same to the bit as a build that
/// waited for the compile, and as the interpreter's.
#[test]
fn a_run_that_changes_over_to_native_code_mid_way_is_the_same_to_the_bit() {
    let patch = load(&patches().join("fig4-baseline.yaml"), &[], &[]);
    let cfg = RunConfig { t_end: 20.0, dt: 5e-4, ..RunConfig::default() };
    let waited = Machine::build(&patch, &BuildOptions::default()).unwrap().run(&cfg).unwrap();
    for _ in 0..3 {
        let options = BuildOptions { background: true, ..BuildOptions::default() };
        let machine = Machine::build(&patch, &options).unwrap();
        same("in the background", &machine.run(&cfg).unwrap(), &waited);
        if std::env::var_os("PATCHBOARD_INTERPRET").is_none() {
            assert!(machine.program().is_native(), "the code is made in the end");
        }
    }
}

/// Native code takes the plain steps between two instants with work in one call (`pb_run`,
/// each step a call of `pb_step`): the same as the interpreter's steps one by one — every
/// sample, the count of steps, the smallest and largest, the lamps, the peaks, and the very step
/// where the budget of steps runs out — with samples at every step, at irregular instants and
/// every 10 ms, on a time-scaled patch, on one with switches and stops, and on a time-scaled one
/// driven by a ramp whose breakpoints fall between grid points (each landed on, the runs of
/// plain steps between them on the ramp's pieces).
#[test]
fn plain_steps_in_one_native_call_are_the_steps_one_by_one() {
    let instants: std::sync::Arc<[f64]> = (0..300).map(|k| 0.37 * k as f64 + 0.013 * (k % 7) as f64).collect();
    let ramp = ("u", "{ramp: [[0.0505, 0], [0.2003, 0.1], [0.4507, -0.1], [0.8001, 0.05]]}");
    // Each patch, its settings, how long it runs, and whether it takes more steps than its
    // grid's (a located switch, a command's breakpoint landed on).
    let patches = [
        (root().join("examples/textbook/lorenz.yaml"), None, 4.0, false),
        (patches().join("fig4-baseline.yaml"), None, 6.0, true),
        (root().join("examples/silverbox/silverbox.yaml"), Some(ramp), 1.0, true),
    ];
    for (path, set, t_end, more) in patches {
        let sets: Vec<(String, String)> = set.iter().map(|(a, b)| (a.to_string(), b.to_string())).collect();
        let (native, interpreted) = both(&load(&path, &[], &sets), PotMode::Computed);
        let base = RunConfig { t_end, dt: 1e-3, sample: 0.01, ..RunConfig::default() };
        // Room for the grid's steps and two more.
        let budget = (t_end / 1e-3) as usize + 2;
        let cases = [
            ("every 10 ms", base.clone()),
            ("every step", RunConfig { sample: 1e-3, ..base.clone() }),
            ("at recorded instants", RunConfig { instants: Some(instants.clone()), ..base.clone() }),
            ("peaks kept", RunConfig { peaks: true, ..base.clone() }),
            ("out of steps", RunConfig { max_steps: budget, ..base.clone() }),
        ];
        for (case, cfg) in cases {
            let what = format!("{} {case}", path.display());
            match (native.run(&cfg), interpreted.run(&cfg)) {
                (Ok(a), Ok(b)) => {
                    same(&what, &a, &b);
                    assert_eq!((a.h_min, a.h_max), (b.h_min, b.h_max), "{what}: smallest and largest step");
                    assert_eq!(a.peaks, b.peaks, "{what}: peaks");
                    assert!(a.steps >= (t_end / 1e-3) as usize, "{what}: {} steps", a.steps);
                }
                (Err(a), Err(b)) => assert_eq!(a, b, "{what}"),
                (a, b) => panic!("{what}: native {:?}, interpreted {:?}", a.map(|r| r.steps), b.map(|r| r.steps)),
            }
        }
        let short = RunConfig { max_steps: budget, ..base };
        assert_eq!(native.run(&short).is_err(), more, "{}: the grid and two steps more", path.display());
    }
}
