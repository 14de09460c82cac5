//! `patchboard run`: the recording in physical units, with what the summary prints, and the
//! sensitivities `--sensitivity` asks for.

use super::{array, bad, build, describe, load_patch, pot_mode, raise, run_failed, Fail};
use patchboard_engine::recorder::sample_time;
use patchboard_engine::{Machine, Method, Run, RunConfig, RunRequest, Sensitivity, SensitivityError};
use patchboard_patch::Patch;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::path::PathBuf;

/// The run settings of `patchboard run`: the arguments over the patch's `run:` defaults over
/// the engine's (the CLI's `setup::run_config`).
struct RunArgs {
    t_end: Option<f64>,
    dt: Option<f64>,
    sample: Option<f64>,
    method: Option<String>,
    halt_on_overload: bool,
}

fn run_config(patch: &Patch, a: &RunArgs) -> Result<RunConfig, Fail> {
    let method: Option<Method> = a.method.as_deref().map(str::parse).transpose().map_err(bad)?;
    let asked = RunRequest { t_end: a.t_end, dt: a.dt, sample: a.sample, method, halt_on_overload: a.halt_on_overload };
    RunConfig::for_patch(patch, &asked).map_err(bad)
}

/// `patchboard run`: the recording in physical units, with what the summary prints, and
/// ∂pen/∂p for each name of `sensitivity` (`--sensitivity`).
#[pyfunction]
#[pyo3(signature = (patch, mods, sets, t_end=None, dt=None, sample=None, method=None, pots="settings", halt_on_overload=false, sensitivity=Vec::new()))]
#[allow(clippy::too_many_arguments)]
pub fn run<'py>(
    py: Python<'py>,
    patch: PathBuf,
    mods: Vec<PathBuf>,
    sets: Vec<(String, String)>,
    t_end: Option<f64>,
    dt: Option<f64>,
    sample: Option<f64>,
    method: Option<String>,
    pots: &str,
    halt_on_overload: bool,
    sensitivity: Vec<String>,
) -> PyResult<Bound<'py, PyDict>> {
    let pots = pot_mode(pots).map_err(|f| raise(py, f))?;
    let args = RunArgs { t_end, dt, sample, method, halt_on_overload };
    let done = py.detach(move || -> Result<(Patch, Machine, RunConfig, Run, Vec<Sensitivity>), Fail> {
        let patch = load_patch(&patch, &mods, &sets)?;
        let machine = build(&patch, pots)?;
        let cfg = run_config(&patch, &args)?;
        cfg.validate_for(machine.program()).map_err(bad)?;
        let failed = |e: &dyn std::fmt::Display| run_failed(format!("the run failed: {e}"));
        if sensitivity.is_empty() {
            let run = machine.run(&cfg).map_err(|e| failed(&e))?;
            return Ok((patch, machine, cfg, run, Vec::new()));
        }
        let names: Vec<&str> = sensitivity.iter().map(String::as_str).collect();
        let s = match machine.run_sensitive(&cfg, &names) {
            Ok(s) => s,
            Err(SensitivityError::Run(e)) => return Err(failed(&e)),
            Err(e) => return Err(bad(e)),
        };
        let missing = s.missing();
        if !missing.is_empty() {
            return Err(run_failed(missing.join("\n")));
        }
        Ok((patch, machine, cfg, s.run, s.sensitivities))
    });
    let (patch, machine, cfg, r, sens) = done.map_err(|f| raise(py, f))?;

    let out = PyDict::new(py);
    out.set_item("title", describe(&patch))?;
    out.set_item("patch", patch.file.display().to_string())?;
    let rec = &r.recording;
    // The sample times as the CSV writes them (`0.35`, not `0.35000000000000003`).
    let t: Vec<f64> = rec.t.iter().map(|&t| sample_time(t, rec.sample).parse::<f64>().unwrap_or(t)).collect();
    out.set_item("t", array(py, t))?;
    let pens = PyList::empty(py);
    for (i, p) in rec.pens.iter().enumerate() {
        let pen = PyDict::new(py);
        pen.set_item("id", &p.id)?;
        pen.set_item("label", &p.label)?;
        pen.set_item("unit", &p.unit)?;
        pen.set_item("full_scale", p.full_scale)?;
        pen.set_item("values", array(py, rec.physical(i)))?;
        pens.append(pen)?;
    }
    out.set_item("pens", pens)?;
    let sensitivities = PyList::empty(py);
    for x in &sens {
        let Ok(rec) = &x.recording else { continue };
        for (i, p) in rec.pens.iter().enumerate() {
            let d = PyDict::new(py);
            d.set_item("name", &x.name)?;
            d.set_item("pen", &p.id)?;
            d.set_item("unit", &p.unit)?;
            d.set_item("values", array(py, rec.physical(i)))?;
            sensitivities.append(d)?;
        }
    }
    out.set_item("sensitivities", sensitivities)?;
    let overloads = PyList::empty(py);
    for o in &r.overloads {
        let d = PyDict::new(py);
        d.set_item("component", &o.component)?;
        d.set_item("kind", &o.kind)?;
        d.set_item("first", o.first)?;
        d.set_item("peak", o.peak)?;
        d.set_item("peak_at", o.peak_at)?;
        d.set_item("range", o.range)?;
        d.set_item("text", o.to_string())?;
        overloads.append(d)?;
    }
    out.set_item("overloads", overloads)?;
    let diverged = match &r.diverged {
        Some(d) => {
            let x = PyDict::new(py);
            x.set_item("t", d.t)?;
            x.set_item("component", &d.component)?;
            x.set_item("value", d.value)?;
            x.into_any()
        }
        None => py.None().into_bound(py),
    };
    out.set_item("diverged", diverged)?;
    out.set_item("halted", r.halted)?;
    out.set_item("simulated", r.simulated)?;
    out.set_item("steps", r.steps)?;
    out.set_item("rejected", r.rejected)?;
    out.set_item("mode_changes", r.events.len())?;
    out.set_item("chattered", r.chattered)?;
    out.set_item("method", cfg.method.to_string())?;
    out.set_item("dt", cfg.dt)?;
    out.set_item("sample", cfg.sample)?;
    out.set_item("t_end", cfg.t_end)?;
    out.set_item("components", machine.component_count())?;
    out.set_item("integrators", machine.program().state_count())?;
    Ok(out)
}
