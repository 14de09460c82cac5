//! patchboard's tests: the examples of what it does.

mod architecture;
mod cli;
mod course;
mod desk;
mod diagnosis;
mod docs;
mod engine;
mod errors;
mod faults;
mod robust;
mod support;
mod textbook;
mod thesis;
