//! The catalogue as data: every hypothesis file in `patches/hypotheses/` declares its title,
//! its physics in one sentence, and for each parameter a range, a neutral value (the default),
//! a symbol and a unit. At the neutral value a hypothesis leaves the Figure 4 patch exactly as
//! it is (to 1e-9 of full scale), run on its dial settings (as `diagnose` runs it) and on its
//! computed pots; moved 30 % into its range it changes θ̇.
//!
//! The runs: a 35° order for 6 s and a 10° order held to 12 s. Some effects need the hold:
//! Karnopp's stick changes nothing until the rudder first sticks (about 5 s after a 10° order,
//! 15 s after a 35° one).

use crate::support::{load, patches};
use patchboard_engine::{BuildOptions, Machine, PotMode, RunConfig};
use patchboard_patch::{InputValue, ModFile, Patch};
use std::path::PathBuf;

const PENS: [(&str, f64); 4] = [("theta", 35.0), ("theta_dot", 10.0), ("p_l", 3000.0), ("z", 0.5)];

fn files() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(patches().join("hypotheses"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .collect();
    files.sort();
    files
}

/// The pens of a 35° run (6 s) and a 10° run (12 s), one column after the other.
fn pens(patch: &Patch, pots: PotMode) -> Vec<Vec<f64>> {
    let mut out = vec![Vec::new(); PENS.len()];
    for (order, t_end) in [(35.0, 6.0), (10.0, 12.0)] {
        let mut p = patch.clone();
        p.set("theta0", &format!("{order}")).unwrap();
        let m = Machine::build(&p, &BuildOptions { pots, ..BuildOptions::default() }).unwrap_or_else(|d| panic!("{d}"));
        let run = m.run(&RunConfig { t_end, dt: 5e-4, sample: 0.01, ..RunConfig::default() }).unwrap();
        for (k, (pen, _)) in PENS.iter().enumerate() {
            out[k].extend(run.recording.column(pen).unwrap());
        }
    }
    out
}

#[test]
fn every_hypothesis_declares_its_parameters_and_is_neutral_at_its_neutral_value() {
    let base_patch = load(&patches().join("fig4-baseline.yaml"), &[], &[]);
    let modes = [PotMode::Settings, PotMode::Computed];
    let base = modes.map(|m| pens(&base_patch, m));
    let mut report = String::new();
    for file in files() {
        let m = ModFile::load(&file).unwrap_or_else(|d| panic!("{d}"));
        let name = m.name.clone();
        assert!(m.title.is_some(), "{name}: no title");
        let physics = m.physics.clone().unwrap_or_else(|| panic!("{name}: no physics"));
        let sentences = physics.trim_end_matches('.').split(". ").skip(1).filter(|s| s.starts_with(char::is_uppercase));
        assert_eq!(sentences.count(), 0, "{name}: physics in one sentence: {physics}");
        let inputs = m.inputs().unwrap_or_else(|d| panic!("{d}"));
        assert!(!inputs.is_empty(), "{name}: no parameter");
        for i in &inputs {
            let (Some((lo, hi)), Some(neutral)) = (i.range, i.neutral) else {
                panic!("{name}: {} lacks range or neutral", i.name)
            };
            assert!(i.symbol.is_some() && i.unit.is_some(), "{name}: {} lacks symbol or unit", i.name);
            assert_eq!(i.value, InputValue::Number(neutral), "{name}: {}'s default is not its neutral value", i.name);
            assert!(lo <= neutral && neutral <= hi);
        }
        let mut patch = base_patch.clone();
        patch.apply(&m).unwrap_or_else(|d| panic!("{d}"));
        for (mode, base) in modes.iter().zip(&base) {
            let neutral = pens(&patch, *mode);
            for (k, (pen, fs)) in PENS.iter().enumerate() {
                let worst = base[k].iter().zip(&neutral[k]).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
                assert!(worst <= 1e-9 * fs, "{name}: {pen} moves by {worst} at the neutral value ({mode:?})");
            }
        }
        let first = &inputs[0];
        let ((lo, hi), n) = (first.range.unwrap(), first.neutral.unwrap());
        let moved_value = (n + 0.3 * (hi - lo)).min(hi);
        patch.set(&first.name, &format!("{moved_value}")).unwrap();
        let moved = pens(&patch, PotMode::Settings);
        let change = base[0][1].iter().zip(&moved[1]).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        report.push_str(&format!("{name:<26} {} = {moved_value}: θ̇ moves by {change:.3e} deg/s\n", first.name));
        assert!(change > 1e-3, "{name}: moving {} to {moved_value} changes θ̇ by only {change}", first.name);
    }
    println!("{report}");
}

/// The new mods run the same natively and interpreted, to the bit (the engine's invariant,
/// held here for the components they add: a zero constant, switches on the friction logic,
/// integrators at gain 100, a switched supply term).
#[test]
fn the_new_mods_run_the_same_natively_and_interpreted() {
    let cases: [(&str, &str, f64, f64); 5] = [
        ("fig4-as-communicated.yaml", "mods/eq7-as-written.yaml", 35.0, 1.0),
        ("fig4-baseline.yaml", "mods/karnopp-friction.yaml", 10.0, 12.0),
        ("fig4-baseline.yaml", "mods/uncompensated-actuator.yaml", -20.0, 6.0),
        ("fig4-baseline.yaml", "mods/servovalve-second-order.yaml", 35.0, 6.0),
        ("fig4-baseline.yaml", "hypotheses/servovalve_second_order.yaml", 10.0, 6.0),
    ];
    for (patch, m, order, t_end) in cases {
        let sets = [("theta0".to_string(), format!("{order}"))];
        let p = load(&patches().join(patch), &[patches().join(m)], &sets);
        let runs: Vec<_> = [false, true]
            .map(|interpret| {
                let machine = Machine::build(&p, &BuildOptions { interpret, ..BuildOptions::default() }).unwrap();
                assert_eq!(machine.program().is_native(), !interpret, "{m}");
                machine.run(&RunConfig { t_end, dt: 5e-4, ..RunConfig::default() }).unwrap()
            })
            .into();
        assert_eq!((runs[0].steps, runs[0].events.len()), (runs[1].steps, runs[1].events.len()), "{m}");
        for (x, y) in runs[0].recording.traces.iter().zip(&runs[1].recording.traces) {
            assert!(x.iter().zip(y).all(|(a, b)| a == b), "{m}: native and interpreted differ");
        }
    }
}
