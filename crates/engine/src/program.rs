//! The compiled program: flat, ordered, indexed. One signal per component (its output, by
//! index), the algebraic blocks in topological order, the integrators as states.
//!
//! Evaluating the program at (t, x) fills every signal and every state rate. Comparator
//! outputs and integrator stops are *modes*: live (decided at every evaluation, as the
//! machine does and as fixed-step RK4 uses them) or frozen (held through a step by the
//! adaptive method, which then locates the instant they change).

use crate::components::{Block, Integrator, Term};

/// Discrete modes: comparator outputs (±1) and integrator stops (−1, 0, +1).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Modes {
    pub comparators: Vec<f64>,
    pub stops: Vec<i8>,
}

/// How an evaluation treats the modes.
#[derive(Debug, Clone, Copy)]
pub enum Mode<'a> {
    /// Comparators decide from their inputs at every evaluation (as the machine and fixed-step
    /// RK4 do); integrator stops are those given, decided at the start of the step.
    Live(&'a [i8]),
    /// Every mode held as given (the adaptive method, which locates their changes).
    Frozen(&'a Modes),
}

/// A discrete value a hold block carries from step to step.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Hold {
    Track {
        input: Term,
        control: Term,
    },
    Sample {
        input: Term,
        period: f64,
    },
    /// A relay's output, decided after each step from its input sum.
    Relay {
        inputs: Vec<Term>,
        on: f64,
        off: f64,
    },
}

#[derive(Debug, Clone)]
pub struct Program {
    /// Algebraic blocks in evaluation order, each with the signal it writes.
    pub(crate) ops: Vec<(u32, Block<Term>)>,
    /// Integrators: the signal each drives, and its inputs.
    pub(crate) states: Vec<(u32, Integrator<Term>)>,
    pub(crate) comparators: usize,
    /// The signal of each comparator, by mode slot.
    pub(crate) comparator_signals: Vec<u32>,
    pub(crate) holds: Vec<Hold>,
    /// Signal count (one per component).
    pub(crate) signals: usize,
    /// Signals that overload beyond ±1.
    pub(crate) amplifiers: Vec<u32>,
    /// Times (problem time) at which a command jumps or kinks.
    pub(crate) breaks: Vec<f64>,
    /// β: machine time per problem time.
    pub(crate) time_scale: f64,
}

impl Program {
    pub fn state_count(&self) -> usize {
        self.states.len()
    }

    pub fn signal_count(&self) -> usize {
        self.signals
    }

    /// How many blocks one evaluation computes (after folding pots and inverters).
    pub fn op_count(&self) -> usize {
        self.ops.len()
    }

    /// Initial state: every integrator's output starts at −IC.
    pub fn initial_state(&self) -> Vec<f64> {
        self.states.iter().map(|(_, i)| -i.ic).collect()
    }

    /// Fills `v` (signals) and `dx` (state rates in machine time) at machine time `t`.
    /// `piece_at` names the piece of each command function the step lies on.
    #[inline]
    #[allow(clippy::too_many_arguments)] // the hot kernel: flat buffers, no packing per call
    pub fn eval(&self, t: f64, piece_at: f64, x: &[f64], v: &mut [f64], dx: &mut [f64], mode: Mode<'_>, held: &[f64]) {
        assert!(
            v.len() == self.signals
                && x.len() == self.states.len()
                && dx.len() == x.len()
                && held.len() == self.holds.len(),
            "buffers sized for another program"
        );
        if let Mode::Live(s) = mode {
            assert!(s.len() == self.states.len());
        }
        for (k, (dst, _)) in self.states.iter().enumerate() {
            v[*dst as usize] = x[k];
        }
        let (tp, pp) = (t / self.time_scale, piece_at / self.time_scale);
        for (dst, op) in &self.ops {
            let y = match op {
                Block::Potentiometer(p) => p.setting * p.input.read(v),
                Block::Summer(s) => s.eval(v),
                Block::Constant(c) => c.value,
                Block::Command(c) => c.eval(tp, pp),
                Block::Multiplier(m) => m.eval(v),
                Block::Divider(d) => d.eval(v),
                Block::Function(f) => f.eval(v),
                Block::Limiter(l) => l.eval(v),
                Block::DeadZone(d) => d.eval(v),
                Block::Comparator(c) => match mode {
                    Mode::Frozen(m) => m.comparators[c.slot as usize],
                    Mode::Live(_) => c.decide(v),
                },
                Block::Switch(s) => s.eval(v),
                Block::SinCos(s) => s.eval(v),
                Block::TrackHold(h) => h.eval(v, held),
                Block::SampleHold(h) => h.eval(held),
                Block::SSurface(c) => c.eval(v),
                Block::Relay(r) => held[r.slot as usize],
                Block::Integrator(_) => unreachable!("integrators are states, not ops"),
            };
            v[*dst as usize] = y;
        }
        let stops = match mode {
            Mode::Frozen(m) => &m.stops[..],
            Mode::Live(s) => s,
        };
        for (k, (_, integ)) in self.states.iter().enumerate() {
            dx[k] = if stops[k] != 0 { 0.0 } else { integ.raw_rate(v) };
        }
    }

    /// Decides, at the start of a step, which integrators rest on a stop, and zeroes their
    /// rates in `dx` (the rates of an evaluation with the previous stops).
    pub fn decide_stops(&self, x: &[f64], v: &[f64], stops: &mut [i8], dx: &mut [f64]) {
        for (k, (_, integ)) in self.states.iter().enumerate() {
            let raw = integ.raw_rate(v);
            stops[k] = integ.stop(x[k], raw);
            dx[k] = if stops[k] != 0 { 0.0 } else { raw };
        }
    }

    /// The modes the signals in `v` (and states `x`) call for now.
    pub fn live_modes(&self, x: &[f64], v: &[f64], out: &mut Modes) {
        assert!(v.len() == self.signals && x.len() == self.states.len(), "buffers sized for another program");
        out.comparators.resize(self.comparators, 0.0);
        out.stops.resize(self.states.len(), 0);
        for (_, op) in &self.ops {
            if let Block::Comparator(c) = op {
                out.comparators[c.slot as usize] = c.decide(v);
            }
        }
        for (k, (_, integ)) in self.states.iter().enumerate() {
            out.stops[k] = integ.stop(x[k], integ.raw_rate(v));
        }
    }

    /// Puts every limited integrator back within its stops.
    pub fn clamp(&self, x: &mut [f64]) {
        for (k, (_, integ)) in self.states.iter().enumerate() {
            x[k] = integ.clamp(x[k]);
        }
    }

    /// Updates the held values after an accepted step ending at machine time `t`; true when a
    /// held value changed (the signals must then be evaluated again).
    pub(crate) fn update_holds(&self, t: f64, v: &[f64], held: &mut [f64], first: bool) -> bool {
        assert!(v.len() == self.signals && held.len() == self.holds.len());
        let mut changed = false;
        let tp = t / self.time_scale;
        for (k, h) in self.holds.iter().enumerate() {
            let new = match h {
                Hold::Track { input, control } if control.read(v) > 0.0 => input.read(v),
                Hold::Track { .. } => held[k],
                Hold::Relay { inputs, on, off } => {
                    let now = if first { -1.0 } else { held[k] };
                    crate::components::relay::decide(crate::components::sum(inputs, v), *on, *off, now)
                }
                Hold::Sample { input, period } => {
                    let phase = tp / period;
                    if first || (phase - phase.round()).abs() < 1e-9 {
                        input.read(v)
                    } else {
                        held[k]
                    }
                }
            };
            if new != held[k] {
                held[k] = new;
                changed = true;
            }
        }
        changed
    }

    /// The sample periods (problem time) of the sample-holds.
    pub(crate) fn sample_periods(&self) -> impl Iterator<Item = f64> + '_ {
        self.holds.iter().filter_map(|h| match h {
            Hold::Sample { period, .. } => Some(*period),
            Hold::Track { .. } | Hold::Relay { .. } => None,
        })
    }
}
