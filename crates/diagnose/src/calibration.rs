//! Calibration: the patch's uncertain constants and unknown initial states, fitted from the
//! recordings with every hypothesis.
//!
//! On a real rig the model's nominal constants are not known to the percent, nor the initial
//! level of a state no sensor records. A run input that declares `calibrate: true` (one value
//! for every run) or `calibrate: per-run` (one per run: an initial state), with its `range`
//! and optionally `sd` (a prior of its default ± sd), is a *calibration parameter*: the
//! calibration stage fits them jointly by Levenberg–Marquardt from several starts, and every
//! hypothesis is then fitted jointly with them, so that an effect is judged by what it adds
//! beyond a recalibration. Calibration parameters stand after a model's hypothesis parameters
//! in its parameter vector.

use crate::fit::{fit_best, Fit};
use crate::model::{Model, SimError};
use crate::nuisance::Context;
use patchboard_patch::Patch;

pub use crate::uncertain::{CalParam, Calibration};

/// What the calibration found: each parameter with its 95 % interval, the correlations, and
/// the pairs the recordings cannot tell apart.
#[derive(Debug, Clone, PartialEq)]
pub struct Calibrated {
    pub params: Vec<CalParam>,
    pub values: Vec<f64>,
    pub intervals: Vec<(f64, f64)>,
    /// Correlation of each pair of estimates, row-major.
    pub correlations: Vec<Vec<f64>>,
    /// Pairs correlated at |ρ| ≥ 0.98: (a, b, ρ) — only their combination is identified.
    pub unidentifiable: Vec<(String, String, f64)>,
    /// Groups of parameters that trade against each other without changing the recordings
    /// (`identified.rs`): none of them is fixed, only a combination.
    pub together: Vec<Vec<String>>,
    /// The runs no fit saw (validation runs), whose own initial states were read from their
    /// own records after the calibration.
    pub own_runs: Vec<String>,
    /// Starts tried, and the best fit's sum of squares.
    pub starts: usize,
    pub fit: Fit,
}

/// A per-run calibrated value: (run, input, value).
pub type PerRun = (String, String, f64);

/// Estimates correlated this closely are not identified separately.
pub const UNIDENTIFIABLE: f64 = 0.98;

/// Fits the calibration parameters of `model` (the patch as it is) from several starts: the
/// nominal values, the box's centre and its quarter points; the best by the sum of squares.
pub fn calibrate(model: &Model, ctx: Context) -> Result<Calibrated, SimError> {
    let cal = model.calibration();
    let nominal = cal.nominal();
    let at = |q: f64| -> Vec<f64> { cal.params.iter().map(|c| c.param.lo + q * (c.param.hi - c.param.lo)).collect() };
    let starts = [nominal.clone(), at(0.5), at(0.25), at(0.75)];
    // A start the patch cannot be simulated from (a constant that makes it diverge) is passed
    // over; only when none can be is the calibration a failure.
    let fit = fit_best(model, ctx, &starts, 20)?;
    let n = cal.params.len();
    let k0 = model.hypothesis_params();
    let mut correlations = vec![vec![0.0; n]; n];
    let mut together = Vec::new();
    if let Some(id) = &fit.identified {
        let symbol = |i: usize| model.params()[i].symbol.clone();
        for a in (0..n).filter(|&a| id.fixed[k0 + a]) {
            for b in (0..n).filter(|&b| id.fixed[k0 + b]) {
                let d = (id.cov[(k0 + a, k0 + a)] * id.cov[(k0 + b, k0 + b)]).sqrt();
                correlations[a][b] = if d > 0.0 { id.cov[(k0 + a, k0 + b)] / d } else { 0.0 };
            }
        }
        together = id.together.iter().map(|g| g.iter().map(|&i| symbol(i)).collect()).collect();
    }
    let mut unidentifiable = Vec::new();
    for (a, row) in correlations.iter().enumerate() {
        for (b, &rho) in row.iter().enumerate().skip(a + 1) {
            if rho.abs() >= UNIDENTIFIABLE {
                unidentifiable.push((cal.params[a].param.symbol.clone(), cal.params[b].param.symbol.clone(), rho));
            }
        }
    }
    // The runs no fit saw start where their own records say.
    let mut fit = fit;
    let (values, own) = crate::fit::own_states(model, ctx, ctx.validation, &fit.values)?;
    fit.values = values;
    for (i, interval) in own {
        fit.intervals[i] = interval;
    }
    let own_runs = ctx.validation.iter().map(|r| r.name.clone()).collect();
    Ok(Calibrated {
        params: cal.params.clone(),
        correlations,
        unidentifiable,
        together,
        own_runs,
        starts: starts.len(),
        values: fit.values[k0..].to_vec(),
        intervals: fit.intervals[k0..].to_vec(),
        fit,
    })
}

impl Calibrated {
    /// The calibration as report.md has it: each parameter against its nominal value, with
    /// its interval, and the pairs the recordings cannot tell apart.
    pub fn markdown(&self) -> String {
        use std::fmt::Write as _;
        let sig = crate::numbers::sig;
        let mut s = format!(
            "\n## Calibration\n\nThe patch's uncertain constants and unknown initial states, fitted jointly from {} starts (Levenberg–Marquardt); every hypothesis was then fitted with them, so an effect is what it adds beyond a recalibration.\n\n| parameter | nominal | calibrated | 95 % | unit |\n|---|---|---|---|---|\n",
            self.starts
        );
        for (i, (c, v)) in self.params.iter().zip(&self.values).enumerate() {
            let p = &c.param;
            let prior = c.prior.map_or(String::new(), |(n, sd)| format!(" (prior {} ± {})", sig(n), sig(sd)));
            let _ = writeln!(
                s,
                "| {} | {}{prior} | {} | {} | {} |",
                p.symbol,
                sig(p.neutral),
                sig(*v),
                self.interval_text(i),
                p.unit
            );
        }
        for g in &self.together {
            let _ = writeln!(s, "\n{}", together_text(g));
        }
        if !self.own_runs.is_empty() {
            let _ = writeln!(s, "\n{}", own_runs_text(&self.own_runs));
        }
        for (a, b, rho) in &self.unidentifiable {
            let _ = writeln!(
                s,
                "\n{a} and {b} are correlated at {rho:.3}: the recordings fix only their combination, not each (pots or constants that act alike)."
            );
        }
        s
    }

    /// Parameter `i`'s 95 % interval as text, inside its range: "not fixed" when the
    /// recordings do not fix it.
    pub fn interval_text(&self, i: usize) -> String {
        let (p, (lo, hi)) = (&self.params[i].param, self.intervals[i]);
        if lo.is_infinite() && hi.is_infinite() {
            return "not fixed by the recordings".into();
        }
        format!("{} … {}", crate::numbers::sig(lo.max(p.lo)), crate::numbers::sig(hi.min(p.hi)))
    }

    pub fn json(&self) -> serde_json::Value {
        let params: Vec<serde_json::Value> = self
            .params
            .iter()
            .zip(&self.values)
            .zip(&self.intervals)
            .map(|((c, v), (lo, hi))| {
                serde_json::json!({"symbol": c.param.symbol, "input": c.param.input, "run": c.run, "nominal": c.param.neutral,
                    "value": v, "interval": [lo.max(c.param.lo), hi.min(c.param.hi)], "unit": c.param.unit,
                    "prior": c.prior.map(|(n, sd)| [n, sd])})
            })
            .collect();
        let pairs: Vec<serde_json::Value> =
            self.unidentifiable.iter().map(|(a, b, r)| serde_json::json!({"a": a, "b": b, "correlation": r})).collect();
        serde_json::json!({"params": params, "unidentifiable": pairs, "together": self.together,
            "own_runs": self.own_runs, "correlations": self.correlations, "starts": self.starts})
    }

    /// The calibrated values of the shared constants as `inputs:` lines of a patch, and each
    /// run's own (per-run) values: (run, input, value).
    pub fn settings(&self, values: &[f64]) -> (Vec<(String, f64)>, Vec<PerRun>) {
        let (mut shared, mut per_run) = (Vec::new(), Vec::new());
        for (c, v) in self.params.iter().zip(values) {
            match &c.run {
                None => shared.push((c.param.input.clone(), *v)),
                Some(r) => per_run.push((r.clone(), c.param.input.clone(), *v)),
            }
        }
        (shared, per_run)
    }
}

/// A group of parameters that trade unseen, said to the user.
pub fn together_text(group: &[String]) -> String {
    let names = match group {
        [a, b] => format!("{a} and {b}"),
        [rest @ .., last] => format!("{} and {last}", rest.join(", ")),
        [] => String::new(),
    };
    format!(
        "{names} are not told apart by the recordings: moved together across their ranges, they change the simulation by less than the noise does. None of them is fixed, only a combination: fix all but one (a constant known from elsewhere, a relation the physics gives) or record what tells them apart."
    )
}

/// The note on runs no fit saw, whose own initial states were read from their own records.
pub fn own_runs_text(runs: &[String]) -> String {
    format!(
        "{} {} not fitted: {} own initial states were read from {} own record, every other parameter held (no other run can tell where a run started).",
        runs.join(", "),
        if runs.len() == 1 { "was" } else { "were" },
        if runs.len() == 1 { "its" } else { "their" },
        if runs.len() == 1 { "its" } else { "their" },
    )
}

/// The calibration of `base` against a recording set alone (`patchboard calibrate`): fitted to
/// the estimation runs with `offsets` (auto reads as per run) and no drift; `None` when the
/// patch declares nothing to calibrate.
pub fn calibrate_set(
    base: &Patch,
    set: &crate::RecordingSet,
    pots: patchboard_engine::PotMode,
    offsets: crate::nuisance::Offsets,
) -> Result<Option<Calibrated>, SimError> {
    use crate::nuisance::{noise_level, Drift, Nuisances, Offsets};
    let names: Vec<String> = set.runs.iter().map(|r| r.name.clone()).collect();
    let calibration = std::sync::Arc::new(Calibration::of(base, &names));
    if calibration.is_empty() {
        return Ok(None);
    }
    let opts = crate::model::ModelOptions { pots, calibration, ..crate::model::ModelOptions::default() };
    let model = Model::new(base, &[], &opts)?;
    let scales: crate::nuisance::Scales = model.machine().pens().map(|p| (p.id.clone(), p.full_scale.abs())).collect();
    let (est, val): (Vec<_>, Vec<_>) =
        set.runs.iter().cloned().partition(|r| r.spec.role != crate::manifest::Role::Validation);
    let noise = noise_level(&set.runs, &scales);
    let ctx = Context {
        runs: &est,
        scales: &scales,
        nuis: Nuisances {
            offsets: if offsets == Offsets::Auto { Offsets::PerRun } else { offsets },
            drift: Drift::Off,
        },
        validation: &val,
        sigma: crate::fit::mean(&noise).max(1e-4),
    };
    calibrate(&model, ctx).map(Some)
}

impl Calibrated {
    /// The calibrated patch: `base` (a path as the patch will see it) with the shared constants
    /// at their calibrated values, each run's own values listed for its `--set`.
    pub fn patch_text(&self, title: &str, base: &str) -> String {
        use std::fmt::Write as _;
        let q = crate::recordings::quote;
        let mut s = String::from(
            "# Written by `patchboard calibrate`: the patch with its constants calibrated from the recordings.\n",
        );
        let _ = writeln!(s, "patch: calibrated\ntitle: {}\nbase: {}", q(&format!("{title} — calibrated")), q(base));
        let (shared, per_run) = self.settings(&self.values);
        if !shared.is_empty() {
            s.push_str("inputs:\n");
            for (name, v) in shared {
                let _ = writeln!(
                    s,
                    "  {name}: {{default: {}, description: \"calibrated\"}}",
                    patchboard_engine::shortest(v)
                );
            }
        }
        s.push_str(&runs_section(&per_run));
        s
    }
}

/// Each run's own values as a patch's `runs:` section (empty when there are none): what
/// `patchboard run PATCH --data DIR --run NAME` sets for that run.
pub fn runs_section(per_run: &[PerRun]) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let mut runs: Vec<&str> = Vec::new();
    for (run, _, _) in per_run {
        if !runs.contains(&run.as_str()) {
            runs.push(run);
        }
    }
    if runs.is_empty() {
        return s;
    }
    s.push_str(
        "# Each run's own values (its initial states; the rig's offsets and drifts, when per run), set by `patchboard run PATCH --data DIR --run NAME`.\nruns:\n",
    );
    for run in runs {
        let values: Vec<String> = per_run
            .iter()
            .filter(|(r, _, _)| r == run)
            .map(|(_, name, v)| format!("{name}: {}", patchboard_engine::shortest(*v)))
            .collect();
        let _ = writeln!(s, "  {}: {{{}}}", crate::recordings::quote(run), values.join(", "));
    }
    s
}
