//! Native code for a program's evaluation, compiled by Cranelift when the machine is built.
//!
//! Why: the interpreter pays a dispatch and a few indirections per block, four evaluations a
//! step; for the 86-component Figure 4 patch that made the compiled patch 3.2× slower than
//! the same equations written by hand. Straight-line native code does what hand-written code
//! does. Cranelift is pure Rust (no system library), maintained by the Bytecode Alliance for
//! wasmtime, and targets x86-64, AArch64, RISC-V and s390x; where it cannot make code for the
//! host, or the build asks for it, the interpreter runs instead, with the same results.
//!
//! The code mirrors the interpreter operation for operation, in the same order, so the two
//! agree to the bit (the tests hold them to it). Each kind's file says whether native code
//! computes it inline and writes that code (`Component::inline`, `emit`); for the rest (long
//! commands, dividers, tables, log/exp/tanh, the S-surface, delays, backlashes, noise, min/max
//! selectors) it calls back into the interpreter's evaluation. It reads every number from the
//! program's laid-out array (`layout.rs`), so a live setting reuses the code.

mod body;
mod chain;
mod compile;
mod decide;
pub mod emitter;
mod frame;
mod layout;
mod step;
pub mod walk;

pub(crate) use chain::{Back, ChainCall, ChainCode, ChainPlan, Gain};
use frame::Frame;

use crate::program::{Modes, NativeCode, Plain, Program, Ran, StepEnd};
use std::sync::Arc;

impl Frame {
    fn new(p: &Program, consts: &[f64]) -> Frame {
        Frame {
            tp: 0.0,
            pp: 0.0,
            x: std::ptr::null(),
            v: std::ptr::null_mut(),
            dx: std::ptr::null_mut(),
            switches: std::ptr::null(),
            stops: std::ptr::null(),
            held: std::ptr::null(),
            consts: consts.as_ptr(),
            program: (p as *const Program).cast(),
            out_switches: std::ptr::null_mut(),
            out_stops: std::ptr::null_mut(),
            t: 0.0,
            h: 0.0,
            beta: p.time_scale,
            x1: std::ptr::null_mut(),
            f1: std::ptr::null_mut(),
            coef: std::ptr::null_mut(),
            on: std::ptr::null(),
            adj: std::ptr::null_mut(),
            dp: std::ptr::null_mut(),
            grid: 0,
            h0: 0.0,
            n: 1,
            mask: 7,
            h_min: f64::INFINITY,
            h_max: f64::NEG_INFINITY,
            step: std::ptr::null(),
        }
    }
}

impl Frame {
    /// A step's frame: from (t, x) with rates `dx` over `h`, its end at problem time `tp`, its
    /// pieces `pp`'s, written to `end`'s buffers.
    #[allow(clippy::too_many_arguments)]
    fn step(
        p: &Program,
        consts: &[f64],
        [t, h, tp, pp]: [f64; 4],
        (x, dx): (*const f64, *mut f64),
        end: StepEnd,
        modes: &Modes,
        held: &[f64],
    ) -> Frame {
        let StepEnd { x1, f1, v, out } = end;
        Frame {
            tp,
            pp,
            x,
            v: v.as_mut_ptr(),
            dx,
            switches: modes.switches.as_ptr(),
            stops: modes.stops.as_ptr(),
            held: held.as_ptr(),
            out_switches: out.switches.as_mut_ptr(),
            out_stops: out.stops.as_mut_ptr(),
            t,
            h,
            x1: x1.as_mut_ptr(),
            f1: f1.as_mut_ptr(),
            ..Frame::new(p, consts)
        }
    }
}

/// A step's bits: (the modes differ, every amplifier within ±1, every state within ±`SANE`).
fn step_bits(bits: u32) -> (bool, bool, bool) {
    (bits & 1 != 0, bits & 2 != 0, bits & 4 != 0)
}

type EvalFn = unsafe extern "C" fn(*const Frame);
type LiveFn = unsafe extern "C" fn(*const Frame) -> u32;

/// The memory of a module whose code is made: freed when what holds it (the code made in it)
/// is dropped.
pub(crate) struct Memory(Option<cranelift_jit::JITModule>);

// SAFETY: after `finalize_definitions` a module is never used again but to free its memory
// when the code made in it is dropped; the code itself is immutable and reads only what each
// call's frame points to.
unsafe impl Send for Memory {}
// SAFETY: as for `Send`: nothing in the module is mutated after its code is made.
unsafe impl Sync for Memory {}

impl Drop for Memory {
    fn drop(&mut self) {
        if let Some(m) = self.0.take() {
            // SAFETY: the memory is dropped with the code made in it, when nothing refers to
            // that code any more, so nothing can call into it again.
            unsafe { m.free_memory() };
        }
    }
}

/// A whole step compiled for one program shape, in a module of its own: made first, as a run
/// spends its time there.
pub(crate) struct StepCode {
    step: LiveFn,
    /// Held for its drop, which frees the code.
    _memory: Memory,
}

/// The rest of the code compiled for one program shape: a whole evaluation, one that computes
/// only the rates (the inner stages of a step), the mode decision, and the lamps' check.
pub(crate) struct Code {
    eval: EvalFn,
    rates: EvalFn,
    live: LiveFn,
    within: LiveFn,
    /// The plain steps after the frame's, each a call of the step (`Frame::step`).
    run: LiveFn,
    shape: u64,
    consts: usize,
    /// Held for its drop, which frees the code.
    _memory: Memory,
}

impl std::fmt::Debug for Code {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Code {{ shape: {:016x}, consts: {} }}", self.shape, self.consts)
    }
}

impl std::fmt::Debug for StepCode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "StepCode")
    }
}

/// The code compiled for the shapes the process's programs have taken, shared by every machine:
/// a setting that turns a gain into ±1 (which the code leaves out) changes the shape, and going
/// back and forth between such settings must not compile again each time; machines built from
/// patches that compile alike (a diagnosis builds one for every set of effects it tries, and
/// the pots' hypotheses all compile to the patch's own program) share it. A shape is known by
/// its hash and then by every byte it was hashed from (`walk::Shape`), the most recently used
/// last. Each shape's code is a slot that is filled once: at once, or by a thread of its own
/// while the program starts interpreted (`BuildOptions::background`).
#[derive(Debug, Default)]
pub(crate) struct Codes(std::sync::Mutex<Vec<Known>>);

/// A shape whose code is kept: its hash, its bytes, how many numbers it reads, its code.
type Known = (u64, Arc<[u8]>, usize, Slot);

impl Codes {
    /// The process's cache.
    fn shared() -> &'static Codes {
        static CODES: std::sync::OnceLock<Codes> = std::sync::OnceLock::new();
        CODES.get_or_init(Codes::default)
    }
}

/// One shape's native code: being made (empty), made, or why it could not be; its step, made
/// first; and a flag raised once each is made, which a program reads before every evaluation
/// (one load, no call).
#[derive(Debug, Default)]
pub(crate) struct Made {
    code: std::sync::OnceLock<Result<Arc<Code>, String>>,
    ready: Arc<std::sync::atomic::AtomicBool>,
    step: std::sync::OnceLock<StepCode>,
    step_ready: Arc<std::sync::atomic::AtomicBool>,
}

type Slot = Arc<Made>;

impl Made {
    fn set(&self, code: Result<Arc<Code>, String>) {
        let ok = code.is_ok();
        let _ = self.code.set(code);
        if ok {
            self.ready.store(true, std::sync::atomic::Ordering::Release);
        }
    }

    fn set_step(&self, step: StepCode) {
        let _ = self.step.set(step);
        self.step_ready.store(true, std::sync::atomic::Ordering::Release);
    }

    /// The step, then the rest, for `p` laid out as `l`; a code generator that panics leaves
    /// the interpreter running, never a slot that a build of the same shape would wait on for
    /// ever. Should the rest fail after the step was made, the step stays native (the same
    /// numbers) and the program says why the rest is interpreted (`Program::interpreted`).
    fn make(&self, p: &Program, l: &layout::Layout) {
        fn guarded<T>(f: impl FnOnce() -> Result<T, String>) -> Result<T, String> {
            std::panic::catch_unwind(std::panic::AssertUnwindSafe(f))
                .unwrap_or_else(|_| Err("the code generator failed".into()))
        }
        match guarded(|| compile::step_code(p, l)) {
            Ok(step) => {
                self.set_step(step);
                self.set(guarded(|| compile::rest_code(p, l)).map(Arc::new));
            }
            Err(why) => self.set(Err(why)),
        }
    }
}

/// The most plain steps one call takes: their count comes back in the top bits of an `i32`.
const MAX_RUN: u64 = 1 << 24;

/// How many shapes the process keeps code for.
const SHAPES: usize = 64;

/// A program's native evaluation: the code for its shape and its numbers laid out.
#[derive(Debug, Clone)]
pub(crate) struct Native {
    code: Slot,
    consts: Vec<f64>,
}

impl Native {
    /// Native code for `p`, reusing the process's when a program of the same shape was compiled
    /// (or is being compiled: `Codes`); why not when the cache cannot be read. Code that cannot be made (a
    /// host with no code generator) leaves the interpreter running, and the program says why
    /// (`Program::interpreted`). With `background` a new shape is compiled on a thread of its
    /// own and the program runs interpreted until it is made — the same numbers to the bit, so
    /// a run may change over mid-way; else it is compiled here.
    pub fn for_program(p: &Program, background: bool) -> Result<Native, String> {
        let poisoned = |_| "the cache of native code was poisoned by a panic".to_string();
        let l = layout::numbers(p);
        let mut all = Codes::shared().0.lock().map_err(poisoned)?;
        let known = all
            .iter()
            .position(|(shape, key, n, _)| *shape == l.shape && *n == l.numbers.len() && key[..] == l.key[..]);
        if let Some(at) = known {
            let entry = all.remove(at);
            let slot = Arc::clone(&entry.3);
            all.push(entry);
            drop(all);
            if !background {
                // Made by another build of the same shape, or being made: waited for.
                let _ = slot.code.wait();
            }
            return Ok(Native { code: slot, consts: l.numbers });
        }
        let slot: Slot = Arc::default();
        if all.len() >= SHAPES {
            all.remove(0);
        }
        all.push((l.shape, Arc::clone(&l.key), l.numbers.len(), Arc::clone(&slot)));
        // The compile runs without the cache held: other shapes compile meanwhile.
        drop(all);
        let (program, layout, made) = (p.clone(), l.clone(), Arc::clone(&slot));
        let work = move || made.make(&program, &layout);
        let spawned =
            background && std::thread::Builder::new().name("patchboard-jit".into()).spawn(work.clone()).is_ok();
        if !spawned {
            work();
        }
        Ok(Native { code: slot, consts: l.numbers })
    }

    /// The code, once made (the program calls native code only then: `Program::ready_native`).
    fn code(&self) -> &Code {
        match self.code.code.get() {
            Some(Ok(code)) => code,
            _ => unreachable!("native code is called only once it is made"),
        }
    }

    /// The step, once made (`Program::ready_step`).
    fn step_code(&self) -> &StepCode {
        match self.code.step.get() {
            Some(step) => step,
            None => unreachable!("a native step is taken only once it is made"),
        }
    }
}

/// The program's native evaluation (`Program::eval`, `live`, `within`, `step_end` call
/// these when the program has native code).
impl NativeCode for Native {
    fn ready_flags(&self) -> [Arc<std::sync::atomic::AtomicBool>; 2] {
        [Arc::clone(&self.code.step_ready), Arc::clone(&self.code.ready)]
    }

    fn wait(&self) -> Result<(), &str> {
        self.code.code.wait().as_ref().map(|_| ()).map_err(String::as_str)
    }

    /// Evaluates `p` natively (every signal when `full`, else the rates and what called-back
    /// blocks read); the buffers are sized for it (checked by `Program::eval`).
    #[inline]
    #[allow(clippy::too_many_arguments)]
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
    ) {
        let frame = Frame {
            tp,
            pp,
            x: x.as_ptr(),
            v: v.as_mut_ptr(),
            dx: dx.as_mut_ptr(),
            switches: modes.switches.as_ptr(),
            stops: modes.stops.as_ptr(),
            held: held.as_ptr(),
            ..Frame::new(p, &self.consts)
        };
        let f = if full { self.code().eval } else { self.code().rates };
        // SAFETY: the code was compiled for this program's shape (checked by its fingerprint),
        // reads and writes only within the buffers `Program::eval` checked to be sized for the
        // program, and reads `consts.len()` numbers, the count it was compiled for.
        unsafe { f(&frame) }
    }

    /// The modes the signals call for (`Program::live`): written to `out`, sized for `p`;
    /// true when any differs from `now`.
    fn live(&self, p: &Program, x: &[f64], v: &[f64], now: &Modes, out: &mut Modes) -> bool {
        let frame = Frame {
            x: x.as_ptr(),
            v: v.as_ptr() as *mut f64,
            switches: now.switches.as_ptr(),
            stops: now.stops.as_ptr(),
            out_switches: out.switches.as_mut_ptr(),
            out_stops: out.stops.as_mut_ptr(),
            ..Frame::new(p, &self.consts)
        };
        // SAFETY: as for `eval`; the decision only reads x, v, the present modes and the
        // numbers, and writes the two output buffers, sized for the program by `Program::live`.
        unsafe { (self.code().live)(&frame) != 0 }
    }

    /// Whether every amplifier of `p` is within ±1 in `v` and every watched input within its
    /// range (sized for `p`; a NaN is not).
    fn within(&self, p: &Program, v: &[f64]) -> bool {
        let frame = Frame { v: v.as_ptr() as *mut f64, ..Frame::new(p, &self.consts) };
        // SAFETY: the check reads only the amplifiers' signals, every one below `v.len()`
        // (the program's signal count, checked by the caller).
        unsafe { (self.code().within)(&frame) != 0 }
    }

    /// A whole RK4 step (`solver::rk4_step`) from (t, x0) with rates `k1` over `h` (machine
    /// time) into `x1`, put back within its stops (`Program::clamp`), and the step's end at
    /// problem time `tp`: every signal into `v`, the rates into `f1`, the modes the signals call
    /// for into `out`. Returns (the modes differ from `modes`, every amplifier within ±1, every
    /// state within ±`SANE`). Buffers sized for `p` (checked by the caller).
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
    ) -> (bool, bool, bool) {
        let times = [t, h, tp, pp];
        let frame = Frame::step(p, &self.consts, times, (x0.as_ptr(), k1.as_ptr() as *mut f64), end, modes, held);
        // SAFETY: as for `eval` and `live` together; the step reads x0 and k1 and writes x1 and
        // f1, each a state vector of the program's size, and the signal buffer.
        let bits = unsafe { (self.step_code().step)(&frame) };
        step_bits(bits)
    }

    /// The plain steps of `run` in one call of `pb_run` (`step::plain_run`), once all the code
    /// is made: x and k are read at the start and written where the last step taken ended.
    fn plain_run(
        &self,
        p: &Program,
        times: [f64; 4],
        run: Plain,
        (x, k): (&mut [f64], &mut [f64]),
        end: StepEnd,
        modes: &Modes,
        held: &[f64],
    ) -> Ran {
        let mut frame = Frame {
            grid: run.grid,
            h0: run.h0,
            n: run.n.clamp(1, MAX_RUN),
            mask: if run.modes { 7 } else { 6 },
            step: self.step_code().step as *const u8,
            ..Frame::step(p, &self.consts, times, (x.as_mut_ptr(), k.as_mut_ptr()), end, modes, held)
        };
        // SAFETY: as for `step_end`; the run also writes x and k, state vectors of the
        // program's size, and the frame, which it is handed mutably.
        let bits = unsafe { (self.code().run)(std::ptr::addr_of_mut!(frame)) };
        Ran { taken: u64::from(bits >> 3), h: [frame.h_min, frame.h_max], next: step_bits(bits) }
    }
}

/// The callback for the blocks native code does not inline: the interpreter's evaluation of
/// op `op` at the frame's instant.
///
/// # Safety
/// `frame` points to a live frame whose buffers are sized for its program.
unsafe extern "C" fn call_op(frame: *const Frame, op: u32) -> f64 {
    // SAFETY: the caller (native code) passes the frame it was given, which `Native::eval`
    // built from slices sized for the program.
    let f = unsafe { &*frame };
    let p = unsafe { &*f.program.cast::<Program>() };
    let v = unsafe { std::slice::from_raw_parts(f.v, p.signals) };
    let sw = unsafe { std::slice::from_raw_parts(f.switches, p.guards.len()) };
    let held = unsafe { std::slice::from_raw_parts(f.held, p.held_len) };
    crate::program::op_value(&*p.ops[op as usize].1, f.tp, f.pp, v, sw, held)
}

// The C library's own sine and cosine: the functions `f64::sin` and `f64::cos` call, so native
// code and the interpreter agree to the bit, without a wrapper between. glibc's `sincos`
// computes both with the same kernels, as compilers assume when they fuse the two calls.
extern "C" {
    pub(crate) fn sin(x: f64) -> f64;
    pub(crate) fn cos(x: f64) -> f64;
}

#[cfg(all(target_os = "linux", target_env = "gnu"))]
extern "C" {
    pub(crate) fn sincos(x: f64, sin: *mut f64, cos: *mut f64);
}

/// Where `sincos` is not available no pair is fused (`components::sincos::pairs`), so this is never
/// called.
#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
pub(crate) unsafe extern "C" fn sincos(_: f64, _: *mut f64, _: *mut f64) {
    unreachable!("no sine and cosine are fused on this host")
}

#[cfg(test)]
mod tests {
    use crate::{BuildOptions, Machine};
    use patchboard_patch::Patch;
    use std::sync::Arc;

    fn machine(text: &str) -> Machine {
        let patch = Patch::parse(text, std::path::Path::new("shape.yaml")).unwrap();
        Machine::build(&patch, &BuildOptions::default()).unwrap()
    }

    /// Machines whose programs compile alike share one code, whatever their patches call their
    /// parts or set their numbers to; another wiring, or a gain of 1 (which the code leaves
    /// out), is another shape and has code of its own.
    #[test]
    fn machines_of_one_shape_share_their_code_and_no_other() {
        let patch = |pot: &str, setting: f64, reads: &str| {
            format!(
                "components:\n  {pot}: {{kind: pot, input: x, setting: {setting}}}\n  x: {{kind: integrator, inputs: [{pot}], ic: 1}}\n  y: {{kind: integrator, inputs: [{reads}], ic: 0.5}}\n  s: {{kind: sin, input: x, full_scale_deg: 90}}\npens: [{{id: y, signal: y}}]\n"
            )
        };
        let code = |m: &Machine| Arc::clone(&m.program.native_ready);
        let a = machine(&patch("p", 0.5, "x"));
        let b = machine(&patch("damping", 0.7, "x"));
        assert!(a.program.is_native() && b.program.is_native());
        assert!(Arc::ptr_eq(&code(&a), &code(&b)), "the same shape, other names and numbers: one code");
        for other in [patch("p", 0.5, "s"), patch("p", 1.0, "x")] {
            let c = machine(&other);
            assert!(!Arc::ptr_eq(&code(&a), &code(&c)), "{other}");
        }
        // A block called back for (tanh) has no inline code, but what it reads is stored for it.
        let called = |reads: &str| {
            machine(&format!(
                "components:
  x: {{kind: integrator, inputs: [t], ic: 1}}
  y: {{kind: integrator, inputs: [x], ic: 0.5}}
  t: {{kind: function, function: tanh, input: {reads}}}
pens: [{{id: y, signal: y}}]
"
            ))
        };
        let (tx, ty) = (called("x"), called("y"));
        assert!(!tx.program.called_back().is_empty(), "tanh is called back for");
        assert!(!Arc::ptr_eq(&code(&tx), &code(&ty)), "a called-back block reading another signal");
    }
}
