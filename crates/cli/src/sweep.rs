//! `patchboard sweep`: one patch run over a family of settings, in parallel.
//!
//! The machine is built once; each member is a clone of it with the varied names set live
//! (`Machine::set_many`: no text, no parse, the native code reused), so a member costs its run
//! alone. Several `--vary` make a grid, the first outermost. Every member's setting is tried
//! before any run, so a value a pot cannot take costs no run. The summary and the settling
//! time are defined in `patchboard_engine::stats`, the family of settings in
//! `patchboard_engine::family`.

use crate::args::SweepArgs;
use crate::charts;
use crate::output::{write_atomic, Outputs};
use crate::setup::{build_machine, describe, load_with_dials, outputs, run_config};
use crate::Exit;
use anyhow::Context;
use patchboard_engine::csv;
use patchboard_engine::family::{file_stem, grid, label, parse_vary, Vary, MAX_MEMBERS};
use patchboard_engine::stats::{summarise, PenStats, BAND, TAIL};
use patchboard_engine::{shortest, Machine, Run};
use patchboard_patch::hint::unknown_name_help;
use patchboard_patch::InputValue;
use patchboard_plot::{Chart, Lane, Trace};
use rayon::prelude::*;
use serde_json::{json, Value};
use std::path::Path;

/// One member run: its values, label, file and summary.
struct Member {
    values: Vec<f64>,
    label: String,
    stem: String,
    run: Run,
    pens: Vec<PenStats>,
}

pub fn sweep(a: &SweepArgs) -> anyhow::Result<u8> {
    let mut outs = outputs(&a.patch);
    if let Some(path) = &a.plot {
        charts::format_of(path)?;
        outs.file(path, "--plot")?;
    }
    let varies = varies(&a.vary)?;
    let (patch, dials) = load_with_dials(&a.patch)?;
    let machine = build_machine(&patch, &a.patch, &dials)?;
    let cfg = run_config(&patch, &a.run)?;
    check_names(&machine, &varies, &a.patch.over.sets)?;
    let pens = pens(&machine, &a.pens)?;
    if let Some(path) = &a.plot {
        charts::check_size(path, charts::lanes_size(pens.len()), &format!("{} lanes (one per pen)", pens.len()))?;
    }
    let members = grid(&varies);
    if members.len() > MAX_MEMBERS {
        errln!("error: the --vary grid has {} members, more than {MAX_MEMBERS}: use fewer values", members.len());
        return Err(Exit(2).into());
    }
    let machines = set_members(&machine, &varies, &members)?;
    if let Some(dir) = &a.out {
        claim_out(&mut outs, dir, &varies, &members)?;
    }
    let started = std::time::Instant::now();
    // Each member's own program: a varied name may set a sample-hold's period.
    if let Some((m, e)) =
        machines.iter().zip(&members).find_map(|(m, v)| cfg.validate_for(m.program()).err().map(|e| (v, e)))
    {
        errln!("error: --vary {}: {e}", label(&varies, m));
        return Err(Exit(2).into());
    }
    let runs = run_all(machines, &cfg, a.jobs)?;
    let elapsed = started.elapsed().as_secs_f64();
    let members: Vec<Member> = members
        .into_iter()
        .zip(runs)
        .map(|(values, run)| Member {
            label: label(&varies, &values),
            stem: file_stem(&varies, &values),
            pens: summarise(&run, &pens),
            values,
            run,
        })
        .collect();
    let names: Vec<&str> = varies.iter().map(|v| v.name.as_str()).collect();
    outln!(
        "{}: sweep of {} — {} members, {:.3} s of problem time each, run in {:.0} ms on {} thread(s)",
        describe(&patch),
        names.join(" × "),
        members.len(),
        cfg.t_end,
        elapsed * 1e3,
        a.jobs.unwrap_or_else(rayon::current_num_threads)
    );
    out!("{}", table(&members));
    if let Some(dir) = &a.out {
        write_out(dir, &names, &varies, &members, &describe(&patch))?;
    }
    if let Some(path) = &a.plot {
        let title = a.title.clone().unwrap_or_else(|| format!("{}: {} swept", describe(&patch), names.join(" × ")));
        let (chart, (w, h)) = (chart(&members, &pens, title, a.zoom), charts::lanes_size(pens.len()));
        charts::write(path, |f| chart.render(f, w, h))?;
        outln!("wrote {}", path.display());
    }
    Ok(exit_code(&members, a.run.halt_on_overload))
}

/// A clone of `machine` set to each member's values, every member set before any run: a value
/// a name cannot take is an error now, each one reported.
fn set_members(machine: &Machine, varies: &[Vary], members: &[Vec<f64>]) -> anyhow::Result<Vec<Machine>> {
    let mut machines = Vec::with_capacity(members.len());
    let mut bad = false;
    for values in members {
        let mut m = machine.clone();
        let settings = varies.iter().zip(values).map(|(v, x)| (v.name.as_str(), InputValue::Number(*x)));
        match m.set_many(settings) {
            Ok(()) => machines.push(m),
            Err(d) => {
                errln!("error: --vary {}: {d}", label(varies, values));
                bad = true;
            }
        }
    }
    if bad {
        return Err(Exit(2).into());
    }
    Ok(machines)
}

/// The files `--out` will write, checked before the work: one CSV per member (no two of the
/// same name) and the summaries.
fn claim_out(outs: &mut Outputs, dir: &Path, varies: &[Vary], members: &[Vec<f64>]) -> anyhow::Result<()> {
    outs.dir(dir, "--out")?;
    let mut stems = std::collections::HashSet::new();
    for values in members {
        let stem = file_stem(varies, values);
        if !stems.insert(stem.clone()) {
            errln!("error: --out: two members would both write {stem}.csv: give values that differ as file names");
            return Err(Exit(2).into());
        }
    }
    for name in stems.iter().map(|s| format!("{s}.csv")).chain(["summary.csv".into(), "summary.json".into()]) {
        outs.file(&dir.join(name), "--out")?;
    }
    Ok(())
}

/// Every member's CSV, the summary CSV and the summary JSON into `dir`.
fn write_out(dir: &Path, names: &[&str], varies: &[Vary], members: &[Member], title: &str) -> anyhow::Result<()> {
    for m in members {
        let path = dir.join(format!("{}.csv", m.stem));
        write_atomic(&path, |w| m.run.recording.write_csv(w))?;
    }
    let csv = dir.join("summary.csv");
    write_atomic(&csv, |w| w.write_all(summary_csv(names, members).as_bytes()))?;
    let json = dir.join("summary.json");
    let value = summary_json(title, varies, members);
    write_atomic(&json, |w| writeln!(w, "{}", serde_json::to_string_pretty(&value).expect("JSON")))?;
    outln!("wrote {} member CSVs, {} and {}", members.len(), csv.display(), json.display());
    Ok(())
}

/// 1 when a member diverged (each said), 3 when one halted on an overload as asked, else 0.
fn exit_code(members: &[Member], halt_on_overload: bool) -> u8 {
    let halted = members.iter().any(|m| m.run.halted && !m.run.overloads.is_empty());
    let mut diverged = false;
    for m in members {
        if let Some(d) = &m.run.diverged {
            outln!(
                "member `{}` diverged at t = {:.4} s: {} reached {:e} machine units; its figures end there",
                m.stem,
                d.t,
                d.component,
                d.value
            );
            diverged = true;
        }
    }
    if diverged {
        1
    } else if halted && halt_on_overload {
        3
    } else {
        0
    }
}

fn varies(specs: &[String]) -> anyhow::Result<Vec<Vary>> {
    let mut out: Vec<Vary> = Vec::new();
    let mut bad = false;
    for spec in specs {
        match parse_vary(spec) {
            Ok(v) if out.iter().any(|o| o.name == v.name) => {
                errln!("error: --vary {spec}: `{}` is varied twice; give its values in one --vary", v.name);
                bad = true;
            }
            Ok(v) => out.push(v),
            Err(m) => {
                errln!("error: --vary {spec}: {m}");
                bad = true;
            }
        }
    }
    if bad {
        return Err(Exit(2).into());
    }
    Ok(out)
}

/// Each varied name is a run input, parameter or pot of the machine, and not also `--set`.
fn check_names(machine: &Machine, varies: &[Vary], sets: &[String]) -> anyhow::Result<()> {
    let mut bad = false;
    let known = machine.knob_names();
    for v in varies {
        if machine.knob(&v.name).is_none() {
            let hint = match unknown_name_help(&machine.patch().file, &v.name, known.iter().map(String::as_str)) {
                Some(s) => s,
                None => format!("the names it takes are {}", known.join(", ")),
            };
            errln!(
                "error: --vary {}: `{}` is no run input, parameter or pot of patch `{}`; {hint}",
                v.name,
                v.name,
                machine.patch().name
            );
            bad = true;
        }
        if let Some(s) = sets.iter().find(|s| s.split_once('=').is_some_and(|(n, _)| n.trim() == v.name)) {
            errln!("error: --vary {0} and --set {s} both set `{0}`: drop one", v.name);
            bad = true;
        }
    }
    if bad {
        return Err(Exit(2).into());
    }
    Ok(())
}

/// The pens to summarise and draw: those asked for (each checked), else every pen.
fn pens(machine: &Machine, asked: &[String]) -> anyhow::Result<Vec<String>> {
    let ids: Vec<String> = machine.pens().map(|p| p.id.clone()).collect();
    if asked.is_empty() {
        return Ok(ids);
    }
    let unknown: Vec<&String> = asked.iter().filter(|p| !ids.contains(p)).collect();
    if !unknown.is_empty() {
        for p in unknown {
            errln!("error: --pen {p}: the patch has no pen `{p}`; its pens are {}", ids.join(", "));
        }
        return Err(Exit(2).into());
    }
    Ok(asked.to_vec())
}

fn run_all(
    machines: Vec<Machine>,
    cfg: &patchboard_engine::RunConfig,
    jobs: Option<usize>,
) -> anyhow::Result<Vec<Run>> {
    let go = || machines.into_par_iter().map(|m| m.run(cfg)).collect::<Result<Vec<Run>, _>>();
    let runs = match jobs {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n.max(1))
            .build()
            .context("cannot start the worker threads")?
            .install(go),
        None => go(),
    };
    runs.context("a member's run failed")
}

fn opt(v: Option<f64>, none: &str) -> String {
    v.map_or(none.to_string(), |v| format!("{v:.3}"))
}

fn table(members: &[Member]) -> String {
    use std::fmt::Write;
    let w = members.iter().map(|m| m.label.chars().count()).max().unwrap_or(6).max(6);
    let mut s = format!(
        "{:<w$}  {:<20} {:>14} {:>9} {:>14} {:>10} {:>10}\n",
        "member", "pen", "peak", "at s", "final", "overload", "settles s"
    );
    for m in members {
        for p in &m.pens {
            let _ = writeln!(
                s,
                "{:<w$}  {:<20} {:>14.4} {:>9.3} {:>14.4} {:>10} {:>10}",
                m.label,
                format!("{} [{}]", p.pen, p.unit),
                p.peak,
                p.peak_at,
                p.last,
                opt(p.overload, "none"),
                opt(p.settling, "—")
            );
        }
        if !m.run.overloads.is_empty() {
            let o = &m.run.overloads[0];
            let _ = writeln!(
                s,
                "{:<w$}  {} amplifiers overloaded, the first `{}` at t = {:.4} s",
                "",
                m.run.overloads.len(),
                o.component,
                o.first
            );
        }
    }
    let _ = writeln!(
        s,
        "peak: the sample of largest magnitude, with its sign; overload: when the pen's amplifier first went beyond ±1;\n\
         settles: the time after which the pen stays within ±{} % of its full scale of its final value (— : not within \
         the first {} % of the run)",
        BAND * 100.0,
        100.0 - TAIL * 100.0
    );
    s
}

fn summary_csv(names: &[&str], members: &[Member]) -> String {
    let f = |v: Option<f64>| v.map(shortest).unwrap_or_default();
    let mut out = Vec::new();
    let head = ["peak", "peak_at", "final", "overload_at", "settling_time", "overloaded_amplifiers"];
    let columns = std::iter::once("member").chain(names.iter().copied()).chain(["pen", "unit"]).chain(head);
    csv::row(&mut out, columns).expect("writing to memory");
    for m in members {
        for p in &m.pens {
            let numbers = [shortest(p.peak), shortest(p.peak_at), shortest(p.last), f(p.overload), f(p.settling)];
            let fields = std::iter::once(m.stem.clone())
                .chain(m.values.iter().map(|v| shortest(*v)))
                .chain([p.pen.clone(), p.unit.clone()])
                .chain(numbers)
                .chain([m.run.overloads.len().to_string()]);
            csv::row(&mut out, fields).expect("writing to memory");
        }
    }
    String::from_utf8(out).expect("CSV of UTF-8 text")
}

fn summary_json(title: &str, varies: &[Vary], members: &[Member]) -> Value {
    let num = |v: f64| if v.is_finite() { json!(v) } else { Value::Null };
    json!({
        "title": title,
        "vary": varies.iter().map(|v| json!({"name": v.name, "values": v.values})).collect::<Vec<_>>(),
        "settling": format!(
            "the time after which the pen stays within ±{} % of its full scale of its final value; null when not within the first {} % of the run",
            BAND * 100.0,
            100.0 - TAIL * 100.0
        ),
        "members": members.iter().map(|m| json!({
            "label": m.label,
            "values": varies.iter().zip(&m.values).map(|(v, x)| (v.name.clone(), json!(x))).collect::<serde_json::Map<_, _>>(),
            "csv": format!("{}.csv", m.stem),
            "halted": m.run.halted,
            "overloaded_amplifiers": m.run.overloads.len(),
            "first_overload": m.run.overloads.first().map(|o| json!({"component": o.component, "t": o.first})),
            "pens": m.pens.iter().map(|p| json!({
                "pen": p.pen,
                "unit": p.unit,
                "peak": num(p.peak),
                "peak_at": p.peak_at,
                "final": num(p.last),
                "overload_at": p.overload,
                "settling_time": p.settling,
            })).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
    })
}

/// One lane per pen in physical units, one trace per member: shaded in order of the first
/// varied value (dark blue lowest, orange highest), dashed in turn along a second; each lane at
/// its pen's full scale, or zoomed to the family's own range.
fn chart(members: &[Member], pens: &[String], title: String, zoom: bool) -> Chart {
    let first = &members[0].run.recording;
    let order = |d: usize| -> Vec<f64> {
        let mut v: Vec<f64> = members.iter().filter_map(|m| m.values.get(d).copied()).collect();
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    };
    let (firsts, seconds) = (order(0), order(1));
    let place = |m: &Member| {
        let rank = firsts.iter().position(|&v| Some(&v) == m.values.first()).unwrap_or(0);
        rank as f64 / (firsts.len().max(2) - 1) as f64
    };
    let dashed = |m: &Member| seconds.iter().position(|&v| Some(&v) == m.values.get(1)).is_some_and(|i| i % 2 == 1);
    let lanes = pens
        .iter()
        .filter_map(|pen| {
            let p = &first.pens[first.pen(pen)?];
            let traces = members
                .iter()
                .filter_map(|m| {
                    let rec = &m.run.recording;
                    let t = Trace::new(m.label.clone(), rec.t.clone(), rec.physical(rec.pen(pen)?)).shade(place(m));
                    Some(if dashed(m) { t.dashed() } else { t })
                })
                .collect();
            let fs = p.full_scale.abs();
            let lane = Lane::new(format!("{}  [{}]", p.label, p.unit), traces).marks(vec![0.0]);
            Some(if zoom { lane } else { lane.range(-fs, fs) })
        })
        .collect();
    Chart { title, lanes }
}
