//! Repetitive operation, as a mode-control panel runs it: OPERATE for `op_time`, back to IC,
//! OPERATE again, with a run input, parameter or pot stepped between repetitions; the
//! repetitions come back as one recording, side by side (pen `x` of repetition k is `x#k`).
//!
//! Built on [`Machine::set`] (each repetition's settings, live) and [`Machine::run`] (each run
//! starts from the initial conditions: the return to IC).

use crate::config::{RunConfig, RunError};
use crate::machine::Machine;
use crate::recorder::{Recording, Run};
use patchboard_patch::{Diagnostics, InputValue, Pen};
use std::fmt;

/// What repetitive operation does: how many repetitions, how long each, what is stepped.
#[derive(Debug, Clone, PartialEq)]
pub struct RepOp {
    pub repetitions: usize,
    /// OPERATE time of each repetition, problem time, s.
    pub op_time: f64,
    /// Names set before each repetition: one value per repetition.
    pub steps: Vec<(String, Vec<f64>)>,
}

/// Why a repetitive operation could not be made.
#[derive(Debug)]
pub enum RepOpError {
    Config(String),
    /// A name stepped is none the machine takes (the same for every repetition).
    Unknown(Diagnostics),
    /// A stepped value was refused (which repetition, why).
    Setting(usize, Diagnostics),
    Run(usize, RunError),
}

impl fmt::Display for RepOpError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RepOpError::Config(m) => write!(f, "bad repetitive operation: {m}"),
            RepOpError::Unknown(d) => write!(f, "{d}"),
            RepOpError::Setting(k, d) => write!(f, "repetition {k}: a value stepped was refused\n{d}"),
            RepOpError::Run(k, e) => write!(f, "repetition {k}: {e}"),
        }
    }
}

impl std::error::Error for RepOpError {}

impl Machine {
    /// Runs `rep.repetitions` repetitions of `rep.op_time` each (the rest of `cfg` as given),
    /// setting each stepped name to its value before each. The run returned has one pen per
    /// pen and repetition (`x#1`, `x#2`, …, labelled with the values stepped), the lamps and
    /// events of every repetition (components named `id#k`), the steps of all of them, and
    /// is halted or diverged when any repetition was. The machine itself is left as it was.
    pub fn rep_op(&self, cfg: &RunConfig, rep: &RepOp) -> Result<Run, RepOpError> {
        if rep.repetitions == 0 {
            return Err(RepOpError::Config("at least one repetition".into()));
        }
        for (name, values) in &rep.steps {
            if values.len() != rep.repetitions {
                return Err(RepOpError::Config(format!(
                    "`{name}` is stepped through {} values for {} repetitions: give one value per repetition",
                    values.len(),
                    rep.repetitions
                )));
            }
        }
        let unknown: Vec<&str> = rep.steps.iter().map(|(n, _)| n.as_str()).filter(|n| self.knob(n).is_none()).collect();
        if !unknown.is_empty() {
            let mut probe = self.clone();
            let tried = probe.set_many(unknown.into_iter().map(|n| (n, InputValue::Number(0.0))));
            return Err(RepOpError::Unknown(tried.err().unwrap_or_default()));
        }
        let cfg = RunConfig { t_end: rep.op_time, ..cfg.clone() };
        cfg.validate().map_err(|e| RepOpError::Config(e.to_string()))?;
        let mut m = self.clone();
        let mut runs = Vec::with_capacity(rep.repetitions);
        for k in 0..rep.repetitions {
            let settings = rep.steps.iter().map(|(n, v)| (n.as_str(), InputValue::Number(v[k])));
            m.set_many(settings).map_err(|d| RepOpError::Setting(k + 1, d))?;
            runs.push(m.run(&cfg).map_err(|e| RepOpError::Run(k + 1, e))?);
        }
        Ok(side_by_side(&runs, rep))
    }
}

/// One run of the repetitions, side by side.
fn side_by_side(runs: &[Run], rep: &RepOp) -> Run {
    let first = &runs[0];
    let t = runs.iter().map(|r| &r.recording.t).max_by_key(|t| t.len()).cloned().unwrap_or_default();
    let mut pens: Vec<Pen> = Vec::new();
    let mut traces: Vec<Vec<f64>> = Vec::new();
    for (k, run) in runs.iter().enumerate() {
        let stepped: Vec<String> = rep.steps.iter().map(|(n, v)| format!("{n}={}", v[k])).collect();
        for (pen, trace) in run.recording.pens.iter().zip(&run.recording.traces) {
            let mut pen = pen.clone();
            pen.id = format!("{}#{}", pen.id, k + 1);
            pen.label = if stepped.is_empty() {
                format!("{} #{}", pen.label, k + 1)
            } else {
                format!("{} ({})", pen.label, stepped.join(", "))
            };
            pens.push(pen);
            let mut trace = trace.clone();
            trace.resize(t.len(), f64::NAN); // a halted repetition recorded less
            traces.push(trace);
        }
    }
    let tag = |k: usize, id: &str| format!("{id}#{}", k + 1);
    let mut overloads = Vec::new();
    let mut events = Vec::new();
    let mut peaks = Vec::new();
    for (k, run) in runs.iter().enumerate() {
        overloads
            .extend(run.overloads.iter().map(|o| crate::Overload { component: tag(k, &o.component), ..o.clone() }));
        events.extend(run.events.iter().map(|e| crate::Event { component: tag(k, &e.component), ..e.clone() }));
        peaks.extend(run.peaks.iter().map(|p| crate::Peak { component: tag(k, &p.component), ..p.clone() }));
    }
    let chattered = runs.iter().find_map(|r| r.chattered);
    Run {
        recording: Recording { t, sample: first.recording.sample, pens, traces, knots: Vec::new() },
        overloads,
        simulated: runs.iter().map(|r| r.simulated).fold(f64::INFINITY, f64::min),
        steps: runs.iter().map(|r| r.steps).sum(),
        rejected: runs.iter().map(|r| r.rejected).sum(),
        h_min: runs.iter().map(|r| r.h_min).fold(f64::INFINITY, f64::min),
        h_max: runs.iter().map(|r| r.h_max).fold(0.0, f64::max),
        events,
        chattered,
        halted: runs.iter().any(|r| r.halted),
        diverged: runs
            .iter()
            .enumerate()
            .find_map(|(k, r)| r.diverged.clone().map(|d| crate::Divergence { component: tag(k, &d.component), ..d })),
        peaks,
    }
}
