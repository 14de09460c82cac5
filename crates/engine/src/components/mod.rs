//! The machine's components, one file each, each with its equation.
//!
//! A component is built from its patched fields into a [`Block`] whose inputs are the
//! patch's [`Input`]s (ids with gains); compiling maps every input to a [`Term`] (a signal
//! index with its gain), giving the flat program the run steps.

use crate::build::{Ctx, Input};

pub mod backlash;
pub mod command;
pub mod comparator;
pub mod constant;
pub mod dead_zone;
pub mod delay;
pub mod divider;
pub mod flip_flop;
pub mod function;
pub mod integrator;
pub mod limiter;
pub mod logic;
pub mod min_max;
pub mod multiplier;
pub mod noise;
pub mod potentiometer;
pub mod relay;
pub mod s_surface;
pub mod sample_hold;
pub mod sincos;
pub mod summer;
pub mod switch;
pub mod track_hold;

pub use backlash::Backlash;
pub use command::Command;
pub use comparator::Comparator;
pub use constant::Constant;
pub use dead_zone::DeadZone;
pub use delay::Delay;
pub use divider::Divider;
pub use flip_flop::FlipFlop;
pub use function::{Function, FunctionGenerator};
pub use integrator::Integrator;
pub use limiter::Limiter;
pub use logic::{Gate, Logic};
pub use min_max::Select;
pub use multiplier::Multiplier;
pub use noise::Noise;
pub use potentiometer::Potentiometer;
pub use relay::Relay;
pub use s_surface::SSurface;
pub use sample_hold::SampleHold;
pub use sincos::SinCos;
pub use summer::Summer;
pub use switch::Switch;
pub use track_hold::TrackHold;

/// A compiled input: the index of the source signal and the amplifier input gain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Term {
    pub src: u32,
    pub gain: f64,
}

impl Term {
    /// `gain · v[src]`.
    #[inline(always)]
    pub fn read(&self, v: &[f64]) -> f64 {
        self.gain * v[self.src as usize]
    }
}

/// Σ gᵢ·uᵢ over a list of compiled inputs, from the first term on (native code sums in the
/// same order, so both agree to the bit); 0 for no terms.
#[inline(always)]
pub fn sum(terms: &[Term], v: &[f64]) -> f64 {
    let Some((first, rest)) = terms.split_first() else { return 0.0 };
    let mut s = first.read(v);
    for t in rest {
        s += t.read(v);
    }
    s
}

/// Every component, generic over how an input is named: `Input` when built, `Term` when
/// compiled.
#[derive(Debug, Clone, PartialEq)]
pub enum Block<S> {
    Constant(Constant),
    Command(Command),
    Potentiometer(Potentiometer<S>),
    Summer(Summer<S>),
    Integrator(Integrator<S>),
    Multiplier(Multiplier<S>),
    Divider(Divider<S>),
    Function(FunctionGenerator<S>),
    Limiter(Limiter<S>),
    DeadZone(DeadZone<S>),
    Comparator(Comparator<S>),
    Switch(Switch<S>),
    SinCos(SinCos<S>),
    TrackHold(TrackHold<S>),
    SampleHold(SampleHold<S>),
    SSurface(SSurface<S>),
    Relay(Relay<S>),
    Delay(Delay<S>),
    Backlash(Backlash<S>),
    Noise(Noise),
    Logic(Logic<S>),
    FlipFlop(FlipFlop<S>),
    Select(Select<S>),
}

impl<S> Block<S> {
    /// Every input, for the graph.
    pub fn inputs(&self) -> Vec<&S> {
        match self {
            Block::Constant(_) | Block::Command(_) | Block::Noise(_) => vec![],
            Block::Potentiometer(c) => vec![&c.input],
            Block::Summer(c) => c.inputs.iter().collect(),
            Block::Integrator(c) => c
                .inputs
                .iter()
                .chain(&c.ic_input)
                .chain(c.ic_control.as_ref().map(|c| &c.0))
                .chain(c.hold.as_ref().map(|c| &c.0))
                .collect(),
            Block::Multiplier(c) => vec![&c.a, &c.b],
            Block::Divider(c) => vec![&c.numerator, &c.denominator],
            Block::Function(c) => vec![&c.input],
            Block::Limiter(c) => vec![&c.input],
            Block::DeadZone(c) => [Some(&c.input), c.bias.as_ref().map(|b| &b.0), c.bias.as_ref().map(|b| &b.1)]
                .into_iter()
                .flatten()
                .collect(),
            Block::Comparator(c) => c.inputs.iter().collect(),
            Block::Switch(c) => {
                [Some(&c.control), Some(&c.positive), c.negative.as_ref()].into_iter().flatten().collect()
            }
            Block::SinCos(c) => vec![&c.input],
            Block::TrackHold(c) => vec![&c.input, &c.control],
            Block::SampleHold(c) => vec![&c.input],
            Block::SSurface(c) => vec![&c.error, &c.rate],
            Block::Relay(c) => c.inputs.iter().collect(),
            Block::Delay(c) => vec![&c.input],
            Block::Backlash(c) => vec![&c.input],
            Block::Logic(c) => c.inputs.iter().collect(),
            Block::FlipFlop(c) => vec![&c.set, &c.reset],
            Block::Select(c) => c.inputs.iter().collect(),
        }
    }

    /// Whether the output depends on the inputs at the same instant. Integrators,
    /// sample-holds, relays, flip-flops and delays do not, so they break loops.
    pub fn feeds_through(&self) -> bool {
        !matches!(
            self,
            Block::Integrator(_) | Block::SampleHold(_) | Block::Relay(_) | Block::FlipFlop(_) | Block::Delay(_)
        )
    }

    /// Whether the output is an amplifier's, which overloads beyond ±1 machine unit.
    /// Pots only attenuate; comparators and commands are checked where they are built.
    pub fn can_overload(&self) -> bool {
        match self {
            Block::Potentiometer(_)
            | Block::Comparator(_)
            | Block::Constant(_)
            | Block::Relay(_)
            | Block::Logic(_)
            | Block::FlipFlop(_)
            | Block::SSurface(_) => false,
            Block::Summer(s) => s.limits.is_none(),
            _ => true,
        }
    }

    /// The same block with every input renamed by `f`.
    pub fn map<T>(self, f: &mut impl FnMut(S) -> T) -> Block<T> {
        match self {
            Block::Constant(c) => Block::Constant(c),
            Block::Command(c) => Block::Command(c),
            Block::Potentiometer(c) => Block::Potentiometer(Potentiometer { input: f(c.input), setting: c.setting }),
            Block::Summer(c) => Block::Summer(Summer {
                inputs: c.inputs.into_iter().map(&mut *f).collect(),
                scale: c.scale,
                limits: c.limits,
                feedback: c.feedback,
            }),
            Block::Integrator(c) => Block::Integrator(Integrator {
                inputs: c.inputs.into_iter().map(&mut *f).collect(),
                ic: c.ic,
                limits: c.limits,
                ic_input: c.ic_input.map(&mut *f),
                ic_control: c.ic_control.map(|(t, s)| (f(t), s)),
                hold: c.hold.map(|(t, s)| (f(t), s)),
            }),
            Block::Multiplier(c) => Block::Multiplier(Multiplier { a: f(c.a), b: f(c.b) }),
            Block::Divider(c) => Block::Divider(Divider { numerator: f(c.numerator), denominator: f(c.denominator) }),
            Block::Function(c) => Block::Function(FunctionGenerator { input: f(c.input), function: c.function }),
            Block::Limiter(c) => Block::Limiter(Limiter { input: f(c.input), lo: c.lo, hi: c.hi }),
            Block::DeadZone(c) => {
                Block::DeadZone(DeadZone { input: f(c.input), width: c.width, bias: c.bias.map(|(a, b)| (f(a), f(b))) })
            }
            Block::Comparator(c) => {
                Block::Comparator(Comparator { inputs: c.inputs.into_iter().map(f).collect(), slot: c.slot })
            }
            Block::Switch(c) => Block::Switch(Switch {
                control: f(c.control),
                positive: f(c.positive),
                negative: c.negative.map(&mut *f),
            }),
            Block::SinCos(c) => {
                Block::SinCos(SinCos { input: f(c.input), full_scale_deg: c.full_scale_deg, cosine: c.cosine })
            }
            Block::TrackHold(c) => {
                Block::TrackHold(TrackHold { input: f(c.input), control: f(c.control), slot: c.slot, hold: c.hold })
            }
            Block::SampleHold(c) => Block::SampleHold(SampleHold { input: f(c.input), period: c.period, slot: c.slot }),
            Block::SSurface(c) => Block::SSurface(SSurface { error: f(c.error), rate: f(c.rate), ke: c.ke, kv: c.kv }),
            Block::Relay(c) => Block::Relay(Relay {
                inputs: c.inputs.into_iter().map(f).collect(),
                on: c.on,
                off: c.off,
                slot: c.slot,
            }),
            Block::Delay(c) => {
                Block::Delay(Delay { input: f(c.input), delay: c.delay, initial: c.initial, slot: c.slot })
            }
            Block::Backlash(c) => Block::Backlash(Backlash { input: f(c.input), half: c.half, slot: c.slot }),
            Block::Noise(c) => Block::Noise(c),
            Block::Logic(c) => {
                Block::Logic(Logic { gate: c.gate, inputs: c.inputs.into_iter().map(f).collect(), slot: c.slot })
            }
            Block::FlipFlop(c) => {
                Block::FlipFlop(FlipFlop { set: f(c.set), reset: f(c.reset), initial: c.initial, slot: c.slot })
            }
            Block::Select(c) => Block::Select(Select { inputs: c.inputs.into_iter().map(f).collect(), max: c.max }),
        }
    }
}

/// One kind of component: its name in a patch, what it is, and how to build it.
pub struct Kind {
    pub name: &'static str,
    pub summary: &'static str,
    pub build: fn(&mut Ctx) -> Option<Block<Input>>,
}

/// The registry: a new component is one new file and one line here.
pub const KINDS: &[Kind] = &[
    Kind { name: "constant", summary: "reference voltage: a fixed machine-unit value", build: constant::build },
    Kind {
        name: "command",
        summary: "a run input or inline steps/ramp, divided by its full scale",
        build: command::build,
    },
    Kind { name: "pot", summary: "coefficient potentiometer: a·u, a ∈ [0, 1]", build: potentiometer::build },
    Kind {
        name: "summer",
        summary: "inverting summer: −Σ gᵢ·uᵢ (optionally a feedback pot and a feedback limiter)",
        build: summer::build,
    },
    Kind { name: "inverter", summary: "inverter: −u", build: summer::build_inverter },
    Kind {
        name: "integrator",
        summary: "inverting integrator, optionally limited, with IC/HOLD mode control: −(IC + ∫Σ gᵢ·uᵢ dt)",
        build: integrator::build,
    },
    Kind { name: "multiplier", summary: "x·y", build: multiplier::build },
    Kind { name: "divider", summary: "x/y", build: divider::build },
    Kind {
        name: "function",
        summary: "function generator: abs, sign, sqrt_abs, signed_sqrt, x_abs_x, square, table, log, exp, tanh",
        build: function::build,
    },
    Kind { name: "limiter", summary: "saturation between lo and hi", build: limiter::build },
    Kind { name: "dead_zone", summary: "dead zone of half-width d: u − d, 0, u + d", build: dead_zone::build },
    Kind { name: "comparator", summary: "+1 when Σ gᵢ·uᵢ > 0, else −1", build: comparator::build },
    Kind {
        name: "switch",
        summary: "electronic switch: `positive` when control > 0, else `negative`",
        build: switch::build,
    },
    Kind { name: "sin", summary: "sine generator: sin(u·full-scale angle)", build: sincos::build_sin },
    Kind { name: "cos", summary: "cosine generator: cos(u·full-scale angle)", build: sincos::build_cos },
    Kind {
        name: "track_hold",
        summary: "tracks its input while control > 0, holds otherwise",
        build: track_hold::build,
    },
    Kind {
        name: "relay",
        summary: "relay with hysteresis: +1 above `on`, −1 below `off`, holds between",
        build: relay::build,
    },
    Kind {
        name: "s_surface",
        summary: "S-surface controller: 2/(1 + exp(−k_e·e − k_v·ė)) − 1",
        build: s_surface::build,
    },
    Kind {
        name: "sample_hold",
        summary: "samples its input every `period` seconds and holds it",
        build: sample_hold::build,
    },
    Kind { name: "delay", summary: "time delay (transport lag): u(t − τ)", build: delay::build },
    Kind { name: "backlash", summary: "backlash, play b: clamp(y, u − b/2, u + b/2)", build: backlash::build },
    Kind { name: "noise", summary: "band-limited seeded noise of rms σ and bandwidth f_c", build: noise::build },
    Kind { name: "and", summary: "logic AND: +1 when every input > 0, else −1", build: logic::build_and },
    Kind { name: "or", summary: "logic OR: +1 when any input > 0, else −1", build: logic::build_or },
    Kind { name: "not", summary: "logic NOT: +1 when the input ≤ 0, else −1", build: logic::build_not },
    Kind {
        name: "flip_flop",
        summary: "set–reset flip-flop: +1 once set > 0, −1 once reset > 0, holds between",
        build: flip_flop::build,
    },
    Kind { name: "max", summary: "greatest of: max gᵢ·uᵢ", build: min_max::build_max },
    Kind { name: "min", summary: "least of: min gᵢ·uᵢ", build: min_max::build_min },
];
