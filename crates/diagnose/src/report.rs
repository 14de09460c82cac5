//! The diagnosis written out: `report.json`, `report.md` (what was found, how sure, what it does
//! to each channel, what is minor, what to record next; then the details), and `extended.yaml`,
//! the patch extended with what was found, runnable. Charts are in `charts.rs`.

use crate::catalogue::Effect;
use crate::colour::NoiseSource;
use crate::diagnosis::Diagnosis;
use crate::diagnosis::Finding;
use crate::diagnosis::Verdict;
use crate::fit::mean;
use crate::symptoms::ChannelSymptoms;
use patchboard_patch::Patch;
use serde_json::{json, Value};
use std::fmt::Write as _;

pub use crate::numbers::sig;
use crate::numbers::{pct, unit_suffix};

use crate::screen::expression_value;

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
                // What its expression gives, said once: beside the setting where they agree.
                let expression = expression_value(patch, id);
                let agrees = expression.is_some_and(|e| (e - p.neutral).abs() <= crate::screen::POT_CHECK);
                let mut s = format!(
                    "{id} is set at {}{}; the recordings want {} {}",
                    sig(p.neutral),
                    if agrees { ", as its expression gives" } else { "" },
                    sig(v),
                    interval_text(p, (lo, hi))
                );
                if let Some(e) = expression.filter(|_| !agrees) {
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
        .map(|(p, v, i)| format!("{} = {}{} {}", p.symbol, sig(v), unit_suffix(&p.unit), interval_text(p, i)))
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

/// What the rivals on the same dials mean, for a physical effect or for pots freed: for pots,
/// a group that frees them and others it leaves at their settings is the same change; an
/// effect that moves them alike is a reason they are off.
fn same_dials_text(f: &Finding) -> String {
    if f.same_dials.is_empty() {
        return String::new();
    }
    let dials: Vec<&str> = f.pots.iter().map(|(id, _, _)| id.as_str()).collect();
    let verb = |ids: &[&String], v: &str| format!("{}{}", v, if ids.len() == 1 { "s" } else { "" });
    match f.hypothesis.effect {
        Effect::Pots(_) => {
            let (groups, effects): (Vec<&String>, Vec<&String>) =
                f.same_dials.iter().partition(|id| f.same_groups.contains(id));
            let mut s = String::new();
            if !groups.is_empty() {
                let ids: Vec<&str> = groups.iter().map(|g| g.as_str()).collect();
                let _ = write!(
                    s,
                    "; {} {} these dials and others it leaves at their settings: the same change",
                    ids.join(", "),
                    verb(&groups, "free")
                );
            }
            if !effects.is_empty() {
                let ids: Vec<&str> = effects.iter().map(|g| g.as_str()).collect();
                let _ = write!(
                    s,
                    "; {} {} these dials to the same place: a reason the dials are off, which the recordings cannot tell from a mis-set dial",
                    ids.join(", "),
                    verb(&effects, "move")
                );
            }
            s
        }
        _ => format!(
            "; on the machine that is the change resetting {} alone would make ({}), so the recordings cannot tell it from a dial set wrong: the physics is a reason for the dial's error",
            dials.join(", "),
            f.same_dials.join(", ")
        ),
    }
}

/// The verdict in one paragraph.
pub fn verdict_text(d: &Diagnosis, patch: &Patch) -> String {
    verdict_sentences(d, patch).join(" ")
}

/// The verdict's sentences: what was found, then each thing said of it (the held-out gain,
/// what is minor, a tie, the dials to read, a partial fit, …), as the command line prints them
/// one to a line.
pub fn verdict_sentences(d: &Diagnosis, patch: &Patch) -> Vec<String> {
    let mut out = headline(d, patch);
    let explained = d.verdict != Verdict::Unexplained;
    if !d.minor.is_empty() && explained {
        let m: Vec<String> = d.minor.iter().map(|f| finding_text(f, patch)).collect();
        out.push(format!(
            "Minor (a small recalibration, buying under {} σ of the noise in held-out error): {}.",
            d.minor_share,
            m.join("; ")
        ));
    }
    out.extend(tie_text(d));
    let pots = d.suspect_pots();
    if !pots.is_empty() {
        out.push(format!("Dials to read on the machine: {}.", pots.join(", ")));
        for (id, dial, e) in d.disagreeing.iter().filter(|(id, _, _)| pots.contains(id)) {
            out.push(format!(
                "{id}'s dial ({}) disagrees with its own expression ({}) and could explain the misfit alone: the first suspect among the pots that act alike.",
                sig(*dial),
                sig(*e)
            ));
        }
    }
    if let (Some(p), true) = (&d.partial, explained) {
        out.push(format!("The fit is partial: {p}."));
    }
    if !d.implausible.is_empty() {
        out.push(format!(
            "The rig's reading carries {}: more than a rig plausibly carries, which may be absorbing physics.",
            d.implausible.join("; ")
        ));
    }
    for b in d.at_bound.iter().filter(|_| explained) {
        out.push(format!(
            "{b}: where that end is no physical limit, a wider range may fit better; where it is one, this form of the effect is what limits the fit."
        ));
    }
    let coloured: Vec<&str> =
        d.noise_estimates.iter().filter(|(_, n)| n.source == NoiseSource::Coloured).map(|(c, _)| c.as_str()).collect();
    if !coloured.is_empty() {
        out.push(format!(
            "The noise on {} is coloured: it is judged as the part of the residual the model's own signals do not predict, not as the white noise of the recording.",
            coloured.join(", ")
        ));
    }
    out
}

/// The verdict's first sentences: what was found and, where something was, what it gains.
fn headline(d: &Diagnosis, patch: &Patch) -> Vec<String> {
    let v = match d.verdict {
        Verdict::Consistent => {
            return vec![format!(
                "Consistent: no effect of the catalogue matters (none improves BIC by {} or more and buys {} σ of the noise in held-out error); the patch explains the recordings to {} of full scale, at the noise of about {}.",
                d.threshold,
                d.minor_share,
                pct(mean(&d.baseline.nrmse)),
                pct(mean(&d.noise))
            )]
        }
        Verdict::Unexplained => return vec![unexplained_text(d)],
        v => v,
    };
    let names: Vec<String> = d.causes.iter().map(|f| finding_text(f, patch)).collect();
    // A partial fit says so in its first words, before the findings it qualifies; so does a
    // discrepancy that is the recording's alone (a slow transducer), the patch itself right.
    let kind = match v {
        Verdict::Ambiguous => "Ambiguous",
        _ if d.measurement_only() => "Discrepancy in the measurement, not the patch",
        _ => "Discrepancy",
    };
    let judged = if !d.validation.is_empty() {
        "Validation"
    } else if d.held_out {
        "Held-out"
    } else {
        "With one run nothing can be held out: the in-sample"
    };
    vec![
        format!("{kind}{}: {}.", if d.partial.is_some() { ", in part" } else { "" }, names.join("; and ")),
        format!(
            "{judged} error falls from {} to {} of full scale (gain {:.0} %).",
            pct(mean(&d.baseline_holdout)),
            pct(mean(&d.extended_holdout)),
            100.0 * d.gain
        ),
    ]
}

/// The tie, when explanations tie with the first effect, and the experiment that separates
/// them.
fn tie_text(d: &Diagnosis) -> Option<String> {
    let first = d.causes.first().filter(|_| !d.ambiguous_with.is_empty())?;
    let tie = format!("The data fit {} as well as {}", d.ambiguous_with.join(", "), first.hypothesis.id);
    Some(match &d.experiment {
        // A separation under the noise separates nothing: the explanations predict alike
        // whatever was tried (two forms of one change, say).
        Some(e) if e.separation_sigma < 1.0 => format!(
            "{tie}; no experiment tried tells them apart (the best, run `{}` again with {}, separates their predictions by {:.1} σ): on these inputs they are one change, and only a measurement of the parts can say which.",
            e.run, e.change, e.separation_sigma
        ),
        Some(e) => format!(
            "{tie}; to tell them apart, record run `{}` again with {} (the two predictions then differ by {:.1} σ).",
            e.run, e.change, e.separation_sigma
        ),
        None => format!("{tie}."),
    })
}

/// The verdict when the catalogue does not explain the recordings: where the residual stands,
/// why nothing found is a finding, and the nearest candidates.
fn unexplained_text(d: &Diagnosis) -> String {
    let Some(u) = &d.unexplained else {
        return "Not explained by the catalogue.".into();
    };
    let mut s = format!(
        "Not explained by the catalogue: the residual on {} is {} of full scale where the noise is about {}, and structured (lag-1 autocorrelation {:.2})",
        u.channel,
        pct(u.left),
        pct(u.noise),
        u.autocorrelation
    );
    if let Some((phase, v)) = &u.phase {
        let _ = write!(s, "; it concentrates {phase} ({})", pct(*v));
    }
    let _ = write!(s, "; {}.", u.reason);
    if !u.candidates.is_empty() {
        let _ = write!(
            s,
            " The nearest candidates are {} ({} error with them: {} → {} of full scale); none is a finding. Write the missing effect as a hypothesis; the residual charts (`run-NAME.png`) show its shape.",
            u.candidates.join(", "),
            if d.held_out { "held-out" } else { "in-sample" },
            pct(mean(&d.baseline_holdout)),
            pct(mean(&d.extended_holdout)),
        );
    }
    s
}

/// An interval as far as the parameter's declared range allows: (lo, hi, whether it was cut).
pub fn clipped(p: &crate::catalogue::Param, (lo, hi): (f64, f64)) -> (f64, f64, bool) {
    let (a, b) = (lo.max(p.lo), hi.min(p.hi));
    (a, b, a != lo || b != hi)
}

/// `(95 %: lo … hi)`, cut to the declared range and said so.
fn interval_text(p: &crate::catalogue::Param, i: (f64, f64)) -> String {
    if i.0.is_infinite() && i.1.is_infinite() {
        return "(not fixed by the recordings: its interval spans its range)".into();
    }
    let (lo, hi, cut) = clipped(p, i);
    format!("(95 %: {} … {}{})", sig(lo), sig(hi), if cut { ", cut to its range" } else { "" })
}

fn finding_json(f: &Finding) -> Value {
    let mut params = serde_json::Map::new();
    let mut interval = serde_json::Map::new();
    let mut units = serde_json::Map::new();
    for (p, v, i) in f.params() {
        let (lo, hi, _) = clipped(p, i);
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
        "same_groups": f.same_groups,
    })
}

pub fn json(d: &Diagnosis, symptoms: &[ChannelSymptoms], sentences: &[String], patch: &Patch) -> Value {
    let ranking: Vec<Value> = d
        .ranking
        .iter()
        .map(|r| {
            let params: serde_json::Map<String, Value> =
                r.hypothesis.params.iter().zip(&r.fit.values).map(|(p, v)| (p.symbol.clone(), json!(v))).collect();
            let intervals: serde_json::Map<String, Value> = r
                .hypothesis
                .params
                .iter()
                .zip(&r.fit.intervals)
                .map(|(p, i)| {
                    let (lo, hi, _) = clipped(p, *i);
                    (p.symbol.clone(), json!([lo, hi]))
                })
                .collect();
            json!({"id": r.hypothesis.id, "title": r.hypothesis.title, "bic": r.fit.bic, "delta_bic": r.delta_bic,
                   "holdout_nrmse": r.holdout, "params": params, "interval": intervals})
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
        "differenced": d.screen.differenced,
        "left_out": d.screen.left_out,
    });
    json!({
        "verdict": d.verdict.as_str(),
        "measurement_only": d.measurement_only(),
        "summary": verdict_text(d, patch),
        "causes": d.causes.iter().map(finding_json).collect::<Vec<_>>(),
        "minor": d.minor.iter().map(finding_json).collect::<Vec<_>>(),
        "ambiguous_with": d.ambiguous_with,
        "suspect_pots": d.suspect_pots(),
        "experiment": d.experiment,
        "partial": d.partial,
        "unexplained": d.unexplained.as_ref().map(|u| json!({"channel": u.channel, "left": u.left, "noise": u.noise,
            "phase": u.phase, "autocorrelation": u.autocorrelation, "candidates": u.candidates, "reason": u.reason})),
        "at_bound": d.at_bound,
        "passed_over": d.passed_over.iter().map(|(id, why)| json!({"id": id, "why": why})).collect::<Vec<_>>(),
        "ranking": ranking,
        "pot_screen": screen,
        "baseline": {"nrmse": d.baseline.nrmse, "holdout_nrmse": d.baseline_holdout, "bic": d.baseline.bic},
        "extended": {"nrmse": d.extended.nrmse, "holdout_nrmse": d.extended_holdout, "bic": d.extended.bic},
        "nuisances": {"offsets": d.nuisances.offsets.as_str(), "drift": d.nuisances.drift.as_str(),
                      "offsets_found": d.extended.found.offsets, "drifts_found": d.extended.found.drifts},
        "gain": d.gain,
        "held_out": d.held_out,
        "validation_runs": d.validation,
        "calibration": d.calibrated.as_ref().map(|c| c.json()),
        "criteria": {"bic_threshold": d.threshold, "minor_share_sigma": d.minor_share},
        "noise": d.noise,
        "noise_estimates": d.noise_estimates.iter().map(|(c, n)| (c.clone(), json!({
            "source": n.source.as_str(),
            "used": n.used, "white": n.white, "residual": n.residual, "ar_order": n.order, "ar": n.ar,
            "predictable": n.predictable, "independence_z": if n.z.is_finite() { json!(n.z) } else { json!(null) },
            "rho": n.rho,
            "bounded_by": n.bounded_by.as_ref().map(|(what, left)| json!({"fit": what, "left": left})),
        }))).collect::<serde_json::Map<_, _>>(),
        "simulations": d.simulations,
        "jacobians": json!({
            "exact": d.jacobians.exact,
            "differenced": d.jacobians.differenced.iter().map(|(why, n)| json!({"why": why, "count": n})).collect::<Vec<_>>(),
        }),
        "costs": d.costs.iter().map(|(stage, sims)| json!({"stage": stage, "simulations_so_far": sims})).collect::<Vec<_>>(),
        "skipped": d.skipped,
        "refused": d.refused.iter().map(|(h, why)| json!({"hypotheses": h, "first": why})).collect::<Vec<_>>(),
        "symptoms": sentences,
        "channels": symptoms,
    })
}
