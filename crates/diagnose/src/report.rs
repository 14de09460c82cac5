//! The diagnosis written out: `report.json`, `report.md`, `extended.yaml`, charts.

use crate::fit::full_scale;
use crate::recordings::RecordingSet;
use crate::select::{Diagnosis, Verdict};
use crate::simulate::{Model, Prediction, SimError};
use crate::symptoms::ChannelSymptoms;
use patchboard_plot::{Bars, Chart, Lane, Trace};
use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Where the patch came from, for `extended.yaml`.
pub struct Sources {
    /// The patch's title, for the extended patch's.
    pub title: String,
    pub patch: PathBuf,
    pub mods: Vec<PathBuf>,
    pub catalogue: PathBuf,
}

fn causes_json(d: &Diagnosis) -> Value {
    let mut k = 0;
    let mut out = Vec::new();
    for h in &d.causes {
        let (mut params, mut interval, mut units) =
            (serde_json::Map::new(), serde_json::Map::new(), serde_json::Map::new());
        for p in h.params {
            params.insert(p.name.into(), json!(d.extended.values[k]));
            let (lo, hi) = d.extended.intervals[k];
            interval.insert(p.name.into(), json!([lo, hi]));
            units.insert(p.name.into(), json!(p.unit));
            k += 1;
        }
        out.push(json!({"id": h.id, "label": h.label, "physics": h.physics, "params": params, "interval": interval, "units": units}));
    }
    Value::Array(out)
}

pub fn json(d: &Diagnosis, symptoms: &[ChannelSymptoms], sentences: &[String]) -> Value {
    let ranking: Vec<Value> = d
        .ranking
        .iter()
        .map(|r| {
            let params: serde_json::Map<String, Value> = r.hypothesis.params.iter().zip(&r.fit.values).map(|(p, v)| (p.name.to_string(), json!(v))).collect();
            json!({"id": r.hypothesis.id, "label": r.hypothesis.label, "bic": r.fit.bic, "delta_bic": r.delta_bic, "holdout_nrmse": r.holdout_nrmse, "params": params})
        })
        .collect();
    json!({
        "verdict": d.verdict.as_str(),
        "causes": causes_json(d),
        "ambiguous_with": d.ambiguous_with,
        "experiment": d.experiment,
        "partial": d.partial,
        "ranking": ranking,
        "baseline": {"nrmse": d.baseline.nrmse, "holdout_nrmse": d.baseline_holdout, "bic": d.baseline.bic},
        "extended": {"nrmse": d.extended.nrmse, "holdout_nrmse": d.extended_holdout, "bic": d.extended.bic, "offsets": d.extended.offsets},
        "gain": d.gain,
        "noise": d.noise,
        "symptoms": sentences,
        "channels": symptoms,
    })
}

fn pct(v: f64) -> String {
    format!("{:.2} %", 100.0 * v)
}

/// The verdict in one paragraph.
pub fn verdict_text(d: &Diagnosis) -> String {
    let describe = |i: usize| {
        let h = d.causes[i];
        let offset: usize = d.causes[..i].iter().map(|h| h.params.len()).sum();
        let params: Vec<String> = h
            .params
            .iter()
            .enumerate()
            .map(|(j, p)| {
                let (v, (lo, hi)) = (d.extended.values[offset + j], d.extended.intervals[offset + j]);
                format!("{} = {} {} (95 %: {} … {})", p.name, sig(v), p.unit, sig(lo), sig(hi))
            })
            .collect();
        format!("{} — {}: {}", h.id, h.physics, params.join(", "))
    };
    match d.verdict {
        Verdict::Consistent => format!(
            "Consistent: no effect of the catalogue pays for itself (none improves BIC by 10 or more); the patch explains the recordings to {} of full scale, at the noise level of about {}.",
            pct(crate::select::mean(&d.baseline.nrmse)),
            pct(crate::select::mean(&d.noise))
        ),
        _ => {
            let mut s = format!("{}: ", if d.verdict == Verdict::Ambiguous { "Ambiguous" } else { "Discrepancy" });
            let names: Vec<String> = (0..d.causes.len()).map(describe).collect();
            s.push_str(&names.join("; and "));
            let _ = write!(
                s,
                ". Held-out error falls from {} to {} of full scale (gain {:.0} %).",
                pct(crate::select::mean(&d.baseline_holdout)),
                pct(crate::select::mean(&d.extended_holdout)),
                100.0 * d.gain
            );
            if !d.ambiguous_with.is_empty() {
                let _ = write!(s, " The data fit {} equally well: {}.", d.ambiguous_with.join(", "), d.experiment.as_deref().unwrap_or(""));
            }
            if let Some(p) = &d.partial {
                let _ = write!(s, " The fit is partial: {p}.");
            }
            s
        }
    }
}

fn sig(v: f64) -> String {
    if !v.is_finite() {
        "—".into()
    } else if v.abs() >= 1000.0 || v == 0.0 {
        format!("{v:.0}")
    } else {
        format!("{v:.4}")
    }
}

pub fn markdown(d: &Diagnosis, set: &RecordingSet, sentences: &[String]) -> String {
    let mut s = String::from("# Diagnosis\n\n");
    let _ = writeln!(
        s,
        "Recording set `{}`: {} runs; channels {}.\n",
        set.dir.display(),
        set.runs.len(),
        set.channels().join(", ")
    );
    s.push_str("## Verdict\n\n");
    s.push_str(&verdict_text(d));
    s.push_str("\n\n## Symptoms (the patch as it is)\n\n");
    for line in sentences {
        let _ = writeln!(s, "- {line}");
    }
    if !d.baseline.offsets.is_empty() {
        let offs: Vec<String> = d.baseline.offsets.iter().map(|(c, v)| format!("{c} {v:+.4}")).collect();
        let _ = writeln!(s, "- Channel offsets fitted as nuisance (recording − simulation): {}.", offs.join(", "));
    }
    s.push_str("\n## Ranking\n\nEach hypothesis fitted alone to all runs. ΔBIC is against the patch as it is (negative is better); the held-out error is leave-one-run-out.\n\n");
    s.push_str("| hypothesis | fitted | ΔBIC | held-out NRMSE |\n|---|---|---|---|\n");
    let _ = writeln!(s, "| *(the patch as it is)* | — | 0 | {} |", pct(crate::select::mean(&d.baseline_holdout)));
    for r in &d.ranking {
        let params: Vec<String> = r
            .hypothesis
            .params
            .iter()
            .zip(&r.fit.values)
            .map(|(p, v)| format!("{} = {} {}", p.name, sig(*v), p.unit))
            .collect();
        let _ = writeln!(
            s,
            "| {} — {} | {} | {:.1} | {} |",
            r.hypothesis.id,
            r.hypothesis.label,
            params.join(", "),
            r.delta_bic,
            pct(r.holdout_nrmse)
        );
    }
    s.push_str("\n## Gain on held-out runs\n\n| channel | patch as it is | extended |\n|---|---|---|\n");
    for (c, b) in &d.baseline_holdout {
        let _ = writeln!(s, "| {c} | {} | {} |", pct(*b), pct(d.extended_holdout.get(c).copied().unwrap_or(f64::NAN)));
    }
    s.push_str("\nCharts: `run-NAME.png` (recording, patch, extended patch, residuals), `ranking.png`. The corrected patch: `extended.yaml`.\n");
    s
}

fn relative(from_dir: &Path, to: &Path) -> String {
    let (Ok(a), Ok(b)) = (from_dir.canonicalize(), to.canonicalize()) else { return to.display().to_string() };
    let (ac, bc): (Vec<_>, Vec<_>) = (a.components().collect(), b.components().collect());
    let common = ac.iter().zip(&bc).take_while(|(x, y)| x == y).count();
    let mut p = PathBuf::new();
    for _ in common..ac.len() {
        p.push("..");
    }
    for c in &bc[common..] {
        p.push(c);
    }
    p.display().to_string()
}

/// The corrected patch: the base, its mods, the chosen hypotheses with their fitted values.
pub fn extended_yaml(d: &Diagnosis, src: &Sources, out: &Path) -> String {
    let mut s = String::from(
        "# Written by `patchboard diagnose`: the patch extended with the effects the recordings call for.\n",
    );
    let _ = writeln!(
        s,
        "patch: extended\ntitle: \"{}\"",
        verdict_text(d).split(':').next().unwrap_or("").to_string() + " — extended patch"
    );
    let _ = writeln!(s, "base: {}", relative(out, &src.patch));
    let mut mods: Vec<String> = src.mods.iter().map(|m| relative(out, m)).collect();
    mods.extend(d.causes.iter().filter_map(|h| h.file).map(|f| relative(out, &src.catalogue.join(f))));
    if !mods.is_empty() {
        let _ = writeln!(s, "mods: [{}]", mods.join(", "));
    }
    let mut k = 0;
    let mut inputs = String::new();
    for h in &d.causes {
        for p in h.params {
            let v = d.extended.values[k];
            k += 1;
            if p.input.is_empty() {
                let _ = writeln!(s, "# {} = {v} {} (a property of the recorder, not of the patch)", p.name, p.unit);
            } else {
                let _ = writeln!(
                    inputs,
                    "  {}: {{default: {v}, unit: \"{}\", description: \"{} fitted by diagnose\"}}",
                    p.input, p.unit, h.id
                );
            }
        }
    }
    if !inputs.is_empty() {
        s.push_str("inputs:\n");
        s.push_str(&inputs);
    }
    s
}

/// Per run: each channel's recording against the patch and the extended patch, and the residuals.
pub fn run_charts(
    out: &Path,
    set: &RecordingSet,
    base: &[Prediction],
    ext: &[Prediction],
    d: &Diagnosis,
) -> Result<(), patchboard_plot::PlotError> {
    for (k, r) in set.runs.iter().enumerate() {
        let mut lanes = Vec::new();
        let mut res = Vec::new();
        for (c, m) in &r.channels {
            let (ob, oe) =
                (d.baseline.offsets.get(c).copied().unwrap_or(0.0), d.extended.offsets.get(c).copied().unwrap_or(0.0));
            let shift = |p: &[f64], o: f64| p.iter().map(|v| v + o).collect::<Vec<f64>>();
            let mut traces = vec![
                Trace::new("recording", r.t.clone(), m.clone()).ink(2),
                Trace::new("patch as it is", r.t.clone(), shift(&base[k][c], ob)).ink(0),
            ];
            if !d.causes.is_empty() {
                traces.push(Trace::new("extended patch", r.t.clone(), shift(&ext[k][c], oe)).ink(1));
            }
            lanes.push(Lane::new(
                format!("{c}  [{}]", crate::recordings::CHANNELS.iter().find(|x| x.0 == c).map_or("", |x| x.1)),
                traces,
            ));
            let fs = full_scale(c);
            let mut rt = vec![Trace::new(
                "patch as it is",
                r.t.clone(),
                m.iter().zip(&base[k][c]).map(|(m, p)| (m - p - ob) / fs * 100.0).collect(),
            )
            .ink(0)];
            if !d.causes.is_empty() {
                rt.push(
                    Trace::new(
                        "extended patch",
                        r.t.clone(),
                        m.iter().zip(&ext[k][c]).map(|(m, p)| (m - p - oe) / fs * 100.0).collect(),
                    )
                    .ink(1),
                );
            }
            res.push(Lane::new(format!("{c} residual, % of full scale"), rt).marks(vec![0.0]));
        }
        lanes.extend(res);
        let n = lanes.len() as u32;
        let chart = Chart { title: format!("run {} (V/V0 = {})", r.name, r.speed_ratio), lanes };
        chart.write_png(&out.join(format!("run-{}.png", r.name)), 1300, 190 * n + 60)?;
    }
    let bars = Bars {
        title: "BIC improvement over the patch as it is (each hypothesis alone)".into(),
        x_label: "BIC(patch) − BIC(patch + hypothesis)".into(),
        bars: d.ranking.iter().map(|r| (r.hypothesis.id.to_string(), -r.delta_bic)).collect(),
    };
    bars.write_png(&out.join("ranking.png"), 1100, 60 + 42 * d.ranking.len() as u32)
}

/// Predictions of the patch as it is and of the extended patch, for the charts.
pub fn predictions(
    base: &Model,
    ext: &Model,
    set: &RecordingSet,
    d: &Diagnosis,
) -> Result<(Vec<Prediction>, Vec<Prediction>), SimError> {
    Ok((base.simulate(&set.runs, &[])?, ext.simulate(&set.runs, &d.extended.values)?))
}

/// Offsets by channel, for the summary.
pub fn offsets_line(o: &BTreeMap<String, f64>) -> String {
    o.iter().map(|(c, v)| format!("{c} {v:+.4}")).collect::<Vec<_>>().join(", ")
}
