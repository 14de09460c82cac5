//! The compiled program: flat, ordered, indexed. One signal per component (its output, by
//! index), the algebraic blocks in topological order, the integrators as states.
//!
//! Evaluating the program at (t, x) fills every signal and every state rate with every
//! discrete *mode* held as given: comparator and relay outputs, whether a track-hold tracks,
//! which integrators rest on a stop. [`Program::live`] then says which modes the signals call
//! for; where they differ from the held ones, a mode changes within the step, and the run
//! locates the instant (on both methods), so a switch does not depend on the step size.

use crate::components::{At, Component, Guard, Hold, Integrator, Range};
use crate::signal::Term;
use std::sync::Arc;

/// One block's output from the signals before it (the interpreter's step, and what native
/// code calls for the blocks it does not inline). `tp`, `pp`: problem time and the time whose
/// command pieces hold.
#[inline(always)]
pub(crate) fn op_value(op: &dyn Component, tp: f64, pp: f64, v: &[f64], sw: &[f64], held: &[f64]) -> f64 {
    op.value(&At { tp, pp, v, sw, held })
}

/// The discrete modes: one *switch* per comparator, relay, logic gate, flip-flop and
/// track-hold, and per integrator mode control (±1: a comparator's, relay's, gate's or
/// flip-flop's output; +1 while a track-hold tracks, while an integrator is in IC or in HOLD),
/// one *stop* per integrator (−1 low, 0 free, +1 high).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Modes {
    pub switches: Vec<f64>,
    pub stops: Vec<i8>,
}

#[derive(Debug, Clone)]
pub struct Program {
    /// Algebraic blocks in evaluation order, each with the signal it writes.
    pub(crate) ops: Vec<(u32, Box<dyn Component>)>,
    /// Integrators: the signal each drives, and its inputs.
    pub(crate) states: Vec<(u32, Integrator)>,
    /// Per switch slot: the signal of its block and what decides it.
    pub(crate) guards: Vec<(u32, Box<dyn Guard>)>,
    pub(crate) holds: Vec<Hold>,
    /// The signal of each hold's block.
    pub(crate) holders: Vec<u32>,
    /// How many numbers the holds keep (a delay keeps several).
    pub(crate) held_len: usize,
    /// Input ranges watched by the lamps.
    pub(crate) ranges: Vec<Range>,
    /// Whether anything happens at every instant: holds, delays, integrators in IC.
    pub(crate) instant_work: bool,
    /// Signal count (one per component).
    pub(crate) signals: usize,
    /// Signals that overload beyond ±1.
    pub(crate) amplifiers: Vec<u32>,
    /// Times (problem time) at which a command jumps or kinks.
    pub(crate) breaks: Vec<f64>,
    /// β: machine time per problem time.
    pub(crate) time_scale: f64,
    /// The same evaluation as native code, or why there is none (the interpreter runs).
    pub(crate) native: Result<Arc<dyn NativeCode>, String>,
    /// Raised once `native`'s code is made, and once its step is, which is made first
    /// (`NativeCode::ready_flags`).
    pub(crate) native_ready: Arc<std::sync::atomic::AtomicBool>,
    pub(crate) native_step_ready: Arc<std::sync::atomic::AtomicBool>,
}

/// The largest |state| a run takes for sane: one beyond it (or a NaN) has diverged.
pub(crate) const SANE: f64 = 1e12;

/// What a step's end writes: the new state, its rates, the signals there and the modes they
/// call for.
pub(crate) struct StepEnd<'a> {
    pub x1: &'a mut [f64],
    pub f1: &'a mut [f64],
    pub v: &'a mut [f64],
    pub out: &'a mut Modes,
}

/// A run of plain steps asked of native code at once (`Program::plain_run`): after the first,
/// step j ends at grid point `grid + j` of `h0` (machine time); at most `n` steps; a step is
/// plain when every amplifier is within, every state sane and, where `modes` count, the modes
/// unchanged.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Plain {
    pub grid: u64,
    pub h0: f64,
    pub n: u64,
    pub modes: bool,
}

/// What a run of plain steps did: how many it took, their smallest and largest step (when it
/// took any), and of the step after them, left in the step's end buffers but not taken, (the
/// modes differ, every amplifier within, every state sane).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Ran {
    pub taken: u64,
    pub h: [f64; 2],
    pub next: (bool, bool, bool),
}

/// The program's evaluation compiled to native code (the JIT's, `jit/`), as the program calls
/// it: each the same as the interpreted evaluation of that name. Buffers are sized for the
/// program (checked by the caller); times are problem time.
#[allow(clippy::too_many_arguments)]
pub(crate) trait NativeCode: std::fmt::Debug + Send + Sync {
    /// The flags raised once the step is made and once all the code is (it may be being
    /// compiled in the background, the step first: until each is made the program interprets
    /// what it does, to the same bits).
    fn ready_flags(&self) -> [Arc<std::sync::atomic::AtomicBool>; 2];
    /// Waits until the code is made, or says why it could not be.
    fn wait(&self) -> Result<(), &str>;
    /// The signals `v` and rates `dx` at (tp, x) (`full`: every block, else those the rates need).
    fn eval(
        &self,
        p: &Program,
        full: bool,
        tp: f64,
        pp: f64,
        x: &[f64],
        v: &mut [f64],
        dx: &mut [f64],
        modes: &Modes,
        held: &[f64],
    );
    /// The modes `v` calls for into `out`; whether they differ from `now`.
    fn live(&self, p: &Program, x: &[f64], v: &[f64], now: &Modes, out: &mut Modes) -> bool;
    /// A whole RK4 step from (t, x0) over `h` (machine time) with rates `k1` into `end.x1`, put
    /// back within its stops, and its end at problem time `tp` (the step's pieces those of
    /// `pp`): the signals, the rates and the modes they call for (`Program::step_end`). Returns
    /// (the modes differ from `modes`, every amplifier within ±1, every state within ±`SANE`).
    /// Times are passed apart, each in a register.
    fn step_end(
        &self,
        p: &Program,
        t: f64,
        h: f64,
        tp: f64,
        pp: f64,
        x0: &[f64],
        k1: &[f64],
        end: StepEnd,
        modes: &Modes,
        held: &[f64],
    ) -> (bool, bool, bool);
    /// The plain steps of `run` from (t, x) with rates `k` (the first of `h`, its end at
    /// problem time `tp`, its pieces `pp`'s), `x` and `k` left where the last one taken ended;
    /// the step after them as `step_end` leaves it.
    fn plain_run(
        &self,
        p: &Program,
        first: [f64; 4],
        run: Plain,
        at: (&mut [f64], &mut [f64]),
        end: StepEnd,
        modes: &Modes,
        held: &[f64],
    ) -> Ran;
    /// Whether every amplifier is within ±1 in `v` and every watched input within its range.
    fn within(&self, p: &Program, v: &[f64]) -> bool;
}

impl Program {
    /// The problem time of a step begun at machine time `piece_at`: where its commands' and
    /// delays' pieces are chosen. A step that begins on a breakpoint b begins at the machine
    /// time b·β, and (b·β)/β may come out an ulp short of b, which would give the whole step the
    /// piece before it — a ramp extrapolated past its kink, a step's old value —, an error of
    /// the step's order at every breakpoint of a time-scaled patch (RK4 of second order on a
    /// recorded input). Nudged up by a few ulps, the division finds the piece the step was
    /// landed for; no step is that short.
    #[inline]
    pub(crate) fn piece_time(&self, piece_at: f64) -> f64 {
        self.piece_of(self.problem_time(piece_at))
    }

    /// The problem time whose pieces hold for a step begun at problem time `tp`
    /// (`piece_time`, from its division).
    #[inline]
    pub(crate) fn piece_of(&self, tp: f64) -> f64 {
        if self.time_scale == 1.0 {
            tp
        } else {
            tp + tp.abs() * (4.0 * f64::EPSILON)
        }
    }

    /// Problem time at machine time `t`: t/β, without a division on an unscaled patch (the
    /// same number: t/1 is t), which every step would otherwise wait for.
    #[inline]
    pub(crate) fn problem_time(&self, t: f64) -> f64 {
        if self.time_scale == 1.0 {
            t
        } else {
            t / self.time_scale
        }
    }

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

    /// How many discrete modes the program has (switches and integrator stops).
    pub fn mode_count(&self) -> usize {
        self.guards.len() + self.states.iter().filter(|(_, i)| i.limits.is_some()).count()
    }

    /// Initial state: every integrator's output starts at −IC.
    pub fn initial_state(&self) -> Vec<f64> {
        self.states.iter().map(|(_, i)| -i.ic).collect()
    }

    /// Modes sized for this program: every switch −1 (a flip-flop at its initial state), every
    /// integrator free.
    pub fn blank_modes(&self) -> Modes {
        Modes { switches: self.guards.iter().map(|(_, g)| g.initial()).collect(), stops: vec![0; self.states.len()] }
    }

    /// How many numbers the holds keep.
    pub fn held_count(&self) -> usize {
        self.held_len
    }

    /// Fills `v` (signals) and `dx` (state rates in machine time) at machine time `t`, with the
    /// modes held as given. `piece_at` names the piece of each command function the step lies
    /// on.
    #[inline]
    #[allow(clippy::too_many_arguments)] // the hot kernel: flat buffers, no packing per call
    pub fn eval(&self, t: f64, piece_at: f64, x: &[f64], v: &mut [f64], dx: &mut [f64], modes: &Modes, held: &[f64]) {
        self.evaluate(true, t, piece_at, x, v, dx, modes, held)
    }

    /// As [`Program::eval`], for the rates alone: `v` is scratch afterwards (the inner stages
    /// of a step, whose signals nobody reads).
    #[inline]
    #[allow(clippy::too_many_arguments)]
    pub fn rates(&self, t: f64, piece_at: f64, x: &[f64], v: &mut [f64], dx: &mut [f64], modes: &Modes, held: &[f64]) {
        self.evaluate(false, t, piece_at, x, v, dx, modes, held)
    }

    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn evaluate(
        &self,
        full: bool,
        t: f64,
        piece_at: f64,
        x: &[f64],
        v: &mut [f64],
        dx: &mut [f64],
        modes: &Modes,
        held: &[f64],
    ) {
        assert!(
            v.len() == self.signals
                && x.len() == self.states.len()
                && dx.len() == x.len()
                && held.len() == self.held_len
                && modes.switches.len() == self.guards.len()
                && modes.stops.len() == x.len(),
            "buffers sized for another program"
        );
        let (tp, pp) = (self.problem_time(t), self.piece_time(piece_at));
        if let Some(native) = self.ready_native() {
            native.eval(self, full, tp, pp, x, v, dx, modes, held);
            return;
        }
        for (k, (dst, _)) in self.states.iter().enumerate() {
            v[*dst as usize] = x[k];
        }
        for (dst, op) in &self.ops {
            v[*dst as usize] = op_value(&**op, tp, pp, v, &modes.switches, held);
        }
        for (k, (_, integ)) in self.states.iter().enumerate() {
            dx[k] = if modes.stops[k] != 0 || integ.paused(&modes.switches) { 0.0 } else { integ.raw_rate(v) };
        }
    }

    /// Native code when it is made (else the interpreter runs).
    #[inline]
    pub(crate) fn ready_native(&self) -> Option<&dyn NativeCode> {
        match &self.native {
            Ok(n) if self.native_ready.load(std::sync::atomic::Ordering::Acquire) => Some(&**n),
            _ => None,
        }
    }

    /// Native code for a whole step, when it is made: before the rest when the code is made in
    /// the background, as a run spends its time there.
    #[inline]
    pub(crate) fn ready_step(&self) -> Option<&dyn NativeCode> {
        match &self.native {
            Ok(n) if self.native_step_ready.load(std::sync::atomic::Ordering::Acquire) => Some(&**n),
            _ => None,
        }
    }

    /// The signals of the blocks native code calls the interpreter back for (each kind says
    /// whether it is computed inline: `Component::inline`); none when nothing is native.
    pub fn called_back(&self) -> Vec<u32> {
        match self.is_native() {
            true => self.ops.iter().filter(|(_, op)| !op.inline()).map(|(s, _)| *s).collect(),
            false => Vec::new(),
        }
    }

    /// Whether evaluations run as native code (the JIT) rather than interpreted, once the code
    /// is made (this waits for a compile in the background).
    pub fn is_native(&self) -> bool {
        self.interpreted().is_none()
    }

    /// Why evaluations are interpreted, when they are: asked for (`BuildOptions::interpret`,
    /// `PATCHBOARD_INTERPRET`), or the host could not make native code (and why). Waits for a
    /// compile in the background.
    pub fn interpreted(&self) -> Option<&str> {
        match &self.native {
            Ok(n) => n.wait().err(),
            Err(why) => Some(why),
        }
    }

    /// The modes the signals `v` (and states `x`) call for, given the present ones `now`;
    /// true when they differ from `now`.
    pub fn live(&self, x: &[f64], v: &[f64], now: &Modes, out: &mut Modes) -> bool {
        assert!(
            v.len() == self.signals
                && x.len() == self.states.len()
                && now.switches.len() == self.guards.len()
                && now.stops.len() == self.states.len(),
            "buffers sized for another program"
        );
        out.switches.resize(self.guards.len(), -1.0);
        out.stops.resize(self.states.len(), 0);
        if let Some(native) = self.ready_native() {
            return native.live(self, x, v, now, out);
        }
        let mut differs = false;
        for (k, (_, g)) in self.guards.iter().enumerate() {
            let s = g.decide(v, now.switches[k]);
            differs |= s != now.switches[k];
            out.switches[k] = s;
        }
        for (k, (_, integ)) in self.states.iter().enumerate() {
            let s = if integ.limits.is_some() { integ.stop(x[k], integ.raw_rate(v)) } else { 0 };
            differs |= s != now.stops[k];
            out.stops[k] = s;
        }
        differs
    }

    /// At a step's end (machine time `t`, the step begun at `piece_at`): the whole evaluation
    /// into `v` and `dx`, and the modes the signals call for into `out`. Returns (the modes
    /// differ from `modes`, every amplifier is within ±1 when native code can say). A step
    /// taken natively does this in the same call (`Program::step_end`).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn end(
        &self,
        t: f64,
        piece_at: f64,
        x: &[f64],
        v: &mut [f64],
        dx: &mut [f64],
        modes: &Modes,
        held: &[f64],
        out: &mut Modes,
    ) -> (bool, Option<bool>) {
        self.eval(t, piece_at, x, v, dx, modes, held);
        (self.live(x, v, modes, out), self.within(v))
    }

    /// Whether every amplifier is within ±1 in `v` and every watched input within its range (a
    /// NaN is not): the lamps' common case, when native code can say.
    #[inline]
    pub(crate) fn within(&self, v: &[f64]) -> Option<bool> {
        assert!(v.len() == self.signals, "buffers sized for another program");
        self.ready_native().map(|n| n.within(self, v))
    }

    /// Whether the instants between steps have work beyond the modes and the lamps (holds,
    /// delays, integrators in IC).
    pub(crate) fn has_instant_work(&self) -> bool {
        self.instant_work
    }

    /// At an instant: every integrator in IC takes its IC (from `v`); true when a state moved.
    pub(crate) fn reset_ics(&self, v: &[f64], modes: &Modes, x: &mut [f64]) -> bool {
        let mut moved = false;
        for (k, (_, integ)) in self.states.iter().enumerate() {
            if let Some((_, slot)) = integ.ic_control {
                if modes.switches[slot as usize] > 0.0 {
                    let y = integ.clamp(integ.ic_output(v));
                    moved |= y.to_bits() != x[k].to_bits();
                    x[k] = y;
                }
            }
        }
        moved
    }

    /// At an instant: every backlash keeps its output (its signal in `v` is unchanged by it).
    pub(crate) fn take_play(&self, v: &[f64], held: &mut [f64]) {
        for h in &self.holds {
            if let Hold::Backlash { input, half, slot } = h {
                let u = input.read(v);
                held[*slot as usize] = held[*slot as usize].clamp(u - half, u + half);
            }
        }
    }

    /// The delays: (input, τ in problem time, slot of its cubic).
    pub(crate) fn delays(&self) -> impl Iterator<Item = (Term, f64, u32)> + '_ {
        self.holds.iter().filter_map(|h| match h {
            Hold::Delay { input, delay, slot } => Some((*input, *delay, *slot)),
            _ => None,
        })
    }

    /// Puts every limited integrator back within its stops.
    pub fn clamp(&self, x: &mut [f64]) {
        for (k, (_, integ)) in self.states.iter().enumerate() {
            x[k] = integ.clamp(x[k]);
        }
    }

    /// At an instant, before the modes change: every tracking track-hold takes its input.
    pub(crate) fn track(&self, v: &[f64], modes: &Modes, held: &mut [f64]) {
        for h in &self.holds {
            if let Hold::Track { input, switch, slot } = h {
                if modes.switches[*switch as usize] > 0.0 {
                    held[*slot as usize] = input.read(v);
                }
            }
        }
    }

    /// The sample-holds due at problem time `tp` (every one when `first`) take their inputs;
    /// true when a held value changed (the signals must then be evaluated again).
    pub(crate) fn sample(&self, tp: f64, v: &[f64], held: &mut [f64], first: bool) -> bool {
        let mut changed = false;
        for h in &self.holds {
            if let Hold::Sample { input, period, slot } = h {
                let phase = tp / period;
                if first || (phase - phase.round()).abs() < 1e-9 {
                    let new = input.read(v);
                    changed |= new.to_bits() != held[*slot as usize].to_bits();
                    held[*slot as usize] = new;
                }
            }
        }
        changed
    }

    /// The sample periods (problem time) of the sample-holds.
    pub(crate) fn sample_periods(&self) -> impl Iterator<Item = f64> + '_ {
        self.holds.iter().filter_map(|h| match h {
            Hold::Sample { period, .. } => Some(*period),
            _ => None,
        })
    }
}
