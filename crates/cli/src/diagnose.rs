//! `patchboard diagnose` and `patchboard synth`.

use crate::args::{CalibrateArgs, DiagnoseArgs, DriftArg, OffsetsArg, PatchArgs, SynthArgs};
use crate::setup::{load_patch, pot_mode};
use crate::{outdir, Exit};
use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use patchboard_diagnose::fit::mean;
use patchboard_diagnose::reported::Reported;
use patchboard_diagnose::{
    report, report_files, Catalogue, Drift, Manifest, Nuisances, Offsets, Options, RecordingSet, Strategy,
};
use patchboard_diagnose::{SynthError, SynthOptions};
use patchboard_engine::{BuildOptions, Machine};
use std::collections::BTreeMap;
use std::path::Path;

/// The files a recording set holds.
fn set_file(name: &str) -> bool {
    name == "recordings.yaml" || name.ends_with(".csv")
}

/// Prints diagnostics and gives the exit code of bad input.
fn bad(d: impl std::fmt::Display) -> anyhow::Error {
    errln!("{d}");
    Exit(2).into()
}

fn bad_message(m: impl std::fmt::Display) -> anyhow::Error {
    errln!("error: {m}");
    Exit(2).into()
}

pub fn diagnose(a: &DiagnoseArgs) -> anyhow::Result<u8> {
    if let Some(n) = a.jobs {
        rayon::ThreadPoolBuilder::new().num_threads(n).build_global().context("cannot set the number of jobs")?;
    }
    let (mut set, mut problems) = RecordingSet::read(&a.data).map_err(bad)?;
    let patch_path = match (&a.patch, &set.manifest.patch) {
        (Some(p), _) => p.clone(),
        (None, Some(p)) => p.clone(),
        (None, None) => {
            return Err(bad_message(format!(
                "{}: the manifest names no `patch:` and no --patch is given: say which patch simulates the recordings",
                a.data.join("recordings.yaml").display()
            )))
        }
    };
    let patch = load_patch(&a.over.on(&patch_path))?;
    outdir::check(&a.out, &report_files::owns, "a diagnosis report").map_err(bad_message)?;
    let machine = Machine::build(&patch, &BuildOptions { pots: pot_mode(a.over.pots), ..BuildOptions::default() })
        .map_err(bad)?;
    problems.extend(set.problems(&machine, patch.run.dt.unwrap_or(5e-4)));
    problems.into_result(()).map_err(bad)?;
    set.segments(a.segments).map_err(bad_message)?;
    set.validate(&a.validate).map_err(bad_message)?;
    let (catalogue, missing) = Catalogue::for_patch(a.catalogue.as_deref(), &patch_path).map_err(bad)?;
    if let Some(beside) = missing {
        errln!(
            "note: no catalogue at {} (and no --catalogue DIR): the built-in lags and the patch's pots are the only hypotheses",
            beside.display()
        );
    }

    let progress = Progress::new();
    let report = |done: usize, total: usize, what: &str| progress.report(done, total, what);
    let opts = Options {
        catalogue,
        pots: pot_mode(a.over.pots),
        nuisances: nuisances(a.offsets, a.drift),
        threshold: Options::THRESHOLD,
        ambiguity: Options::AMBIGUITY,
        minor: Options::MINOR,
        strategy: Strategy::default(),
        pots_fitted: a.pots_fitted,
        progress: &report,
    };
    opts.check().map_err(|e| bad_message(format!("the diagnosis's options: {e}")))?;
    let started = std::time::Instant::now();
    let d = patchboard_diagnose::diagnose(&patch, &set, &opts).context("the diagnosis failed")?;
    progress.bar.finish_and_clear();
    let elapsed = started.elapsed().as_secs_f64();

    let reported = Reported::of(&patch, &machine, &set, &d)?;

    let sources = patchboard_diagnose::extended::Sources {
        title: patch.title.clone().unwrap_or_else(|| patch.name.clone()),
        patch: patch_path.clone(),
        mods: a.over.mods.clone(),
        sets: a
            .over
            .sets
            .iter()
            .filter_map(|s| s.split_once('='))
            .map(|(k, v)| (k.trim().into(), v.trim().into()))
            .collect(),
    };
    outdir::write(&a.out, &report_files::files(&d, &set, &patch, &reported, &sources, &a.out)?)?;
    out!("{}", report_files::summary(&d, &reported, &patch));
    outln!(
        "diagnosed {} runs in {elapsed:.1} s ({:.0} simulations of the set); wrote {}/report.json, report.md, extended.yaml and charts",
        set.runs.len(),
        d.simulations,
        a.out.display()
    );
    Ok(0)
}

/// What `diagnose` shows of its work: a bar on a terminal; elsewhere (a log, a pipe) a line
/// every 10 s, so a long diagnosis is never silent.
struct Progress {
    bar: ProgressBar,
    terminal: bool,
    started: std::time::Instant,
    last: std::sync::Mutex<std::time::Instant>,
}

impl Progress {
    fn new() -> Progress {
        let bar = ProgressBar::new(1);
        bar.set_style(
            ProgressStyle::with_template("{spinner} fitting [{bar:30}] {pos}/{len} {msg} ({elapsed})")
                .expect("a valid template")
                .progress_chars("=> "),
        );
        let started = std::time::Instant::now();
        let terminal = std::io::IsTerminal::is_terminal(&std::io::stderr());
        Progress { bar, terminal, started, last: std::sync::Mutex::new(started) }
    }

    fn report(&self, done: usize, total: usize, what: &str) {
        self.bar.set_length(total as u64);
        self.bar.set_position(done as u64);
        self.bar.set_message(what.to_string());
        if !self.terminal {
            let mut last = self.last.lock().unwrap_or_else(|p| p.into_inner());
            if last.elapsed().as_secs_f64() >= 10.0 {
                *last = std::time::Instant::now();
                errln!("diagnose: {what} ({:.0} s)", self.started.elapsed().as_secs_f64());
            }
        }
    }
}

/// The rig's nuisances as the options ask.
fn nuisances(offsets: OffsetsArg, drift: DriftArg) -> Nuisances {
    Nuisances {
        offsets: match offsets {
            OffsetsArg::Common => Offsets::Common,
            OffsetsArg::PerRun => Offsets::PerRun,
            OffsetsArg::None => Offsets::None,
            OffsetsArg::Auto => Offsets::Auto,
        },
        drift: match drift {
            DriftArg::On => Drift::On,
            DriftArg::Off => Drift::Off,
            DriftArg::Auto => Drift::Auto,
        },
    }
}

/// `PEN=V` pairs (repeatable options).
fn pairs(option: &str, items: &[String]) -> anyhow::Result<BTreeMap<String, f64>> {
    let mut out = BTreeMap::new();
    for o in items {
        let Some((c, v)) = o.split_once('=') else {
            return Err(bad_message(format!("{option} {o}: write PEN=V, e.g. {option} theta=0.5")));
        };
        let v: f64 = v.trim().parse().map_err(|_| bad_message(format!("{option} {o}: `{v}` is not a number")))?;
        if out.insert(c.trim().to_string(), v).is_some() {
            return Err(bad_message(format!("{option} {o}: `{}` is given twice; give each pen once", c.trim())));
        }
    }
    Ok(out)
}

pub fn synth(a: &SynthArgs) -> anyhow::Result<u8> {
    let pa: PatchArgs = a.over.on(&a.patch);
    let patch = load_patch(&pa)?;
    let manifest = Manifest::load(&a.runs).map_err(bad)?;
    let opts = SynthOptions {
        noise: a.noise,
        coloured: a.coloured,
        coloured_time: a.coloured_time,
        lag: a.lag,
        lag_on: pairs("--lag-on", &a.lag_on)?,
        offsets: pairs("--offset", &a.offsets)?,
        offset_spread: pairs("--offset-spread", &a.offset_spread)?,
        drift: pairs("--drift", &a.drift)?,
        bits: a.bits,
        start: a.start,
        rate: a.rate,
        seed: a.seed,
        pots: pot_mode(a.over.pots),
    };
    outdir::check(&a.out, &set_file, "a recording set").map_err(bad_message)?;
    let set = match patchboard_diagnose::synth(&patch, &manifest, &opts) {
        Ok(s) => s,
        Err(SynthError::Invalid(m)) => {
            return Err(bad_message(format!("{m} (recording the runs of {})", a.runs.display())))
        }
        Err(e) => return Err(e.into()),
    };
    // The set names its patch, relative to where it stands, so that `diagnose --data` finds it.
    let rel = patchboard_patch::paths::relative_path(&a.out, &a.patch);
    outdir::write(&a.out, &set.files(Some(&rel)))?;
    outln!(
        "wrote {} runs to {} ({} Hz, channels {})",
        set.runs.len(),
        a.out.display(),
        a.rate,
        set.channels().join(", ")
    );
    Ok(0)
}

/// `patchboard calibrate`: the patch's calibration against a recording set, printed, and the
/// calibrated patch written.
pub fn calibrate(a: &CalibrateArgs) -> anyhow::Result<u8> {
    let (mut set, mut problems) = RecordingSet::read(&a.data).map_err(bad)?;
    set.segments(a.segments).map_err(bad_message)?;
    set.validate(&a.validate).map_err(bad_message)?;
    let Some(patch_path) = a.patch.clone().or_else(|| set.manifest.patch.clone()) else {
        return Err(bad_message(format!(
            "{}: the manifest names no `patch:` and no --patch is given",
            a.data.join("recordings.yaml").display()
        )));
    };
    let patch = load_patch(&a.over.on(&patch_path))?;
    let machine = Machine::build(&patch, &BuildOptions { pots: pot_mode(a.over.pots), ..BuildOptions::default() })
        .map_err(bad)?;
    problems.extend(set.problems(&machine, patch.run.dt.unwrap_or(5e-4)));
    problems.into_result(()).map_err(bad)?;
    let mut outs = crate::output::Outputs::new().reads(&patch_path);
    outs.file(&a.out, "--out")?;
    let Some(c) = patchboard_diagnose::calibration::calibrate_set(
        &patch,
        &set,
        pot_mode(a.over.pots),
        nuisances(a.offsets, DriftArg::Off).offsets,
    )
    .context("the calibration failed")?
    else {
        return Err(bad_message(format!(
            "{}: no run input declares `calibrate:`; mark the uncertain constants, e.g. `k: {{default: 0.05, range: [0.02, 0.1], calibrate: true}}`",
            patch_path.display()
        )));
    };
    outln!("calibrated from {} starts ({} runs):", c.starts, set.runs.len());
    for (i, (p, v)) in c.params.iter().zip(&c.values).enumerate() {
        let (v, n, range) = (report::sig(*v), report::sig(p.param.neutral), c.interval_text(i));
        outln!("  {:<16} {v} (95 %: {range}) {}, nominal {n}", p.param.symbol, p.param.unit);
    }
    for g in &c.together {
        outln!("  {}", patchboard_diagnose::calibration::together_text(g));
    }
    if !c.own_runs.is_empty() {
        outln!("  {}", patchboard_diagnose::calibration::own_runs_text(&c.own_runs));
    }
    for (x, y, rho) in &c.unidentifiable {
        outln!("  {x} and {y} are correlated at {rho:.3}: only their combination is identified");
    }
    outln!("  RMS error {:.2} % of full scale", 100.0 * mean(&c.fit.nrmse));
    let dir = a.out.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let base = patchboard_patch::paths::relative_path(dir, &patch_path);
    let title = patch.title.clone().unwrap_or_else(|| patch.name.clone());
    crate::output::write_bytes(&a.out, c.patch_text(&title, &base).as_bytes())?;
    outln!("wrote {}", a.out.display());
    Ok(0)
}
