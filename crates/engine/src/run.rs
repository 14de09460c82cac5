//! Running a machine: the checks before a run, then the run itself by the method asked for
//! (`rk4.rs`, `dopri.rs`) on the run in progress that both share (`sim.rs`).

use crate::config::{Method, RunConfig, RunError};
use crate::machine::Machine;
use crate::recorder::Run;
use crate::sim::RunInProgress;

impl Machine {
    /// The shortest delay τ (problem time) of the program, and its component.
    pub(crate) fn shortest_delay(&self) -> Option<(f64, &str)> {
        let p = &self.program;
        p.ops
            .iter()
            .filter_map(|(s, b)| {
                b.as_any().downcast_ref::<crate::components::delay::Delay>().map(|d| (d.delay, self.id(*s)))
            })
            .min_by(|a, b| a.0.total_cmp(&b.0))
    }

    /// Runs the machine from its initial conditions to `cfg.t_end`.
    pub fn run(&self, cfg: &RunConfig) -> Result<Run, RunError> {
        cfg.validate()?;
        if let Some((tau, id)) = self.shortest_delay() {
            if cfg.method == Method::Rk4 && cfg.dt > tau {
                return Err(RunError::Config(format!(
                    "dt = {} s is longer than the delay of `{id}` ({tau} s): a step must not reach past the history; use --dt {tau} or less",
                    cfg.dt
                )));
            }
        }
        let mut sim = RunInProgress::new(self, cfg);
        if sim.start() {
            return Ok(sim.finish(0.0, true));
        }
        let (t, halted) = match cfg.method {
            Method::Rk4 => crate::rk4::run(&mut sim, None)?,
            Method::Dopri => crate::dopri::run(&mut sim)?,
        };
        Ok(sim.finish(t, halted))
    }
}
