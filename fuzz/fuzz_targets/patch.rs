//! Any text as a patch: loaded (its parameter file, bases and mods resolved beside the
//! project's patches), built by the interpreter, and run briefly. A panic, an abort, a stack
//! overflow or a hang is a finding; diagnostics are the answer the loader owes.
#![no_main]

use libfuzzer_sys::fuzz_target;
use patchboard_engine::{BuildOptions, Machine, RunConfig};
use patchboard_patch::Patch;
use std::path::PathBuf;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    // Inside patches/, so that `parameters: table1.yaml` and the mods resolve.
    let path = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../patches/fuzzed.yaml"));
    let Ok(patch) = Patch::parse(text, &path) else { return };
    let Ok(machine) = Machine::build(&patch, &BuildOptions { interpret: true, ..BuildOptions::default() }) else {
        return;
    };
    let cfg = RunConfig { t_end: 0.02, dt: 1e-3, sample: 1e-3, max_steps: 20_000, ..RunConfig::default() };
    if cfg.validate_for(machine.program()).is_ok() {
        let _ = machine.run(&cfg);
    }
});
