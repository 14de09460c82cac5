//! `patchboard._patchboard`: the native half of the Python package. Glue only, like the CLI:
//! each function takes what the command line takes, calls the same library code the CLI calls
//! (`patchboard_patch`, `patchboard_engine`, `patchboard_diagnose`) and hands the results to
//! Python — numbers as numpy arrays, reports as the JSON the CLI writes. The pure-Python
//! `patchboard/__init__.py` shapes them (pandas, the exception classes, files written).
//!
//! Errors: what the CLI reports with exit code 2 (a bad patch, mod, setting, recording set or
//! catalogue) raises `patchboard.PatchError` carrying the located diagnostics; what it reports
//! with exit code 1 (a run or a diagnosis that could not be made) raises `patchboard.RunError`.

use numpy::PyArray1;
use patchboard_diagnose::markdown::markdown_left;
use patchboard_diagnose::reported::Reported;
use patchboard_diagnose::{
    charts, report, Catalogue, Diagnosis, Drift, Manifest, Nuisances, Offsets, Options, RecordingSet, Strategy,
};
use patchboard_diagnose::{SynthError, SynthOptions};
use patchboard_engine::{BuildOptions, Machine, PotMode};
use patchboard_patch::diag::{clip, QUOTE_LIMIT};
use patchboard_patch::potcheck::{self, PotTable};
use patchboard_patch::{Diagnostic, Diagnostics, Patch};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

mod running;

/// Why a call failed, made in Rust (with or without the GIL) and raised in Python.
enum Fail {
    /// Located diagnostics: a patch, mod, parameter file, manifest, recording or catalogue.
    Diags(Diagnostics),
    /// Bad input the CLI reports as `error: …` with exit code 2, located nowhere in a file
    /// (a `--set`, a run setting): one message each.
    Bad(Vec<String>),
    /// A run or a diagnosis that could not be made (the CLI's exit code 1).
    Run(String),
}

impl From<Diagnostics> for Fail {
    fn from(d: Diagnostics) -> Self {
        Fail::Diags(d)
    }
}

fn bad(m: impl std::fmt::Display) -> Fail {
    Fail::Bad(vec![m.to_string()])
}

fn run_failed(m: impl std::fmt::Display) -> Fail {
    Fail::Run(m.to_string())
}

/// One diagnostic as Python sees it: `file`, `line`, `column`, `component`, `message`, `help`.
fn diagnostic_dict<'py>(py: Python<'py>, d: &Diagnostic) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    out.set_item("file", d.location.file.display().to_string())?;
    out.set_item("line", d.location.line)?;
    out.set_item("column", d.location.column)?;
    out.set_item("component", d.component.clone())?;
    out.set_item("message", d.message.clone())?;
    out.set_item("help", d.help.clone())?;
    Ok(out)
}

/// A message located nowhere, in the same shape.
fn message_dict<'py>(py: Python<'py>, m: &str) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    for k in ["file", "line", "column", "component", "help"] {
        out.set_item(k, py.None())?;
    }
    out.set_item("message", m)?;
    Ok(out)
}

/// The Python exception for a failure: the classes live in `patchboard._errors`, so that
/// Python code can define, document and subclass them.
fn raise(py: Python<'_>, f: Fail) -> PyErr {
    let made = (|| -> PyResult<PyErr> {
        let errors = py.import("patchboard._errors")?;
        let (class, text, diags) = match f {
            Fail::Diags(d) => {
                let list = PyList::empty(py);
                for x in &d.0 {
                    list.append(diagnostic_dict(py, x)?)?;
                }
                ("PatchError", d.to_string(), list)
            }
            Fail::Bad(ms) => {
                let list = PyList::empty(py);
                for m in &ms {
                    list.append(message_dict(py, m)?)?;
                }
                let text = ms.iter().map(|m| format!("error: {m}")).collect::<Vec<_>>().join("\n");
                ("PatchError", text, list)
            }
            Fail::Run(m) => ("RunError", m, PyList::empty(py)),
        };
        let value = errors.getattr(class)?.call1((text, diags))?;
        Ok(PyErr::from_value(value))
    })();
    made.unwrap_or_else(|e| e)
}

fn pot_mode(s: &str) -> Result<PotMode, Fail> {
    match s {
        "settings" => Ok(PotMode::Settings),
        "computed" => Ok(PotMode::Computed),
        _ => Err(bad(format!("pots={s:?}: use \"settings\" (the dials) or \"computed\" (the expressions)"))),
    }
}

/// The patch with its mods and `--set` overrides applied, as the CLI's `setup::load_patch`:
/// every bad setting reported at once.
fn load_patch(path: &Path, mods: &[PathBuf], sets: &[(String, String)]) -> Result<Patch, Fail> {
    let mut patch = Patch::load(path)?;
    for m in mods {
        patch.apply_mod(m)?;
    }
    let mut wrong = Vec::new();
    for (name, value) in sets {
        if let Err(m) = patch.set(name.trim(), value.trim()) {
            let s = format!("{name}={value}");
            wrong.push(format!("--set {}: {}", clip(&s, QUOTE_LIMIT), clip(&m, 8 * QUOTE_LIMIT)));
        }
    }
    if !wrong.is_empty() {
        return Err(Fail::Bad(wrong));
    }
    Ok(patch)
}

fn build(patch: &Patch, pots: PotMode) -> Result<Machine, Fail> {
    Ok(Machine::build(patch, &BuildOptions { pots, ..BuildOptions::default() })?)
}

/// The patch's title and its mods, as the CLI's summary line names it.
fn describe(patch: &Patch) -> String {
    let mut s = patch.title.clone().unwrap_or_else(|| patch.name.clone());
    if !patch.mods.is_empty() {
        s.push_str(&format!(" + {}", patch.mods.join(" + ")));
    }
    s
}

fn array<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_vec(py, v)
}

/// `patchboard pots --json`: every pot against its expression and the published table, as JSON
/// text (the rows the CLI prints).
#[pyfunction]
#[pyo3(signature = (patch, mods, sets, table=None, pots="settings"))]
fn pots(
    py: Python<'_>,
    patch: PathBuf,
    mods: Vec<PathBuf>,
    sets: Vec<(String, String)>,
    table: Option<PathBuf>,
    pots: &str,
) -> PyResult<String> {
    let mode = pot_mode(pots).map_err(|f| raise(py, f))?;
    let done = py.detach(move || -> Result<String, Fail> {
        let p = load_patch(&patch, &mods, &sets)?;
        // A patch that does not build is a bad patch here as in `check`, not a pot off.
        build(&p, mode)?;
        let beside = patch.parent().map(|d| d.join("table2.yaml")).filter(|p| p.exists());
        let table = match table.or(beside) {
            Some(path) => Some(PotTable::load(&path)?),
            None => None,
        };
        let tol = table.as_ref().map_or(5e-4, |t| t.tolerance);
        let rows = potcheck::check(&p, table.as_ref(), tol);
        serde_json::to_string(&rows).map_err(run_failed)
    });
    done.map_err(|f| raise(py, f))
}

/// A diagnosis made, with what its report is written from. Its methods give the report as the
/// CLI writes it (`report.json`, `report.md`, `extended.yaml`, the charts).
#[pyclass(module = "patchboard._patchboard", frozen)]
struct Diagnosed {
    d: Diagnosis,
    patch: Patch,
    set: RecordingSet,
    patch_path: PathBuf,
    mods: Vec<PathBuf>,
    sets: Vec<(String, String)>,
    /// The curves and symptoms the report is written from.
    reported: Reported,
    elapsed: f64,
}

#[pymethods]
impl Diagnosed {
    /// `report.json`, as JSON text.
    fn report_json(&self) -> PyResult<String> {
        let json = report::json(&self.d, &self.reported.symptoms, &self.reported.sentences, &self.patch);
        serde_json::to_string_pretty(&json).map_err(|e| PyRuntimeError::new_err(e.to_string()))
    }

    /// The verdict in one paragraph, as `patchboard diagnose` prints it.
    fn verdict_text(&self) -> String {
        report::verdict_text(&self.d, &self.patch)
    }

    /// `discrepancy`, `ambiguous`, `consistent` or `not explained`.
    fn verdict(&self) -> &'static str {
        self.d.verdict.as_str()
    }

    /// `report.md`.
    fn markdown(&self) -> String {
        let r = &self.reported;
        markdown_left(&self.d, &self.set, &r.sentences, &r.left, &self.patch)
    }

    /// The symptoms of the patch as it is, one sentence per channel.
    fn symptoms(&self) -> Vec<String> {
        self.reported.sentences.clone()
    }

    /// The symptoms of what the extended patch still leaves, one sentence per channel.
    fn symptoms_left(&self) -> Vec<String> {
        self.reported.left.clone()
    }

    /// `extended.yaml` and `extended-settings.yaml` (when there is one), their paths written
    /// relative to `out`, the directory they are to stand in.
    fn extended(&self, out: PathBuf) -> (String, Option<String>) {
        let sources = patchboard_diagnose::extended::Sources {
            title: self.patch.title.clone().unwrap_or_else(|| self.patch.name.clone()),
            patch: self.patch_path.clone(),
            mods: self.mods.clone(),
            sets: self.sets.iter().map(|(k, v)| (k.trim().into(), v.trim().into())).collect(),
        };
        patchboard_diagnose::extended::extended(&self.d, &sources, &self.patch, &out)
    }

    /// The charts (`run-NAME.png`, `ranking.png`, `experiment.png`): (file name, PNG bytes).
    fn charts<'py>(&self, py: Python<'py>) -> PyResult<Vec<(String, Bound<'py, PyBytes>)>> {
        let files = py
            .detach(|| {
                let r = &self.reported;
                charts::charts(&self.set, &r.base, &r.extended, &self.d, &r.scales, &r.units)
            })
            .map_err(|e| raise(py, run_failed(format!("the charts failed: {e}"))))?;
        Ok(files.into_iter().map(|(n, b)| (n, PyBytes::new(py, &b))).collect())
    }

    /// Every run as recorded and as predicted, at the recorded instants, each prediction shifted
    /// by the offsets the diagnosis read (as the charts draw them): `{run: {"t": array,
    /// "channels": {pen: {"recorded", "patch", "extended": array}}}}`.
    fn predictions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let out = PyDict::new(py);
        let n = self.set.runs.len();
        for (k, r) in self.set.runs.iter().enumerate() {
            let run = PyDict::new(py);
            run.set_item("t", array(py, r.t.clone()))?;
            let channels = PyDict::new(py);
            for (c, m) in &r.channels {
                // The same reading of the offsets as `charts::charts`: one per run, or common.
                let offset = |f: &patchboard_diagnose::nuisance::Found| {
                    f.offsets
                        .get(c)
                        .map_or(0.0, |v| if v.len() == n { v[k] } else { v.first().copied().unwrap_or(0.0) })
                };
                let (ob, oe) = (offset(&self.d.baseline.found), offset(&self.d.extended.found));
                let (Some(b), Some(e)) = (self.reported.base[k].get(c), self.reported.extended[k].get(c)) else {
                    continue;
                };
                let ch = PyDict::new(py);
                ch.set_item("recorded", array(py, m.clone()))?;
                ch.set_item("patch", array(py, b.iter().map(|v| v + ob).collect()))?;
                ch.set_item("extended", array(py, e.iter().map(|v| v + oe).collect()))?;
                ch.set_item("unit", self.reported.units.get(c).cloned().unwrap_or_default())?;
                ch.set_item("full_scale", self.reported.scales.get(c).copied().unwrap_or(1.0))?;
                channels.set_item(c, ch)?;
            }
            run.set_item("channels", channels)?;
            out.set_item(&r.name, run)?;
        }
        Ok(out)
    }

    /// The recording set's directory.
    fn data(&self) -> String {
        self.set.dir.display().to_string()
    }

    /// The patch the recordings were diagnosed against.
    fn patch(&self) -> String {
        self.patch_path.display().to_string()
    }

    /// Seconds the diagnosis took (without the predictions and the report).
    fn elapsed(&self) -> f64 {
        self.elapsed
    }
}

fn offsets_of(s: &str) -> Result<Offsets, Fail> {
    match s {
        "auto" => Ok(Offsets::Auto),
        "common" => Ok(Offsets::Common),
        "per-run" | "per_run" => Ok(Offsets::PerRun),
        "none" => Ok(Offsets::None),
        _ => Err(bad(format!("offsets={s:?}: use \"auto\", \"common\", \"per-run\" or \"none\""))),
    }
}

fn drift_of(s: &str) -> Result<Drift, Fail> {
    match s {
        "auto" => Ok(Drift::Auto),
        "on" => Ok(Drift::On),
        "off" => Ok(Drift::Off),
        _ => Err(bad(format!("drift={s:?}: use \"auto\", \"on\" or \"off\""))),
    }
}

/// `patchboard diagnose`, as `crates/cli/src/diagnose.rs` makes it, without the files: the
/// Python side writes them when asked.
#[pyfunction]
#[pyo3(signature = (patch, data, mods, sets, catalogue=None, offsets="auto", drift="auto", pots="settings", pots_fitted=3, validate=Vec::new(), progress=None))]
#[allow(clippy::too_many_arguments)]
fn diagnose(
    py: Python<'_>,
    patch: Option<PathBuf>,
    data: PathBuf,
    mods: Vec<PathBuf>,
    sets: Vec<(String, String)>,
    catalogue: Option<PathBuf>,
    offsets: &str,
    drift: &str,
    pots: &str,
    pots_fitted: usize,
    validate: Vec<String>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Diagnosed> {
    let prepared = (|| Ok((pot_mode(pots)?, Nuisances { offsets: offsets_of(offsets)?, drift: drift_of(drift)? })))();
    let (mode, nuisances) = prepared.map_err(|f| raise(py, f))?;
    let done = py.detach(move || -> Result<Diagnosed, Fail> {
        let (mut set, mut problems) = RecordingSet::read(&data)?;
        let patch_path = match (patch, &set.manifest.patch) {
            (Some(p), _) => p,
            (None, Some(p)) => p.clone(),
            (None, None) => {
                let manifest = data.join("recordings.yaml");
                let why = "the manifest names no `patch:` and no patch is given";
                return Err(bad(format!("{}: {why}: say which patch simulates the recordings", manifest.display())));
            }
        };
        let p = load_patch(&patch_path, &mods, &sets)?;
        let machine = build(&p, mode)?;
        problems.extend(set.problems(&machine, p.run.dt.unwrap_or(5e-4)));
        problems.into_result(())?;
        set.validate(&validate).map_err(bad)?;
        // No catalogue beside the patch: the built-in lags and the pots (as on the command line).
        let (catalogue, _) = Catalogue::for_patch(catalogue.as_deref(), &patch_path)?;

        let report_progress = |done: usize, total: usize, what: &str| {
            if let Some(cb) = &progress {
                Python::attach(|py| {
                    if let Err(e) = cb.call1(py, (done, total, what)) {
                        e.write_unraisable(py, None);
                    }
                });
            }
        };
        let opts = Options {
            catalogue,
            pots: mode,
            nuisances,
            threshold: Options::THRESHOLD,
            ambiguity: Options::AMBIGUITY,
            minor: Options::MINOR,
            strategy: Strategy::default(),
            pots_fitted,
            progress: &report_progress,
        };
        let started = std::time::Instant::now();
        let d = patchboard_diagnose::diagnose(&p, &set, &opts)
            .map_err(|e| run_failed(format!("the diagnosis failed: {e}")))?;
        let elapsed = started.elapsed().as_secs_f64();

        let reported =
            Reported::of(&p, &machine, &set, &d).map_err(|e| run_failed(format!("the predictions failed: {e}")))?;
        Ok(Diagnosed { d, patch: p, set, patch_path, mods, sets, reported, elapsed })
    });
    done.map_err(|f| raise(py, f))
}

/// `patchboard synth`: a recording set made from a patch as a rig would record it. Gives the
/// runs (name, t, channels, columns) and, for `out`, the set's files as the CLI writes them.
#[pyfunction]
#[pyo3(signature = (patch, runs, mods, sets, out=None, noise=0.0, coloured_noise=0.0, noise_time=1.0, lag=0.0, lag_on=BTreeMap::new(), offsets=BTreeMap::new(), offset_spread=BTreeMap::new(), drift=BTreeMap::new(), bits=None, start=0.0, rate=100.0, seed=1, pots="settings"))]
#[allow(clippy::too_many_arguments)]
fn synth<'py>(
    py: Python<'py>,
    patch: PathBuf,
    runs: PathBuf,
    mods: Vec<PathBuf>,
    sets: Vec<(String, String)>,
    out: Option<PathBuf>,
    noise: f64,
    coloured_noise: f64,
    noise_time: f64,
    lag: f64,
    lag_on: BTreeMap<String, f64>,
    offsets: BTreeMap<String, f64>,
    offset_spread: BTreeMap<String, f64>,
    drift: BTreeMap<String, f64>,
    bits: Option<u32>,
    start: f64,
    rate: f64,
    seed: u64,
    pots: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let mode = pot_mode(pots).map_err(|f| raise(py, f))?;
    let opts = SynthOptions {
        noise,
        coloured: coloured_noise,
        coloured_time: noise_time,
        lag,
        lag_on,
        offsets,
        offset_spread,
        drift,
        bits,
        start,
        rate,
        seed,
        pots: mode,
    };
    type Made = (RecordingSet, Option<Vec<(String, Vec<u8>)>>, BTreeMap<String, String>);
    let done = py.detach(move || -> Result<Made, Fail> {
        let p = load_patch(&patch, &mods, &sets)?;
        let units: BTreeMap<String, String> = p.pens.iter().map(|p| (p.id.clone(), p.unit.clone())).collect();
        let manifest = Manifest::load(&runs)?;
        let set = match patchboard_diagnose::synth(&p, &manifest, &opts) {
            Ok(s) => s,
            Err(SynthError::Invalid(m)) => return Err(bad(format!("{m} (recording the runs of {})", runs.display()))),
            Err(e) => return Err(run_failed(e)),
        };
        // The set names its patch, relative to where it stands, so that diagnose finds it.
        let files = out.map(|o| set.files(Some(&patchboard_patch::paths::relative_path(&o, &patch))));
        Ok((set, files, units))
    });
    let (set, files, units) = done.map_err(|f| raise(py, f))?;
    let result = PyDict::new(py);
    let list = PyList::empty(py);
    for r in &set.runs {
        let run = PyDict::new(py);
        run.set_item("name", &r.name)?;
        run.set_item("t", array(py, r.t.clone()))?;
        let channels = PyDict::new(py);
        for (c, v) in &r.channels {
            channels.set_item(c, array(py, v.clone()))?;
        }
        run.set_item("channels", channels)?;
        let columns = PyDict::new(py);
        for (c, v) in &r.columns {
            columns.set_item(c, array(py, v.clone()))?;
        }
        run.set_item("columns", columns)?;
        list.append(run)?;
    }
    result.set_item("runs", list)?;
    result.set_item("channels", set.channels())?;
    result.set_item("units", units)?;
    match files {
        Some(f) => {
            let f: Vec<(String, Bound<'py, PyBytes>)> = f.into_iter().map(|(n, b)| (n, PyBytes::new(py, &b))).collect();
            result.set_item("files", f)?
        }
        None => result.set_item("files", py.None())?,
    }
    Ok(result)
}

/// The component kinds the engine knows: (name, summary), as `patchboard kinds` lists them.
#[pyfunction]
fn kinds() -> Vec<(&'static str, &'static str)> {
    patchboard_engine::components::KINDS.iter().map(|k| (k.name, k.summary)).collect()
}

/// The native half of `patchboard`: see the package's documentation.
#[pymodule]
fn _patchboard(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(running::run, m)?)?;
    m.add_function(wrap_pyfunction!(pots, m)?)?;
    m.add_function(wrap_pyfunction!(diagnose, m)?)?;
    m.add_function(wrap_pyfunction!(synth, m)?)?;
    m.add_function(wrap_pyfunction!(kinds, m)?)?;
    m.add_class::<Diagnosed>()?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
