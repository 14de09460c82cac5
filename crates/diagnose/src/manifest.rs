//! A recording set's manifest, `recordings.yaml`: which patch, which runs, what each run gave
//! the patch's inputs, and which file holds what was recorded. The same format, with a
//! `duration` per run and the pens to record, tells `synth` what to make.
//!
//! ```yaml
//! patch: ../patch.yaml                      # optional: the default --patch, relative to this file
//! units: {x: m, v: m/s}                     # optional: checked against the pens
//! runs:
//!   - name: step_a
//!     file: step_a.csv
//!     inputs:                                # any run input of the patch, as --set takes it
//!       gain: 1.0
//!       force: {steps: [[0.5, 35.0]]}
//!   - name: recorded
//!     file: recorded.csv
//!     role: validation                       # never fitted: the verdict is judged on it
//!     inputs:
//!       force: {column: force}               # the command as recorded: a column of the CSV
//!       valve: {column: valve, between: hold} # held between samples (default: linear)
//! ```
//!
//! Every mistake is a located diagnostic, and all of them come back at once.

use patchboard_patch::fields::{check_keys, expect_map, number, text};
use patchboard_patch::input::{read_text, TEXT_LIMIT};
use patchboard_patch::yaml::{self, Node};
use patchboard_patch::{Diagnostic, Diagnostics, Location, TimeFunction};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// What a run gave one of the patch's inputs.
#[derive(Debug, Clone, PartialEq)]
pub enum RunValue {
    /// A number (a run input used in expressions, or a constant command).
    Number(f64),
    /// A command signal (`{steps: …}` or `{ramp: …}`).
    Signal(TimeFunction),
    /// A column of the run's CSV, fed to a command input as the recording defines it.
    Column(String, Between),
}

/// What a recorded command does between its samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Between {
    /// Straight lines from sample to sample: a continuous signal (the default).
    #[default]
    Linear,
    /// Each sample held until the next: a command from a digital controller or a
    /// sample-and-hold (a zero-order hold).
    Hold,
}

/// One run of the manifest.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSpec {
    pub name: String,
    /// The CSV, relative to the manifest.
    pub file: Option<String>,
    /// (input name, value, where it is written).
    pub inputs: Vec<(String, RunValue, Location)>,
    /// How long to record, s (a synth manifest).
    pub duration: Option<f64>,
    /// Whether the fit sees the run, or only the judgement of it.
    pub role: Role,
    pub location: Location,
}

/// What a run is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Role {
    /// Fitted (and, without validation runs, held out in turn from the others).
    #[default]
    Estimation,
    /// Never fitted: the verdict, the gains and the ranking are judged on it.
    Validation,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Manifest {
    pub path: PathBuf,
    /// The patch the set was recorded from, resolved against the manifest's directory.
    pub patch: Option<PathBuf>,
    /// (channel, unit, where it is written).
    pub units: Vec<(String, String, Location)>,
    /// The pens to record (a synth manifest; default every pen).
    pub channels: Vec<String>,
    pub runs: Vec<RunSpec>,
}

const KEYS: &[&str] = &["patch", "units", "channels", "runs", "title", "description", "source"];
const RUN_KEYS: &[&str] = &["name", "file", "inputs", "duration", "role", "description"];

/// A run name becomes a file name: letters, digits, `_`, `-` and `.`, not first.
pub fn valid_name(name: &str) -> bool {
    !name.is_empty()
        && name.len() <= 100
        && !name.starts_with('.')
        && name.chars().all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
}

impl Manifest {
    pub fn load(path: &Path) -> Result<Manifest, Diagnostics> {
        let text = read_text(path, "the manifest", TEXT_LIMIT).map_err(|mut d| {
            // A directory named as a recording set that holds none.
            if !path.exists() && path.parent().is_some_and(Path::is_dir) {
                d.help = Some(
                    "a recording set is a directory holding recordings.yaml (the runs, their inputs and \
                     channels) and one CSV per run: docs/diagnosis.md; `patchboard synth` makes one"
                        .into(),
                );
            }
            d
        })?;
        Self::parse(&text, path)
    }

    pub fn parse(text_in: &str, path: &Path) -> Result<Manifest, Diagnostics> {
        let file = Arc::new(path.to_path_buf());
        let root = yaml::parse(text_in, &file)?;
        let mut diags = Diagnostics::default();
        if expect_map(&root, "a manifest", &mut diags).is_none() {
            return Err(diags);
        }
        check_keys(&root, KEYS, "a manifest", None, &mut diags);
        let dir = path.parent().unwrap_or(Path::new("."));
        let patch = root.get("patch").and_then(|n| match text(n, "`patch`") {
            Ok(p) => Some(dir.join(p)),
            Err(d) => {
                diags.push(d);
                None
            }
        });
        let mut units = Vec::new();
        if let Some(u) = root.get("units") {
            for (k, v) in expect_map(u, "`units`", &mut diags).unwrap_or(&[]) {
                match (text(k, "a channel"), text(v, "a unit")) {
                    (Ok(c), Ok(unit)) => units.push((c.to_string(), unit.to_string(), k.location.clone())),
                    (a, b) => diags.extend(Diagnostics([a.err(), b.err()].into_iter().flatten().collect())),
                }
            }
        }
        let mut channels = Vec::new();
        if let Some(c) = root.get("channels") {
            match c.as_seq() {
                Some(items) => {
                    for i in items {
                        match text(i, "a pen id") {
                            Ok(s) => channels.push(s.to_string()),
                            Err(d) => diags.push(d),
                        }
                    }
                }
                None => diags.push(Diagnostic::new(c.location.clone(), "`channels` must be a list of pen ids")),
            }
        }
        let mut runs: Vec<RunSpec> = Vec::new();
        match root.get("runs") {
            Some(r) => match r.as_seq() {
                Some(items) => {
                    for item in items {
                        if let Some(run) = read_run(item, &mut diags) {
                            if runs.iter().any(|o| o.name == run.name) {
                                diags.push(
                                    Diagnostic::new(run.location.clone(), format!("two runs are named `{}`", run.name))
                                        .help("every run needs its own name: it names its file"),
                                );
                            }
                            if let Some(o) = runs.iter().find(|o| o.file.is_some() && o.file == run.file) {
                                diags.push(
                                    Diagnostic::new(
                                        run.location.clone(),
                                        format!(
                                            "runs `{}` and `{}` read the same file `{}`",
                                            o.name,
                                            run.name,
                                            run.file.as_deref().unwrap_or("")
                                        ),
                                    )
                                    .help("each run is its own recording: give each its own CSV"),
                                );
                            }
                            runs.push(run);
                        }
                    }
                }
                None => diags.push(Diagnostic::new(r.location.clone(), "`runs` must be a list")),
            },
            None => diags.push(
                Diagnostic::new(root.location.clone(), "the manifest has no `runs`")
                    .help("list the runs: `runs: [{name: a, file: a.csv, inputs: {…}}]`"),
            ),
        }
        if runs.is_empty() && root.get("runs").is_some() && diags.is_empty() {
            diags.push(Diagnostic::new(root.location.clone(), "the manifest lists no runs"));
        }
        diags.into_result(Manifest { path: path.to_path_buf(), patch, units, channels, runs })
    }
}

fn read_run(item: &Node, diags: &mut Diagnostics) -> Option<RunSpec> {
    expect_map(item, "a run", diags)?;
    check_keys(item, RUN_KEYS, "a run", None, diags);
    let name = match item.get("name").map(|n| text(n, "a run's `name`")) {
        Some(Ok(n)) => n.to_string(),
        Some(Err(d)) => {
            diags.push(d);
            return None;
        }
        None => {
            diags.push(Diagnostic::new(item.location.clone(), "a run needs a `name`"));
            return None;
        }
    };
    if !valid_name(&name) {
        diags.push(
            Diagnostic::new(item.location.clone(), format!("the run name `{name}` cannot name a file"))
                .help("use letters, digits, `_`, `-` and `.` (not first), at most 100 of them"),
        );
    }
    let file = item.get("file").and_then(|f| match text(f, "a run's `file`") {
        Ok(f) => Some(f.to_string()),
        Err(d) => {
            diags.push(d);
            None
        }
    });
    let duration = item.get("duration").and_then(|d| match number(d, "a run's `duration`") {
        Ok(v) if v > 0.0 && v <= 1e5 => Some(v),
        Ok(v) => {
            diags.push(Diagnostic::new(d.location.clone(), format!("`duration` must be in (0, 100000] s, not {v}")));
            None
        }
        Err(e) => {
            diags.push(e);
            None
        }
    });
    let role = match item.get("role").map(|r| (r, r.as_str())) {
        None | Some((_, Some("estimation"))) => Role::Estimation,
        Some((_, Some("validation"))) => Role::Validation,
        Some((r, _)) => {
            diags.push(
                Diagnostic::new(r.location.clone(), format!("run `{name}`: `role` is {}", r.describe()))
                    .help("`role: estimation` (fitted, the default) or `role: validation` (only judged on)"),
            );
            Role::Estimation
        }
    };
    let mut inputs = Vec::new();
    if let Some(i) = item.get("inputs") {
        for (k, v) in expect_map(i, "a run's `inputs`", diags).unwrap_or(&[]) {
            let Ok(name) = text(k, "an input name").map_err(|d| diags.push(d)) else { continue };
            if inputs.iter().any(|(n, _, _)| n == name) {
                diags.push(Diagnostic::new(k.location.clone(), format!("input `{name}` is given twice")));
                continue;
            }
            if let Some(value) = read_value(name, v, diags) {
                inputs.push((name.to_string(), value, k.location.clone()));
            }
        }
    }
    // A run is named where its `name:` key stands.
    let location = item
        .as_map()
        .and_then(|m| m.iter().find(|(k, _)| k.as_str() == Some("name")))
        .map_or_else(|| item.location.clone(), |(k, _)| k.location.clone());
    Some(RunSpec { name, file, inputs, duration, role, location })
}

fn read_value(name: &str, v: &Node, diags: &mut Diagnostics) -> Option<RunValue> {
    if let Some(x) = v.as_f64() {
        return Some(RunValue::Number(x));
    }
    if let Some(c) = v.get("column") {
        let between = match v.get("between").map(|b| (b, b.as_str())) {
            None => Some(Between::Linear),
            Some((_, Some("linear"))) => Some(Between::Linear),
            Some((_, Some("hold"))) => Some(Between::Hold),
            Some((b, _)) => {
                diags.push(
                    Diagnostic::new(b.location.clone(), format!("input `{name}`: `between` is {}", b.describe()))
                        .help("`between: linear` (straight lines between samples, the default) or `between: hold` (each sample held until the next)"),
                );
                None
            }
        };
        if v.as_map().is_some_and(|m| m.iter().any(|(k, _)| !matches!(k.as_str(), Some("column" | "between")))) {
            diags.push(Diagnostic::new(
                v.location.clone(),
                format!("input `{name}`: `{{column: NAME}}` takes only `between: linear | hold` beside it"),
            ));
        }
        return match text(c, "a column name") {
            Ok(c) => between.map(|b| RunValue::Column(c.to_string(), b)),
            Err(d) => {
                diags.push(d);
                None
            }
        };
    }
    match TimeFunction::from_node(v, &format!("input `{name}`")) {
        Ok(f) => Some(RunValue::Signal(f)),
        Err(d) => {
            let mut d = d;
            for x in &mut d.0 {
                x.help.get_or_insert_with(|| {
                    "a number, `{steps: [[t, v], …]}`, `{ramp: [[t, v], …]}` or `{column: NAME}`".into()
                });
            }
            diags.extend(d);
            None
        }
    }
}
