//! A horizontal bar chart, for rankings (e.g. ΔBIC of each hypothesis).

use crate::draw::{err, format_tick, INKS, PAPER};
use crate::render::{self, Figure, Format};
use crate::PlotError;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Labelled bars, drawn top to bottom in the order given.
#[derive(Debug, Clone, PartialEq)]
pub struct Bars {
    pub title: String,
    pub x_label: String,
    pub bars: Vec<(String, f64)>,
}

impl Bars {
    pub fn render(&self, format: Format, width: u32, height: u32) -> Result<Vec<u8>, PlotError> {
        render::render(self, format, width, height)
    }
}

impl Figure for Bars {
    fn is_empty(&self) -> bool {
        self.bars.is_empty()
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        root.fill(&PAPER).map_err(err)?;
        let max = self.bars.iter().map(|b| b.1).fold(0.0f64, f64::max).max(1e-12);
        let min = self.bars.iter().map(|b| b.1).fold(0.0f64, f64::min);
        let n = self.bars.len();
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(190)
            .build_cartesian_2d(min * 1.05..max * 1.05, 0.0..n as f64)
            .map_err(err)?;
        let labels: Vec<String> = self.bars.iter().map(|b| b.0.clone()).collect();
        chart
            .configure_mesh()
            .disable_y_mesh()
            .x_desc(&self.x_label)
            .y_labels(n)
            .y_label_formatter(&|y| {
                let i = (n as f64 - y - 0.5).round();
                if (n as f64 - y - 0.5 - i).abs() < 0.05 && i >= 0.0 {
                    labels.get(i as usize).cloned().unwrap_or_default()
                } else {
                    String::new()
                }
            })
            .x_label_formatter(&|v| format_tick(*v))
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(err)?;
        chart
            .draw_series(self.bars.iter().enumerate().map(|(i, (_, v))| {
                let top = n as f64 - i as f64 - 0.15;
                Rectangle::new([(0.0, top - 0.7), (*v, top)], INKS[if i == 0 { 0 } else { 1 }].filled())
            }))
            .map_err(err)?;
        Ok(())
    }
}
