//! The thesis's patches against the thesis: the equations, Table II, the scale.

mod communicated;
mod crosscheck;
mod damping;
mod hypotheses;
mod pots;
