//! The recorder look: cream paper, a light orange grid, dark inks, each lane titled with its
//! pen's name and full scale, the legend in a margin of its own beside the lanes.

use crate::lanes::{clip, pen_runs};
use crate::render::Figure;
use crate::{Chart, Lane, Trace};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::{CoordTranslate, Shift};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::collections::BTreeSet;

pub(crate) const PAPER: RGBColor = RGBColor(252, 250, 242);
pub(crate) const GRID_FINE: RGBColor = RGBColor(240, 214, 190);
pub(crate) const GRID_BOLD: RGBColor = RGBColor(222, 170, 130);
pub(crate) const INK_TEXT: RGBColor = RGBColor(40, 40, 40);
const MARK: RGBColor = RGBColor(170, 170, 170);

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

pub(crate) fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

pub(crate) type Plot<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Draws a trace's points on a chart, cut to the chart's range and ready for a wide pen.
pub(crate) fn pen<DB: DrawingBackend>(
    chart: &mut Plot<'_, DB>,
    points: &[(f64, f64)],
    x: (f64, f64),
    y: (f64, f64),
    ink: RGBColor,
    dashed: bool,
) -> Result<(), String> {
    let style = ink.stroke_width(2);
    for piece in clip(points, x, y) {
        let coords = chart.as_coord_spec().clone();
        for run in pen_runs(&piece, |p| coords.translate(&p)) {
            if dashed {
                chart.draw_series(DashedLineSeries::new(run, 8, 5, style)).map_err(err)?;
            } else {
                chart.draw_series(LineSeries::new(run, style)).map_err(err)?;
            }
        }
    }
    Ok(())
}

/// One legend entry: a pen sample and the label, wrapped to the legend's width.
pub(crate) struct Entry {
    pub ink: RGBColor,
    pub dashed: bool,
    pub lines: Vec<String>,
}

const LEGEND_FONT: u32 = 13;
const LEGEND_SAMPLE: i32 = 26;

/// Words wrapped into lines no wider than `width` pixels (a long word stands alone).
pub(crate) fn wrap<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, text: &str, width: u32) -> Vec<String> {
    let font: TextStyle = ("sans-serif", LEGEND_FONT).into_font().into();
    let fits = |s: &str| area.estimate_text_size(s, &font).map(|(w, _)| w <= width).unwrap_or(true);
    let mut lines: Vec<String> = Vec::new();
    for word in text.split_whitespace() {
        match lines.last_mut() {
            Some(line) if fits(&format!("{line} {word}")) => {
                line.push(' ');
                line.push_str(word);
            }
            _ => lines.push(word.to_string()),
        }
    }
    lines
}

/// The width of a legend margin for these labels: the widest label, at most `max` pixels.
pub(crate) fn legend_width<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, labels: &[&str], max: u32) -> u32 {
    let font: TextStyle = ("sans-serif", LEGEND_FONT).into_font().into();
    let widest = labels.iter().map(|l| area.estimate_text_size(l, &font).map(|s| s.0).unwrap_or(0)).max().unwrap_or(0);
    (widest + LEGEND_SAMPLE as u32 + 24).min(max)
}

/// Draws legend entries top-down from `top` in an area of their own.
pub(crate) fn legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
    top: i32,
) -> Result<(), String> {
    let font = ("sans-serif", LEGEND_FONT).into_font().color(&INK_TEXT);
    let line_h = LEGEND_FONT as i32 + 4;
    let mut y = top;
    for e in entries {
        let mid = y + line_h / 2;
        let x0 = 8;
        if e.dashed {
            for k in 0..2 {
                let a = x0 + k * 15;
                area.draw(&PathElement::new(vec![(a, mid), (a + 9, mid)], e.ink.stroke_width(2))).map_err(err)?;
            }
        } else {
            area.draw(&PathElement::new(vec![(x0, mid), (x0 + LEGEND_SAMPLE - 4, mid)], e.ink.stroke_width(2)))
                .map_err(err)?;
        }
        for line in &e.lines {
            area.draw(&Text::new(line.clone(), (x0 + LEGEND_SAMPLE + 2, y + 1), font.clone())).map_err(err)?;
            y += line_h;
        }
        y += 4;
    }
    Ok(())
}

/// The chart's title, at 22 px or smaller until it fits the width.
pub(crate) fn titled<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
) -> Result<DrawingArea<DB, Shift>, String> {
    let room = root.dim_in_pixel().0.saturating_sub(24);
    let mut size = 22;
    while size > 11 {
        let style: TextStyle = ("sans-serif", size).into_font().into();
        if root.estimate_text_size(title, &style).map(|(w, _)| w <= room).unwrap_or(true) {
            break;
        }
        size -= 1;
    }
    // plotters' `titled`, the title two pixels lower in the same room: over its tall letters a
    // mark (θ̇, Ṗ) reaches nearly a fifth of the size higher, and would be cut off at the top.
    let style = ("sans-serif", size).into_font().color(&INK_TEXT);
    let (_, text_h) = root.estimate_text_size(title, &style).map_err(err)?;
    let pad = (text_h / 2).min(5) as i32;
    let at = (root.dim_in_pixel().0 as i32 / 2, pad + 2);
    root.draw(&Text::new(title, at, style.pos(Pos::new(HPos::Center, VPos::Top)))).map_err(err)?;
    Ok(root.split_vertically(pad * 2 + text_h as i32).1)
}

fn ink(trace: &Trace, k: usize) -> RGBColor {
    match trace.shade {
        Some(at) => shade(at),
        None => INKS[trace.ink.unwrap_or(k) % INKS.len()],
    }
}

/// An ordered colour map from dark blue through violet and red to orange (matplotlib's
/// plasma, stopped short of its yellow, which would not show on the paper).
pub(crate) fn shade(at: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] =
        [(13.0, 8.0, 135.0), (106.0, 0.0, 168.0), (177.0, 42.0, 144.0), (225.0, 100.0, 98.0), (245.0, 147.0, 52.0)];
    let x = at.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - i as f64;
    let mix = |a: f64, b: f64| (a + (b - a) * f).round() as u8;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Which traces to draw dashed, lane by lane: those dashed, and every trace (by its label, in
/// every lane, so the legend holds) that in some lane lies on one drawn before it, within a
/// pen's width over most of the run: the trace beneath then shows through the gaps.
fn dashes(chart: &Chart) -> Vec<Vec<bool>> {
    let mut on_another: BTreeSet<&str> = BTreeSet::new();
    for lane in &chart.lanes {
        let (lo, hi) = lane.paper();
        let width = 0.008 * (hi - lo);
        for (k, t) in lane.traces.iter().enumerate() {
            let below = lane.traces[..k].iter().filter(|u| !u.dashed && !on_another.contains(u.label.as_str()));
            if !t.dashed && below.clone().any(|u| lies_on(t, u, width)) {
                on_another.insert(&t.label);
            }
        }
    }
    chart
        .lanes
        .iter()
        .map(|l| l.traces.iter().map(|t| t.dashed || on_another.contains(t.label.as_str())).collect())
        .collect()
}

/// Whether `a` lies on `b`: the same instants, and within `width` at four samples in five.
fn lies_on(a: &Trace, b: &Trace, width: f64) -> bool {
    if a.t.is_empty() || a.t != b.t || a.y.len() != b.y.len() {
        return false;
    }
    let close = a.y.iter().zip(&b.y).filter(|(x, y)| (*x - *y).abs() <= width).count();
    5 * close >= 4 * a.y.len()
}

/// Whether a lane prints a legend: several traces, or a chart of one lane; not a lane whose
/// traces repeat the first lane's (their legend is already there).
fn shows_legend(c: &Chart, i: usize) -> bool {
    fn labels(l: &Lane) -> Vec<&str> {
        l.traces.iter().map(|t| t.label.as_str()).collect()
    }
    let lane = &c.lanes[i];
    let repeats = i > 0 && labels(lane) == labels(&c.lanes[0]);
    (lane.traces.len() > 1 || c.lanes.len() == 1) && !repeats
}

impl Figure for Chart {
    fn is_empty(&self) -> bool {
        self.lanes.iter().all(|l| l.traces.iter().all(|t| t.t.is_empty()))
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        root.fill(&PAPER).map_err(err)?;
        let root = titled(root, &self.title)?;
        let (t0, t1) = self
            .lanes
            .iter()
            .flat_map(|l| l.traces.iter())
            .flat_map(|t| t.t.iter().copied())
            .filter(|t| t.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), t| (a.min(t), b.max(t)));
        let t1 = if t1 > t0 { t1 } else { t0 + 1.0 };
        let (w, _) = root.dim_in_pixel();
        let labels: Vec<&str> = (0..self.lanes.len())
            .filter(|&i| shows_legend(self, i))
            .flat_map(|i| self.lanes[i].traces.iter().map(|t| t.label.as_str()))
            .collect();
        let legend_w = if labels.is_empty() { 0 } else { legend_width(&root, &labels, w * 3 / 10) };
        let lanes = root.split_evenly((self.lanes.len().max(1), 1));
        let dashed = dashes(self);
        for (i, (lane, area)) in self.lanes.iter().zip(lanes.iter()).enumerate() {
            let last = i + 1 == self.lanes.len();
            let (plot_area, legend_area) = area.split_horizontally(w - legend_w);
            let (lo, hi) = lane.paper();
            let mut chart = ChartBuilder::on(&plot_area)
                .caption(&lane.title, ("sans-serif", 15).into_font().color(&INK_TEXT))
                .margin(6)
                .margin_right(if legend_w > 0 { 8 } else { 18 })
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
            for &m in lane.marks.iter().filter(|m| (lo..=hi).contains(*m)) {
                chart.draw_series(LineSeries::new([(t0, m), (t1, m)], MARK.stroke_width(1))).map_err(err)?;
            }
            let dashed = &dashed[i];
            for (k, trace) in lane.traces.iter().enumerate() {
                let points: Vec<(f64, f64)> = trace.t.iter().copied().zip(trace.y.iter().copied()).collect();
                pen(&mut chart, &points, (t0, t1), (lo, hi), ink(trace, k), dashed[k])?;
            }
            if legend_w > 0 && shows_legend(self, i) {
                let entries: Vec<Entry> = lane
                    .traces
                    .iter()
                    .enumerate()
                    .map(|(k, t)| Entry {
                        ink: ink(t, k),
                        dashed: dashed[k],
                        lines: wrap(&legend_area, &t.label, legend_w - LEGEND_SAMPLE as u32 - 16),
                    })
                    .collect();
                legend(&legend_area, &entries, 30)?;
            }
        }
        Ok(())
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_trace_on_one_drawn_before_it_is_dashed_in_every_lane_and_one_apart_is_not() {
        let t: Vec<f64> = (0..50).map(f64::from).collect();
        let y: Vec<f64> = t.iter().map(|t| (t * 0.2).sin()).collect();
        let near: Vec<f64> = y.iter().map(|y| y + 0.01).collect();
        let apart: Vec<f64> = y.iter().map(|y| y + 0.2).collect();
        let traces = |second: &[f64]| {
            vec![
                Trace::new("a", t.clone(), y.clone()),
                Trace::new("on a", t.clone(), second.to_vec()),
                Trace::new("apart", t.clone(), apart.clone()),
                Trace::new("dashed", t.clone(), y.clone()).dashed(),
            ]
        };
        // In the second lane "on a" parts from "a": it is dashed there too, as the legend says.
        let chart =
            Chart { title: "c".into(), lanes: vec![Lane::new("1", traces(&near)), Lane::new("2", traces(&apart))] };
        assert_eq!(dashes(&chart), [[false, true, false, true], [false, true, false, true]]);
    }

    #[test]
    fn the_ordered_map_runs_from_dark_blue_to_orange_and_never_to_the_papers_light() {
        assert_eq!(shade(0.0), RGBColor(13, 8, 135));
        assert_eq!(shade(1.0), RGBColor(245, 147, 52));
        let lightness = |c: RGBColor| u32::from(c.0) + u32::from(c.1) + u32::from(c.2);
        let steps: Vec<u32> = (0..=20).map(|i| lightness(shade(f64::from(i) / 20.0))).collect();
        assert!(steps.windows(2).all(|w| w[1] >= w[0]), "lightness rises with the value: {steps:?}");
        assert!(steps.iter().all(|&l| l < lightness(PAPER) * 3 / 4));
    }
}
