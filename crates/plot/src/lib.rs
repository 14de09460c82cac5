//! Recorder charts: PNG in the look of a 1970s strip-chart recorder.
//!
//! A [`Chart`] is lanes of traces over time. Nothing here knows of patches or machines: the
//! caller hands over numbers and labels, so the same code draws a run's pens (overlay or
//! strips), a diagnosis's measured-against-simulated lanes and a ranking's bars. DejaVu Sans
//! is embedded and registered once, so no system font or library is needed.
//!
//! ```
//! use patchboard_plot::{Chart, Lane, Trace};
//! let t: Vec<f64> = (0..100).map(|i| i as f64 * 0.1).collect();
//! let y: Vec<f64> = t.iter().map(|t| t.sin()).collect();
//! let chart = Chart { title: "demo".into(), lanes: vec![Lane::new("sin", vec![Trace::new("sin t", t, y)])] };
//! let path = std::env::temp_dir().join("patchboard-plot-doc.png");
//! chart.write_png(&path, 800, 400).unwrap();
//! assert!(std::fs::metadata(&path).unwrap().len() > 1000);
//! ```

mod bars;
mod draw;

pub use bars::Bars;
use std::path::{Path, PathBuf};

/// Why a chart could not be written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    #[error("cannot draw the chart {path}: {message}")]
    Draw { path: PathBuf, message: String },
    #[error("cannot write the chart {path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error("the chart {0} has nothing to draw")]
    Empty(PathBuf),
}

/// One line on a lane.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    pub label: String,
    pub t: Vec<f64>,
    pub y: Vec<f64>,
    /// Index into the recorder's inks; `None` takes the trace's position on its lane.
    pub ink: Option<usize>,
    pub dashed: bool,
}

impl Trace {
    pub fn new(label: impl Into<String>, t: Vec<f64>, y: Vec<f64>) -> Self {
        Trace { label: label.into(), t, y, ink: None, dashed: false }
    }
    pub fn ink(mut self, ink: usize) -> Self {
        self.ink = Some(ink);
        self
    }
    pub fn dashed(mut self) -> Self {
        self.dashed = true;
        self
    }
}

/// One strip of chart paper with its own vertical scale.
#[derive(Debug, Clone, PartialEq)]
pub struct Lane {
    pub title: String,
    pub traces: Vec<Trace>,
    /// The vertical range; widened to show anything beyond it. `None`: fitted to the data.
    pub range: Option<(f64, f64)>,
    /// Lines drawn across the lane at these values (e.g. the ±1 overload limits).
    pub marks: Vec<f64>,
}

impl Lane {
    pub fn new(title: impl Into<String>, traces: Vec<Trace>) -> Self {
        Lane { title: title.into(), traces, range: None, marks: Vec::new() }
    }
    pub fn range(mut self, lo: f64, hi: f64) -> Self {
        self.range = Some((lo, hi));
        self
    }
    pub fn marks(mut self, marks: Vec<f64>) -> Self {
        self.marks = marks;
        self
    }
}

/// A whole recorder chart: a title and one or more lanes sharing the time axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Chart {
    pub title: String,
    pub lanes: Vec<Lane>,
}

impl Chart {
    /// Draws the chart to a PNG at `path`, written whole or not at all.
    pub fn write_png(&self, path: &Path, width: u32, height: u32) -> Result<(), PlotError> {
        if self.lanes.iter().all(|l| l.traces.iter().all(|t| t.t.is_empty())) {
            return Err(PlotError::Empty(path.to_path_buf()));
        }
        atomic_png(path, |tmp| draw::chart(self, tmp, width, height))
    }
}

/// Draws into a temporary PNG beside `path`, then renames it into place.
pub(crate) fn atomic_png(path: &Path, draw: impl FnOnce(&Path) -> Result<(), String>) -> Result<(), PlotError> {
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "chart".into());
    let tmp = dir.join(format!(".{name}.{}.tmp.png", std::process::id()));
    if let Err(message) = draw(&tmp) {
        let _ = std::fs::remove_file(&tmp);
        return Err(PlotError::Draw { path: path.to_path_buf(), message });
    }
    std::fs::rename(&tmp, path).map_err(|source| {
        let _ = std::fs::remove_file(&tmp);
        PlotError::Io { path: path.to_path_buf(), source }
    })
}
