//! Which pots a diagnosis may find mis-set: every pot of the patch but those whose number is not
//! one dial turned once for the whole set.
//!
//! - A pot whose expression reads a constant the calibration fits is the calibration's to move:
//!   freed, it would be a recalibration, not a cause.
//! - A pot whose number the machine computes from run inputs that differ between the runs
//!   (Figure 4's `pot_v: {kind: pot, expression: speed_ratio^2}` over runs at two speeds) is set
//!   run by run. One number freed for every run would override what each run sets (a run at 0.6
//!   of full speed read at the dial of a run at full speed). A wrong expression there is an
//!   effect for the catalogue (a modification scaling the pot), not a dial. Where every run
//!   gives it the same number (constants a patch declares as run inputs, `k: {default: 50}`),
//!   it is a dial like any other, at that number.
//!
//! - A pot the patch marks `exact: true` (a units conversion, a kinematic scale such as the
//!   integration of a rate into its angle) is a number no one can mis-set.
//!
//! ```text
//! free = pots − {exact} − {expression reads a calibrated constant} − {number differs between the runs}
//! ```

use crate::model::Model;
use crate::recordings::Measured;
use patchboard_patch::expr::Expr;
use std::collections::BTreeMap;

/// The pots a diagnosis frees, (id, the number every run sets it to) each, and those it leaves
/// alone, by why.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Dials {
    pub free: Vec<(String, f64)>,
    pub left_out: BTreeMap<String, Vec<String>>,
}

/// The pots of `model`'s machine as `runs` set them (the calibration where it starts), sorted
/// into those a diagnosis may free and those it may not.
pub fn dials(model: &Model, runs: &[Measured]) -> Dials {
    let calibrated: Vec<&str> = model.calibration().params.iter().map(|c| c.param.input.as_str()).collect();
    let patch = model.machine().patch();
    let neutral = model.neutral();
    let per_run: Vec<Vec<(String, f64)>> = runs
        .iter()
        .filter_map(|r| {
            let mut m = model.machine().clone();
            let (settings, _, _) = model.split(&neutral, Some(&r.name));
            let all: Vec<_> = r.inputs().into_iter().chain(settings).collect();
            m.set_many(all.iter().map(|(n, v)| (n.as_str(), v.clone()))).ok()?;
            Some(m.pot_settings())
        })
        .collect();
    let mut d = Dials::default();
    for (i, (id, setting)) in model.machine().pot_settings().into_iter().enumerate() {
        let e = patch.component(&id).and_then(|c| c.field("expression")).and_then(|e| e.as_str());
        let e = e.and_then(|e| Expr::parse(e).ok());
        let names: Vec<&str> = e.as_ref().map_or(Vec::new(), |e| e.names().into_iter().collect());
        let read = |of: &dyn Fn(&str) -> bool| -> Vec<&str> { names.iter().copied().filter(|n| of(n)).collect() };
        let numbers: Vec<f64> = per_run.iter().map(|s| s[i].1).collect();
        let (lo, hi) = numbers.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| (l.min(*x), h.max(*x)));
        let fitted = read(&|n| calibrated.contains(&n));
        let exact = patch.component(&id).and_then(|c| c.field("exact")).and_then(|e| e.as_bool()) == Some(true);
        let why = if exact {
            "marked `exact: true` in the patch: a number no one can mis-set".to_string()
        } else if !fitted.is_empty() {
            format!(
                "computed from constants the calibration fits ({}): freed, a dial would recalibrate, not find a cause",
                fitted.join(", ")
            )
        } else if hi - lo > 1e-12 * hi.abs().max(1e-12) {
            let inputs = read(&|n| patch.input(n).is_some());
            format!(
                "computed run by run from run inputs ({}), {} to {} over these runs: one number freed for every run would override each run's own",
                inputs.join(", "),
                crate::numbers::sig(lo),
                crate::numbers::sig(hi)
            )
        } else {
            d.free.push((id, numbers.first().copied().unwrap_or(setting)));
            continue;
        };
        d.left_out.entry(why).or_default().push(id);
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::ModelOptions;
    use crate::{synth, Manifest, SynthOptions};
    use patchboard_engine::PotMode;
    use patchboard_patch::Patch;
    use std::path::Path;

    const PATCH: &str = "inputs:\n  v: {default: 1.0}\ncomponents:\n  ref: {kind: constant, value: 1}\n  a: {kind: pot, input: ref, setting: 0.3, expression: 0.5}\n  b: {kind: pot, input: ref, expression: v^2}\n  c: {kind: pot, input: ref, setting: 0.2, expression: v/2}\n  x: {kind: integrator, inputs: [a, b, c]}\npens: [{id: x, signal: x}]\n";

    /// The pots sorted with the pots run at `pots` over two runs at these speeds `v`.
    fn sorted(pots: PotMode, v: [f64; 2]) -> Dials {
        sorted_in(PATCH, pots, v)
    }

    fn sorted_in(patch: &str, pots: PotMode, v: [f64; 2]) -> Dials {
        let patch = Patch::parse(patch, Path::new("dials.yaml")).expect("the patch parses");
        let runs = format!(
            "channels: [x]\nruns:\n  - {{name: one, duration: 1, inputs: {{v: {}}}}}\n  - {{name: two, duration: 1, inputs: {{v: {}}}}}\n",
            v[0], v[1]
        );
        let manifest = Manifest::parse(&runs, Path::new("runs.yaml")).expect("the manifest parses");
        let model = Model::new(&patch, &[], &ModelOptions { pots, ..ModelOptions::default() }).expect("it builds");
        let set = synth(&model.machine().patch().clone(), &manifest, &SynthOptions::default()).expect("recorded");
        dials(&model, &set.runs)
    }

    #[test]
    fn a_pot_the_runs_set_apart_is_no_dial_of_the_set() {
        let d = sorted(PotMode::Settings, [0.6, 1.0]);
        assert_eq!(d.free, vec![("a".to_string(), 0.3), ("c".to_string(), 0.2)], "c runs at its setting");
        let (why, ids) = d.left_out.iter().next().expect("b is left out");
        assert_eq!(ids, &["b"]);
        assert!(why.contains("run by run") && why.contains("(v), 0.3600 to 1.000 "), "{why}");
        let computed = sorted(PotMode::Computed, [0.6, 1.0]);
        assert_eq!(computed.free, vec![("a".to_string(), 0.5)], "a computed from a number");
        let mut left: Vec<&String> = computed.left_out.values().flatten().collect();
        left.sort();
        assert_eq!(left, ["b", "c"], "c computed from v too");
    }

    #[test]
    fn a_pot_every_run_sets_alike_is_a_dial_at_their_number() {
        let d = sorted(PotMode::Computed, [0.6, 0.6]);
        assert!(d.left_out.is_empty(), "{:?}", d.left_out);
        let b = d.free.iter().find(|(id, _)| id == "b").expect("b is free");
        assert!((b.1 - 0.36).abs() < 1e-12, "b at the runs' 0.36, not the default's 1: {}", b.1);
    }

    #[test]
    fn a_pot_the_patch_marks_exact_is_no_dial() {
        let patch = PATCH.replace("expression: 0.5}", "expression: 0.5, exact: true}");
        let d = sorted_in(&patch, PotMode::Settings, [0.6, 0.6]);
        assert_eq!(d.free, vec![("b".to_string(), 0.36), ("c".to_string(), 0.2)]);
        let (why, ids) = d.left_out.iter().next().expect("a is left out");
        assert_eq!((ids.as_slice(), why.contains("`exact: true`")), (&["a".to_string()][..], true), "{why}");
    }
}
