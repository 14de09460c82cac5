//! The steps every command shares, below the commands that use them: a patch loaded with its
//! mods and settings, its machine built, the run settings resolved and checked, a machine run,
//! and the output checks of a command.

use crate::args::{MethodArg, PatchArgs, Pots, RunSettings};
use crate::output::Outputs;
use crate::Exit;
use anyhow::Context;
use patchboard_engine::{
    BuildOptions, Machine, Method, PotMode, Run, RunConfig, RunRequest, RunRequestError, SensitiveRun, SensitivityError,
};
use patchboard_patch::diag::{clip, QUOTE_LIMIT};
use patchboard_patch::Patch;

/// The patch with its mods and `--set` overrides applied; diagnostics printed on failure. A
/// `--set` of a pot's dial is refused here: the commands that run a machine take it
/// (`load_with_dials`).
pub fn load_patch(a: &PatchArgs) -> anyhow::Result<Patch> {
    load(a, false).map(|(p, _)| p)
}

/// As [`load_patch`], with the `--set`s that dial a pot kept apart, for [`build_machine`].
pub fn load_with_dials(a: &PatchArgs) -> anyhow::Result<(Patch, Dials)> {
    load(a, true)
}

/// Pot dials set with `--set POT=VALUE`: (pot, setting).
pub type Dials = Vec<(String, f64)>;

fn load(a: &PatchArgs, dials_allowed: bool) -> anyhow::Result<(Patch, Dials)> {
    let mut patch = Patch::load(&a.patch).map_err(|d| {
        errln!("{d}");
        Exit(2)
    })?;
    for m in &a.over.mods {
        patch.apply_mod(m).map_err(|d| {
            errln!("{d}");
            Exit(2)
        })?;
    }
    let mut bad = false;
    let mut dials = Dials::new();
    for s in &a.over.sets {
        let result = match s.split_once('=') {
            Some((name, value)) if is_pot(&patch, name.trim()) => {
                dial(name.trim(), value.trim(), dials_allowed).map(|v| dials.push((name.trim().to_string(), v)))
            }
            Some((name, value)) => patch.set(name.trim(), value.trim()),
            None => Err(format!("`--set {s}` must read NAME=VALUE")),
        };
        if let Err(m) = result {
            errln!("error: --set {}: {}", clip(s, QUOTE_LIMIT), clip(&m, 8 * QUOTE_LIMIT));
            bad = true;
        }
    }
    if bad {
        return Err(Exit(2).into());
    }
    Ok((patch, dials))
}

/// Whether `name` is a pot of the patch and no run input or parameter (which `--set` takes
/// first).
fn is_pot(patch: &Patch, name: &str) -> bool {
    patch.input(name).is_none()
        && patch.parameters.get(name).is_none()
        && patch.component(name).is_some_and(|c| c.kind == "pot")
}

/// A pot's dial from `--set POT=VALUE`: a number (the machine checks it lies in [0, 1]).
fn dial(name: &str, value: &str, allowed: bool) -> Result<f64, String> {
    if !allowed {
        return Err(format!(
            "`{name}` is a pot: this command reads the patch, not a machine, so it takes no dial; write the setting into a mod (`set: {{{name}: {{setting: {value}}}}}`) and give it with --mod"
        ));
    }
    patchboard_patch::yaml::parse_number(value)
        .ok_or_else(|| format!("pot `{name}` takes a number in [0, 1], not `{value}`"))
}

pub fn pot_mode(p: Pots) -> PotMode {
    match p {
        Pots::Settings => PotMode::Settings,
        Pots::Computed => PotMode::Computed,
    }
}

/// The machine of `patch`, its pots dialled as `--set` asked.
pub fn build_machine(patch: &Patch, a: &PatchArgs, dials: &Dials) -> anyhow::Result<Machine> {
    let pots = match a.over.pots {
        Pots::Settings => PotMode::Settings,
        Pots::Computed => PotMode::Computed,
    };
    let fail = |d: patchboard_patch::Diagnostics| -> anyhow::Error {
        errln!("{d}");
        Exit(2).into()
    };
    // Native code is made in the background while the run starts interpreted: a short run
    // does not wait for the compile, a long one changes over to it (the same numbers).
    let options = BuildOptions { pots, background: true, ..BuildOptions::default() };
    let mut m = Machine::build(patch, &options).map_err(fail)?;
    m.set_many(dials.iter().map(|(n, v)| (n.as_str(), patchboard_patch::InputValue::Number(*v)))).map_err(fail)?;
    Ok(m)
}

pub fn describe(patch: &Patch) -> String {
    let mut s = patch.title.clone().unwrap_or_else(|| patch.name.clone());
    if !patch.mods.is_empty() {
        s.push_str(&format!(" + {}", patch.mods.join(" + ")));
    }
    s
}

/// The output checks of a command on `patch`: nothing it reads may be written over.
pub fn outputs(patch: &PatchArgs) -> Outputs {
    patch.over.mods.iter().fold(Outputs::new().reads(&patch.patch), |o, m| o.reads(m))
}

/// The run settings: the command line over the patch's `run:` defaults over the engine's.
pub fn run_config(patch: &Patch, a: &RunSettings) -> anyhow::Result<RunConfig> {
    let method = a.method.map(|m| match m {
        MethodArg::Rk4 => Method::Rk4,
        MethodArg::Dopri => Method::Dopri,
    });
    let asked = RunRequest { t_end: a.t_end, dt: a.dt, sample: a.sample, method, halt_on_overload: a.halt_on_overload };
    match RunConfig::for_patch(patch, &asked) {
        Ok(cfg) => Ok(cfg),
        Err(RunRequestError::Method(m)) => Err(anyhow::anyhow!(m)),
        Err(RunRequestError::Invalid(e)) => {
            errln!("error: {e}");
            Err(Exit(2).into())
        }
    }
}

/// Runs `machine` on `cfg`, the settings checked against its program first (a sample-hold's
/// period against the step budget): a bad setting is explained and exits 2.
pub fn run_machine(machine: &Machine, cfg: &RunConfig) -> anyhow::Result<Run> {
    if let Err(e) = cfg.validate_for(machine.program()) {
        errln!("error: {e}");
        return Err(Exit(2).into());
    }
    machine.run(cfg).context("the run failed")
}

/// [`run_machine`] with the sensitivities to `names`: a name that is no number, or a patch the
/// tangents do not follow, is refused (exit 2); a name along which this run has no derivative
/// fails the command (exit 1), saying why.
pub fn run_sensitive(machine: &Machine, cfg: &RunConfig, names: &[String]) -> anyhow::Result<SensitiveRun> {
    if let Err(e) = cfg.validate_for(machine.program()) {
        errln!("error: {e}");
        return Err(Exit(2).into());
    }
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    let s = match machine.run_sensitive(cfg, &names) {
        Ok(s) => s,
        Err(SensitivityError::Run(e)) => return Err(anyhow::Error::new(e).context("the run failed")),
        Err(e) => {
            errln!("error: {e}");
            return Err(Exit(2).into());
        }
    };
    let missing = s.missing();
    for m in &missing {
        errln!("error: {m}");
    }
    if !missing.is_empty() {
        return Err(Exit(1).into());
    }
    Ok(s)
}
