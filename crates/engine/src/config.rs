//! Run settings, validated before the run starts.

use std::fmt;

/// The integration method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// Classical fourth-order Runge–Kutta on a fixed grid of `dt`, with every mode change
    /// located and stepped to.
    #[default]
    Rk4,
    /// Dormand–Prince 5(4), adaptive, with every mode change located.
    Dopri,
}

impl std::str::FromStr for Method {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "rk4" => Ok(Method::Rk4),
            "dopri" | "dopri5" => Ok(Method::Dopri),
            _ => Err(format!("unknown method `{s}`: use `rk4` or `dopri`")),
        }
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Method::Rk4 => "rk4",
            Method::Dopri => "dopri",
        })
    }
}

/// How long, how finely, and how a run is stepped. Times are problem time, s.
#[derive(Debug, Clone, PartialEq)]
pub struct RunConfig {
    pub t_end: f64,
    /// Fixed step (RK4) or first step (adaptive).
    pub dt: f64,
    /// Recorder sample interval. It never shapes a step.
    pub sample: f64,
    /// The longest step the adaptive method may take (default: a tenth of the run).
    pub max_step: Option<f64>,
    pub method: Method,
    /// Relative and absolute tolerances of the adaptive method.
    pub rtol: f64,
    pub atol: f64,
    /// Stop at the first overload, as `--halt-on-overload`.
    pub halt_on_overload: bool,
    /// A run that needs more steps than this stops with an error (chattering, a stiff patch).
    pub max_steps: usize,
    /// Keep every amplifier's peak |output| (`Run::peaks`, for a scaling report).
    pub peaks: bool,
    /// Record at these instants (problem time, s, increasing) instead of every `sample`: each
    /// read from the step's interpolant, as every sample is, so a recording's own instants are
    /// simulated exactly, whatever their spacing. They never shape a step.
    pub instants: Option<std::sync::Arc<[f64]>>,
    /// Also record both sides of every discontinuity: at each command breakpoint and each
    /// located mode change, the pens just before and just after (`Recording::knots`).
    pub knots: bool,
}

impl Default for RunConfig {
    fn default() -> Self {
        RunConfig {
            t_end: 10.0,
            dt: 1e-3,
            sample: 0.01,
            max_step: None,
            method: Method::Rk4,
            rtol: 1e-8,
            atol: 1e-10,
            halt_on_overload: false,
            max_steps: 50_000_000,
            peaks: false,
            instants: None,
            knots: false,
        }
    }
}

/// Why a run could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RunError {
    #[error("bad run setting: {0}")]
    Config(String),
    #[error("the adaptive step fell below {h:e} s at t = {t:.6} s: the patch is stiff or chatters there")]
    StepTooSmall { t: f64, h: f64 },
    #[error("the run took more than {steps} steps by t = {t:.6} s: raise --dt, or shorten t_end (with --method dopri, a patch that chatters takes tiny steps: try rk4)")]
    TooManySteps { t: f64, steps: usize },
}

/// What a caller asks of a run; each setting left `None` falls to the patch's `run:` defaults,
/// then to the engine's.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RunRequest {
    pub t_end: Option<f64>,
    pub dt: Option<f64>,
    pub sample: Option<f64>,
    pub method: Option<Method>,
    pub halt_on_overload: bool,
}

/// Why a patch's run settings cannot be made: its `run.method` is no method, or the settings are
/// out of bounds.
#[derive(Debug, thiserror::Error)]
pub enum RunRequestError {
    #[error("{0}")]
    Method(String),
    #[error("{0}")]
    Invalid(RunError),
}

impl RunConfig {
    /// The settings of a run of `patch`: `asked` over the patch's `run:` defaults over the
    /// engine's, validated.
    pub fn for_patch(patch: &patchboard_patch::Patch, asked: &RunRequest) -> Result<RunConfig, RunRequestError> {
        let d = &patch.run;
        let method = match (asked.method, d.method.as_deref()) {
            (Some(m), _) => m,
            (None, Some(m)) => m
                .parse()
                .map_err(|e: String| RunRequestError::Method(format!("{}: run.method: {e}", patch.file.display())))?,
            (None, None) => Method::Rk4,
        };
        let defaults = RunConfig::default();
        let cfg = RunConfig {
            t_end: asked.t_end.or(d.t_end).unwrap_or(defaults.t_end),
            dt: asked.dt.or(d.dt).unwrap_or(defaults.dt),
            sample: asked.sample.or(d.sample).unwrap_or(defaults.sample),
            method,
            halt_on_overload: asked.halt_on_overload,
            ..defaults
        };
        cfg.validate().map_err(RunRequestError::Invalid)?;
        Ok(cfg)
    }

    pub fn validate(&self) -> Result<(), RunError> {
        let bad = |m: String| Err(RunError::Config(m));
        let n = crate::recorder::shortest; // 1e-300, not three hundred zeros
        if !(self.t_end > 0.0 && self.t_end.is_finite()) {
            return bad(format!("t_end must be a positive time, not {}", n(self.t_end)));
        }
        if !(self.dt > 0.0 && self.dt <= self.t_end) {
            return bad(format!("dt must be in (0, t_end], not {}", n(self.dt)));
        }
        if let Some(ts) = &self.instants {
            if let Some(k) = (0..ts.len()).find(|&k| !ts[k].is_finite() || ts[k] < 0.0 || (k > 0 && ts[k] <= ts[k - 1]))
            {
                return bad(format!("the recording instants must increase from t ≥ 0; instant {k} is {}", n(ts[k])));
            }
            if ts.len() > 10_000_000 {
                return bad(format!("{} recording instants are too many (at most 10,000,000)", ts.len()));
            }
        } else if !(self.sample > 0.0 && self.sample <= self.t_end) {
            return bad(format!("the sample interval must be in (0, t_end], not {}", n(self.sample)));
        }
        if self.instants.is_none() && self.t_end / self.sample > 1e7 {
            return bad(format!(
                "{:.3e} samples of {} s over {} s are too many (at most 10,000,000): raise --sample",
                self.t_end / self.sample,
                n(self.sample),
                self.t_end
            ));
        }
        if self.method == Method::Rk4 && self.t_end / self.dt > self.max_steps as f64 {
            return bad(format!(
                "dt = {} s would take {:.3e} steps over {} s, more than the limit of {}: raise --dt",
                n(self.dt),
                self.t_end / self.dt,
                n(self.t_end),
                self.max_steps
            ));
        }
        if let Some(h) = self.max_step {
            if !(h > 0.0 && h.is_finite()) {
                return bad(format!("the longest step must be positive, not {h}"));
            }
        }
        if !(self.rtol > 0.0 && self.atol > 0.0 && self.rtol.is_finite() && self.atol.is_finite()) {
            return bad("the tolerances must be positive".into());
        }
        Ok(())
    }

    /// [`validate`](Self::validate), and what the settings mean for this program: every
    /// sample-hold instant is a step's end, so a period that gives more instants over the run
    /// than the step budget is refused before the run, not after millions of steps.
    pub fn validate_for(&self, program: &crate::Program) -> Result<(), RunError> {
        self.validate()?;
        for q in program.sample_periods() {
            let landings = self.t_end / q;
            if landings > self.max_steps as f64 {
                return Err(RunError::Config(format!(
                    "a sample-hold's period of {} s lands {landings:.3e} steps over t_end = {} s, more than the \
                     limit of {} steps: lengthen the `period`, or shorten t_end",
                    crate::recorder::shortest(q),
                    self.t_end,
                    self.max_steps
                )));
            }
        }
        Ok(())
    }
}
