//! The pot check against Table II, and the scale of the corrected baseline.
