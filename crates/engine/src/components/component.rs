//! What a kind of component is, declared once in its own file.
//!
//! A kind is a [`Kind`]: its name in a patch, its summary, its builder, its named ports and
//! how a schematic draws it. What the builder returns is a [`Component`]: the block itself,
//! which says what it reads, whether its output follows its inputs at once, how it lowers into
//! the program (switches, held values, watched ranges, breakpoints), its interpreted value,
//! and — when it is computed inline — its numbers and its native code. Nothing outside the
//! kind's file knows any of this: the machine, the interpreter, the JIT and the schematic ask.

use crate::build::Ctx;
use crate::jit::emitter::Emitter;
use crate::jit::walk::Walk;
use crate::signal::Term;
use cranelift_codegen::ir::Value;
use std::any::{Any, TypeId};
use std::fmt::Debug;

/// One kind of component: its name in a patch, what it is, how to build it, its named input
/// ports and how a schematic draws it.
pub struct Kind {
    pub name: &'static str,
    pub summary: &'static str,
    pub build: fn(&mut Ctx) -> Option<Box<dyn Component>>,
    /// Every field that names a wire (`input`, `inputs`, named ports such as a switch's
    /// `control`), each with the label its wire carries in a schematic (`ctl`; empty: none).
    pub ports: &'static [(&'static str, &'static str)],
    /// How a schematic draws one: its symbol and what it writes inside and beside it.
    pub look: fn(&patchboard_patch::Component) -> Look,
}

/// The ports of a block with one or more unlabelled inputs (`input`, `inputs`).
pub const INPUT: &[(&str, &str)] = &[("input", ""), ("inputs", "")];

/// `s` cut to `max` characters with an ellipsis, for a schematic's labels.
pub fn shorten(s: &str, max: usize) -> String {
    if s.chars().count() <= max {
        s.to_string()
    } else {
        format!("{}…", s.chars().take(max - 1).collect::<String>())
    }
}

/// How a schematic draws a component: a symbol by name (the plot crate's, e.g. `summer`,
/// `integrator`; `block` for a plain box), the text inside it and lines beside it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Look {
    pub symbol: &'static str,
    pub inside: Option<String>,
    pub lines: Vec<String>,
}

impl Look {
    pub fn new(symbol: &'static str) -> Look {
        Look { symbol, ..Look::default() }
    }

    /// A plain box with the kind's name inside (shortened).
    pub fn block(c: &patchboard_patch::Component) -> Look {
        Look::new("block").inside(shorten(&c.kind, 6))
    }

    pub fn inside(mut self, text: impl Into<String>) -> Look {
        self.inside = Some(text.into());
        self
    }

    pub fn line(mut self, text: impl Into<String>) -> Look {
        self.lines.push(text.into());
        self
    }

    /// A field's text as a schematic prints it (a true minus sign), when the field is text.
    pub fn text(c: &patchboard_patch::Component, key: &str) -> Option<String> {
        c.field(key).and_then(|n| n.as_str()).map(|s| s.trim().replace('-', "−"))
    }
}

/// What a block reads at an instant: problem time `tp`, the time `pp` whose command pieces
/// hold, the signals `v` computed so far, the switches `sw` and the held values.
#[derive(Clone, Copy)]
pub struct At<'a> {
    pub tp: f64,
    pub pp: f64,
    pub v: &'a [f64],
    pub sw: &'a [f64],
    pub held: &'a [f64],
}

/// A built block. Its inputs are [`Term`]s: numbered among the builder's wires when built,
/// signal indices once the machine has resolved them.
pub trait Component: Debug + Send + Sync + Object {
    /// Every input, in the order the block reads them.
    fn inputs(&self) -> Vec<Term>;

    /// Every input, to be renamed (resolved, or folded through pots and inverters).
    fn inputs_mut(&mut self) -> Vec<&mut Term>;

    /// Whether the output depends on the inputs at the same instant. Blocks that remember
    /// (integrators, sample-holds, relays, flip-flops, delays) do not, so they break loops.
    fn feeds_through(&self) -> bool {
        true
    }

    /// Whether the output is an amplifier's, which overloads beyond ±1 machine unit.
    fn can_overload(&self) -> bool {
        true
    }

    /// A linear block that every reader may read through instead, as a gain on its input
    /// (a pot, a unit inverter): decided by the structure alone, never by a number.
    fn alias(&self) -> Option<Term> {
        None
    }

    /// The inputs across whose sign the output jumps while every mode is held (a switch's
    /// control, the input of a sign function or of a staircase), `None` for a block whose output is
    /// continuous in its inputs. A run locates such a jump only where the input is itself a
    /// switch's output ([`Component::switched`]); elsewhere a run's sensitivities refuse it.
    fn jumps_across(&self) -> Option<Vec<Term>> {
        None
    }

    /// Whether the output is a switch's, changing only at located instants.
    fn switched(&self) -> bool {
        false
    }

    /// Claims what the block needs of the program (switches, held values, watched input
    /// ranges, breakpoints) and remembers where they are; `signal` is its own output.
    fn lower(&mut self, _signal: u32, _l: &mut Lowering) {}

    /// The output from the signals before it: the interpreter's evaluation, and what native
    /// code calls back for when the block is not [`Component::inline`].
    fn value(&self, at: &At) -> f64;

    /// The output's partial derivative in each input of [`Component::inputs`] in turn, into
    /// `d` (in the signal, the term's gain within), every mode held as `at` holds it: what a
    /// run's sensitivities chain (`linear.rs`). `false`: the block gives none, and they
    /// are taken by differences of its value.
    fn partials(&self, _at: &At, _d: &mut [f64]) -> bool {
        false
    }

    /// Native code for [`Component::partials`] where it gives them: one value per input, the
    /// same numbers to the bit, read from the block's laid-out numbers (the emitter is at their
    /// start, [`Emitter::rewind`] goes back to it). `None`: native code takes them by
    /// differences of the block's inline code, as the interpreter does of its value.
    fn emit_partials(&self, _e: &mut Emitter) -> Option<Vec<Value>> {
        None
    }

    /// Whether [`Component::partials`] are the same at every point (a linear block's), so a
    /// run takes them once.
    fn linear(&self) -> bool {
        false
    }

    /// Whether native code computes the block itself (with [`Component::layout`] and
    /// [`Component::emit`]); otherwise it calls back for [`Component::value`]. Decided here
    /// alone.
    fn inline(&self) -> bool {
        false
    }

    /// The numbers the inline code reads, in the order [`Component::emit`] reads them, and
    /// what of the block's shape the code depends on (`w.shape`).
    fn layout(&self, _w: &mut Walk) {}

    /// The inline code: the same value as [`Component::value`], to the bit. `index` is the
    /// block's place among the program's ops.
    fn emit(&self, _e: &mut Emitter, _index: usize) -> Value {
        unreachable!("{self:?} is called back for, not inline")
    }
}

/// What every component is besides its behaviour: cloned behind a box, and asked what it is.
pub trait Object {
    fn clone_box(&self) -> Box<dyn Component>;
    fn as_any(&self) -> &dyn Any;
    fn as_any_mut(&mut self) -> &mut dyn Any;
    /// The kind's type, for the shape native code is compiled for.
    fn kind_id(&self) -> TypeId;
    /// Whether `other` is the same block with the same numbers.
    fn same(&self, other: &dyn Component) -> bool;
}

impl<T: Component + Clone + PartialEq + 'static> Object for T {
    fn clone_box(&self) -> Box<dyn Component> {
        Box::new(self.clone())
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
    fn as_any_mut(&mut self) -> &mut dyn Any {
        self
    }
    fn kind_id(&self) -> TypeId {
        TypeId::of::<T>()
    }
    fn same(&self, other: &dyn Component) -> bool {
        other.as_any().downcast_ref::<T>().is_some_and(|o| o == self)
    }
}

impl Clone for Box<dyn Component> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}

/// What decides a switch (a discrete mode held through each step, whose change the run
/// locates): a comparator's sum, a relay's thresholds, a gate, a flip-flop, a track-hold's
/// control, an integrator's mode control.
pub trait Guard: Debug + Send + Sync + GuardObject {
    /// The switch's value the signals `v` call for, given the present one.
    fn decide(&self, v: &[f64], now: f64) -> f64;

    /// The switch's value before the run settles it.
    fn initial(&self) -> f64 {
        -1.0
    }

    /// The mode's name after its component's id in an event (`ic` and `hold`, an
    /// integrator's two), when the component has more than one.
    fn mode(&self) -> Option<&'static str> {
        None
    }

    /// The event function of the switch away from `now`: a number of the signals `v` that
    /// passes through zero where [`Guard::decide`] turns (a comparator's sum, a relay's sum
    /// less the threshold it would cross, a gate's least or greatest input), from which a
    /// run's sensitivities take how the instant of a switch moves with a parameter. `None` for
    /// a guard that turns only when another switch does (a flip-flop): no derivative is taken
    /// across its switch alone.
    fn margin(&self, _v: &[f64], _now: f64) -> Option<f64> {
        None
    }

    /// The numbers [`Guard::emit`] reads, in its order, and the shape it depends on.
    fn layout(&self, w: &mut Walk);

    /// Native code for [`Guard::decide`] (`now`: the present value): the same, to the bit.
    fn emit(&self, e: &mut Emitter, now: Value) -> Value;
}

/// A guard whose switch is its block's output (a comparator, relay, gate or flip-flop): the
/// inputs it decides from, and whether it remembers (its output then does not follow its
/// inputs at the same instant, so a loop through it is not algebraic).
pub trait Decides: Guard + Clone + PartialEq + 'static {
    const REMEMBERS: bool;
    fn inputs(&self) -> Vec<Term>;
    fn inputs_mut(&mut self) -> Vec<&mut Term>;
}

/// The block of a [`Decides`] guard: its output is the switch the guard decides, a logic level
/// (±1, never an amplifier's), read from the switches at `slot`.
#[derive(Debug, Clone, PartialEq)]
pub struct Switched<G> {
    pub guard: G,
    pub slot: u32,
}

impl<G: Decides> Switched<G> {
    pub fn boxed(guard: G) -> Box<dyn Component> {
        Box::new(Switched { guard, slot: 0 })
    }
}

impl<G: Decides> Component for Switched<G> {
    fn inputs(&self) -> Vec<Term> {
        self.guard.inputs()
    }
    fn inputs_mut(&mut self) -> Vec<&mut Term> {
        self.guard.inputs_mut()
    }
    fn feeds_through(&self) -> bool {
        !G::REMEMBERS
    }
    fn can_overload(&self) -> bool {
        false
    }
    fn switched(&self) -> bool {
        true
    }
    fn lower(&mut self, signal: u32, l: &mut Lowering) {
        self.slot = l.switch(signal, Box::new(self.guard.clone()));
    }
    fn value(&self, at: &At) -> f64 {
        at.sw[self.slot as usize]
    }
    /// Nought: the switch holds between located instants.
    fn partials(&self, _: &At, d: &mut [f64]) -> bool {
        d.fill(0.0);
        true
    }
    fn linear(&self) -> bool {
        true
    }
    fn inline(&self) -> bool {
        true
    }
    fn layout(&self, w: &mut Walk) {
        w.shape(self.slot);
    }
    fn emit(&self, e: &mut Emitter, _: usize) -> Value {
        e.switch(self.slot)
    }
}

/// Guards cloned behind a box, and told apart for the shape.
pub trait GuardObject {
    fn clone_box(&self) -> Box<dyn Guard>;
    fn kind_id(&self) -> TypeId;
}

impl<T: Guard + Clone + 'static> GuardObject for T {
    fn clone_box(&self) -> Box<dyn Guard> {
        Box::new(self.clone())
    }
    fn kind_id(&self) -> TypeId {
        TypeId::of::<T>()
    }
}

impl Clone for Box<dyn Guard> {
    fn clone(&self) -> Self {
        GuardObject::clone_box(&**self)
    }
}

/// A value a block carries from instant to instant, outside the integrators, at `slot` of
/// the held values: what the run does with it between steps.
#[derive(Debug, Clone, PartialEq)]
pub enum Hold {
    /// Follows the input while `switch` is on (a track-hold).
    Track { input: Term, switch: u32, slot: u32 },
    /// The input at every multiple of `period`, problem time (a sample-hold).
    Sample { input: Term, period: f64, slot: u32 },
    /// The output kept within `half` of the input, taken at every instant (a backlash).
    Backlash { input: Term, half: f64, slot: u32 },
    /// The input's history, kept by the run, which lays out the polynomial for each step at
    /// `slot` (`delay::HELD` numbers); `delay` in problem time.
    Delay { input: Term, delay: f64, slot: u32 },
}

/// An input range a block must be driven within (else its overload lamp lights): the block's
/// signal, its input, and the range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    pub signal: u32,
    pub input: Term,
    pub lo: f64,
    pub hi: f64,
}

/// What the blocks claim of the program as they are lowered, in evaluation order.
#[derive(Debug, Default)]
pub struct Lowering {
    pub(crate) guards: Vec<(u32, Box<dyn Guard>)>,
    pub(crate) holds: Vec<Hold>,
    /// The signal of each hold's block.
    pub(crate) holders: Vec<u32>,
    pub(crate) held_len: usize,
    pub(crate) ranges: Vec<Range>,
    pub(crate) breaks: Vec<f64>,
}

impl Lowering {
    /// A switch of block `signal`, decided by `guard`: its slot among the switches.
    pub fn switch(&mut self, signal: u32, guard: Box<dyn Guard>) -> u32 {
        self.guards.push((signal, guard));
        (self.guards.len() - 1) as u32
    }

    /// The slot the next held value will take.
    pub fn next_held(&self) -> u32 {
        self.held_len as u32
    }

    /// A held value of block `signal`, taking `len` numbers from [`Lowering::next_held`].
    pub fn hold(&mut self, signal: u32, hold: Hold, len: usize) {
        self.holds.push(hold);
        self.holders.push(signal);
        self.held_len += len;
    }

    /// An input range block `signal` watches.
    pub fn range(&mut self, signal: u32, input: Term, lo: f64, hi: f64) {
        self.ranges.push(Range { signal, input, lo, hi });
    }

    /// Times (problem time) at which the block's output jumps or kinks: steps land on them.
    pub fn breaks(&mut self, times: impl IntoIterator<Item = f64>) {
        self.breaks.extend(times);
    }
}

/// The guard of a mode control (a track-hold's, an integrator's IC or HOLD): on (+1) while the
/// control signal is positive, else −1; the mode's name when its component has several.
#[derive(Debug, Clone, PartialEq)]
pub struct Positive(pub Term, pub Option<&'static str>);

impl Guard for Positive {
    fn mode(&self) -> Option<&'static str> {
        self.1
    }
    fn decide(&self, v: &[f64], _: f64) -> f64 {
        if self.0.read(v) > 0.0 {
            1.0
        } else {
            -1.0
        }
    }
    fn margin(&self, v: &[f64], _: f64) -> Option<f64> {
        Some(self.0.read(v))
    }
    fn layout(&self, w: &mut Walk) {
        w.term(&self.0);
    }
    fn emit(&self, e: &mut Emitter, _: Value) -> Value {
        let c = e.read(&self.0);
        let zero = e.f64(0.0);
        let pos = e.gt(c, zero);
        let (one, minus) = (e.f64(1.0), e.f64(-1.0));
        e.select(pos, one, minus)
    }
}
