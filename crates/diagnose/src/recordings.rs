//! Recording sets: `recordings.yaml` and one CSV per run, read and checked, or written.
//!
//! ```yaml
//! units: {t: s, theta: deg, theta_dot: deg/s, p_l: psi, z: in}
//! runs:
//!   - name: step35_v100
//!     file: step35_v100.csv
//!     speed_ratio: 1.0
//!     command:
//!       steps: [[0.5, 35.0]]
//! ```

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The channels a recording may carry, with the one unit each is read in.
pub const CHANNELS: &[(&str, &str)] =
    &[("theta", "deg"), ("theta_dot", "deg/s"), ("p_l", "psi"), ("z", "in"), ("y", "in")];

/// A mistake in a recording set, located.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("error: {file}{}: {message}", line.map(|l| format!(":{l}")).unwrap_or_default())]
pub struct DataError {
    pub file: PathBuf,
    pub line: Option<usize>,
    pub message: String,
}

fn err(file: &Path, line: Option<usize>, message: impl Into<String>) -> DataError {
    DataError { file: file.to_path_buf(), line, message: message.into() }
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    #[serde(default)]
    pub units: BTreeMap<String, String>,
    /// Only in a synth manifest: the channels to write (default theta, theta_dot, p_l).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub channels: Vec<String>,
    pub runs: Vec<ManifestRun>,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ManifestRun {
    pub name: String,
    #[serde(default)]
    pub file: Option<String>,
    #[serde(default = "one")]
    pub speed_ratio: f64,
    pub command: Command,
    /// Only in a synth manifest: how long to record, s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
}

fn one() -> f64 {
    1.0
}

#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Command {
    /// θ0 breakpoints [time s, value deg], piecewise constant, 0 before the first.
    pub steps: Vec<(f64, f64)>,
}

impl Command {
    /// As a `--set theta0=…` value.
    pub fn as_yaml(&self) -> String {
        let pts: Vec<String> = self.steps.iter().map(|(t, v)| format!("[{t}, {v}]")).collect();
        format!("{{steps: [{}]}}", pts.join(", "))
    }
}

/// One measured run: its conditions and its samples.
#[derive(Debug, Clone, PartialEq)]
pub struct Measured {
    pub name: String,
    pub speed_ratio: f64,
    pub command: Command,
    pub t: Vec<f64>,
    /// Channel id → samples, physical units.
    pub channels: BTreeMap<String, Vec<f64>>,
}

/// A whole recording set.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordingSet {
    pub dir: PathBuf,
    pub runs: Vec<Measured>,
}

impl RecordingSet {
    /// The channels present in at least one run.
    pub fn channels(&self) -> Vec<String> {
        let mut v: Vec<String> = CHANNELS
            .iter()
            .map(|(c, _)| c.to_string())
            .filter(|c| self.runs.iter().any(|r| r.channels.contains_key(c)))
            .collect();
        v.dedup();
        v
    }

    pub fn load(dir: &Path) -> Result<RecordingSet, DataError> {
        let mpath = dir.join("recordings.yaml");
        let text =
            std::fs::read_to_string(&mpath).map_err(|e| err(&mpath, None, format!("cannot read the manifest: {e}")))?;
        let manifest: Manifest = serde_yaml::from_str(&text).map_err(|e| {
            err(
                &mpath,
                e.location().map(|l| l.line()),
                format!("bad manifest: {e}; see docs/diagnosis.md for the format"),
            )
        })?;
        for (k, u) in &manifest.units {
            let expected = if k == "t" { Some("s") } else { CHANNELS.iter().find(|(c, _)| c == k).map(|(_, u)| *u) };
            match expected {
                None => {
                    let known: Vec<&str> = CHANNELS.iter().map(|(c, _)| *c).collect();
                    return Err(err(
                        &mpath,
                        line_of(&text, k),
                        format!("unknown channel `{k}` in `units`; the channels are t, {}", known.join(", ")),
                    ));
                }
                Some(e) if e != u => {
                    return Err(err(
                        &mpath,
                        line_of(&text, k),
                        format!("channel `{k}` is in `{u}`; patchboard reads it in `{e}`: convert the data or the key"),
                    ))
                }
                _ => {}
            }
        }
        let mut runs = Vec::new();
        for run in &manifest.runs {
            let Some(file) = &run.file else {
                return Err(err(&mpath, line_of(&text, &run.name), format!("run `{}` names no `file`", run.name)));
            };
            if !(0.0..=1.0).contains(&run.speed_ratio) {
                return Err(err(
                    &mpath,
                    line_of(&text, &run.name),
                    format!("run `{}`: speed_ratio {} is outside [0, 1]", run.name, run.speed_ratio),
                ));
            }
            let (t, channels) = read_csv(&dir.join(file))?;
            runs.push(Measured {
                name: run.name.clone(),
                speed_ratio: run.speed_ratio,
                command: run.command.clone(),
                t,
                channels,
            });
        }
        if runs.is_empty() {
            return Err(err(&mpath, None, "the manifest lists no runs"));
        }
        Ok(RecordingSet { dir: dir.to_path_buf(), runs })
    }

    /// Writes the set: `recordings.yaml` and one CSV per run.
    pub fn write(&self, dir: &Path) -> std::io::Result<()> {
        std::fs::create_dir_all(dir)?;
        let mut units = BTreeMap::new();
        units.insert("t".to_string(), "s".to_string());
        for c in self.channels() {
            let u = CHANNELS.iter().find(|(k, _)| *k == c).map(|(_, u)| *u).unwrap_or("");
            units.insert(c, u.to_string());
        }
        let manifest = Manifest {
            units,
            channels: Vec::new(),
            runs: self
                .runs
                .iter()
                .map(|r| ManifestRun {
                    name: r.name.clone(),
                    file: Some(format!("{}.csv", r.name)),
                    speed_ratio: r.speed_ratio,
                    command: r.command.clone(),
                    duration: None,
                })
                .collect(),
        };
        for r in &self.runs {
            let mut w = csv::Writer::from_path(dir.join(format!("{}.csv", r.name)))?;
            let cols: Vec<&String> = r.channels.keys().collect();
            let mut header = vec!["t".to_string()];
            header.extend(cols.iter().map(|c| c.to_string()));
            w.write_record(&header)?;
            for (k, t) in r.t.iter().enumerate() {
                let mut row = vec![format!("{t}")];
                row.extend(cols.iter().map(|c| format!("{}", r.channels[*c][k])));
                w.write_record(&row)?;
            }
            w.flush()?;
        }
        let yaml = serde_yaml::to_string(&manifest).map_err(std::io::Error::other)?;
        std::fs::write(dir.join("recordings.yaml"), yaml)
    }
}

fn line_of(text: &str, key: &str) -> Option<usize> {
    text.lines().position(|l| l.contains(key)).map(|i| i + 1)
}

/// Sample times and the channels by id.
type Columns = (Vec<f64>, BTreeMap<String, Vec<f64>>);

fn read_csv(path: &Path) -> Result<Columns, DataError> {
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| err(path, None, format!("cannot read: {e}")))?;
    let header: Vec<String> =
        rdr.headers().map_err(|e| err(path, Some(1), format!("bad header: {e}")))?.iter().map(str::to_string).collect();
    let Some(ti) = header.iter().position(|h| h == "t") else {
        return Err(err(
            path,
            Some(1),
            "no `t` column: the first line must name the columns, e.g. `t,theta,theta_dot,p_l`",
        ));
    };
    let mut cols: Vec<(usize, String)> = Vec::new();
    for (i, h) in header.iter().enumerate() {
        if i == ti {
            continue;
        }
        if !CHANNELS.iter().any(|(c, _)| c == h) {
            let known: Vec<&str> = CHANNELS.iter().map(|(c, _)| *c).collect();
            return Err(err(path, Some(1), format!("unknown column `{h}`; the channels are {}", known.join(", "))));
        }
        cols.push((i, h.clone()));
    }
    if cols.is_empty() {
        return Err(err(path, Some(1), "no channel column besides `t`"));
    }
    let mut t = Vec::new();
    let mut data: Vec<Vec<f64>> = vec![Vec::new(); cols.len()];
    for (k, rec) in rdr.records().enumerate() {
        let line = k + 2;
        let rec = rec.map_err(|e| err(path, Some(line), format!("bad row: {e}")))?;
        let num = |i: usize, name: &str| -> Result<f64, DataError> {
            let s = rec.get(i).ok_or_else(|| err(path, Some(line), format!("the row has no `{name}` value")))?;
            let v: f64 =
                s.parse().map_err(|_| err(path, Some(line), format!("`{s}` in column `{name}` is not a number")))?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(err(path, Some(line), format!("`{s}` in column `{name}` is not a finite number")))
            }
        };
        let tv = num(ti, "t")?;
        if let Some(&prev) = t.last() {
            if tv <= prev {
                return Err(err(
                    path,
                    Some(line),
                    format!(
                        "time goes back or stands still: t = {tv} after {prev}; samples must be in increasing time"
                    ),
                ));
            }
        }
        t.push(tv);
        for (j, (i, name)) in cols.iter().enumerate() {
            data[j].push(num(*i, name)?);
        }
    }
    if t.len() < 10 {
        return Err(err(path, None, format!("only {} samples: a run needs at least 10", t.len())));
    }
    Ok((t, cols.into_iter().map(|(_, n)| n).zip(data).collect()))
}
