//! Running a machine: the step loop, the recorder, the overload lamps, event location.

use crate::config::{Method, RunConfig, RunError};
use crate::machine::Machine;
use crate::overload::Lamps;
use crate::program::{Mode, Modes, Program};
use crate::recorder::{Event, Recording, Run};
use crate::solver::{dopri_dense, dopri_step, rk4_step, Work};

/// The instants a step must land on: recorder samples, command breakpoints, sample-hold
/// instants and the end, in machine time.
struct Stops {
    beta: f64,
    sample: f64,
    next_sample: u64,
    breaks: Vec<f64>,
    next_break: usize,
    periods: Vec<(f64, u64)>,
    t_end: f64,
}

impl Stops {
    fn new(p: &Program, cfg: &RunConfig) -> Self {
        Stops {
            beta: p.time_scale,
            sample: cfg.sample,
            next_sample: 1,
            breaks: p.breaks.iter().copied().filter(|&b| b > 0.0 && b < cfg.t_end).collect(),
            next_break: 0,
            periods: p.sample_periods().map(|q| (q, 1)).collect(),
            t_end: cfg.t_end,
        }
    }

    /// The next stop after machine time `t` (problem time `t/β`).
    fn next(&mut self, t: f64) -> f64 {
        let tp = t / self.beta;
        let tol = 1e-12 * self.t_end.max(1.0);
        while (self.next_sample as f64) * self.sample <= tp + tol {
            self.next_sample += 1;
        }
        while self.next_break < self.breaks.len() && self.breaks[self.next_break] <= tp + tol {
            self.next_break += 1;
        }
        let mut next = (self.next_sample as f64 * self.sample).min(self.t_end);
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

    /// Whether machine time `t` is a recorder sample instant.
    fn is_sample(&self, t: f64) -> bool {
        let k = (t / self.beta / self.sample).round();
        (t / self.beta - k * self.sample).abs() <= 1e-9 * self.sample
    }
}

struct Sim<'m> {
    m: &'m Machine,
    p: &'m Program,
    cfg: &'m RunConfig,
    x: Vec<f64>,
    held: Vec<f64>,
    w: Work,
    lamps: Lamps,
    rec: Recording,
    steps: usize,
    rejected: usize,
    events: Vec<Event>,
}

impl Sim<'_> {
    /// After the state reached machine time `t`: holds, lamps, recorder. True to halt.
    fn settle(&mut self, t: f64, mode: Mode<'_>, stops: &Stops, first: bool) -> bool {
        if self.p.update_holds(t, &self.w.v, &mut self.held, first) {
            let Work { v, k, .. } = &mut self.w;
            self.p.eval(t, t, &self.x, v, &mut k[0], mode, &self.held);
        }
        let tp = t / self.p.time_scale;
        let over = self.lamps.check(tp, &self.w.v);
        if first || stops.is_sample(t) {
            self.rec.t.push(tp);
            for (i, (_, s)) in self.m.pens.iter().enumerate() {
                self.rec.traces[i].push(self.w.v[*s as usize]);
            }
        }
        over && self.cfg.halt_on_overload
    }

    /// Records which modes changed at machine time `t`.
    fn log_changes(&mut self, t: f64, before: &Modes, after: &Modes) {
        let tp = t / self.p.time_scale;
        for (k, (a, b)) in before.comparators.iter().zip(&after.comparators).enumerate() {
            if a != b {
                let s = self.p.comparator_signals[k];
                self.events.push(Event { t: tp, component: self.m.id(s).to_string(), value: *b });
            }
        }
        for (k, (a, b)) in before.stops.iter().zip(&after.stops).enumerate() {
            if a != b {
                let s = self.p.states[k].0;
                self.events.push(Event { t: tp, component: self.m.id(s).to_string(), value: f64::from(*b) });
            }
        }
    }

    fn diverged(&self) -> bool {
        self.x.iter().any(|x| !x.is_finite() || x.abs() > 1e12)
    }

    fn finish(self, t: f64, halted: bool) -> Run {
        let m = self.m;
        Run {
            overloads: self.lamps.report(|s| (m.id(s).to_string(), m.kinds[s as usize].clone())),
            recording: self.rec,
            simulated: t / self.p.time_scale,
            steps: self.steps,
            rejected: self.rejected,
            events: self.events,
            halted,
        }
    }
}

impl Machine {
    /// Runs the machine from its initial conditions to `cfg.t_end`.
    pub fn run(&self, cfg: &RunConfig) -> Result<Run, RunError> {
        cfg.validate()?;
        let p = &self.program;
        let mut sim = Sim {
            m: self,
            p,
            cfg,
            x: p.initial_state(),
            held: vec![0.0; p.holds.len()],
            w: Work::new(p),
            lamps: Lamps::new(&p.amplifiers),
            rec: Recording::new(self.pens.iter().map(|(pen, _)| pen.clone()).collect()),
            steps: 0,
            rejected: 0,
            events: Vec::new(),
        };
        match cfg.method {
            Method::Rk4 => run_rk4(&mut sim).map(|(t, halted)| sim.finish(t, halted)),
            Method::Dopri => run_dopri(&mut sim).map(|(t, halted)| sim.finish(t, halted)),
        }
    }
}

/// Fixed steps of `dt`, shortened to land on every stop.
fn run_rk4(sim: &mut Sim) -> Result<(f64, bool), RunError> {
    let (p, cfg) = (sim.p, sim.cfg);
    let beta = p.time_scale;
    let mut stops = Stops::new(p, cfg);
    let (h0, t_end) = (cfg.dt * beta, cfg.t_end * beta);
    let mut t = 0.0;
    let mut on_stop = vec![0i8; p.state_count()];
    let start = |sim: &mut Sim, t: f64, on_stop: &mut [i8]| {
        let Work { v, k, .. } = &mut sim.w;
        p.eval(t, t, &sim.x, v, &mut k[0], Mode::Live(on_stop), &sim.held);
        p.decide_stops(&sim.x, v, on_stop, &mut k[0]);
    };
    start(sim, t, &mut on_stop);
    if sim.settle(t, Mode::Live(&on_stop), &stops, true) {
        return Ok((t, true));
    }
    let mut next = stops.next(t);
    while t < t_end * (1.0 - 1e-15) {
        let mut h = h0;
        let landing = t + h >= next * (1.0 - 1e-12);
        if landing {
            h = next - t;
        }
        rk4_step(p, t, h, &mut sim.x, &mut sim.w, &on_stop, &sim.held);
        p.clamp(&mut sim.x);
        t = if landing { next } else { t + h };
        sim.steps += 1;
        if sim.steps > cfg.max_steps {
            return Err(RunError::TooManySteps { t: t / beta, steps: cfg.max_steps });
        }
        start(sim, t, &mut on_stop);
        if sim.settle(t, Mode::Live(&on_stop), &stops, false) || sim.diverged() {
            return Ok((t, true));
        }
        if landing {
            next = stops.next(t);
        }
    }
    Ok((t, false))
}

/// Modes that agree with the signals they produce (a comparator feeding another settles).
/// `live` is scratch space, so that no step allocates.
fn settle_modes(p: &Program, t: f64, x: &[f64], w: &mut Work, modes: &mut Modes, live: &mut Modes, held: &[f64]) {
    for _ in 0..=p.comparators + p.state_count() {
        {
            let Work { v, k, .. } = w;
            p.eval(t, t, x, v, &mut k[0], Mode::Frozen(modes), held);
        }
        p.live_modes(x, &w.v, live);
        if *live == *modes {
            return;
        }
        std::mem::swap(modes, live);
    }
}

/// Adaptive Dormand–Prince with modes frozen within each step and their changes located by
/// bisection on the dense output.
fn run_dopri(sim: &mut Sim) -> Result<(f64, bool), RunError> {
    let (p, cfg) = (sim.p, sim.cfg);
    let beta = p.time_scale;
    let mut stops = Stops::new(p, cfg);
    let t_end = cfg.t_end * beta;
    let h_max = cfg.sample * beta;
    let mut t = 0.0;
    let mut h = (cfg.dt * beta).min(h_max);
    let mut modes = Modes::default();
    {
        let Work { v, .. } = &mut sim.w;
        let mut dx = vec![0.0; p.state_count()];
        let free = vec![0i8; p.state_count()];
        p.eval(t, t, &sim.x, v, &mut dx, Mode::Live(&free), &sim.held);
    }
    p.live_modes(&sim.x, &sim.w.v, &mut modes);
    let mut live = modes.clone();
    settle_modes(p, t, &sim.x, &mut sim.w, &mut modes, &mut live, &sim.held);
    if sim.settle(t, Mode::Frozen(&modes), &stops, true) {
        return Ok((t, true));
    }
    let mut before = modes.clone();
    let mut x0 = sim.x.clone();
    let mut xe = sim.x.clone();
    let mut next = stops.next(t);
    while t < t_end * (1.0 - 1e-15) {
        let landing = t + h >= next * (1.0 - 1e-12);
        let step = if landing { next - t } else { h };
        x0.copy_from_slice(&sim.x);
        let err = dopri_step(p, t, step, &x0, &mut sim.w, &modes, &sim.held, cfg.rtol, cfg.atol);
        if err.is_nan() || err > 1.0 {
            sim.rejected += 1;
            h = step * if err.is_finite() { (0.9 * err.powf(-0.2)).clamp(0.1, 0.9) } else { 0.1 };
            if h < 1e-13 * t_end.max(1.0) {
                return Err(RunError::StepTooSmall { t: t / beta, h: h / beta });
            }
            continue;
        }
        p.live_modes(&sim.w.y1, &sim.w.v, &mut live);
        let (t_new, event) = if live != modes {
            // Earliest θ at which the modes the state calls for differ from the frozen ones.
            let (mut lo, mut hi) = (0.0f64, 1.0f64);
            while (hi - lo) * step > 1e-14 * t_end.max(1.0) {
                let mid = 0.5 * (lo + hi);
                dopri_dense(step, mid, &x0, &sim.w, &mut xe);
                let mut dx = std::mem::take(&mut sim.w.xt);
                p.eval(t + mid * step, t, &xe, &mut sim.w.v, &mut dx, Mode::Frozen(&modes), &sim.held);
                sim.w.xt = dx;
                p.live_modes(&xe, &sim.w.v, &mut live);
                if live != modes {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            dopri_dense(step, hi, &x0, &sim.w, &mut xe);
            sim.x.copy_from_slice(&xe);
            (if hi >= 1.0 && landing { next } else { t + hi * step }, true)
        } else {
            sim.x.copy_from_slice(&sim.w.y1);
            (if landing { next } else { t + step }, false)
        };
        t = t_new;
        p.clamp(&mut sim.x);
        sim.steps += 1;
        if sim.steps > cfg.max_steps {
            return Err(RunError::TooManySteps { t: t / beta, steps: cfg.max_steps });
        }
        before.clone_from(&modes);
        if event {
            p.live_modes(&sim.x, &sim.w.v, &mut modes);
        }
        settle_modes(p, t, &sim.x, &mut sim.w, &mut modes, &mut live, &sim.held);
        if before != modes {
            sim.log_changes(t, &before, &modes);
        }
        if sim.settle(t, Mode::Frozen(&modes), &stops, false) || sim.diverged() {
            return Ok((t, true));
        }
        if !event {
            h = step * (0.9 * err.max(1e-10).powf(-0.2)).clamp(0.2, 5.0);
            h = h.min(h_max);
        }
        if t >= next * (1.0 - 1e-12) {
            next = stops.next(t);
        }
    }
    Ok((t, false))
}
