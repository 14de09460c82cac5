//! The Jacobian of a model's residuals from the engine's sensitivities, against central
//! differences of the residuals themselves: a hypothesis's parameter and a pot's dial on the
//! steering gear (switches, stops, stick–slip), through the nuisances a rig makes the fit
//! solve (an offset per run and channel with a drift per run, or one offset per channel).

use super::{recordings, rig, three};
use crate::support::{load, patches};
use patchboard_diagnose::fit::Context;
use patchboard_diagnose::model::{Model, ModelOptions};
use patchboard_diagnose::{Catalogue, Drift, Hypothesis, Nuisances, Offsets};
use std::collections::BTreeMap;
use std::sync::Arc;

#[test]
fn the_residuals_jacobian_from_sensitivities_is_their_central_differences() {
    let base = load(&patches().join("fig4-baseline.yaml"), &[], &[]);
    let channels = ["theta", "theta_dot", "p_l"];
    let set = recordings(&["rate_damping"], &[("rd_c", 6.0e4)], &three(&[0.6, 0.9], &channels), rig());
    let catalogue = Catalogue::load(&patches().join("hypotheses")).unwrap();
    let damping = catalogue.hypotheses.iter().find(|h| h.id == "rate_damping").unwrap().clone();
    let opts = ModelOptions::default();
    let dial = Model::new(&base, &[], &opts).unwrap().machine().number("pot4").unwrap();
    let model = Model::new(&base, &[damping, Arc::new(Hypothesis::pot("pot4", dial))], &opts).unwrap();
    let scales: BTreeMap<String, f64> =
        [("theta", 35.0), ("theta_dot", 10.0), ("p_l", 3000.0)].into_iter().map(|(c, s)| (c.to_string(), s)).collect();
    let values = vec![3.0e4, dial * 0.97];
    for nuis in [
        Nuisances { offsets: Offsets::PerRun, drift: Drift::On },
        Nuisances { offsets: Offsets::Common, drift: Drift::Off },
    ] {
        let ctx = Context { runs: &set.runs, scales: &scales, nuis, validation: &[], sigma: 0.01 };
        let exact = model.jacobian(ctx, &values).unwrap().unwrap_or_else(|why| panic!("{why}"));
        for (j, p) in model.params().iter().enumerate() {
            let h = 1e-6 * (p.hi - p.lo);
            let at = |d: f64| {
                let mut v = values.clone();
                v[j] += d;
                model.residuals(ctx, &v).unwrap()
            };
            let d = (at(h) - at(-h)) / (2.0 * h);
            let gap = (exact.column(j) - &d).amax() / d.amax();
            assert!(d.amax() > 0.0 && gap < 1e-5, "{nuis:?}, column {j}: {gap:e} of its largest entry apart");
        }
    }
}

/// The columns apart (what the pot screen reads) are the Jacobian's, each parameter's own; a
/// lag among the hypotheses acts after the simulation, so every column says why the engine
/// takes none (the screen then differences each pot).
#[test]
fn each_column_apart_is_the_jacobians_or_says_why_there_is_none() {
    let base = load(&patches().join("fig4-baseline.yaml"), &[], &[]);
    let channels = ["theta", "theta_dot", "p_l"];
    let set = recordings(&["rate_damping"], &[("rd_c", 6.0e4)], &three(&[0.6, 0.9], &channels), rig());
    let opts = ModelOptions::default();
    let m = Model::new(&base, &[], &opts).unwrap();
    let dials: Vec<(&str, f64)> = ["pot1", "pot4", "pot7"].map(|p| (p, m.machine().number(p).unwrap())).to_vec();
    let pots = Arc::new(Hypothesis::pots(&dials));
    let scales: BTreeMap<String, f64> =
        [("theta", 35.0), ("theta_dot", 10.0), ("p_l", 3000.0)].into_iter().map(|(c, s)| (c.to_string(), s)).collect();
    let nuis = Nuisances { offsets: Offsets::PerRun, drift: Drift::Off };
    let ctx = Context { runs: &set.runs, scales: &scales, nuis, validation: &[], sigma: 0.01 };
    let values: Vec<f64> = dials.iter().map(|(_, s)| s * 0.98).collect();
    let model = Model::new(&base, &[Arc::clone(&pots)], &opts).unwrap();
    let whole = model.jacobian(ctx, &values).unwrap().unwrap_or_else(|why| panic!("{why}"));
    let apart = model.columns(ctx, &values).unwrap();
    assert_eq!(apart.len(), 3);
    for (j, c) in apart.iter().enumerate() {
        let c = c.as_ref().unwrap_or_else(|why| panic!("column {j}: {why}"));
        assert!(c.amax() > 0.0 && c == &whole.column(j).into_owned(), "column {j} is not the Jacobian's");
    }
    let lagged = Model::new(&base, &[pots, Arc::new(Hypothesis::recorder_lag())], &opts).unwrap();
    let mut with_lag = values.clone();
    with_lag.push(0.02);
    for c in lagged.columns(ctx, &with_lag).unwrap() {
        let why = c.expect_err("a lag has no sensitivity in the engine");
        assert!(why.contains("lags the reading"), "{why}");
    }
}
