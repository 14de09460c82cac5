//! The analog machine of patchboard.
//!
//! A [`Machine`] is a patch validated and compiled into a flat [`Program`]: one signal per
//! component, the algebraic blocks in topological order, the integrators as states. Running
//! it steps the program with RK4 or with Dormand–Prince (every mode change located on both:
//! comparator and relay flips, track-hold instants, integrator stops), records the patch's
//! pens and lights an [`Overload`] lamp for any amplifier beyond ±1 machine unit. Run inputs,
//! parameters and pot dials are live: [`Machine::set`] changes them without building again, and
//! [`Machine::rep_op`] runs a patch repetitively with a setting stepped between repetitions.
//! Machine semantics follow the CI-5000 / EAI machines:
//! summers and integrators invert, pots attenuate, ±1 is the reference.
//!
//! ```
//! use patchboard_engine::{BuildOptions, Machine, RunConfig};
//! use patchboard_patch::Patch;
//! # let dir = std::env::temp_dir().join("patchboard-doc-lib");
//! # std::fs::create_dir_all(&dir).unwrap();
//! let path = dir.join("decay.yaml");
//! std::fs::write(&path, "components:\n  x: {kind: integrator, inputs: [x], ic: -1}\npens:\n  - {id: x, signal: x}\n").unwrap();
//! let machine = Machine::build(&Patch::load(&path).unwrap(), &BuildOptions::default()).unwrap();
//! let run = machine.run(&RunConfig { t_end: 1.0, ..RunConfig::default() }).unwrap();
//! let x = run.recording.column("x").unwrap();
//! assert!((x.last().unwrap() - (-1.0f64).exp()).abs() < 1e-9); // ẋ = −x, x(0) = 1
//! ```

pub mod board;
pub mod build;
pub mod components;
pub mod config;
pub mod csv;
mod dopri;
pub mod family;
pub mod jit;
mod linear;
pub mod machine;
pub mod overload;
pub mod program;
pub mod recorder;
mod repop;
mod rk4;
mod run;
pub mod scaling;
mod sensitive;
pub mod settings;
pub mod signal;
mod sim;
mod solver;
pub mod stats;
mod tangent;
mod tape;

pub use build::{Input, PotMode};
pub use config::{Method, RunConfig, RunError, RunRequest, RunRequestError};
pub use machine::{BuildOptions, Machine};
pub use overload::{Overload, Peak};
pub use program::{Modes, Program};
pub use recorder::{shortest, Divergence, Event, Knot, Recording, Run};
pub use repop::{RepOp, RepOpError};
pub use sensitive::{write_sensitivities, SensitiveRun, Sensitivity, SensitivityError, CHAIN_COST};
pub use settings::KnobKind;
pub use tangent::{Way, CHAINED_FROM};
