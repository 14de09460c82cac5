//! The recorder look: cream paper, a light orange grid, dark inks, each lane titled with its
//! pen's name and full scale.

use crate::Chart;
use plotters::prelude::*;
use plotters::style::FontStyle;
use std::path::Path;
use std::sync::Once;

pub(crate) const PAPER: RGBColor = RGBColor(252, 250, 242);
const GRID_FINE: RGBColor = RGBColor(240, 214, 190);
const GRID_BOLD: RGBColor = RGBColor(222, 170, 130);
const INK_TEXT: RGBColor = RGBColor(40, 40, 40);

/// Recorder inks: red, blue, black, green, violet, brown, teal, orange.
pub(crate) const INKS: [RGBColor; 8] = [
    RGBColor(200, 30, 30),
    RGBColor(20, 70, 180),
    RGBColor(25, 25, 25),
    RGBColor(20, 130, 60),
    RGBColor(120, 50, 160),
    RGBColor(140, 80, 30),
    RGBColor(0, 128, 128),
    RGBColor(230, 120, 0),
];

static FONT: Once = Once::new();

/// Registers the embedded DejaVu Sans as the `sans-serif` family, once per process.
pub(crate) fn register_font() {
    FONT.call_once(|| {
        let bytes: &'static [u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");
        // The font is embedded and known good; a failure here would leave text undrawn, not
        // crash, so it is ignored.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, bytes);
    });
}

fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// The vertical range of a lane: its declared range widened to any data outside it.
fn lane_range(lane: &crate::Lane) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for t in &lane.traces {
        for &y in t.y.iter().filter(|y| y.is_finite()) {
            lo = lo.min(y);
            hi = hi.max(y);
        }
    }
    if let Some((a, b)) = lane.range {
        lo = lo.min(a);
        hi = hi.max(b);
    }
    if lo.is_finite() {
        // A little paper beyond the extremes, so a pen at full scale stays inside the lane.
        let pad = if lane.range.is_some() { 0.04 } else { 0.08 } * (hi - lo).max(1e-9);
        lo -= pad;
        hi += pad;
    }
    if !lo.is_finite() || !hi.is_finite() || hi <= lo {
        (-1.0, 1.0)
    } else {
        (lo, hi)
    }
}

pub(crate) fn chart(c: &Chart, path: &Path, width: u32, height: u32) -> Result<(), String> {
    register_font();
    let root = BitMapBackend::new(path, (width, height)).into_drawing_area();
    root.fill(&PAPER).map_err(err)?;
    let root = root.titled(&c.title, ("sans-serif", 22).into_font().color(&INK_TEXT)).map_err(err)?;
    let (t0, t1) = c
        .lanes
        .iter()
        .flat_map(|l| l.traces.iter())
        .flat_map(|t| t.t.iter().copied())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), t| (a.min(t), b.max(t)));
    let t1 = if t1 > t0 { t1 } else { t0 + 1.0 };
    let lanes = root.split_evenly((c.lanes.len().max(1), 1));
    for (i, (lane, area)) in c.lanes.iter().zip(lanes.iter()).enumerate() {
        let last = i + 1 == c.lanes.len();
        let (lo, hi) = lane_range(lane);
        let mut chart = ChartBuilder::on(area)
            .caption(&lane.title, ("sans-serif", 15).into_font().color(&INK_TEXT))
            .margin(6)
            .margin_right(18)
            .x_label_area_size(if last { 34 } else { 18 })
            .y_label_area_size(64)
            .build_cartesian_2d(t0..t1, lo..hi)
            .map_err(err)?;
        chart
            .configure_mesh()
            .light_line_style(GRID_FINE.stroke_width(1))
            .bold_line_style(GRID_BOLD.stroke_width(1))
            .axis_style(GRID_BOLD.stroke_width(1))
            .x_labels(12)
            .y_labels(5)
            .x_desc(if last { "t, s" } else { "" })
            .label_style(("sans-serif", 12).into_font().color(&INK_TEXT))
            .y_label_formatter(&|v| format_tick(*v))
            .draw()
            .map_err(err)?;
        for &m in &lane.marks {
            chart
                .draw_series(LineSeries::new([(t0, m), (t1, m)], RGBColor(170, 170, 170).stroke_width(1)))
                .map_err(err)?;
        }
        for (k, trace) in lane.traces.iter().enumerate() {
            let ink = INKS[trace.ink.unwrap_or(k) % INKS.len()];
            let style = ink.stroke_width(2);
            let points: Vec<(f64, f64)> =
                trace.t.iter().copied().zip(trace.y.iter().copied()).filter(|(_, y)| y.is_finite()).collect();
            if trace.dashed {
                chart
                    .draw_series(DashedLineSeries::new(points, 8, 5, ink.stroke_width(2)))
                    .map_err(err)?
                    .label(&trace.label)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], ink.stroke_width(2)));
            } else {
                chart
                    .draw_series(LineSeries::new(points, style))
                    .map_err(err)?
                    .label(&trace.label)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], ink.stroke_width(2)));
            }
        }
        let labels = |l: &crate::Lane| l.traces.iter().map(|t| t.label.clone()).collect::<Vec<_>>();
        let repeats = i > 0 && labels(lane) == labels(&c.lanes[0]);
        if (lane.traces.len() > 1 || c.lanes.len() == 1) && !repeats {
            chart
                .configure_series_labels()
                .background_style(PAPER.mix(0.9))
                .border_style(GRID_BOLD)
                .label_font(("sans-serif", 13).into_font().color(&INK_TEXT))
                .position(SeriesLabelPosition::UpperRight)
                .draw()
                .map_err(err)?;
        }
    }
    root.present().map_err(err)
}

/// Tick labels without trailing noise: 0.5, 35, 1.2e6.
pub(crate) fn format_tick(v: f64) -> String {
    let a = v.abs();
    if a < 1e-12 {
        return "0".into();
    }
    if a != 0.0 && !(1e-3..1e5).contains(&a) {
        format!("{v:.1e}")
    } else if a >= 100.0 {
        format!("{v:.0}")
    } else {
        let s = format!("{v:.3}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        if s == "-0" {
            "0".into()
        } else {
            s.to_string()
        }
    }
}
