//! Recorder charts, X–Y plots and schematics, as PNG or SVG bytes, in the look of a 1970s
//! strip-chart recorder.
//!
//! A [`Chart`] is lanes of traces over time, an [`XyChart`] traces of one signal against
//! another, [`Bars`] a ranking, and a [`Schematic`] boxes and wires laid out left to right.
//! Nothing here knows of patches or machines: the caller hands over numbers and labels, so the
//! same code draws a run's pens (overlay or strips), a diagnosis's measured-against-simulated
//! lanes and a patch board. Rendering returns bytes and does no I/O ([`Format::from_path`]
//! reads the format a file's extension names; the caller writes the file). DejaVu Sans is embedded
//! and registered once, so no system font or library is needed.
//!
//! ```
//! use patchboard_plot::{Chart, Format, Lane, Trace};
//! let t: Vec<f64> = (0..100).map(|i| i as f64 * 0.1).collect();
//! let y: Vec<f64> = t.iter().map(|t| t.sin()).collect();
//! let chart = Chart { title: "demo".into(), lanes: vec![Lane::new("sin", vec![Trace::new("sin t", t, y)])] };
//! let png = chart.render(Format::Png, 800, 400).unwrap();
//! assert_eq!(&png[..4], b"\x89PNG");
//! let svg = String::from_utf8(chart.render(Format::Svg, 800, 400).unwrap()).unwrap();
//! assert!(svg.contains("<svg") && svg.contains("sin t"));
//! assert!(chart.render(Format::Png, 40_000, 400).is_err()); // no giant allocation
//! ```

mod bars;
mod draw;
mod font;
mod lanes;
mod raster;
mod render;
mod schematic;
mod xy;

pub use bars::Bars;
pub use lanes::clip;
pub use render::{check_size, Format, MAX_PIXELS, MAX_SIDE};
pub use schematic::{Edge, Layout, Node, Placed, Schematic, Symbol, Wire};
use std::path::PathBuf;
pub use xy::{XyChart, XyPlot, XyTrace};

/// Why a figure could not be rendered or written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    #[error("cannot draw the figure: {0}")]
    Draw(String),
    #[error("the figure has nothing to draw")]
    Empty,
    #[error(
        "a figure of {width} × {height} px is beyond what can be drawn (at most {MAX_SIDE} px a side and \
         {MAX_PIXELS} pixels, and not empty): give a smaller size, or draw fewer lanes or components"
    )]
    TooLarge { width: u32, height: u32 },
    #[error("cannot tell the format of {path} from its extension: name it `.png` or `.svg`")]
    UnknownFormat { path: PathBuf },
    #[error("cannot lay out the schematic: {0}")]
    Schematic(String),
}

/// One line on a lane.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    pub label: String,
    pub t: Vec<f64>,
    pub y: Vec<f64>,
    /// Index into the recorder's inks; `None` takes the trace's position on its lane.
    pub ink: Option<usize>,
    /// A place, 0 to 1, on an ordered colour map (dark blue to orange), used instead of the
    /// inks for a family whose order matters (a sweep's members).
    pub shade: Option<f64>,
    pub dashed: bool,
}

impl Trace {
    pub fn new(label: impl Into<String>, t: Vec<f64>, y: Vec<f64>) -> Self {
        Trace { label: label.into(), t, y, ink: None, shade: None, dashed: false }
    }
    pub fn ink(mut self, ink: usize) -> Self {
        self.ink = Some(ink);
        self
    }
    pub fn dashed(mut self) -> Self {
        self.dashed = true;
        self
    }
    pub fn shade(mut self, at: f64) -> Self {
        self.shade = Some(at.clamp(0.0, 1.0));
        self
    }
}

/// One strip of chart paper with its own vertical scale.
#[derive(Debug, Clone, PartialEq)]
pub struct Lane {
    pub title: String,
    pub traces: Vec<Trace>,
    /// The vertical range; widened to show anything beyond it, and from 0 when the data keep
    /// to one sign (see [`Lane::scale`]). `None`: fitted to the data.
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
    /// The chart as PNG or SVG bytes.
    pub fn render(&self, format: Format, width: u32, height: u32) -> Result<Vec<u8>, PlotError> {
        render::render(self, format, width, height)
    }
}
