//! The machine's components, one file each: each kind's file declares everything about it
//! (its fields, ports, look, lowering, interpreted value and native code, its equation in the
//! doc comment) and its [`Kind`]; the registry below is one line per kind.
//!
//! A component is built from its patched fields into a [`Component`] whose inputs are
//! [`Term`]s numbering the builder's wires; the machine resolves them to signal indices,
//! giving the flat program the run steps.

pub mod component;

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
pub mod quantizer;
pub mod relay;
pub mod s_surface;
pub mod sample_hold;
pub mod sincos;
pub mod summer;
pub mod switch;
pub mod track_hold;

pub use crate::signal::{sum, Term};
pub use component::{
    shorten, At, Component, Decides, Guard, GuardObject, Hold, Kind, Look, Lowering, Object, Positive, Range, Switched,
    INPUT,
};
pub use function::Function;
pub use integrator::Integrator;
pub use potentiometer::Potentiometer;
pub use summer::Summer;

/// The registry: a new component is one new file and one line here.
pub const KINDS: &[Kind] = &[
    constant::KIND,
    command::KIND,
    potentiometer::KIND,
    summer::SUMMER,
    summer::INVERTER,
    integrator::KIND,
    multiplier::KIND,
    divider::KIND,
    function::KIND,
    limiter::KIND,
    dead_zone::KIND,
    comparator::KIND,
    switch::KIND,
    sincos::SIN,
    sincos::COS,
    track_hold::KIND,
    relay::KIND,
    s_surface::KIND,
    sample_hold::KIND,
    delay::KIND,
    backlash::KIND,
    noise::KIND,
    logic::AND,
    logic::OR,
    logic::NOT,
    flip_flop::KIND,
    min_max::MAX,
    min_max::MIN,
    quantizer::KIND,
];

/// The kind of that name.
pub fn kind(name: &str) -> Option<&'static Kind> {
    KINDS.iter().find(|k| k.name == name)
}
