//! The Jacobian of a model's residuals from the engine's sensitivities: each run simulated
//! once with ∂pen/∂p stepped alongside (`Machine::run_sensitive`) for the parameters that act
//! on it (the hypotheses', the shared calibration and the run's own states), read at the
//! recorded instants, and taken through the nuisances the residuals solve (linear in them:
//! `nuisance::tangent`). Exact where a difference of whole runs is not — across a switch whose
//! instant moves, a difference of 1 % of a range reads a chord, not a slope.
//!
//! Where the engine takes no derivative (a lag on the reading, a patch that keeps values
//! between instants or jumps where nothing is located, a switch without an event function, a
//! parameter that moves a command's breakpoint) the reason comes back instead, and the caller
//! takes differences of runs; the report counts which Jacobians were exact and why the others
//! were not (`Model::noted`).

use crate::catalogue::Effect;
use crate::model::{check, Model, SimError};
use crate::nuisance::Context;
use crate::reading::{Prediction, Simulated};
use nalgebra::{DMatrix, DVector};
use patchboard_engine::SensitivityError;
use rayon::prelude::*;
use std::sync::Arc;

/// One run's predictions' derivatives: for each parameter that acts on it, its column and
/// ∂channel/∂p per channel, or why the engine takes none along it.
type RunColumns = Vec<(usize, Result<Prediction, String>)>;

/// The Jacobian, or why the engine takes none.
pub type Exact = Result<DMatrix<f64>, String>;

/// Each column of a Jacobian, or why the engine takes none along its parameter.
pub type Columns = Vec<Result<DVector<f64>, String>>;

impl Model {
    /// ∂r/∂values (physical units, one row per residual of [`Model::residuals`]), or why the
    /// engine takes no derivative along some parameter (the first run's first such).
    pub fn jacobian(&self, ctx: Context, values: &[f64]) -> Result<Exact, SimError> {
        let per_run = match self.per_run(ctx, values)? {
            Ok(p) => p,
            Err(why) => return Ok(Err(why)),
        };
        if let Some(why) = per_run.iter().flatten().find_map(|(_, d)| d.as_ref().err()) {
            return Ok(Err(why.clone()));
        }
        let cols: Result<Vec<_>, String> = self.assemble(ctx, values.len(), per_run).into_iter().collect();
        Ok(cols.map(|c| DMatrix::from_columns(&c)))
    }

    /// Each column of ∂r/∂values apart, or why the engine takes none along its parameter (a
    /// difference of runs is then the caller's): the columns it takes cost one simulation of
    /// each run with their sensitivities, however many the others are.
    pub fn columns(&self, ctx: Context, values: &[f64]) -> Result<Columns, SimError> {
        Ok(match self.per_run(ctx, values)? {
            Ok(per_run) => self.assemble(ctx, values.len(), per_run),
            Err(why) => vec![Err(why); values.len()],
        })
    }

    /// Every run simulated with its sensitivities to the parameters that act on it, or why
    /// there are none for any (a lag).
    fn per_run(&self, ctx: Context, values: &[f64]) -> Result<Result<Vec<RunColumns>, String>, SimError> {
        let values = self.complete(values);
        let names = match self.directions() {
            Ok(n) => n,
            Err(why) => return Ok(Err(why)),
        };
        let per_run = ctx.runs.par_iter().map(|r| self.run_columns(r, &values, &names)).collect::<Result<_, _>>()?;
        Ok(Ok(per_run))
    }

    /// The residuals' columns from the runs' derivatives, through the nuisances and priors;
    /// each run's derivative along a parameter is dropped once its column is made (on a long
    /// record at a high rate they are most of the memory a diagnosis takes).
    fn assemble(&self, ctx: Context, params: usize, per_run: Vec<RunColumns>) -> Columns {
        let prior = self.prior_rows();
        // A run a parameter does not act on: nought on the channels a pen records, as a
        // prediction has them.
        let zeros: Vec<Prediction> = ctx
            .runs
            .iter()
            .map(|r| {
                let recorded = r.channels.iter().filter(|(c, _)| self.machine().pens().any(|p| &p.id == *c));
                recorded.map(|(c, m)| (c.clone(), vec![0.0; m.len()])).collect()
            })
            .collect();
        let mut by_param: Vec<Vec<Option<Result<Prediction, String>>>> = per_run
            .into_iter()
            .map(|cols| {
                let mut row: Vec<Option<Result<Prediction, String>>> = (0..params).map(|_| None).collect();
                for (j, d) in cols.into_iter().filter(|(j, _)| *j < params) {
                    row[j] = Some(d);
                }
                row
            })
            .collect();
        let mut column = |j: usize| -> Result<DVector<f64>, String> {
            let mut dpred = Vec::with_capacity(by_param.len());
            for (row, zero) in by_param.iter_mut().zip(&zeros) {
                dpred.push(match row[j].take() {
                    Some(d) => d?,
                    None => zero.clone(),
                });
            }
            let mut col = crate::nuisance::tangent(ctx.runs, &dpred, ctx.scales, ctx.nuis);
            col.extend(prior.iter().map(|(k, w)| if *k == j { ctx.sigma * w } else { 0.0 }));
            Ok(DVector::from_vec(col))
        };
        (0..params).map(&mut column).collect()
    }

    /// The run input each parameter sets, with the run it is limited to; none when one acts
    /// on the reading (a lag), where the engine has nothing to differentiate.
    fn directions(&self) -> Result<Vec<(String, Option<String>)>, String> {
        let mut names = Vec::new();
        for h in &self.hypotheses {
            if matches!(h.effect, Effect::Lag(_)) {
                return Err(format!("`{}` lags the reading, after the simulation", h.id));
            }
            names.extend(h.params.iter().map(|p| (p.input.clone(), None)));
        }
        names.extend(self.calibration().params.iter().map(|c| (c.param.input.clone(), c.run.clone())));
        Ok(names)
    }

    /// Each prior's row: its parameter's column and ∂(residual)/∂v / σ = 1/sd.
    fn prior_rows(&self) -> Vec<(usize, f64)> {
        let k = self.hypothesis_params();
        let cal = self.calibration().params.iter().enumerate();
        cal.filter_map(|(i, c)| c.prior.map(|(_, sd)| (k + i, 1.0 / sd))).collect()
    }

    /// One run simulated with its sensitivities to the parameters that act on it, read at
    /// its instants.
    fn run_columns(
        &self,
        r: &crate::recordings::Measured,
        values: &[f64],
        names: &[(String, Option<String>)],
    ) -> Result<RunColumns, SimError> {
        let (settings, _, _) = self.split(values, Some(&r.name));
        let acting: Vec<(usize, &str)> = names
            .iter()
            .enumerate()
            .filter(|(_, (_, run))| run.as_deref().is_none_or(|run| run == r.name))
            .map(|(j, (n, _))| (j, n.as_str()))
            .collect();
        let (m, cfg, _) = self.set_up(&r.inputs(), &settings, &r.t, false, &r.name)?;
        let wrt: Vec<&str> = acting.iter().map(|(_, n)| *n).collect();
        let s = match m.run_sensitive(&cfg, &wrt) {
            // Counted as what it costs in runs: differenced, a run a direction besides its own
            // (as n + 1 runs would); chained, what the engine measured (`CHAIN_COST`).
            Ok(s) => {
                self.counted(s.cost());
                s
            }
            Err(SensitivityError::Run(e)) => return Err(SimError::Run { run: r.name.clone(), message: e.to_string() }),
            Err(e) => return Ok(acting.iter().map(|(j, _)| (*j, Err(e.to_string()))).collect()),
        };
        check(&s.run, &cfg, &r.name)?;
        let t: Arc<[f64]> = Arc::clone(cfg.instants.as_ref().expect("set"));
        let column = |sens: patchboard_engine::Sensitivity| match &sens.recording {
            Ok(rec) => {
                let read = Simulated::new(rec, Arc::clone(&t), None, false);
                Ok(r.channels.keys().filter_map(|c| Some((c.clone(), read.read(c, &[])?))).collect())
            }
            Err(why) => Err(format!("run `{}`, `{}`: {why}", r.name, sens.name)),
        };
        // Each recording of every pen dropped once its channels are read.
        Ok(acting.iter().zip(s.sensitivities).map(|((j, _), sens)| (*j, column(sens))).collect())
    }
}
