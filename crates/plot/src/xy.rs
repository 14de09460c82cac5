//! X–Y plots (phase portraits), as the X–Y recorder beside the machine drew them: one signal
//! against another, in the strip charts' paper and inks.

use crate::draw::{err, format_tick, legend, pen, titled, Entry, GRID_BOLD, GRID_FINE, INKS, INK_TEXT, PAPER};
use crate::lanes::{paper, scale};
use crate::render::{self, Figure, Format};
use crate::PlotError;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Room above a plot for its y axis's name.
const Y_NAME_ROOM: u32 = 30;

/// One pen pair: y against x, sample by sample.
#[derive(Debug, Clone, PartialEq)]
pub struct XyTrace {
    pub label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    /// Index into the recorder's inks; `None` takes the trace's position.
    pub ink: Option<usize>,
}

impl XyTrace {
    pub fn new(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        XyTrace { label: label.into(), x, y, ink: None }
    }
}

/// One square of X–Y paper: its axes named (x below, y above the axis), with optional declared ranges (a pen's full
/// scale), which follow the lanes' rule (kept, widened to the data, from 0 when one-signed).
#[derive(Debug, Clone, PartialEq)]
pub struct XyPlot {
    pub x_label: String,
    pub y_label: String,
    pub traces: Vec<XyTrace>,
    pub x_range: Option<(f64, f64)>,
    pub y_range: Option<(f64, f64)>,
}

impl XyPlot {
    pub fn new(x_label: impl Into<String>, y_label: impl Into<String>, traces: Vec<XyTrace>) -> Self {
        XyPlot { x_label: x_label.into(), y_label: y_label.into(), traces, x_range: None, y_range: None }
    }
    pub fn ranges(mut self, x: (f64, f64), y: (f64, f64)) -> Self {
        self.x_range = Some(x);
        self.y_range = Some(y);
        self
    }

    /// The axes' scales (x, y), before the paper's margin.
    pub fn scales(&self) -> ((f64, f64), (f64, f64)) {
        (
            scale(self.traces.iter().flat_map(|t| t.x.iter().copied()), self.x_range),
            scale(self.traces.iter().flat_map(|t| t.y.iter().copied()), self.y_range),
        )
    }
}

/// X–Y plots side by side under one title (three to a row).
#[derive(Debug, Clone, PartialEq)]
pub struct XyChart {
    pub title: String,
    pub plots: Vec<XyPlot>,
}

impl XyChart {
    /// Columns and rows of the grid the plots are drawn in.
    pub fn grid(&self) -> (u32, u32) {
        Self::grid_of(self.plots.len())
    }

    /// Columns and rows of the grid for `plots` plots.
    pub fn grid_of(plots: usize) -> (u32, u32) {
        let n = u32::try_from(plots.max(1)).unwrap_or(u32::MAX);
        let cols = n.min(3);
        (cols, n.div_ceil(cols))
    }

    pub fn render(&self, format: Format, width: u32, height: u32) -> Result<Vec<u8>, PlotError> {
        render::render(self, format, width, height)
    }
}

impl Figure for XyChart {
    fn is_empty(&self) -> bool {
        self.plots.iter().all(|p| p.traces.iter().all(|t| t.x.is_empty() || t.y.is_empty()))
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        root.fill(&PAPER).map_err(err)?;
        let root = titled(root, &self.title)?;
        let (cols, rows) = self.grid();
        let cells = root.split_evenly((rows as usize, cols as usize));
        for (plot, area) in self.plots.iter().zip(cells.iter()) {
            let ((x0, x1), (y0, y1)) = plot.scales();
            let (x0, x1) = paper((x0, x1), plot.x_range.is_some());
            let (y0, y1) = paper((y0, y1), plot.y_range.is_some());
            let legend_h = if plot.traces.len() > 1 { 20 * plot.traces.len() as u32 + 8 } else { 0 };
            let (h_area, legend_area) = area.split_vertically(area.dim_in_pixel().1 - legend_h);
            // The y axis is named above its top, written level: the embedded font draws no
            // rotated text, and a recorder's paper is labelled so.
            let mut chart = ChartBuilder::on(&h_area)
                .margin(10)
                .margin_top(Y_NAME_ROOM)
                .margin_right(24)
                .x_label_area_size(46)
                .y_label_area_size(70)
                .build_cartesian_2d(x0..x1, y0..y1)
                .map_err(err)?;
            chart
                .configure_mesh()
                .light_line_style(GRID_FINE.stroke_width(1))
                .bold_line_style(GRID_BOLD.stroke_width(1))
                .axis_style(GRID_BOLD.stroke_width(1))
                .x_labels(8)
                .y_labels(8)
                .x_desc(&plot.x_label)
                .label_style(("sans-serif", 12).into_font().color(&INK_TEXT))
                .axis_desc_style(("sans-serif", 14).into_font().color(&INK_TEXT))
                .x_label_formatter(&|v| format_tick(*v))
                .y_label_formatter(&|v| format_tick(*v))
                .draw()
                .map_err(err)?;
            let (xs, ys) = chart.plotting_area().get_pixel_range();
            let (ax, ay) = h_area.get_base_pixel();
            let name = ("sans-serif", 14).into_font().color(&INK_TEXT).pos(Pos::new(HPos::Left, VPos::Bottom));
            h_area.draw(&Text::new(plot.y_label.clone(), (xs.start - ax - 8, ys.start - ay - 6), name)).map_err(err)?;
            let mut entries = Vec::new();
            for (k, t) in plot.traces.iter().enumerate() {
                let ink = INKS[t.ink.unwrap_or(k) % INKS.len()];
                let points: Vec<(f64, f64)> = t.x.iter().copied().zip(t.y.iter().copied()).collect();
                pen(&mut chart, &points, (x0, x1), (y0, y1), ink, false)?;
                // The start, so the reader knows which way the pen went.
                if let Some(&p) = points.iter().find(|p| p.0.is_finite() && p.1.is_finite()) {
                    chart.draw_series(std::iter::once(Circle::new(p, 4, ink.stroke_width(2)))).map_err(err)?;
                }
                entries.push(Entry { ink, dashed: false, lines: vec![t.label.clone()] });
            }
            if legend_h > 0 {
                legend(&legend_area, &entries, 0)?;
            }
        }
        Ok(())
    }
}
