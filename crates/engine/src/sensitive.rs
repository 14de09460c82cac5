//! A run with its sensitivities: besides the recording, ∂pen/∂p at every recorded sample for
//! each named run input, parameter or pot dial p, stepped alongside the run (`tangent/`)
//! rather than by running again at p ± δ.
//!
//! ```
//! use patchboard_engine::{BuildOptions, Machine, RunConfig};
//! use patchboard_patch::Patch;
//! let patch = Patch::parse(
//!     "inputs: {k: 0.5}\ncomponents:\n  p: {kind: pot, input: x, expression: k}\n  x: {kind: integrator, inputs: [p*2], ic: -1}\npens: [{id: x, signal: x}]\n",
//!     std::path::Path::new("decay.yaml"),
//! ).unwrap();
//! let m = Machine::build(&patch, &BuildOptions::default()).unwrap(); // ẋ = −2k·x, x(0) = 1
//! let cfg = RunConfig { t_end: 1.0, ..RunConfig::default() };
//! let r = m.run_sensitive(&cfg, &["k"]).unwrap();
//! let dx_dk = r.sensitivities[0].recording.as_ref().unwrap().column("x").unwrap();
//! // x = e^(−2k·t), so ∂x/∂k = −2t·e^(−2k·t): −2/e at t = 1.
//! assert!((dx_dk.last().unwrap() + 2.0 * (-1.0f64).exp()).abs() < 1e-7);
//! ```

use crate::config::{Method, RunConfig, RunError};
use crate::machine::Machine;
use crate::recorder::{sample_time, shortest, Recording, Run};
use crate::settings::KnobKind;
use crate::sim::RunInProgress;
use crate::tangent::{Tangents, Way};
use patchboard_patch::InputValue;

/// What a run with chained sensitivities costs, in runs of the patch alone: so many, and so
/// many more a direction. Measured on the Figure 4 patch as native code, 10 s at dt = 0.5 ms
/// (`examples/jacobian_cost.rs`; BENCHMARKS.md): 7.3–7.5 runs for one direction, 13.3–13.6
/// for twenty, 17.5–18.0 for its 33 pots.
pub const CHAIN_COST: [f64; 2] = [7.1, 0.32];

/// A run and its sensitivities, one per name asked for, in that order; `chained`: whether
/// each stage's derivative was chained through the blocks (`Way::Chained`) or differenced.
#[derive(Debug, Clone)]
pub struct SensitiveRun {
    pub run: Run,
    pub sensitivities: Vec<Sensitivity>,
    pub chained: bool,
}

/// How the run's pens move with one name: a recording of ∂pen/∂p (machine units per unit of
/// p, at the run's own instants; no knots), or why there is no derivative along it (p moves a
/// command's breakpoint or the time scale, or a switch it moves has no event function, or
/// grazes). A caller takes a difference of runs for that one.
#[derive(Debug, Clone)]
pub struct Sensitivity {
    pub name: String,
    pub recording: Result<Recording, String>,
}

impl SensitiveRun {
    /// What the run and its sensitivities cost, in runs of the patch alone: differenced, a
    /// run a direction as well as its own (as forward differences of runs would); chained,
    /// [`CHAIN_COST`]'s (measured on Figure 4 natively, `benches/sensitivities.rs`).
    pub fn cost(&self) -> usize {
        let n = self.sensitivities.len();
        match self.chained {
            true => (CHAIN_COST[0] + CHAIN_COST[1] * n as f64).ceil() as usize,
            false => 1 + n,
        }
    }

    /// What is said of each name along which this run has no derivative (none when every one
    /// was taken).
    pub fn missing(&self) -> Vec<String> {
        let why = |s: &Sensitivity| {
            Some(format!("no sensitivity to `{}` on this run: {}", s.name, s.recording.as_ref().err()?))
        };
        self.sensitivities.iter().filter_map(why).collect()
    }
}

/// CSV of sensitivities that were all taken: `t`, then `d(PEN)/d(NAME)` for each name in turn
/// and each pen, physical units per unit of the name; every number in its shortest exact form.
pub fn write_sensitivities(sensitivities: &[Sensitivity], mut w: impl std::io::Write) -> std::io::Result<()> {
    let taken: Vec<(&str, &Recording)> =
        sensitivities.iter().filter_map(|s| s.recording.as_ref().ok().map(|r| (s.name.as_str(), r))).collect();
    let Some((_, first)) = taken.first() else { return crate::csv::row(&mut w, ["t"]) };
    let names = taken.iter().flat_map(|(n, r)| r.pens.iter().map(move |p| format!("d({})/d({n})", p.id)));
    crate::csv::row(&mut w, std::iter::once("t".to_string()).chain(names))?;
    let cols: Vec<Vec<f64>> = taken.iter().flat_map(|(_, r)| (0..r.pens.len()).map(|i| r.physical(i))).collect();
    for (k, t) in first.t.iter().enumerate() {
        let numbers = cols.iter().map(|c| shortest(c[k]));
        crate::csv::row(&mut w, std::iter::once(sample_time(*t, first.sample)).chain(numbers))?;
    }
    Ok(())
}

/// Why no sensitivities were taken at all.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SensitivityError {
    #[error(transparent)]
    Run(#[from] RunError),
    /// A name that is no number the machine can be set to (or not at p ± δ).
    #[error("no sensitivity to `{name}`: {why}")]
    Setting { name: String, why: String },
    /// The patch has what the tangents do not follow (named).
    #[error("no sensitivities for this patch: {0}")]
    Unsupported(String),
}

impl Machine {
    /// The number `name` (a run input, parameter or pot dial) is set to now; `None` for a
    /// command signal or a name the machine does not have.
    pub fn number(&self, name: &str) -> Option<f64> {
        match self.knob(name)? {
            KnobKind::Input => match self.input(name)?.value {
                InputValue::Number(v) => Some(v),
                InputValue::Signal(_) => None,
            },
            KnobKind::Parameter => self.parameter(name),
            KnobKind::Pot => self.pot_settings().into_iter().find(|(id, _)| id == name).map(|(_, v)| v),
        }
    }

    /// Runs the machine as [`Machine::run`] does (the same recording, to the bit) and, for
    /// each name of `wrt`, how every pen moves with it. RK4 only; a patch that keeps values
    /// between instants (track-holds, sample-holds, backlashes, delays, integrators' IC
    /// controls) or jumps where nothing is located (a switch on an analog control, a staircase,
    /// a sign function) is refused, saying which.
    pub fn run_sensitive(&self, cfg: &RunConfig, wrt: &[&str]) -> Result<SensitiveRun, SensitivityError> {
        self.run_sensitive_by(cfg, wrt, Way::Cheaper)
    }

    /// As [`Machine::run_sensitive`], each stage's derivative taken the `way` asked for (the
    /// same derivative either way; what it costs differs).
    pub fn run_sensitive_by(&self, cfg: &RunConfig, wrt: &[&str], way: Way) -> Result<SensitiveRun, SensitivityError> {
        cfg.validate()?;
        if cfg.method != Method::Rk4 {
            return Err(SensitivityError::Unsupported("they are stepped with RK4 (method: rk4)".into()));
        }
        if let Some(why) = self.not_followed() {
            return Err(SensitivityError::Unsupported(why));
        }
        let at = self.numbers(wrt)?;
        let mut tangents =
            Tangents::new(self, cfg, &at, way).map_err(|(name, why)| SensitivityError::Setting { name, why })?;
        let mut sim = RunInProgress::new(self, cfg);
        let halted = sim.start();
        tangents.instant(&self.program, 0.0, 0.0, None, false, &sim.x, &sim.w.v, &sim.w.k[0], &sim.modes, &sim.held);
        let (t, halted) = if halted { (0.0, true) } else { crate::rk4::run(&mut sim, Some(&mut tangents))? };
        let run = sim.finish(t, halted);
        let chained = tangents.is_chained();
        let chattered = run.chattered.map(|(t, _)| {
            format!(
                "the modes chattered from t = {t:.6} s, and a step that does not locate its switches has no derivative"
            )
        });
        let sensitivities = at
            .into_iter()
            .zip(tangents.finish())
            .map(|((name, _), r)| Sensitivity {
                name,
                recording: match &chattered {
                    Some(why) => Err(why.clone()),
                    None => r,
                },
            })
            .collect();
        Ok(SensitiveRun { run, sensitivities, chained })
    }

    /// Each name of `wrt` with the number it is set to now; a name that is none refused.
    fn numbers(&self, wrt: &[&str]) -> Result<Vec<(String, f64)>, SensitivityError> {
        let refused = |name: &str| SensitivityError::Setting {
            name: name.to_string(),
            why: match self.knob(name) {
                Some(_) => "it is a command signal, not a number".into(),
                None => {
                    let names = self.knob_names();
                    let file = &self.plan.patch.file;
                    let hint = patchboard_patch::hint::unknown_name_help(file, name, names.iter().map(String::as_str));
                    let hint = hint.map_or(String::new(), |h| format!(" ({h})"));
                    format!("the patch has no run input, parameter or pot of that name{hint}")
                }
            },
        };
        wrt.iter().map(|name| self.number(name).map(|v| (name.to_string(), v)).ok_or_else(|| refused(name))).collect()
    }

    /// What the tangents do not follow, the components named: a value kept between instants,
    /// or an output that jumps where the run locates nothing (a switch on an analog control, a
    /// staircase), across which a difference quotient would read the jump. `None`: nothing.
    fn not_followed(&self) -> Option<String> {
        let p = &self.program;
        let mut kept: Vec<&str> = p.holders.iter().map(|s| self.id(*s)).collect();
        kept.extend(p.states.iter().filter(|(_, i)| i.ic_control.is_some()).map(|(s, _)| self.id(*s)));
        if !kept.is_empty() {
            return Some(format!(
                "`{}` {} a value from instant to instant (a held value, a history, an IC control), which the tangents do not follow",
                kept.join("`, `"),
                if kept.len() == 1 { "keeps" } else { "keep" }
            ));
        }
        let switched = |t: &crate::signal::Term| p.ops.iter().any(|(s, op)| *s == t.src && op.switched());
        let jumps: Vec<&str> = p
            .ops
            .iter()
            .filter(|(_, op)| op.jumps_across().is_some_and(|on| on.is_empty() || !on.iter().all(switched)))
            .map(|(s, _)| self.id(*s))
            .collect();
        (!jumps.is_empty()).then(|| {
            format!(
                "`{}` {} where the run locates no change (on an analog signal, not a comparator's or relay's output), which the tangents do not follow",
                jumps.join("`, `"),
                if jumps.len() == 1 { "jumps" } else { "jump" }
            )
        })
    }
}
