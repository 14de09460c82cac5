//! Diagnosis: from measured recordings to the named cause, the extended patch and its gain,
//! for any patch.
//!
//! A [`RecordingSet`] names the patch's own pens and run inputs ([`manifest`]). Given it and
//! the patch, [`diagnose`] simulates every run through live settings of one built machine,
//! describes where the simulation departs ([`symptoms`]), fits each hypothesis of the
//! [`Catalogue`] — patch modifications read as data, plus a lag on every channel or on one,
//! and the pots the [`screen`] finds most suspect — by output error with the rig's nuisances
//! (offsets, drift) solved in closed form, ranks them by BIC and leave-one-run-out error, adds
//! effects greedily while they pay, weighs each effect's share of the gain against the noise,
//! and says whether the data are consistent with the patch, which effect is missing, or which
//! two it cannot tell apart — with the experiment that would, computed ([`experiment`]).
//! [`report`] and [`charts`] write it out; [`synth`] makes recording sets with a rig's mess.
//! Nothing here knows any particular system.
//!
//! ```
//! use patchboard_diagnose::catalogue::Hypothesis;
//! let lag = Hypothesis::channel_lag("p");
//! assert_eq!((lag.params[0].lo, lag.params[0].neutral), (0.0, 0.0));
//! assert!(lag.is_measurement());
//! let pot = Hypothesis::pot("pot4", 0.15);
//! assert!(pot.params[0].lo <= 0.15 && 0.15 <= pot.params[0].hi);
//! ```

pub mod calibration;
pub mod catalogue;
pub mod charts;
pub mod colour;
mod conclude;
pub mod diagnosis;
pub mod dials;
pub mod experiment;
pub mod extended;
pub mod fit;
mod grow;
pub mod horizon;
pub mod identified;
mod jacobian;
pub mod judge;
pub mod manifest;
pub mod markdown;
pub mod model;
pub mod noise_estimate;
pub mod nuisance;
pub mod numbers;
pub mod optimise;
pub mod reading;
pub mod recordings;
pub mod report;
pub mod report_files;
pub mod reported;
mod rivals;
pub mod screen;
pub mod segments;
pub mod select;
mod stages;
pub mod symptoms;
pub mod synth;
pub mod uncertain;

pub use catalogue::{Catalogue, Hypothesis};
pub use diagnosis::{Diagnosis, Options, Strategy, Verdict};
pub use manifest::{Manifest, RunValue};
pub use nuisance::{Drift, Nuisances, Offsets};
pub use recordings::RecordingSet;
pub use select::diagnose;
pub use synth::{synth, SynthError, SynthOptions};
