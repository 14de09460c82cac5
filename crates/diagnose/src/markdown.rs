//! `report.md`: the diagnosis in words, section by section (what was found, how sure, each
//! channel, what is minor, what to record next, the symptoms, the ranking, the pots screened,
//! the nuisances, what was left out).

use crate::colour::NoiseSource;
use crate::diagnosis::{Diagnosis, Verdict};
use crate::fit::mean;
use crate::numbers::{pct, sig, unit_suffix};
use crate::recordings::RecordingSet;
use crate::report::{finding_body, verdict_text};
use patchboard_patch::Patch;
use std::fmt::Write as _;

pub fn markdown(d: &Diagnosis, set: &RecordingSet, sentences: &[String], patch: &Patch) -> String {
    markdown_left(d, set, sentences, &[], patch)
}

/// As [`markdown`], with the symptoms of what the extended patch still leaves (`left`): what the
/// residual looks like once the effects found are in, for writing the missing hypothesis.
pub fn markdown_left(
    d: &Diagnosis,
    set: &RecordingSet,
    sentences: &[String],
    left: &[String],
    patch: &Patch,
) -> String {
    let mut s = format!("# Diagnosis of `{}`\n\n", set.dir.display());
    found(&mut s, d, set, patch);
    how_sure(&mut s, d);
    channels(&mut s, d, patch);
    minor(&mut s, d, patch);
    next(&mut s, d);
    symptoms(&mut s, d, sentences, left);
    ranking(&mut s, d);
    screened(&mut s, d);
    nuisances(&mut s, d, patch);
    left_out(&mut s, d);
    s
}

/// The set, the rig's reading, the verdict and each cause.
fn found(s: &mut String, d: &Diagnosis, set: &RecordingSet, patch: &Patch) {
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
}

/// What each effect buys, the error before and after, what is partial or passed over.
fn how_sure(s: &mut String, d: &Diagnosis) {
    s.push_str("\n## How sure\n\n");
    for f in d.effects() {
        let single = d.ranking.iter().find(|r| r.hypothesis.id == f.hypothesis.id).map_or(f64::NAN, |r| r.delta_bic);
        let alone = if single <= 0.0 {
            format!("alone it improves BIC by {:.0}", -single)
        } else {
            format!("alone it worsens BIC by {single:.0}")
        };
        let _ = writeln!(
            s,
            "- {}: {alone}; added, it lowers the {} error by {:.2} σ of the noise.",
            f.hypothesis.id,
            if d.held_out { "held-out" } else { "in-sample" },
            f.share
        );
    }
    let which = if !d.validation.is_empty() {
        format!("Validation error (the runs the fit never saw: {})", d.validation.join(", "))
    } else if d.held_out {
        "Held-out error (each run predicted from the others)".to_string()
    } else {
        "In-sample error (one run: nothing can be held out)".to_string()
    };
    let _ = writeln!(
        s,
        "- {which}: {} → {} of full scale (gain {:.0} %). Intervals are 95 %, widened for correlated residuals.",
        pct(mean(&d.baseline_holdout)),
        pct(mean(&d.extended_holdout)),
        100.0 * d.gain
    );
    if let Some(p) = &d.partial {
        let _ = writeln!(s, "- The fit is partial: {p}.");
    }
    for (id, why) in &d.passed_over {
        let _ = writeln!(s, "- {id} ranks above what the verdict names, and is not named: {why}.");
    }
}

/// The error on each channel before and after, and the noise it is judged against.
fn channels(s: &mut String, d: &Diagnosis, patch: &Patch) {
    let judged = if d.validation.is_empty() {
        String::new()
    } else {
        format!(" Errors on the validation runs ({}), which the fit never saw.", d.validation.join(", "))
    };
    let _ = writeln!(
        s,
        "\n## What it does to each channel\n{judged}\n\n| channel | noise | patch as it is | extended | change | extended, in the pen's units |\n|---|---|---|---|---|---|"
    );
    for (c, b) in &d.baseline_holdout {
        let e = d.extended_holdout.get(c).copied().unwrap_or(f64::NAN);
        let n = d.noise.get(c).copied().unwrap_or(f64::NAN);
        let pen = patch.pens.iter().find(|p| p.id == *c);
        let units = pen.map_or(String::new(), |p| format!("{} {} RMS", sig(e * p.full_scale.abs()), p.unit));
        let _ =
            writeln!(s, "| {c} | {} | {} | {} | {:+.0} % | {units} |", pct(n), pct(*b), pct(e), 100.0 * (e / b - 1.0));
    }
    if d.noise_estimates.values().any(|n| n.source == NoiseSource::Coloured) {
        s.push_str("\nThe noise each channel is judged against:\n\n");
        for (c, n) in &d.noise_estimates {
            let _ = writeln!(s, "- {c}: {}", n.describe());
        }
    }
    if let Some(c) = &d.calibrated {
        s.push_str(&c.markdown());
    }
}

/// The effects too small against the noise to be causes.
fn minor(s: &mut String, d: &Diagnosis, patch: &Patch) {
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
}

/// An input of the experiment as the manifest writes it, cut short when it is a recorded
/// column of thousands of samples (report.json holds it whole).
fn input_text(name: &str, value: &str) -> String {
    const LONG: usize = 160;
    if value.chars().count() <= LONG {
        return format!("`{name}: {value}`");
    }
    let head: String = value.chars().take(60).collect();
    format!("`{name}: {head}…` ({} characters; whole in report.json, `experiment.inputs`)", value.chars().count())
}

/// The run to record next: the separating experiment, or why none is needed.
fn next(s: &mut String, d: &Diagnosis) {
    s.push_str("\n## What to record next\n\n");
    match &d.experiment {
        Some(e) if e.separation_sigma < 1.0 => {
            let _ = writeln!(
                s,
                "No run of those tried tells {} from {}: the best, run `{}` again with {}, separates their predictions by {:.1} σ. On these inputs they are one change; only a measurement of the parts can say which.",
                d.causes.first().map_or("", |f| f.hypothesis.id.as_str()),
                d.ambiguous_with.first().map_or("", String::as_str),
                e.run,
                e.change,
                e.separation_sigma
            );
        }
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
                e.inputs.iter().map(|(k, v)| input_text(k, v)).collect::<Vec<_>>().join(", ")
            );
        }
        None if d.verdict == Verdict::Consistent => s.push_str(
            "Nothing the catalogue holds is missing. To test it harder, record at conditions not yet covered.\n",
        ),
        None if d.verdict == Verdict::Unexplained => s.push_str(
            "The catalogue lacks the cause: record where the residual concentrates, and write the effect its shape suggests as a hypothesis.\n",
        ),
        None if d.effects().any(|f| !f.alike.is_empty()) => {
            let alike: Vec<String> = d
                .effects()
                .flat_map(|f| f.alike.iter().map(|(p, a)| format!("{p} with {}", a.iter().map(|(q, _)| q.as_str()).collect::<Vec<_>>().join(", "))))
                .collect();
            let _ = writeln!(
                s,
                "Pots that act alike tie ({}): no run like these can tell them apart. Read the dials on the machine, or record runs that work them differently.",
                alike.join("; ")
            );
        }
        None => s.push_str("No two explanations tie: nothing more is needed to choose between them.\n"),
    }
}

/// The symptoms of the patch as it is, and of what the extended patch leaves.
fn symptoms(s: &mut String, d: &Diagnosis, sentences: &[String], left: &[String]) {
    s.push_str("\n## Symptoms (the patch as it is)\n\n");
    for line in sentences {
        let _ = writeln!(s, "- {line}");
    }
    if !left.is_empty() && !d.extended_hypotheses.is_empty() {
        s.push_str("\n## What the extended patch still leaves\n\nThe same symptoms, of the residual once the effects found are in (`run-NAME.png` draws it beneath each channel):\n\n");
        for line in left {
            let _ = writeln!(s, "- {line}");
        }
    }
}

/// Each hypothesis fitted alone.
fn ranking(s: &mut String, d: &Diagnosis) {
    let (fitted, held) = if d.validation.is_empty() {
        ("all runs", "leave-one-run-out, linearised at the fit")
    } else {
        ("the estimation runs", "the error on the validation runs, which the fit never saw")
    };
    let _ = write!(s, "\n## Ranking\n\nEach hypothesis fitted alone to {fitted}. ΔBIC is against the patch as it is (negative is better); the held-out error is {held}.\n\n");
    s.push_str("| hypothesis | fitted | ΔBIC | held-out error |\n|---|---|---|---|\n");
    let _ = writeln!(s, "| *(the patch as it is)* | — | 0 | {} |", pct(mean(&d.baseline_holdout)));
    for r in &d.ranking {
        let params: Vec<String> = r
            .hypothesis
            .params
            .iter()
            .zip(&r.fit.values)
            .map(|(p, v)| {
                let end = if p.on_end(*v) { " (on its range's end)" } else { "" };
                format!("{} = {}{}{end}", p.symbol, sig(*v), unit_suffix(&p.unit))
            })
            .collect();
        let _ = writeln!(
            s,
            "| {} — {} | {} | {:.1} | {} |",
            r.hypothesis.id,
            cell(&r.hypothesis.title),
            params.join(", "),
            r.delta_bic,
            pct(r.holdout)
        );
    }
}

/// The pots screened, and the groups of them.
fn screened(s: &mut String, d: &Diagnosis) {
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
        for (why, pots) in &d.screen.differenced {
            let _ =
                writeln!(s, "\nSensitivities by differences of runs, not the engine's ({}): {why}.", pots.join(", "));
        }
    }
    if d.screen.singles.is_empty() && !d.screen.left_out.is_empty() {
        s.push_str("\n## Pots screened\n");
    }
    for (why, pots) in &d.screen.left_out {
        let _ = writeln!(s, "\nNot screened as dials ({}): {why}.", pots.join(", "));
    }
}

/// The offsets and drifts read, run by run.
fn nuisances(s: &mut String, d: &Diagnosis, patch: &Patch) {
    if !d.extended.found.offsets.is_empty() || !d.extended.found.drifts.is_empty() {
        s.push_str("\n## Nuisances (recording − simulation)\n\n");
        let unit = |c: &str| patch.pens.iter().find(|p| p.id == c).map_or(String::new(), |p| format!(" {}", p.unit));
        // Each run's value named by its run, when there is one per run fitted.
        let per_run = |o: &[f64]| -> String {
            let named = o.len() > 1 && o.len() == d.fitted.len();
            let v: Vec<String> = o
                .iter()
                .enumerate()
                .map(|(k, x)| if named { format!("{} {}", d.fitted[k], sig(*x)) } else { sig(*x) })
                .collect();
            v.join(", ")
        };
        for (c, o) in &d.extended.found.offsets {
            let _ =
                writeln!(s, "- {c} offset{}: {}{}", if o.len() > 1 { "s per run" } else { "" }, per_run(o), unit(c));
        }
        for (c, o) in &d.extended.found.drifts {
            let _ = writeln!(s, "- {c} drift per run: {}{} per s", per_run(o), unit(c));
        }
        if !d.implausible.is_empty() {
            let _ = writeln!(
                s,
                "\nMore than a rig plausibly carries ({} % of full scale): {}. Nuisances that large may be absorbing physics; try `--offsets none` or `--drift off` and compare the verdicts.",
                100.0 * crate::judge::PLAUSIBLE,
                d.implausible.join("; ")
            );
        }
    }
}

/// What the patch refused, and what the diagnosis took and wrote.
fn left_out(s: &mut String, d: &Diagnosis) {
    if !d.skipped.is_empty() || !d.refused.is_empty() {
        s.push_str("\n## Left out\n");
    }
    if !d.skipped.is_empty() {
        s.push_str("\nThe patch refused these values, so what needed them was not tried:\n\n");
        for m in &d.skipped {
            let _ = writeln!(s, "- {}", m.lines().next().unwrap_or(m));
        }
    }
    if !d.refused.is_empty() {
        s.push_str("\nInside these hypotheses' ranges the patch refused some values, so their fits kept to the rest (the first refused, and why):\n\n");
        for (h, why) in &d.refused {
            let _ = writeln!(s, "- {}: {why}", if h.is_empty() { "the patch as it is" } else { h });
        }
    }
    let _ = writeln!(
        s,
        "\nThe diagnosis took {:.0} simulations of the set{}. Charts: `run-NAME.png` (recording, patch, extended patch, residuals), `ranking.png`{}. The extended patch: `extended.yaml`.",
        d.simulations,
        jacobians_text(&d.jacobians),
        if d.experiment.is_some() { ", `experiment.png`" } else { "" }
    );
}

/// How the Jacobians at the optima were taken, as a clause: ", its Jacobians at the optima
/// 12 from the engine's sensitivities and 3 by differences of runs (the first reason)".
fn jacobians_text(j: &crate::model::Jacobians) -> String {
    let differenced: usize = j.differenced.values().sum();
    if j.exact + differenced == 0 {
        return String::new();
    }
    let why = j.differenced.iter().max_by_key(|(_, n)| **n).map_or(String::new(), |(w, _)| format!(": {w}"));
    match differenced {
        0 => format!("; its {} Jacobians at the optima came from the engine's sensitivities", j.exact),
        _ => format!(
            "; of its Jacobians at the optima {} came from the engine's sensitivities, {differenced} from differences of runs (most often{why})",
            j.exact
        ),
    }
}

/// Text for a Markdown table's cell: a `|` (as in `|θ̇|`) written so it does not end the cell.
fn cell(s: &str) -> String {
    s.replace('|', "\\|")
}

#[cfg(test)]
mod tests {
    use super::input_text;

    #[test]
    fn a_recorded_column_is_cut_short_in_the_report() {
        assert_eq!(input_text("u", "{steps: [[0, 1]]}"), "`u: {steps: [[0, 1]]}`");
        let long = format!("{{ramp: [{}]}}", vec!["[0.1, 0.2]"; 100].join(", "));
        let text = input_text("u", &long);
        assert!(
            text.starts_with("`u: {ramp: [[0.1, 0.2]") && text.contains("characters; whole in report.json"),
            "{text}"
        );
        assert!(text.len() < 200, "{text}");
    }
}
