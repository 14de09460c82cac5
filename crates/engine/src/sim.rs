//! A run in progress: what both methods share. The start of the run, the *instants* between
//! steps (track-holds take their inputs, the modes settle and their changes are logged,
//! sample-holds take theirs, the lamps are checked) and the recorder.
//!
//! The recorder never shapes a step: a sample that falls inside a step is read from the
//! step's interpolant (RK4's cubic Hermite, Dormand–Prince's dense output), so the answer at
//! any instant is the same whatever `sample` is. A sample that falls on a step's end is the
//! step's own value.

use crate::config::{RunConfig, RunError};
use crate::machine::Machine;
use crate::overload::Lamps;
use crate::program::{Modes, Program, SANE};
use crate::recorder::{Divergence, Event, Run};
use crate::solver::Work;
use crate::tape::Tape;

/// Where within an adaptive step a delay's input joins its history, besides the step's end.
pub(crate) const INSIDE: [f64; 3] = [0.25, 0.5, 0.75];

/// The instants a step must land on: command breakpoints, sample-hold instants and the end,
/// in machine time.
pub(crate) struct Landings {
    beta: f64,
    breaks: Vec<f64>,
    next_break: usize,
    periods: Vec<(f64, u64)>,
    t_end: f64,
}

impl Landings {
    pub fn new(p: &Program, cfg: &RunConfig) -> Self {
        Landings {
            beta: p.time_scale,
            breaks: p.breaks.iter().copied().filter(|&b| b > 0.0 && b < cfg.t_end).collect(),
            next_break: 0,
            periods: p.sample_periods().map(|q| (q, 1)).collect(),
            t_end: cfg.t_end,
        }
    }

    /// The next landing after machine time `t` (problem time `t/β`).
    pub fn next(&mut self, t: f64) -> f64 {
        let tp = t / self.beta;
        let tol = 1e-12 * self.t_end.max(1.0);
        while self.next_break < self.breaks.len() && self.breaks[self.next_break] <= tp + tol {
            self.next_break += 1;
        }
        let mut next = self.t_end;
        if let Some(&b) = self.breaks.get(self.next_break) {
            next = next.min(b);
        }
        for (q, k) in &mut self.periods {
            while (*k as f64) * *q <= tp + tol {
                *k += 1;
            }
            next = next.min(*k as f64 * *q);
        }
        next * self.beta
    }
}

/// One run in progress.
pub(crate) struct RunInProgress<'m> {
    pub m: &'m Machine,
    pub p: &'m Program,
    pub cfg: &'m RunConfig,
    /// The state at the present instant.
    pub x: Vec<f64>,
    pub held: Vec<f64>,
    /// Per delay, its input's history: (problem time, value) at the instants so far.
    hist: Vec<std::collections::VecDeque<(f64, f64)>>,
    pub modes: Modes,
    scratch: Modes,
    pub w: Work,
    pub tape: Tape,
    lamps: Lamps,
    pub steps: usize,
    pub rejected: usize,
    pub events: Vec<Event>,
    /// Smallest and largest step taken (machine time).
    pub h_min: f64,
    pub h_max: f64,
    /// Whether every amplifier is within ±1 in `w.v`, when the step's end already found out.
    pub within: Option<bool>,
    /// Steps finished without locating their mode changes (chattering).
    pub chatter: usize,
    pub chatter_at: Option<f64>,
}

impl<'m> RunInProgress<'m> {
    pub(crate) fn new(m: &'m Machine, cfg: &'m RunConfig) -> Self {
        let p = &m.program;
        RunInProgress {
            m,
            p,
            cfg,
            x: p.initial_state(),
            held: vec![0.0; p.held_len],
            hist: p.delays().map(|_| std::collections::VecDeque::new()).collect(),
            modes: p.blank_modes(),
            scratch: p.blank_modes(),
            w: Work::new(p),
            tape: Tape::new(p, cfg, m.plan.pens.iter().map(|(pen, s)| (pen.clone(), *s)).collect()),
            lamps: {
                let mut l = Lamps::new(&p.amplifiers, &p.ranges);
                if cfg.peaks {
                    l.keep_peaks();
                }
                l
            },
            steps: 0,
            rejected: 0,
            events: Vec::new(),
            h_min: f64::INFINITY,
            h_max: 0.0,
            chatter: 0,
            chatter_at: None,
            within: None,
        }
    }

    pub fn beta(&self) -> f64 {
        self.p.time_scale
    }

    /// The run's end in machine time.
    pub fn t_end(&self) -> f64 {
        self.cfg.t_end * self.p.time_scale
    }

    /// Signals into `w.v` and rates into `w.k[0]` at (t, x) under the present modes.
    pub fn eval_here(&mut self, t: f64) {
        self.eval_here_piece(t, t);
    }

    /// As [`RunInProgress::eval_here`], on the command pieces that hold at `piece_at`.
    pub fn eval_here_piece(&mut self, t: f64, piece_at: f64) {
        self.within = None;
        let Work { v, k, .. } = &mut self.w;
        self.p.eval(t, piece_at, &self.x, v, &mut k[0], &self.modes, &self.held);
    }

    /// Settles the modes at (t, x): what the signals call for, evaluated again under it, until
    /// nothing changes (a comparator feeding another). True when a mode changed; `w.v` and
    /// `w.k[0]` are then evaluated under the new modes. Every change is logged after the start
    /// (even one undone at the same instant, as a comparator resetting an integrator).
    fn settle(&mut self, t: f64) -> bool {
        let mut changed = false;
        for _ in 0..=self.p.mode_count() + 1 {
            if !self.p.live(&self.x, &self.w.v, &self.modes, &mut self.scratch) {
                break;
            }
            std::mem::swap(&mut self.modes, &mut self.scratch);
            if t > 0.0 {
                self.log_changes(t);
            }
            changed = true;
            self.eval_here(t);
        }
        changed
    }

    /// The start of the run: modes settled at the initial state, every sample-hold sampled,
    /// the first sample recorded. True to halt.
    pub(crate) fn start(&mut self) -> bool {
        self.eval_here(0.0);
        self.settle(0.0);
        self.ics(0.0);
        if self.p.sample(0.0, &self.w.v, &mut self.held, true) {
            self.eval_here(0.0);
            self.settle(0.0);
            self.ics(0.0);
        }
        self.p.track(&self.w.v, &self.modes, &mut self.held);
        if self.p.has_instant_work() {
            // A backlash starts at clamp(0, u ± b/2), its output now; a delay's history starts.
            self.p.take_play(&self.w.v, &mut self.held);
            self.remember(0.0);
        }
        self.finish_instant(0.0)
    }

    /// Every integrator in IC takes its IC from the signals now, the signals evaluated again
    /// and the modes settled, until nothing moves. True when a state moved.
    fn ics(&mut self, t: f64) -> bool {
        let mut moved = false;
        for _ in 0..=self.p.mode_count() + 1 {
            if !self.p.reset_ics(&self.w.v, &self.modes, &mut self.x) {
                break;
            }
            moved = true;
            self.eval_here(t);
            self.settle(t);
        }
        moved
    }

    /// Each delay's input at machine time `t` joins its history (older points no step can
    /// reach are let go).
    fn remember(&mut self, t: f64) {
        let tp = t / self.beta();
        for ((input, tau, _), h) in self.p.delays().zip(&mut self.hist) {
            let u = input.read(&self.w.v);
            match h.back_mut() {
                Some(last) if last.0 >= tp => *last = (tp, u),
                _ => h.push_back((tp, u)),
            }
            while h.len() > 8 && h[4].0 < tp - tau {
                h.pop_front();
            }
        }
    }

    /// Whether the program has delays, whose history each step lays out and remembers.
    pub fn has_delays(&self) -> bool {
        !self.hist.is_empty()
    }

    /// Within an accepted step from machine time `t0` to `t1`: each delay's input at the
    /// fractions `INSIDE` of it, from the states there (`xs`, read from the step's dense
    /// output), so that the history is as dense as the method's accuracy needs, whatever its step.
    pub fn remember_inside(&mut self, t0: f64, t1: f64, xs: &[Vec<f64>]) {
        let beta = self.beta();
        let (mut vs, mut dxs) = self.tape.take_scratch();
        for (theta, x) in INSIDE.iter().zip(xs) {
            let t = t0 + theta * (t1 - t0);
            self.p.eval(t, t0, x, &mut vs, &mut dxs, &self.modes, &self.held);
            for ((input, _, _), h) in self.p.delays().zip(&mut self.hist) {
                h.push_back((t / beta, input.read(&vs)));
            }
        }
        self.tape.give_scratch(vs, dxs);
    }

    /// Before a step of `h` from machine time `t`: the delays' polynomials (nothing without
    /// delays).
    #[inline]
    pub fn prepare(&mut self, t: f64, h: f64) {
        if !self.hist.is_empty() {
            self.lay_out_delays(t, h);
        }
    }

    /// Each delay's polynomial over the window the step reads, `[t − τ, t + h − τ]`, through the history points nearest it.
    fn lay_out_delays(&mut self, t: f64, h: f64) {
        let beta = self.beta();
        let (a0, b0) = (t / beta, (t + h) / beta);
        for ((_, tau, slot), hist) in self.p.delays().zip(&self.hist) {
            let (a, b) = (a0 - tau, b0 - tau);
            if crate::components::delay::before(a0, tau) || hist.is_empty() {
                continue; // the initial value, or nothing known yet
            }
            let n = hist.len();
            let j = hist.partition_point(|p| p.0 <= a).saturating_sub(1);
            let k = hist.partition_point(|p| p.0 < b).min(n - 1).max(j);
            // Points spread over the window when it holds many, else its neighbours around it.
            const P: usize = crate::components::delay::POINTS;
            let mut pts: Vec<(f64, f64)> = Vec::with_capacity(P);
            if k - j + 1 >= P {
                pts.extend((0..P).map(|q| hist[j + q * (k - j) / (P - 1)]));
            } else {
                let (mut lo, mut hi) = (j, k);
                while hi - lo + 1 < P && (lo > 0 || hi + 1 < n) {
                    lo = lo.saturating_sub(1);
                    if hi - lo + 1 < P && hi + 1 < n {
                        hi += 1;
                    }
                }
                pts.extend((lo..=hi).map(|i| hist[i]));
            }
            let c = crate::components::delay::polynomial(&pts, 0.5 * (a + b));
            self.held[slot as usize..slot as usize + c.len()].copy_from_slice(&c);
        }
    }

    /// After the state reached machine time `t`, with `w.v` the signals there under the modes
    /// held through the step: track-holds take their inputs, the modes settle (their changes
    /// logged), sample-holds due now take theirs, the lamps are checked, a sample due now is
    /// recorded. `rates_valid` says whether `w.k[0]` already holds the rates at (t, x) for the
    /// next step; when anything changed they are evaluated again. `settled`: the caller found
    /// the modes the signals call for unchanged already. True to halt.
    pub fn instant(&mut self, t: f64, landing: bool, rates_valid: bool, settled: bool) -> bool {
        if settled && !landing && rates_valid && !self.p.has_instant_work() {
            return self.finish_instant(self.p.problem_time(t)); // the common step: nothing but lamps and recorder
        }
        // Where the pens may jump, the recorder can keep both sides (`RunConfig::knots`).
        let before = (self.tape.wants_knots() && (landing || !settled)).then(|| self.tape.pens_of(&self.w.v));
        if landing {
            // A delay's value here on the piece that begins now (at τ, its first).
            self.prepare(t, 0.0);
        }
        self.p.track(&self.w.v, &self.modes, &mut self.held);
        // An integrator leaving IC here takes its IC input at this very instant.
        let mut fresh = self.ics(t);
        fresh |= !settled && self.settle(t);
        fresh |= self.ics(t);
        if landing && self.p.sample(t / self.beta(), &self.w.v, &mut self.held, false) {
            self.eval_here(t);
            self.settle(t);
            self.ics(t);
            fresh = true;
        }
        if !fresh && !rates_valid {
            self.eval_here(t);
        }
        if self.p.has_instant_work() {
            self.p.take_play(&self.w.v, &mut self.held);
            self.remember(t);
        }
        if let Some(before) = before {
            self.tape.knot(t / self.beta(), before, &self.w.v);
        }
        self.finish_instant(self.p.problem_time(t))
    }

    /// Whether the common instant at problem time `tp`, every amplifier and watched input
    /// within its range there (`within`), has nothing to do: no peaks kept, no sample due.
    #[inline]
    pub fn quiet(&self, tp: f64, within: Option<bool>) -> bool {
        within == Some(true) && !self.cfg.peaks && !self.tape.due_at(tp)
    }

    /// Every instant's last work, all the common one has: the lamps, a sample due now (at
    /// problem time `tp`). True when the run halts on an overload.
    pub fn finish_instant(&mut self, tp: f64) -> bool {
        let within = self.within.take().or_else(|| self.p.within(&self.w.v));
        // Native code's `within` covers the input ranges too.
        let over =
            self.lamps.check(tp, &self.w.v, within) | (within != Some(true) && self.lamps.check_ranges(tp, &self.w.v));
        self.tape.at(tp, &self.w.v);
        over && self.cfg.halt_on_overload
    }

    /// Records which modes changed at machine time `t` (from `scratch`, the modes before, to
    /// `modes`).
    fn log_changes(&mut self, t: f64) {
        let tp = t / self.beta();
        for (k, (a, b)) in self.scratch.switches.iter().zip(&self.modes.switches).enumerate() {
            if a != b {
                let (s, g) = &self.p.guards[k];
                let id = self.m.id(*s);
                let component = match g.mode() {
                    Some(mode) => format!("{id}:{mode}"),
                    None => id.to_string(),
                };
                self.events.push(Event { t: tp, component, value: *b });
            }
        }
        for (k, (a, b)) in self.scratch.stops.iter().zip(&self.modes.stops).enumerate() {
            if a != b {
                let s = self.p.states[k].0;
                self.events.push(Event { t: tp, component: self.m.id(s).to_string(), value: f64::from(*b) });
            }
        }
    }

    /// Counts `n` steps taken at once, the smallest and largest `h` among them (within the
    /// budget: the caller took no more than it leaves).
    pub fn count_steps(&mut self, n: usize, [lo, hi]: [f64; 2]) {
        self.steps += n;
        self.h_min = self.h_min.min(lo);
        self.h_max = self.h_max.max(hi);
    }

    /// Counts a step of size `h` (machine time); an error past the step budget.
    pub fn count_step(&mut self, t: f64, h: f64) -> Result<(), RunError> {
        self.steps += 1;
        self.h_min = self.h_min.min(h);
        self.h_max = self.h_max.max(h);
        if self.steps > self.cfg.max_steps {
            return Err(RunError::TooManySteps { t: t / self.beta(), steps: self.cfg.max_steps });
        }
        Ok(())
    }

    /// The first state that left any sane range, as (state index).
    #[inline]
    pub fn diverged(&self) -> Option<usize> {
        // A NaN fails `≤`, so one pass without a branch per state finds both.
        if self.x.iter().fold(true, |ok, x| ok & (x.abs() <= SANE)) {
            return None;
        }
        self.x.iter().position(|x| x.is_nan() || x.abs() > SANE)
    }

    pub(crate) fn finish(self, t: f64, halted: bool) -> Run {
        let m = self.m;
        let beta = self.p.time_scale;
        let diverged = self.diverged().map(|k| Divergence {
            t: t / beta,
            component: m.id(self.p.states[k].0).to_string(),
            value: self.x[k],
        });
        Run {
            overloads: self.lamps.report(|s| (m.id(s).to_string(), m.kind(s).to_string())),
            peaks: self.lamps.peaks(|s| (m.id(s).to_string(), m.kind(s).to_string())),
            recording: self.tape.finish(),
            simulated: t / beta,
            steps: self.steps,
            rejected: self.rejected,
            h_min: if self.steps > 0 { self.h_min / beta } else { 0.0 },
            h_max: self.h_max / beta,
            events: self.events,
            chattered: self.chatter_at.map(|t| (t / beta, self.chatter)),
            halted,
            diverged,
        }
    }
}
