//! A run's recording as a recorder chart or as X–Y plots.

use crate::args::Layout;
use crate::Exit;
use patchboard_engine::Recording;
use patchboard_patch::Patch;
use patchboard_plot::{Chart, Format, Lane, Trace, XyChart, XyPlot, XyTrace};
use std::path::Path;

pub fn recording_chart(rec: &Recording, title: &str, layout: Layout) -> Chart {
    let lanes = match layout {
        Layout::Overlay => {
            let traces = (0..rec.pens.len())
                .map(|i| {
                    let p = &rec.pens[i];
                    Trace::new(overlay_label(&p.label, p.full_scale.abs(), &p.unit), rec.t.clone(), rec.normalised(i))
                })
                .collect();
            vec![Lane::new("all pens normalised to full scale (±1)", traces).range(-1.0, 1.0).marks(vec![0.0])]
        }
        Layout::Strips => (0..rec.pens.len())
            .map(|i| {
                let p = &rec.pens[i];
                let fs = p.full_scale.abs();
                let title = format!("{}  [{}]   full scale ±{}", p.label, p.unit, fmt_scale(fs));
                Lane::new(title, vec![Trace::new(p.label.clone(), rec.t.clone(), rec.physical(i)).ink(i)])
                    .range(-fs, fs)
                    .marks(vec![0.0])
            })
            .collect(),
    };
    Chart { title: title.to_string(), lanes }
}

/// How a pen reads on the normalised chart: `θ / 35 deg`, `x / 2.5`, or just `gear on` when
/// its full scale is one plain unit.
pub fn overlay_label(label: &str, full_scale: f64, unit: &str) -> String {
    let plain = unit.is_empty() || unit == "1";
    match (plain, full_scale == 1.0) {
        (true, true) => label.to_string(),
        (true, false) => format!("{label} / {}", fmt_scale(full_scale)),
        (false, _) => format!("{label} / {} {unit}", fmt_scale(full_scale)),
    }
}

/// The pen pairs of `--xy X:Y` as indices into the patch's pens; an unknown pen is explained
/// (with the pens there are) and exits 2.
pub fn xy_pairs(patch: &Patch, specs: &[String]) -> anyhow::Result<Vec<(String, String)>> {
    let ids: Vec<&str> = patch.pens.iter().map(|p| p.id.as_str()).collect();
    let mut pairs = Vec::new();
    let mut bad = false;
    for spec in specs {
        let Some((x, y)) = spec.split_once(':').map(|(x, y)| (x.trim(), y.trim())) else {
            errln!("error: --xy {spec}: write it as X_PEN:Y_PEN, e.g. --xy {}", ids[..ids.len().min(2)].join(":"));
            bad = true;
            continue;
        };
        for id in [x, y] {
            if !ids.contains(&id) {
                errln!("error: --xy {spec}: the patch has no pen `{id}`; its pens are {}", ids.join(", "));
                bad = true;
            }
        }
        pairs.push((x.to_string(), y.to_string()));
    }
    if bad {
        return Err(Exit(2).into());
    }
    Ok(pairs)
}

/// Y against X for each pair, in physical units, on axes of ± the pens' full scales.
pub fn xy_chart(rec: &Recording, title: &str, pairs: &[(String, String)]) -> XyChart {
    let plots = pairs
        .iter()
        .filter_map(|(x, y)| {
            let (i, j) = (rec.pen(x)?, rec.pen(y)?);
            let (px, py) = (&rec.pens[i], &rec.pens[j]);
            let axis = |p: &patchboard_patch::Pen| format!("{} [{}]", p.label, p.unit);
            let (fx, fy) = (px.full_scale.abs(), py.full_scale.abs());
            let trace = XyTrace::new(format!("{} against {}", py.label, px.label), rec.physical(i), rec.physical(j));
            Some(XyPlot::new(axis(px), axis(py), vec![trace]).ranges((-fx, fx), (-fy, fy)))
        })
        .collect();
    XyChart { title: title.to_string(), plots }
}

/// The format of a chart file, or an explanation and exit 2 (checked before a run).
pub fn format_of(path: &Path) -> anyhow::Result<Format> {
    Format::from_path(path).map_err(|e| {
        errln!("error: {e}");
        Exit(2).into()
    })
}

/// `a·n + b` pixels, saturating.
fn px(a: u32, n: usize, b: u32) -> u32 {
    u32::try_from(n.max(1)).unwrap_or(u32::MAX).saturating_mul(a).saturating_add(b)
}

/// The recorder chart's size: strips 260 px a pen, the overlay one 700 px lane.
pub fn recording_size(layout: Layout, pens: usize) -> (u32, u32) {
    match layout {
        Layout::Strips => (1400, px(260, pens, 0)),
        Layout::Overlay => (1400, 700),
    }
}

/// A chart of one 300 px lane per pen (compare, sweep).
pub fn lanes_size(lanes: usize) -> (u32, u32) {
    (1400, px(300, lanes, 60))
}

/// X–Y plots, three to a row.
pub fn xy_size(plots: usize) -> (u32, u32) {
    let (cols, rows) = XyChart::grid_of(plots);
    (cols.saturating_mul(700), rows.saturating_mul(660).saturating_add(40))
}

/// Whether a chart of `size` can be drawn, before the run that feeds it; else what drives its
/// size (`why`: "2000 pens on --layout strips") is explained, and exit 2.
pub fn check_size(path: &Path, (w, h): (u32, u32), why: &str) -> anyhow::Result<()> {
    patchboard_plot::check_size(w, h).map_err(|e| {
        errln!("error: --plot {}: {why} need a chart of {w} × {h} px: {e}", path.display());
        Exit(2).into()
    })
}

/// Renders a chart in the format its path names and writes it through the one writer.
pub fn write(
    path: &Path,
    render: impl FnOnce(Format) -> Result<Vec<u8>, patchboard_plot::PlotError>,
) -> anyhow::Result<()> {
    let bytes =
        Format::from_path(path).and_then(render).map_err(|e| anyhow::anyhow!("cannot draw {}: {e}", path.display()))?;
    crate::output::write_bytes(path, &bytes)
}

fn fmt_scale(v: f64) -> String {
    if v.abs() >= 1e5 {
        format!("{v:.3e}")
    } else {
        format!("{}", (v * 1e4).round() / 1e4)
    }
}
