//! Diagnosis: from measured recordings to the named cause, the extended patch and its gain.
//!
//! Given a [`RecordingSet`] and the patch that simulates the system, [`diagnose`] simulates
//! every run, describes where the simulation departs ([`symptoms`]), fits each hypothesis of
//! the [`hypotheses::CATALOGUE`] (each a patch modification with free parameters) by output
//! error, ranks them by BIC and by leave-one-run-out prediction error, adds effects greedily
//! while they pay, and says whether the data are consistent with the patch, which effect is
//! missing, or which two it cannot tell apart. [`report`] writes `report.json`, `report.md`,
//! `extended.yaml` and the charts. [`synth`] makes recording sets from a patch for tests and
//! experiment planning. Everything runs through the public API of the engine.
//!
//! ```
//! use patchboard_diagnose::hypotheses::{find, separating_experiment, CATALOGUE};
//! let h = find("rate_damping_speed").unwrap();
//! assert_eq!(h.params[0].name, "c0");
//! assert!(CATALOGUE.iter().all(|h| h.params.iter().all(|p| p.lo <= p.neutral && p.neutral <= p.hi)));
//! assert!(separating_experiment("rate_damping", "rate_damping_speed").contains("second ship speed"));
//! ```

pub mod fit;
pub mod hypotheses;
pub mod recordings;
pub mod report;
pub mod select;
pub mod simulate;
pub mod symptoms;
pub mod synth;

pub use recordings::{DataError, RecordingSet};
pub use select::{diagnose, Diagnosis, Options, Verdict};
pub use synth::{synth, SynthOptions};
