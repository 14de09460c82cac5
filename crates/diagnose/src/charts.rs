//! The diagnosis's charts, as files to write: per run, each channel's recording against the
//! patch and the extended patch with the residuals beneath; the ranking; the two predictions
//! of the separating experiment.

use crate::diagnosis::Diagnosis;
use crate::reading::Prediction;
use crate::recordings::RecordingSet;
use patchboard_plot::{Bars, Chart, Format, Lane, PlotError, Trace};
use std::collections::BTreeMap;

/// Every chart: (file name, bytes). `base` and `ext`: the patch's and the extended patch's
/// predictions; `units` the pens' units.
pub fn charts(
    set: &RecordingSet,
    base: &[Prediction],
    ext: &[Prediction],
    d: &Diagnosis,
    scales: &BTreeMap<String, f64>,
    units: &BTreeMap<String, String>,
) -> Result<Vec<(String, Vec<u8>)>, PlotError> {
    let mut out = Vec::new();
    let extended = !d.extended_hypotheses.is_empty();
    for (k, r) in set.runs.iter().enumerate() {
        let mut lanes = Vec::new();
        let mut res = Vec::new();
        for (c, m) in &r.channels {
            let offset = |f: &crate::nuisance::Found| {
                let o = f.offsets.get(c).map_or(0.0, |v| {
                    if v.len() == set.runs.len() {
                        v[k]
                    } else {
                        v.first().copied().unwrap_or(0.0)
                    }
                });
                o
            };
            let (ob, oe) = (offset(&d.baseline.found), offset(&d.extended.found));
            let shift = |p: &[f64], o: f64| p.iter().map(|v| v + o).collect::<Vec<f64>>();
            let (Some(b), Some(e)) = (base[k].get(c), ext[k].get(c)) else { continue };
            // The recording drawn last, so that it stays on top where a fit lies on it, and
            // the extended patch dashed, so that it shows where it lies on the patch as it is.
            let mut traces = vec![Trace::new("patch as it is", r.t.clone(), shift(b, ob)).ink(0)];
            if extended {
                traces.push(Trace::new("extended patch", r.t.clone(), shift(e, oe)).ink(1).dashed());
            }
            traces.push(Trace::new("recording", r.t.clone(), m.clone()).ink(2));
            lanes.push(Lane::new(format!("{c}  [{}]", units.get(c).map_or("", String::as_str)), traces));
            let fs = scales.get(c).copied().unwrap_or(1.0);
            let resid =
                |p: &[f64], o: f64| m.iter().zip(p).map(|(m, p)| (m - p - o) / fs * 100.0).collect::<Vec<f64>>();
            let mut rt = vec![Trace::new("patch as it is", r.t.clone(), resid(b, ob)).ink(0)];
            if extended {
                rt.push(Trace::new("extended patch", r.t.clone(), resid(e, oe)).ink(1));
            }
            res.push(Lane::new(format!("{c} residual, % of full scale"), rt).marks(vec![0.0]));
        }
        lanes.extend(res);
        let n = lanes.len().max(1) as u32;
        let chart = Chart { title: format!("run {}", r.name), lanes };
        out.push((format!("run-{}.png", r.name), chart.render(Format::Png, 1300, 190 * n + 60)?));
    }
    let bars = Bars {
        title: "BIC improvement over the patch as it is (each hypothesis alone)".into(),
        x_label: "BIC(patch) − BIC(patch + hypothesis)".into(),
        bars: d.ranking.iter().map(|r| (r.hypothesis.id.clone(), -r.delta_bic)).collect(),
    };
    if !bars.bars.is_empty() {
        out.push(("ranking.png".into(), bars.render(Format::Png, 1100, 60 + 42 * bars.bars.len() as u32)?));
    }
    if let (Some(e), Some(first), Some(other)) = (&d.experiment, d.effects().next(), d.ambiguous_with.first()) {
        let lanes: Vec<Lane> = e
            .predictions
            .iter()
            .map(|(c, t, a, b)| {
                Lane::new(
                    format!("{c}  [{}]", units.get(c).map_or("", String::as_str)),
                    vec![
                        Trace::new(first.hypothesis.id.clone(), t.clone(), a.clone()).ink(1),
                        Trace::new(other.clone(), t.clone(), b.clone()).ink(0).dashed(),
                    ],
                )
            })
            .collect();
        let n = lanes.len().max(1) as u32;
        let chart = Chart {
            title: format!(
                "the separating experiment: run {} with {} ({:.1} σ apart)",
                e.run, e.change, e.separation_sigma
            ),
            lanes,
        };
        out.push(("experiment.png".into(), chart.render(Format::Png, 1300, 220 * n + 60)?));
    }
    Ok(out)
}
