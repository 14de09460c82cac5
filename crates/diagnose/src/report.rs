//! The diagnosis written out: `report.json`, `report.md` (what was found, how sure, what it does
//! to each channel, what is minor, what to record next; then the details), and `extended.yaml`,
//! the patch extended with what was found, runnable. Charts are in `charts.rs`.

use crate::catalogue::Effect;
use crate::fit::mean;
use crate::recordings::{quote, RecordingSet};
use crate::select::{Diagnosis, Finding, Verdict};
use crate::symptoms::ChannelSymptoms;
use patchboard_patch::paths::relative_path;
use patchboard_patch::Patch;
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Where the patch came from, for `extended.yaml`.
pub struct Sources {
    pub title: String,
    pub patch: PathBuf,
    pub mods: Vec<PathBuf>,
    /// The `--set NAME=VALUE` given, as written.
    pub sets: Vec<(String, String)>,
}

/// A number in four significant figures: `0.4043`, `79629`, `1.25e-3`.
pub fn sig(v: f64) -> String {
    if !v.is_finite() {
        return "—".into();
    }
    let a = v.abs();
    if a == 0.0 {
        "0".into()
    } else if a >= 1000.0 {
        format!("{v:.0}")
    } else if a < 1e-3 {
        format!("{v:.3e}")
    } else {
        let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
        format!("{v:.decimals$}")
    }
}

fn pct(v: f64) -> String {
    format!("{:.2} %", 100.0 * v)
}

/// A pot's expression evaluated in the patch, for "its expression gives …".
fn expression_value(patch: &Patch, pot: &str) -> Option<f64> {
    let e = patch.component(pot)?.field("expression")?;
    let src = e.as_str().map(str::to_string).or_else(|| e.as_f64().map(|v| v.to_string()))?;
    patchboard_patch::expr::Expr::parse(&src).ok()?.eval(&|n| patch.lookup(n)).ok()
}

/// A parameter's unit after its value: nothing for a factor (unit "1").
fn unit_suffix(unit: &str) -> String {
    if unit.is_empty() || unit == "1" {
        String::new()
    } else {
        format!(" {unit}")
    }
}

/// One effect in words: its id, then what `finding_body` says.
pub fn finding_text(f: &Finding, patch: &Patch) -> String {
    match &f.hypothesis.effect {
        Effect::Pots(_) => finding_body(f, patch),
        _ => format!("{} — {}", f.hypothesis.id, finding_body(f, patch)),
    }
}

/// One effect in words, without its id: the physics and the fitted values, or for pots the
/// settings against what the recordings want.
pub fn finding_body(f: &Finding, patch: &Patch) -> String {
    let h = &f.hypothesis;
    if let Effect::Pots(_) = &h.effect {
        let each: Vec<String> = f
            .params()
            .map(|(p, v, (lo, hi))| {
                let id = &p.input;
                let mut s = format!(
                    "{id} is set at {}; the recordings want {} (95 %: {} … {})",
                    sig(p.neutral),
                    sig(v),
                    sig(lo),
                    sig(hi)
                );
                if let Some(e) = expression_value(patch, id) {
                    let _ = write!(s, "; its expression gives {}", sig(e));
                }
                if let Some(alike) = f.alike.get(id) {
                    let ids: Vec<&str> = alike.iter().map(|(p, _)| p.as_str()).collect();
                    let worst = alike.iter().map(|(_, c)| c.abs()).fold(1.0, f64::min);
                    let _ = write!(
                        s,
                        " — on these recordings {} act{} alike (sensitivities correlated at {:.3} or closer): any of them may be the one off",
                        ids.join(", "),
                        if ids.len() == 1 { "s" } else { "" },
                        (worst * 1000.0).floor() / 1000.0
                    );
                }
                s
            })
            .collect();
        return each.join("; ") + &same_dials_text(f);
    }
    let params: Vec<String> = f
        .params()
        .map(|(p, v, (lo, hi))| {
            format!("{} = {}{} (95 %: {} … {})", p.symbol, sig(v), unit_suffix(&p.unit), sig(lo), sig(hi))
        })
        .collect();
    let mut s = format!("{}: {}", h.physics, params.join(", "));
    if h.is_measurement() {
        s.push_str(" — a measurement effect: the recording's, not the patch's");
    }
    if !f.pots.is_empty() {
        let moved: Vec<String> = f.pots.iter().map(|(id, a, b)| format!("{id} {} → {}", sig(*a), sig(*b))).collect();
        let _ = write!(s, " (on the dials: {})", moved.join(", "));
        s.push_str(&same_dials_text(f));
    }
    s
}

/// What the rivals on the same dials mean, for a physical effect or for pots freed.
fn same_dials_text(f: &Finding) -> String {
    if f.same_dials.is_empty() {
        return String::new();
    }
    let dials: Vec<&str> = f.pots.iter().map(|(id, _, _)| id.as_str()).collect();
    match f.hypothesis.effect {
        Effect::Pots(_) => format!(
            "; {} move{} these dials to the same place: a reason the dials are off, which the recordings cannot tell from a mis-set dial",
            f.same_dials.join(", "),
            if f.same_dials.len() == 1 { "s" } else { "" }
        ),
        _ => format!(
            "; on the machine that is the change resetting {} alone would make ({}), so the recordings cannot tell it from a dial set wrong: the physics is a reason for the dial's error",
            dials.join(", "),
            f.same_dials.join(", ")
        ),
    }
}

/// The verdict in one paragraph.
pub fn verdict_text(d: &Diagnosis, patch: &Patch) -> String {
    let mut s = match d.verdict {
        Verdict::Consistent => format!(
            "Consistent: no effect of the catalogue matters (none improves BIC by {} or more and buys {} σ of the noise in held-out error); the patch explains the recordings to {} of full scale, at the noise of about {}.",
            d.threshold,
            d.minor_share,
            pct(mean(&d.baseline.nrmse)),
            pct(mean(&d.noise))
        ),
        v => {
            let names: Vec<String> = d.causes.iter().map(|f| finding_text(f, patch)).collect();
            format!(
                "{}: {}. {} error falls from {} to {} of full scale (gain {:.0} %).",
                if v == Verdict::Ambiguous { "Ambiguous" } else { "Discrepancy" },
                names.join("; and "),
                if d.held_out { "Held-out" } else { "With one run nothing can be held out: the in-sample" },
                pct(mean(&d.baseline_holdout)),
                pct(mean(&d.extended_holdout)),
                100.0 * d.gain
            )
        }
    };
    if !d.minor.is_empty() {
        let m: Vec<String> = d.minor.iter().map(|f| finding_text(f, patch)).collect();
        let _ = write!(
            s,
            " Minor (a small recalibration, buying under {} σ of the noise in held-out error): {}.",
            d.minor_share,
            m.join("; ")
        );
    }
    if let (Some(first), false) = (d.causes.first(), d.ambiguous_with.is_empty()) {
        let _ = write!(s, " The data fit {} as well as {}", d.ambiguous_with.join(", "), first.hypothesis.id);
        match &d.experiment {
            Some(e) => {
                let _ = write!(
                    s,
                    "; to tell them apart, record run `{}` again with {} (the two predictions then differ by {:.1} σ).",
                    e.run, e.change, e.separation_sigma
                );
            }
            None => s.push('.'),
        }
    }
    let pots = d.suspect_pots();
    if !pots.is_empty() {
        let _ = write!(s, " Dials to read on the machine: {}.", pots.join(", "));
    }
    if let Some(p) = &d.partial {
        let _ = write!(s, " The fit is partial: {p}.");
    }
    s
}

fn finding_json(f: &Finding) -> Value {
    let mut params = serde_json::Map::new();
    let mut interval = serde_json::Map::new();
    let mut units = serde_json::Map::new();
    for (p, v, (lo, hi)) in f.params() {
        params.insert(p.symbol.clone(), json!(v));
        interval.insert(p.symbol.clone(), json!([lo, hi]));
        units.insert(p.symbol.clone(), json!(p.unit));
    }
    json!({
        "id": f.hypothesis.id, "title": f.hypothesis.title, "physics": f.hypothesis.physics,
        "params": params, "interval": interval, "units": units,
        "share_sigma": f.share, "holdout_nrmse": f.holdout,
        "pots": f.pots.iter().map(|(id, a, b)| json!({"pot": id, "set": a, "fitted": b})).collect::<Vec<_>>(),
        "alike": f.alike,
        "same_dials": f.same_dials,
    })
}

pub fn json(d: &Diagnosis, symptoms: &[ChannelSymptoms], sentences: &[String], patch: &Patch) -> Value {
    let ranking: Vec<Value> = d
        .ranking
        .iter()
        .map(|r| {
            let params: serde_json::Map<String, Value> =
                r.hypothesis.params.iter().zip(&r.fit.values).map(|(p, v)| (p.symbol.clone(), json!(v))).collect();
            json!({"id": r.hypothesis.id, "title": r.hypothesis.title, "bic": r.fit.bic, "delta_bic": r.delta_bic,
                   "holdout_nrmse": r.holdout, "params": params})
        })
        .collect();
    let singles: Vec<Value> = d
        .screen
        .singles
        .iter()
        .take(10)
        .map(|s| json!({"pot": s.pot, "setting": s.setting, "wanted": s.wanted, "drop": s.drop, "alike": s.alike}))
        .collect();
    let group = |g: &crate::screen::Group| {
        let pots: Vec<&str> = g.pots.iter().map(|(p, _)| p.as_str()).collect();
        let settings: Vec<f64> = g.pots.iter().map(|(_, s)| *s).collect();
        json!({"pots": pots, "settings": settings, "wanted": g.wanted, "drop": g.drop})
    };
    let screen = json!({
        "singles": singles,
        "pairs": d.screen.pairs.iter().map(group).collect::<Vec<_>>(),
        "triples": d.screen.triples.iter().map(group).collect::<Vec<_>>(),
    });
    json!({
        "verdict": d.verdict.as_str(),
        "summary": verdict_text(d, patch),
        "causes": d.causes.iter().map(finding_json).collect::<Vec<_>>(),
        "minor": d.minor.iter().map(finding_json).collect::<Vec<_>>(),
        "ambiguous_with": d.ambiguous_with,
        "suspect_pots": d.suspect_pots(),
        "experiment": d.experiment,
        "partial": d.partial,
        "ranking": ranking,
        "pot_screen": screen,
        "baseline": {"nrmse": d.baseline.nrmse, "holdout_nrmse": d.baseline_holdout, "bic": d.baseline.bic},
        "extended": {"nrmse": d.extended.nrmse, "holdout_nrmse": d.extended_holdout, "bic": d.extended.bic},
        "nuisances": {"offsets": d.nuisances.offsets.as_str(), "drift": d.nuisances.drift.as_str(),
                      "offsets_found": d.extended.found.offsets, "drifts_found": d.extended.found.drifts},
        "gain": d.gain,
        "held_out": d.held_out,
        "criteria": {"bic_threshold": d.threshold, "minor_share_sigma": d.minor_share},
        "noise": d.noise,
        "simulations": d.simulations,
        "costs": d.costs.iter().map(|(stage, sims)| json!({"stage": stage, "simulations_so_far": sims})).collect::<Vec<_>>(),
        "skipped": d.skipped,
        "symptoms": sentences,
        "channels": symptoms,
    })
}

pub fn markdown(d: &Diagnosis, set: &RecordingSet, sentences: &[String], patch: &Patch) -> String {
    let mut s = format!("# Diagnosis of `{}`\n\n", set.dir.display());
    let _ = writeln!(
        s,
        "{} runs; channels {}; patch `{}`. The rig read with {}.\n",
        set.runs.len(),
        set.channels().join(", "),
        patch.title.as_deref().unwrap_or(&patch.name),
        d.nuisances.describe()
    );
    s.push_str("## What was found\n\n");
    s.push_str(&verdict_text(d, patch));
    s.push_str("\n\n");
    for f in &d.causes {
        let _ = writeln!(s, "- **{}** — {}; {}", f.hypothesis.id, f.hypothesis.title, finding_body(f, patch));
    }
    s.push_str("\n## How sure\n\n");
    for f in d.effects() {
        let single = d.ranking.iter().find(|r| r.hypothesis.id == f.hypothesis.id).map_or(f64::NAN, |r| r.delta_bic);
        let _ = writeln!(
            s,
            "- {}: alone it improves BIC by {:.0}; added, it lowers the {} error by {:.2} σ of the noise.",
            f.hypothesis.id,
            -single,
            if d.held_out { "held-out" } else { "in-sample" },
            f.share
        );
    }
    let _ = writeln!(
        s,
        "- {}: {} → {} of full scale (gain {:.0} %). Intervals are 95 %, widened for correlated residuals.",
        if d.held_out {
            "Held-out error (each run predicted from the others)"
        } else {
            "In-sample error (one run: nothing can be held out)"
        },
        pct(mean(&d.baseline_holdout)),
        pct(mean(&d.extended_holdout)),
        100.0 * d.gain
    );
    if let Some(p) = &d.partial {
        let _ = writeln!(s, "- The fit is partial: {p}.");
    }
    s.push_str("\n## What it does to each channel\n\n| channel | noise | patch as it is | extended | change |\n|---|---|---|---|---|\n");
    for (c, b) in &d.baseline_holdout {
        let e = d.extended_holdout.get(c).copied().unwrap_or(f64::NAN);
        let n = d.noise.get(c).copied().unwrap_or(f64::NAN);
        let _ = writeln!(s, "| {c} | {} | {} | {} | {:+.0} % |", pct(n), pct(*b), pct(e), 100.0 * (e / b - 1.0));
    }
    s.push_str("\n## What is minor\n\n");
    if d.minor.is_empty() {
        s.push_str("Nothing: no effect found is small against the noise.\n");
    } else {
        let _ = writeln!(
            s,
            "Statistically clear, but each buys less than {} σ of the noise in held-out error: a small recalibration, not a cause.\n",
            d.minor_share
        );
        for f in &d.minor {
            let _ = writeln!(
                s,
                "- **{}** — {}; {} (buys {:.2} σ)",
                f.hypothesis.id,
                f.hypothesis.title,
                finding_body(f, patch),
                f.share
            );
        }
    }
    s.push_str("\n## What to record next\n\n");
    match &d.experiment {
        Some(e) => {
            let _ = writeln!(
                s,
                "Record run `{}` again with {} ({:.0} s): the explanations {} and {} then predict records {:.1} σ apart (`experiment.png`). The run's inputs: {}.",
                e.run,
                e.change,
                e.duration,
                d.causes.first().map_or("", |f| f.hypothesis.id.as_str()),
                d.ambiguous_with.first().map_or("", String::as_str),
                e.separation_sigma,
                e.inputs.iter().map(|(k, v)| format!("`{k}: {v}`")).collect::<Vec<_>>().join(", ")
            );
        }
        None if d.verdict == Verdict::Consistent => s.push_str(
            "Nothing the catalogue holds is missing. To test it harder, record at conditions not yet covered.\n",
        ),
        None => s.push_str("No two explanations tie: nothing more is needed to choose between them.\n"),
    }
    s.push_str("\n## Symptoms (the patch as it is)\n\n");
    for line in sentences {
        let _ = writeln!(s, "- {line}");
    }
    s.push_str("\n## Ranking\n\nEach hypothesis fitted alone to all runs. ΔBIC is against the patch as it is (negative is better); the held-out error is leave-one-run-out, linearised at the fit.\n\n");
    s.push_str("| hypothesis | fitted | ΔBIC | held-out error |\n|---|---|---|---|\n");
    let _ = writeln!(s, "| *(the patch as it is)* | — | 0 | {} |", pct(mean(&d.baseline_holdout)));
    for r in &d.ranking {
        let params: Vec<String> = r
            .hypothesis
            .params
            .iter()
            .zip(&r.fit.values)
            .map(|(p, v)| format!("{} = {}{}", p.symbol, sig(*v), unit_suffix(&p.unit)))
            .collect();
        let _ = writeln!(
            s,
            "| {} — {} | {} | {:.1} | {} |",
            r.hypothesis.id,
            r.hypothesis.title,
            params.join(", "),
            r.delta_bic,
            pct(r.holdout)
        );
    }
    if !d.screen.singles.is_empty() {
        s.push_str("\n## Pots screened\n\nEach pot freed alone, and every pair and triple freed together, one Gauss–Newton step from the settings: the strongest five, three and three.\n\n| pots | set at | wanted | misfit it removes |\n|---|---|---|---|\n");
        let total = d.baseline.sse.max(1e-300);
        let singles =
            d.screen.singles.iter().take(5).map(|p| (vec![(p.pot.clone(), p.setting)], vec![p.wanted], p.drop));
        let groups = d.screen.pairs.iter().chain(&d.screen.triples).map(|g| (g.pots.clone(), g.wanted.clone(), g.drop));
        for (pots, wanted, drop) in singles.chain(groups) {
            let ids: Vec<&str> = pots.iter().map(|(p, _)| p.as_str()).collect();
            let set: Vec<String> = pots.iter().map(|(_, v)| sig(*v)).collect();
            let want: Vec<String> = wanted.iter().map(|v| sig(*v)).collect();
            let _ = writeln!(
                s,
                "| {} | {} | {} | {:.1} % |",
                ids.join(", "),
                set.join(", "),
                want.join(", "),
                100.0 * drop / total
            );
        }
    }
    if !d.extended.found.offsets.is_empty() || !d.extended.found.drifts.is_empty() {
        s.push_str("\n## Nuisances (recording − simulation)\n\n");
        for (c, o) in &d.extended.found.offsets {
            let v: Vec<String> = o.iter().map(|x| sig(*x)).collect();
            let _ = writeln!(s, "- {c} offset{}: {}", if o.len() > 1 { "s per run" } else { "" }, v.join(", "));
        }
        for (c, o) in &d.extended.found.drifts {
            let v: Vec<String> = o.iter().map(|x| sig(*x)).collect();
            let _ = writeln!(s, "- {c} drift per run, per s: {}", v.join(", "));
        }
    }
    if !d.skipped.is_empty() {
        s.push_str("\n## Left out\n\nThe patch refused these values, so what needed them was not tried:\n\n");
        for m in &d.skipped {
            let _ = writeln!(s, "- {}", m.lines().next().unwrap_or(m));
        }
    }
    let _ = writeln!(
        s,
        "\nThe diagnosis took {:.0} simulations of the set. Charts: `run-NAME.png` (recording, patch, extended patch, residuals), `ranking.png`{}. The extended patch: `extended.yaml`.",
        d.simulations,
        if d.experiment.is_some() { ", `experiment.png`" } else { "" }
    );
    s
}

/// The corrected patch (`extended.yaml`, relative to `out`, where it will stand) and the mod
/// beside it that sets what no patch key can (`extended-settings.yaml`: pot dials and
/// parameters), when there is any.
pub fn extended(d: &Diagnosis, src: &Sources, patch: &Patch, out: &Path) -> (String, Option<String>) {
    let mut s = String::from(
        "# Written by `patchboard diagnose`: the patch extended with the effects the recordings call for.\n",
    );
    let _ = writeln!(s, "patch: extended\ntitle: {}", quote(&format!("{} — extended by diagnose", src.title)));
    let _ = writeln!(s, "base: {}", quote(&relative_path(out, &src.patch)));
    let mut mods: Vec<String> = src.mods.iter().map(|m| quote(&relative_path(out, m))).collect();
    let mut settings = String::new();
    let mut parameters = String::new();
    let mut inputs = String::new();
    let mut k = 0;
    for h in &d.extended_hypotheses {
        if let Effect::Mod(m) = &h.effect {
            mods.push(quote(&relative_path(out, &m.path)));
        }
        for p in &h.params {
            let v = patchboard_engine::shortest(d.extended.values[k]);
            k += 1;
            match &h.effect {
                Effect::Lag(_) => {
                    let _ = writeln!(
                        s,
                        "# {}: {} = {v} {} (a property of the recording, not of the patch)",
                        h.id, p.symbol, p.unit
                    );
                }
                Effect::Pots(_) => {
                    let _ = writeln!(settings, "  {}: {{setting: {v}}}", p.input);
                }
                Effect::Mod(_) => {
                    let _ = writeln!(
                        inputs,
                        "  {}: {{default: {v}, unit: {}, description: {}}}",
                        p.input,
                        quote(&p.unit),
                        quote(&format!("{} fitted by diagnose", h.id))
                    );
                }
            }
        }
    }
    // The `--set`s: a run input is redeclared by the patch; a parameter is set by the mod.
    for (name, value) in &src.sets {
        if patch.input(name).is_some() {
            let _ = writeln!(inputs, "  {name}: {{default: {}}}", value.trim());
        } else {
            let _ = writeln!(parameters, "  {name}: {}", value.trim());
        }
    }
    let mut side = None;
    if !settings.is_empty() || !parameters.is_empty() {
        let mut m = String::from("# Written by `patchboard diagnose`: what the extended patch sets beyond its inputs.\nmod: extended-settings\n");
        if !parameters.is_empty() {
            m.push_str("parameters:\n");
            m.push_str(&parameters);
        }
        if !settings.is_empty() {
            m.push_str("set:\n");
            m.push_str(&settings);
        }
        mods.push(quote("extended-settings.yaml"));
        side = Some(m);
    }
    if !mods.is_empty() {
        let _ = writeln!(s, "mods: [{}]", mods.join(", "));
    }
    if !inputs.is_empty() {
        s.push_str("inputs:\n");
        s.push_str(&inputs);
    }
    (s, side)
}
