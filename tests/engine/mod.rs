//! The machine itself: each component against its definition, the solvers against analytic
//! solutions, stops and events.

mod components;
mod events;
mod kinds;
mod modes;
mod native;
mod sensitivities;
mod solvers;
