//! The recorder at work: which instants it samples, the samples taken so far, and the scratch
//! to read one inside a step.
//!
//! Samples are taken every `sample` seconds, or at instants given by the caller (a recording's
//! own, so that a simulation is read exactly where it is compared). A sample that falls inside
//! a step is read from the step's interpolant; one on a step's end is the step's own value. With
//! knots asked for, both sides of every command breakpoint and located mode change are kept too.

use crate::config::RunConfig;
use crate::program::{Modes, Program};
use crate::recorder::{Knot, Recording};
use patchboard_patch::Pen;
use std::sync::Arc;

/// When the recorder samples.
enum Schedule {
    /// Every `sample` s: the `next` of the multiples up to the `last`.
    Every { sample: f64, next: u64, last: u64 },
    /// At given instants, problem time: the `next` of them (those past the run's end are not
    /// reached).
    At { times: Arc<[f64]>, next: usize },
}

impl Schedule {
    /// The problem time of the next sample, if any is left.
    #[inline]
    fn due(&self) -> Option<f64> {
        match self {
            Schedule::Every { sample, next, last } => (next <= last).then(|| *next as f64 * sample),
            Schedule::At { times, next } => times.get(*next).copied(),
        }
    }

    #[inline]
    fn advance(&mut self) {
        match self {
            Schedule::Every { next, .. } => *next += 1,
            Schedule::At { next, .. } => *next += 1,
        }
    }
}

pub(crate) struct Tape {
    sx: Vec<f64>,
    sv: Vec<f64>,
    sdx: Vec<f64>,
    rec: Recording,
    /// The signal each pen records.
    pens: Vec<u32>,
    schedule: Schedule,
    /// Two instants closer than this (problem time) are one.
    tol: f64,
    knots: bool,
}

impl Tape {
    pub fn new(p: &Program, cfg: &RunConfig, pens: Vec<(Pen, u32)>) -> Tape {
        let (schedule, tol, sample) = match &cfg.instants {
            Some(times) => (Schedule::At { times: Arc::clone(times), next: 0 }, 1e-12 * cfg.t_end.max(1.0), 0.0),
            None => {
                let last = (cfg.t_end / cfg.sample * (1.0 + 1e-12)).floor() as u64;
                (Schedule::Every { sample: cfg.sample, next: 0, last }, 1e-9 * cfg.sample, cfg.sample)
            }
        };
        let (pens, signals): (Vec<Pen>, Vec<u32>) = pens.into_iter().unzip();
        Tape {
            sx: vec![0.0; p.state_count()],
            sv: vec![0.0; p.signal_count()],
            sdx: vec![0.0; p.state_count()],
            rec: Recording::new(pens, sample),
            pens: signals,
            schedule,
            tol,
            knots: cfg.knots,
        }
    }

    /// Records the samples due at problem time `tp` (within the tolerance), from the signals
    /// there.
    #[inline]
    pub fn at(&mut self, tp: f64, v: &[f64]) {
        while let Some(ts) = self.schedule.due().filter(|&ts| ts <= tp + self.tol) {
            self.push(ts, v);
        }
    }

    /// Whether a sample is due at problem time `tp` (within the tolerance).
    #[inline]
    pub fn due_at(&self, tp: f64) -> bool {
        self.schedule.due().is_some_and(|ts| ts <= tp + self.tol)
    }

    /// Records a sample at problem time `ts` from the signals `v` (the next one due).
    pub fn push(&mut self, ts: f64, v: &[f64]) {
        self.rec.t.push(ts);
        for (trace, s) in self.rec.traces.iter_mut().zip(&self.pens) {
            trace.push(v[*s as usize]);
        }
        self.schedule.advance();
    }

    /// Records the samples strictly inside the step from machine time `t0` to `t1`, reading
    /// the state from `interp` (θ ∈ (0, 1) → state) under the modes held through the step.
    #[allow(clippy::too_many_arguments)]
    pub fn segment(
        &mut self,
        p: &Program,
        modes: &Modes,
        held: &[f64],
        beta: f64,
        t0: f64,
        t1: f64,
        interp: &dyn Fn(f64, &mut [f64]),
    ) {
        while let Some(ts) = self.due_before(beta, t1) {
            let theta = ((ts * beta - t0) / (t1 - t0)).clamp(0.0, 1.0);
            interp(theta, &mut self.sx);
            p.eval(ts * beta, t0, &self.sx, &mut self.sv, &mut self.sdx, modes, held);
            let sv = std::mem::take(&mut self.sv);
            self.push(ts, &sv);
            self.sv = sv;
        }
    }

    /// The next sample (problem time) if it falls before machine time `t1`: one that a step
    /// ending there reads from its interpolant.
    pub fn due_before(&self, beta: f64, t1: f64) -> Option<f64> {
        self.schedule.due().filter(|ts| ts * beta < t1 - self.tol * beta)
    }

    /// Whether both sides of each discontinuity are kept.
    #[inline]
    pub fn wants_knots(&self) -> bool {
        self.knots
    }

    /// The pens' values in the signals `v`.
    pub fn pens_of(&self, v: &[f64]) -> Vec<f64> {
        self.pens.iter().map(|&s| v[s as usize]).collect()
    }

    /// Keeps a knot at problem time `tp`: the pens `before` and as `v` has them now.
    pub fn knot(&mut self, tp: f64, before: Vec<f64>, v: &[f64]) {
        let after = self.pens_of(v);
        self.rec.knots.push(Knot { t: tp, before, after });
    }

    /// The scratch buffers for an evaluation outside the recorder (signals, rates).
    pub fn take_scratch(&mut self) -> (Vec<f64>, Vec<f64>) {
        (std::mem::take(&mut self.sv), std::mem::take(&mut self.sdx))
    }

    pub fn give_scratch(&mut self, sv: Vec<f64>, sdx: Vec<f64>) {
        (self.sv, self.sdx) = (sv, sdx);
    }

    pub fn finish(self) -> Recording {
        self.rec
    }
}
