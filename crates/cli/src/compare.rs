//! `patchboard compare`: several patches run side by side, their pens in one table and on one
//! chart. Settings given for all apply to every patch; a patch's own `--set` and `--mod`
//! (written after it) to it alone, and its label says them.

use crate::args::CompareArgs;
use crate::charts;
use crate::output::{write_atomic, Outputs};
use crate::setup::{build_machine, load_with_dials, run_config, run_machine};
use patchboard_engine::csv;
use patchboard_engine::stats::PenStats;
use patchboard_engine::Run;
use patchboard_patch::Patch;
use patchboard_plot::{Chart, Lane, Trace};

/// A run's own mods (`+ NAME`) and settings (`NAME=VALUE`).
fn own_parts(patch: &Patch, own_mods: usize, own_sets: &[String]) -> Vec<String> {
    let mut own: Vec<String> = patch.mods[patch.mods.len() - own_mods..].iter().map(|m| format!("+ {m}")).collect();
    own.extend(own_sets.iter().map(|s| s.replace(' ', "")));
    own
}

/// The chart's title when every run is of one patch: the patch and what all runs share, then
/// what differs, run by run (`Figure 4 … (+ frictionless): as patched vs + fig10…, a33=0.005`);
/// `None` when the patches differ.
pub fn chart_title(runs: &[(String, Vec<String>)]) -> Option<String> {
    let (title, first) = runs.first()?;
    if runs.len() < 2 || runs.iter().any(|(t, _)| t != title) {
        return None;
    }
    let shared: Vec<&String> = first.iter().filter(|p| runs.iter().all(|(_, own)| own.contains(p))).collect();
    let head = if shared.is_empty() {
        title.clone()
    } else {
        format!("{title} ({})", shared.iter().map(|s| s.as_str()).collect::<Vec<_>>().join(", "))
    };
    let tails: Vec<String> = runs
        .iter()
        .map(|(_, own)| {
            let mine: Vec<&str> = own.iter().filter(|p| !shared.contains(p)).map(String::as_str).collect();
            if mine.is_empty() {
                "as patched".to_string()
            } else {
                mine.join(", ")
            }
        })
        .collect();
    Some(format!("{head}: {}", tails.join(" vs ")))
}

/// A run's table label and legend: the patch's name (title), then its own mods and settings.
fn labels(patch: &Patch, own_mods: usize, own_sets: &[String]) -> (String, String) {
    let own = own_parts(patch, own_mods, own_sets);
    let title = patch.title.clone().unwrap_or_else(|| patch.name.clone());
    if own.is_empty() {
        return (patch.name.clone(), title);
    }
    (format!("{} {}", patch.name, own.join(" ")), format!("{title} ({})", own.join(", ")))
}

pub fn compare(a: &CompareArgs) -> anyhow::Result<u8> {
    let reads = a.patches.iter().chain(&a.over.mods).chain(a.own.iter().flat_map(|(m, _)| m));
    let mut outs = reads.fold(Outputs::new(), |o, p| o.reads(p));
    if let Some(path) = &a.plot {
        crate::charts::format_of(path)?;
        outs.file(path, "--plot")?;
    }
    if let Some(path) = &a.csv {
        outs.file(path, "--csv")?;
    }
    let mut runs = Vec::new();
    let mut parts: Vec<(String, Vec<String>)> = Vec::new();
    for (k, path) in a.patches.iter().enumerate() {
        let mut args = a.over.on(path);
        let (own_mods, own_sets) = a.own.get(k).cloned().unwrap_or_default();
        args.over.mods.extend(own_mods.iter().cloned());
        args.over.sets.extend(own_sets.iter().cloned());
        let (patch, dials) = load_with_dials(&args)?;
        let machine = build_machine(&patch, &args, &dials)?;
        let cfg = run_config(&patch, &a.run)?;
        if let (0, Some(path)) = (k, &a.plot) {
            let n = if a.pens.is_empty() { patch.pens.len() } else { a.pens.len() };
            charts::check_size(path, charts::lanes_size(n), &format!("{n} lanes (one per pen)"))?;
        }
        let run = run_machine(&machine, &cfg)?;
        let (name, legend) = labels(&patch, own_mods.len(), &own_sets);
        parts.push((
            patch.title.clone().unwrap_or_else(|| patch.name.clone()),
            own_parts(&patch, own_mods.len(), &own_sets),
        ));
        runs.push((name, legend, run));
    }
    let pens: Vec<String> = if a.pens.is_empty() {
        runs[0].2.recording.pens.iter().map(|p| p.id.clone()).collect()
    } else {
        a.pens.clone()
    };
    table(&runs, &pens)?;
    let diverged = say_diverged(&runs);
    if let Some(path) = &a.plot {
        let title = a
            .title
            .clone()
            .unwrap_or_else(|| chart_title(&parts).unwrap_or_else(|| default_title(runs.iter().map(|r| r.1.as_str()))));
        let chart = Chart { title, lanes: lanes(&runs, &pens) };
        let (w, h) = charts::lanes_size(pens.len());
        charts::write(path, |f| chart.render(f, w, h))?;
        outln!("wrote {}", path.display());
    }
    if let Some(path) = &a.csv {
        write_atomic(path, |w| write_csv(w, &runs, &pens))?;
        outln!("wrote {}", path.display());
    }
    Ok(u8::from(diverged))
}

/// Each run: its name, its legend and the run.
type Compared = (String, String, Run);

/// The table of every run's pens: max |x|, RMS, travel, rises, overloads.
fn table(runs: &[Compared], pens: &[String]) -> anyhow::Result<()> {
    let w = runs.iter().map(|r| r.0.chars().count()).max().unwrap_or(0).max(28);
    outln!("{:<w$} {:<12} {:>12} {:>12} {:>12} {:>7}  overloads", "run", "pen", "max |x|", "RMS", "travel", "rises");
    for (name, _, run) in runs {
        for pen in pens {
            let Some(s) = PenStats::of(run, pen) else {
                anyhow::bail!("run `{name}` has no pen `{pen}`");
            };
            outln!(
                "{name:<w$} {:<12} {:>12} {:>12} {:>12} {:>7}  {}",
                format!("{pen} [{}]", s.unit),
                format!("{:.4}", s.max_abs),
                format!("{:.4}", s.rms),
                format!("{:.2}", s.travel),
                s.rises,
                run.overloads.len()
            );
        }
    }
    outln!(
        "max |x|, RMS over the run; travel = Σ|Δx| between samples; rises = upward crossings of 0 (e.g. gear starts)"
    );
    Ok(())
}

/// Says which runs diverged, and where; whether any did.
fn say_diverged(runs: &[Compared]) -> bool {
    let mut diverged = false;
    for (name, _, run) in runs {
        if let Some(d) = &run.diverged {
            outln!(
                "run `{name}` diverged at t = {:.4} s: {} reached {:e} machine units; its figures end there",
                d.t,
                d.component,
                d.value
            );
            diverged = true;
        }
    }
    diverged
}

/// One lane per pen, each run a trace in its own ink (every pen checked in the table).
fn lanes(runs: &[Compared], pens: &[String]) -> Vec<Lane> {
    pens.iter()
        .map(|pen| {
            let first = &runs[0].2.recording;
            let p = &first.pens[first.pen(pen).expect("checked above")];
            let traces = runs
                .iter()
                .enumerate()
                .map(|(k, (_, title, run))| {
                    let i = run.recording.pen(pen).expect("checked above");
                    Trace::new(title.clone(), run.recording.t.clone(), run.recording.physical(i)).ink(k)
                })
                .collect();
            Lane::new(format!("{}  [{}]", p.label, p.unit), traces).marks(vec![0.0])
        })
        .collect()
}

/// The table as CSV.
fn write_csv(w: &mut dyn std::io::Write, runs: &[Compared], pens: &[String]) -> std::io::Result<()> {
    csv::row(w, ["run", "pen", "unit", "max_abs", "rms", "travel", "rises", "overloads"])?;
    for (name, _, run) in runs {
        for pen in pens {
            let s = PenStats::of(run, pen).expect("checked above");
            let numbers = [s.max_abs, s.rms, s.travel].map(|v| v.to_string());
            let counts = [s.rises, run.overloads.len()].map(|n| n.to_string());
            let text =
                [name.as_str(), pen, &s.unit].into_iter().chain(numbers.iter().chain(&counts).map(String::as_str));
            csv::row(w, text)?;
        }
    }
    Ok(())
}

/// A chart title from the patches' titles: `A vs B vs C`, shortened to their common start
/// when they share one (`Course keeping: (a) … vs (b) …`).
pub fn default_title<'a>(titles: impl Iterator<Item = &'a str>) -> String {
    let titles: Vec<&str> = titles.collect();
    let common = match titles.split_first() {
        Some((first, rest)) if !rest.is_empty() => {
            let mut n = first.len();
            for t in rest {
                n = n.min(first.bytes().zip(t.bytes()).take_while(|(a, b)| a == b).count());
            }
            while !first.is_char_boundary(n) {
                n -= 1;
            }
            // Cut at a word boundary, and only when what is shared reads as a heading.
            let cut = first[..n].rfind(' ').unwrap_or(0);
            if cut >= 8 {
                cut
            } else {
                0
            }
        }
        _ => 0,
    };
    if common == 0 {
        return titles.join(" vs ");
    }
    let head = titles[0][..common].trim_end_matches([' ', '—', '-', ':']).trim_end();
    let tails: Vec<&str> = titles.iter().map(|t| t[common..].trim()).collect();
    let full = format!("{head}: {}", tails.join(" vs "));
    if full.chars().count() <= 100 {
        return full;
    }
    // Too long for a title: each run by its first word, the legend says the rest.
    let short: Vec<&str> = tails.iter().map(|t| t.split_whitespace().next().unwrap_or(t)).collect();
    format!("{head}: {}", short.join(" vs "))
}
