//! Recording sets: a directory with `recordings.yaml` (see [`crate::manifest`]) and one CSV per
//! run, read and checked against the patch's pens and run inputs, or written.
//!
//! A CSV holds `t` (seconds, increasing; samples need not be uniform and the first may come
//! after t = 0) and pen ids of the patch, in the pens' units; a column that a run feeds to a
//! command input (`{column: NAME}`) is read as that command.

use crate::manifest::{Between, Manifest, RunSpec, RunValue};
use patchboard_engine::{KnobKind, Machine};
use patchboard_patch::input::read_named;
use patchboard_patch::{closest, Diagnostic, Diagnostics, InputValue, Location, TimeFunction};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The most steps one run's simulation may take: 1,000 s at dt = 0.5 ms, which a diagnosis
/// pays some 400 times.
pub const MAX_STEPS: f64 = 2e6;
/// The most rows a run's CSV may have: beyond it, decimate (and say so).
pub const MAX_ROWS: usize = 1_000_000;
/// The largest CSV read.
pub const CSV_LIMIT: u64 = 256 << 20;

/// One measured run: what it gave the patch and what was recorded.
#[derive(Debug, Clone, PartialEq)]
pub struct Measured {
    pub name: String,
    pub spec: RunSpec,
    pub file: PathBuf,
    /// Sample times, s.
    pub t: Vec<f64>,
    /// Recorded pens (pen id → samples, the pen's units).
    pub channels: BTreeMap<String, Vec<f64>>,
    /// Columns fed to command inputs.
    pub columns: BTreeMap<String, Vec<f64>>,
}

impl Measured {
    /// The run's inputs as the machine takes them: a column becomes a ramp through its samples.
    pub fn inputs(&self) -> Vec<(String, InputValue)> {
        self.spec
            .inputs
            .iter()
            .map(|(name, v, _)| {
                let value = match v {
                    RunValue::Number(x) => InputValue::Number(*x),
                    RunValue::Signal(f) => InputValue::Signal(f.clone()),
                    RunValue::Column(c, between) => {
                        let mut points: Vec<(f64, f64)> =
                            self.t.iter().copied().zip(self.columns[c].iter().copied()).collect();
                        // Before the first sample the command is what it first reads (steps
                        // would start from 0).
                        if let Some(&(_, v0)) = points.first().filter(|p| p.0 > 0.0) {
                            points.insert(0, (0.0, v0));
                        }
                        InputValue::Signal(match between {
                            Between::Linear => TimeFunction::Ramp(points),
                            Between::Hold => TimeFunction::Steps(points),
                        })
                    }
                };
                (name.clone(), value)
            })
            .collect()
    }

    /// The last sample's time, s.
    pub fn t_end(&self) -> f64 {
        self.t.last().copied().unwrap_or(0.0)
    }
}

/// A whole recording set.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordingSet {
    pub dir: PathBuf,
    pub manifest: Manifest,
    pub runs: Vec<Measured>,
}

impl RecordingSet {
    /// The recorded channels, in the order they first appear.
    pub fn channels(&self) -> Vec<String> {
        let mut v: Vec<String> = Vec::new();
        for r in &self.runs {
            for c in r.channels.keys() {
                if !v.contains(c) {
                    v.push(c.clone());
                }
            }
        }
        v
    }

    /// Marks the runs named as validation runs (`--validate`); an unknown name is an error
    /// that lists the runs.
    pub fn validate(&mut self, names: &[String]) -> Result<(), String> {
        for n in names {
            let Some(r) = self.runs.iter_mut().find(|r| r.name == *n) else {
                let runs: Vec<&str> = self.runs.iter().map(|r| r.name.as_str()).collect();
                return Err(format!("--validate {n}: the set has no run `{n}`; its runs are {}", runs.join(", ")));
            };
            r.spec.role = crate::manifest::Role::Validation;
        }
        Ok(())
    }

    /// Reads the manifest and every CSV; every mistake comes back at once.
    pub fn load(dir: &Path) -> Result<RecordingSet, Diagnostics> {
        let (set, diags) = Self::read(dir)?;
        diags.into_result(set)
    }

    /// Reads the manifest and every CSV it can: the set of the runs read, with the mistakes of
    /// the others (to report with those [`RecordingSet::problems`] finds). A manifest that
    /// cannot be read is an error of its own.
    pub fn read(dir: &Path) -> Result<(RecordingSet, Diagnostics), Diagnostics> {
        let manifest = Manifest::load(&dir.join("recordings.yaml"))?;
        let mut diags = Diagnostics::default();
        let mut runs = Vec::new();
        for spec in &manifest.runs {
            let Some(file) = &spec.file else {
                diags.push(
                    Diagnostic::new(spec.location.clone(), format!("run `{}` names no `file`", spec.name))
                        .help("add `file: NAME.csv`, the recording of this run"),
                );
                continue;
            };
            let path = dir.join(file);
            let commands: Vec<&str> = spec
                .inputs
                .iter()
                .filter_map(|(_, v, _)| match v {
                    RunValue::Column(c, _) => Some(c.as_str()),
                    _ => None,
                })
                .collect();
            match read_csv(&path, &commands, &spec.location) {
                Ok((t, channels, columns)) => runs.push(Measured {
                    name: spec.name.clone(),
                    spec: spec.clone(),
                    file: path,
                    t,
                    channels,
                    columns,
                }),
                Err(d) => diags.extend(d),
            }
        }
        Ok((RecordingSet { dir: dir.to_path_buf(), manifest, runs }, diags))
    }

    /// Every mistake of the set against the machine that is to explain it, at once: what
    /// [`RecordingSet::check`] and [`RecordingSet::check_plausible`] find.
    pub fn problems(&self, machine: &Machine, dt: f64) -> Diagnostics {
        let mut diags = Diagnostics::default();
        for found in [self.check(machine), self.check_plausible(machine, dt)] {
            if let Err(d) = found {
                diags.extend(d);
            }
        }
        diags
    }

    /// Checks the set against the machine that is to explain it: every column a pen (in the
    /// pen's unit) or a command, every input one the patch has.
    pub fn check(&self, machine: &Machine) -> Result<(), Diagnostics> {
        let pens: Vec<&patchboard_patch::Pen> = machine.pens().collect();
        let ids: Vec<&str> = pens.iter().map(|p| p.id.as_str()).collect();
        let mut diags = Diagnostics::default();
        for (c, unit, at) in &self.manifest.units {
            if c == "t" {
                if unit != "s" {
                    diags.push(
                        Diagnostic::new(
                            at.clone(),
                            format!("the time column is in `{unit}`; patchboard reads it in `s`"),
                        )
                        .help("convert the time column to seconds"),
                    );
                }
                continue;
            }
            match pens.iter().find(|p| p.id == *c) {
                Some(p) if p.unit != *unit => diags.push(
                    Diagnostic::new(
                        at.clone(),
                        format!("channel `{c}` is in `{unit}`; the patch's pen `{c}` reads `{}`", p.unit),
                    )
                    .help(format!("convert the data to {} or correct the unit", p.unit)),
                ),
                Some(_) => {}
                None => diags.push(no_pen(at.clone(), c, &ids)),
            }
        }
        for r in &self.runs {
            for c in r.channels.keys() {
                if !ids.contains(&c.as_str()) {
                    let at = Location { line: 1, ..Location::file_start(&r.file) };
                    diags.push(no_pen(at, c, &ids).help(format!(
                        "a column is a pen of the patch ({}) or a command fed with `{{column: {c}}}`",
                        ids.join(", ")
                    )));
                }
            }
            if r.channels.is_empty() {
                diags.push(Diagnostic::new(
                    Location::file_start(&r.file),
                    format!("run `{}` records no pen of the patch ({})", r.name, ids.join(", ")),
                ));
            }
            for (name, v, at) in &r.spec.inputs {
                match (machine.knob(name), v) {
                    (None | Some(KnobKind::Pot), _) => {
                        let names = machine.knob_names();
                        let mut d = Diagnostic::new(
                            at.clone(),
                            format!("run `{}` sets `{name}`, which is no run input or parameter of the patch", r.name),
                        );
                        if let Some(s) = closest(name, names.iter().map(String::as_str)) {
                            d = d.help(format!("did you mean `{s}`?"));
                        }
                        diags.push(d);
                    }
                    (Some(KnobKind::Parameter), RunValue::Signal(_) | RunValue::Column(..)) => {
                        diags.push(Diagnostic::new(
                            at.clone(),
                            format!("`{name}` is a parameter: it takes a number, not a signal"),
                        ))
                    }
                    (Some(KnobKind::Input), RunValue::Column(..) | RunValue::Signal(_))
                        if matches!(machine.input(name).map(|i| &i.value), Some(InputValue::Number(_))) =>
                    {
                        diags.push(
                            Diagnostic::new(
                                at.clone(),
                                format!("run input `{name}` is a number in the patch, not a command"),
                            )
                            .help("only a command input (a signal) can follow a recorded column"),
                        )
                    }
                    _ => {}
                }
            }
        }
        diags.into_result(())
    }

    /// Checks that the recordings could be what the patch's pens measure: no run so long that
    /// its simulation at `dt` would take more than `MAX_STEPS` steps (a time column in ms spans
    /// a thousand times its length), no channel that never changes (a sensor not connected),
    /// no value beyond a thousand full scales (wrong units, or a corrupt column).
    pub fn check_plausible(&self, machine: &Machine, dt: f64) -> Result<(), Diagnostics> {
        let mut diags = Diagnostics::default();
        let scales: BTreeMap<&str, f64> = machine.pens().map(|p| (p.id.as_str(), p.full_scale.abs())).collect();
        for r in &self.runs {
            let steps = r.t_end() / dt.max(1e-12);
            if steps > MAX_STEPS {
                diags.push(
                    Diagnostic::new(
                        Location::file_start(&r.file),
                        format!(
                            "run `{}` ends at t = {} s: simulated at dt = {dt} s that is {steps:.1e} steps, more than {MAX_STEPS:.0e}",
                            r.name,
                            r.t_end()
                        ),
                    )
                    .help("is `t` in seconds? (a time column in ms makes a run a thousand times too long)"),
                );
            }
            for (c, v) in &r.channels {
                let fs = scales.get(c.as_str()).copied().unwrap_or(1.0);
                if let Some((k, x)) = v.iter().enumerate().find(|(_, x)| x.abs() > 1e3 * fs) {
                    diags.push(
                        Diagnostic::new(
                            Location { line: k + 2, ..Location::file_start(&r.file) },
                            format!("`{c}` reads {x:e}, more than a thousand times its pen's full scale ({fs})"),
                        )
                        .help("check the column's units, or whether the column is the right one"),
                    );
                }
            }
        }
        let channels: std::collections::BTreeSet<&String> = self.runs.iter().flat_map(|r| r.channels.keys()).collect();
        for c in channels {
            let mut values = self.runs.iter().filter_map(|r| r.channels.get(c)).flatten();
            let Some(first) = values.next() else { continue };
            if values.all(|x| x == first) {
                diags.push(
                    Diagnostic::new(
                        Location::file_start(&self.dir.join("recordings.yaml")),
                        format!("channel `{c}` never changes: every sample of every run reads {first}"),
                    )
                    .help("a sensor not connected, or a column of the wrong data: leave the column out"),
                );
            }
        }
        diags.into_result(())
    }

    /// The set's files: one CSV per run and `recordings.yaml` (the caller writes them as a
    /// directory, whole or not at all). `patch`: what the manifest names as its patch.
    pub fn files(&self, patch: Option<&str>) -> Vec<(String, Vec<u8>)> {
        use std::fmt::Write as _;
        let mut files = Vec::new();
        let mut yaml = String::from("# Written by `patchboard synth`.\n");
        if let Some(p) = patch {
            let _ = writeln!(yaml, "patch: {}", quote(p));
        }
        yaml.push_str("runs:\n");
        for r in &self.runs {
            let file = format!("{}.csv", r.name);
            let _ = writeln!(yaml, "  - name: {}\n    file: {}", quote(&r.name), quote(&file));
            if r.spec.role == crate::manifest::Role::Validation {
                yaml.push_str("    role: validation\n");
            }
            if !r.spec.inputs.is_empty() {
                yaml.push_str("    inputs:\n");
                for (name, v, _) in &r.spec.inputs {
                    let _ = writeln!(yaml, "      {name}: {}", value_yaml(v));
                }
            }
            let mut csv = String::from("t");
            let cols: Vec<(&String, &Vec<f64>)> = r.channels.iter().chain(&r.columns).collect();
            for (c, _) in &cols {
                csv.push(',');
                csv.push_str(c);
            }
            csv.push('\n');
            for (k, t) in r.t.iter().enumerate() {
                csv.push_str(&patchboard_engine::shortest(*t));
                for (_, v) in &cols {
                    csv.push(',');
                    csv.push_str(&patchboard_engine::shortest(v[k]));
                }
                csv.push('\n');
            }
            files.push((file, csv.into_bytes()));
        }
        files.push(("recordings.yaml".to_string(), yaml.into_bytes()));
        files
    }
}

fn no_pen(at: Location, c: &str, ids: &[&str]) -> Diagnostic {
    let mut d = Diagnostic::new(at, format!("`{c}` is no pen of the patch"));
    d = match closest(c, ids.iter().copied()) {
        Some(s) => d.help(format!("did you mean `{s}`?")),
        None => d.help(format!("the pens are: {}", ids.join(", "))),
    };
    d
}

/// A YAML double-quoted string: safe whatever the text holds (`, `, ` #`, quotes).
pub fn quote(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            c if c.is_control() => out.push_str(&format!("\\u{:04x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// A run value as the manifest writes it.
pub fn value_yaml(v: &RunValue) -> String {
    let pts = |p: &[(f64, f64)]| {
        p.iter()
            .map(|(t, v)| format!("[{}, {}]", patchboard_engine::shortest(*t), patchboard_engine::shortest(*v)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    match v {
        RunValue::Number(x) => patchboard_engine::shortest(*x),
        RunValue::Column(c, Between::Linear) => format!("{{column: {c}}}"),
        RunValue::Column(c, Between::Hold) => format!("{{column: {c}, between: hold}}"),
        RunValue::Signal(TimeFunction::Constant(x)) => patchboard_engine::shortest(*x),
        RunValue::Signal(TimeFunction::Steps(p)) => format!("{{steps: [{}]}}", pts(p)),
        RunValue::Signal(TimeFunction::Ramp(p)) => format!("{{ramp: [{}]}}", pts(p)),
    }
}

/// Sample times, the pens' columns and the command columns.
type Columns = (Vec<f64>, BTreeMap<String, Vec<f64>>, BTreeMap<String, Vec<f64>>);

fn read_csv(path: &Path, commands: &[&str], named_at: &Location) -> Result<Columns, Diagnostics> {
    // A file that cannot be read is reported where the manifest names it.
    let text = read_named(path, "the recording", CSV_LIMIT, named_at)?;
    let at = |line: usize| Location { line, ..Location::file_start(path) };
    let err = |line: usize, m: String| Diagnostics::from(Diagnostic::new(at(line), m));
    let first = text.lines().next().unwrap_or("");
    if first.trim().is_empty() {
        return Err(err(
            1,
            "the recording is empty: its first line must name the columns: `t` and the pen ids, e.g. `t,x,v`".into(),
        ));
    }
    for (sep, name) in [(';', "semicolons"), ('\t', "tabs")] {
        if !first.contains(',') && first.contains(sep) {
            return Err(Diagnostic::new(
                at(1),
                format!("the columns are separated by {name}; patchboard reads commas"),
            )
            .help("save the file as comma-separated values")
            .into());
        }
    }
    let mut rdr = csv::ReaderBuilder::new().trim(csv::Trim::All).from_reader(text.as_bytes());
    let (header, ti) = header(&mut rdr, commands, &at)?;
    let (t, mut data) = rows(&mut rdr, &header, ti, &at)?;
    if t.len() < 10 {
        return Err(err(0, format!("only {} samples: a run needs at least 10", t.len())));
    }
    let mut channels = BTreeMap::new();
    let mut columns = BTreeMap::new();
    for (i, h) in header.into_iter().enumerate() {
        if i == ti {
            continue;
        }
        let col = std::mem::take(&mut data[i]);
        if commands.contains(&h.as_str()) {
            columns.insert(h, col);
        } else {
            channels.insert(h, col);
        }
    }
    Ok((t, channels, columns))
}

/// The header: the columns' names (each once, `t` among them, every column the manifest feeds
/// to a command), and where `t` is.
fn header(
    rdr: &mut csv::Reader<&[u8]>,
    commands: &[&str],
    at: &dyn Fn(usize) -> Location,
) -> Result<(Vec<String>, usize), Diagnostics> {
    let err = |line: usize, m: String| Diagnostics::from(Diagnostic::new(at(line), m));
    let header: Vec<String> =
        rdr.headers().map_err(|e| err(1, format!("bad header: {e}")))?.iter().map(str::to_string).collect();
    let mut diags = Diagnostics::default();
    for (i, h) in header.iter().enumerate() {
        if header[..i].contains(h) {
            diags.push(Diagnostic::new(at(1), format!("column `{h}` appears twice")).help("give each column one name"));
        }
    }
    let Some(ti) = header.iter().position(|h| h == "t") else {
        return Err(Diagnostic::new(at(1), format!("no `t` column among {}", header.join(", ")))
            .help("the first line names the columns; the time column is `t`, in seconds")
            .into());
    };
    for c in commands {
        if !header.iter().any(|h| h == c) {
            diags.push(Diagnostic::new(
                at(1),
                format!("the manifest feeds column `{c}` to a command; the file has none"),
            ));
        }
    }
    if !diags.is_empty() {
        return Err(diags);
    }
    Ok((header, ti))
}

/// Every row: the times (increasing, from t ≥ 0, within a day) and each column's numbers
/// (finite and of sane size).
fn rows(
    rdr: &mut csv::Reader<&[u8]>,
    header: &[String],
    ti: usize,
    at: &dyn Fn(usize) -> Location,
) -> Result<(Vec<f64>, Vec<Vec<f64>>), Diagnostics> {
    let err = |line: usize, m: String| Diagnostics::from(Diagnostic::new(at(line), m));
    let mut t = Vec::new();
    let mut data: Vec<Vec<f64>> = vec![Vec::new(); header.len()];
    for (k, rec) in rdr.records().enumerate() {
        let line = k + 2;
        if k >= MAX_ROWS {
            return Err(err(
                line,
                format!("more than {MAX_ROWS} rows: decimate the recording (a diagnosis needs far fewer)"),
            ));
        }
        let rec = rec.map_err(|e| err(line, format!("bad row: {e}")))?;
        if rec.len() != header.len() {
            return Err(err(line, format!("the row has {} fields; the header names {}", rec.len(), header.len())));
        }
        for (i, s) in rec.iter().enumerate() {
            let v: f64 =
                s.parse().map_err(|_| err(line, format!("`{s}` in column `{}` is not a number", header[i])))?;
            if !v.is_finite() || v.abs() > 1e100 {
                return Err(err(line, format!("`{s}` in column `{}` is not a finite number of sane size", header[i])));
            }
            data[i].push(v);
        }
        let tv = data[ti][k];
        if let Some(&prev) = t.last() {
            if tv <= prev {
                return Err(err(
                    line,
                    format!(
                        "time goes back or stands still: t = {tv} after {prev}; samples must be in increasing time"
                    ),
                ));
            }
        } else if tv < 0.0 {
            return Err(err(line, format!("the first sample is at t = {tv}: recordings start at t ≥ 0")));
        }
        if tv > 1e5 {
            return Err(Diagnostic::new(at(line), format!("t = {tv}: more than a day of problem time"))
                .help("the time column is in seconds: convert milliseconds by dividing by 1000")
                .into());
        }
        t.push(tv);
    }
    Ok((t, data))
}
