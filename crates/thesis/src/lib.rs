//! The steering gear of Wessman (1972), equations 1–13, written directly in Rust.
//!
//! Not a patch: the same physics in physical units, stepped with the same classical RK4, so
//! that the reconstructed Figure 4 patch can be held to it sample by sample and the compiled
//! patch's speed can be compared with hand-written code.
//!
//! ```
//! use patchboard_thesis::reference::{Gear, Mods};
//! let samples = Gear { theta0: 35.0, speed_ratio: 1.0, mods: Mods::default() }.run(2.0, 5e-4, 0.01);
//! let [t, theta, ..] = samples[samples.len() - 1];
//! assert_eq!(t, 2.0);
//! assert!(theta > 3.0 && theta < 12.0); // slewing at about 4.5 °/s
//! ```

pub mod reference;
