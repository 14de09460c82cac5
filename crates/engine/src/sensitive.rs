//! A run with its sensitivities: besides the recording, ∂pen/∂p at every recorded sample for
//! each named run input, parameter or pot dial p, stepped alongside the run (`tangent.rs`)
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
use crate::recorder::{Recording, Run};
use crate::settings::KnobKind;
use crate::sim::RunInProgress;
use crate::tangent::Tangents;
use patchboard_patch::InputValue;

/// A run and its sensitivities, one per name asked for, in that order.
#[derive(Debug, Clone)]
pub struct SensitiveRun {
    pub run: Run,
    pub sensitivities: Vec<Sensitivity>,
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
    /// controls) is refused, saying which.
    pub fn run_sensitive(&self, cfg: &RunConfig, wrt: &[&str]) -> Result<SensitiveRun, SensitivityError> {
        cfg.validate()?;
        if cfg.method != Method::Rk4 {
            return Err(SensitivityError::Unsupported("they are stepped with RK4 (method: rk4)".into()));
        }
        if let Some(why) = self.kept_between_instants() {
            return Err(SensitivityError::Unsupported(why));
        }
        let mut at = Vec::with_capacity(wrt.len());
        for name in wrt {
            let value = self.number(name).ok_or_else(|| SensitivityError::Setting {
                name: name.to_string(),
                why: "it is no run input, parameter or pot dial set to a number".into(),
            })?;
            at.push((name.to_string(), value));
        }
        let mut tangents =
            Tangents::new(self, cfg, &at).map_err(|(name, why)| SensitivityError::Setting { name, why })?;
        let mut sim = RunInProgress::new(self, cfg);
        let halted = sim.start();
        tangents.instant(&self.program, 0.0, 0.0, None, &sim.x, &sim.w.v, &sim.w.k[0], &sim.modes, &sim.held);
        let (t, halted) = if halted { (0.0, true) } else { crate::rk4::run(&mut sim, Some(&mut tangents))? };
        let run = sim.finish(t, halted);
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
        Ok(SensitiveRun { run, sensitivities })
    }

    /// What keeps a value between instants, which the tangents do not follow: the components
    /// named, or `None`.
    fn kept_between_instants(&self) -> Option<String> {
        let p = &self.program;
        let mut ids: Vec<&str> = p.holders.iter().map(|s| self.id(*s)).collect();
        ids.extend(p.states.iter().filter(|(_, i)| i.ic_control.is_some()).map(|(s, _)| self.id(*s)));
        (!ids.is_empty()).then(|| {
            format!(
                "`{}` keep a value from instant to instant (a held value, a history, an IC control), which they do not follow",
                ids.join("`, `")
            )
        })
    }
}
