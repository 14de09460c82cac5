//! Each subcommand: load, call the libraries, print.

use crate::args::{CheckArgs, Cli, Command, DrawArgs, PotsArgs, RunArgs, RunSettings};
use crate::output;
use crate::setup::{
    build_machine, describe, load_patch, load_with_dials, outputs, run_config, run_machine, run_sensitive,
};
use crate::{charts, Exit};
use patchboard_engine::components::KINDS;
use patchboard_engine::scaling;
use patchboard_engine::{Machine, Method, Run, RunConfig};
use patchboard_patch::diag::{clip, QUOTE_LIMIT};
use patchboard_patch::potcheck::{self, PotTable};
use patchboard_patch::Patch;

pub fn dispatch(cli: Cli) -> anyhow::Result<u8> {
    match cli.command {
        Command::Run(a) => run(&a),
        Command::Check(a) => check(&a),
        Command::Pots(a) => pots(&a),
        Command::Compare(a) => crate::compare::compare(&a),
        Command::Sweep(a) => crate::sweep::sweep(&a),
        Command::Diagnose(a) => crate::diagnose::diagnose(&a),
        Command::Calibrate(a) => crate::diagnose::calibrate(&a),
        Command::Synth(a) => crate::diagnose::synth(&a),
        Command::Draw(a) => draw(&a),
        Command::Kinds => {
            for k in KINDS {
                outln!("{:<12} {}", k.name, k.summary);
            }
            Ok(0)
        }
    }
}

fn check(a: &CheckArgs) -> anyhow::Result<u8> {
    if let Some(path) = &a.scaling_json {
        outputs(&a.patch).file(path, "--scaling-json")?;
    }
    let (patch, dials) = load_with_dials(&a.patch)?;
    let machine = build_machine(&patch, &a.patch, &dials)?;
    if !a.json {
        outln!(
            "{}: {} components, {} — ok; one evaluation computes {} block{} (pots and unit inverters folded into gains)",
            describe(&patch),
            machine.component_count(),
            integrators(machine.program().state_count()),
            machine.program().op_count(),
            if machine.program().op_count() == 1 { "" } else { "s" }
        );
        if let Some(why) = machine.program().interpreted() {
            outln!("evaluations are interpreted, not compiled to native code: {why} (the same numbers, slower)");
        }
        let back: Vec<String> = machine.called_back().iter().map(|(id, kind)| format!("{id} ({kind})")).collect();
        if !back.is_empty() {
            outln!("native code calls the interpreter back for {}: {}", back.len(), back.join(", "));
        }
        outln!("evaluation order (integrators are states, updated last):");
        for (i, (id, kind)) in machine.order().enumerate() {
            outln!("{:>4}  {id:<14} {kind}", i + 1);
        }
    }
    if !a.run {
        return Ok(0);
    }
    // The patch's own run: its `run:` defaults, every amplifier's peak kept.
    let cfg = RunConfig { peaks: true, ..run_config(&patch, &RunSettings::default())? };
    let result = run_machine(&machine, &cfg)?;
    let report = scaling::report(&machine, &result, &describe(&patch));
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&report.json())?);
    } else {
        outln!();
        out!("{}", report.text());
    }
    if let Some(path) = &a.scaling_json {
        write_scaling_json(path, &report)?;
        // Standard output holds the JSON alone with --json.
        if a.json {
            errln!("wrote {}", path.display());
        } else {
            outln!("wrote {}", path.display());
        }
    }
    Ok(if result.overloads.is_empty() { 0 } else { 1 })
}

fn write_scaling_json(path: &std::path::Path, report: &scaling::Report) -> anyhow::Result<()> {
    let text = serde_json::to_string_pretty(&report.json())?;
    output::write_atomic(path, |w| writeln!(w, "{text}"))
}

fn run(a: &RunArgs) -> anyhow::Result<u8> {
    // Every output path is checked (its directory made) before the run, so a mistake costs no run.
    let mut outs = outputs(&a.patch);
    if let Some(path) = &a.plot {
        charts::format_of(path)?;
        outs.file(path, "--plot")?;
    }
    if let Some(path) = &a.csv {
        outs.file(path, "--csv")?;
    }
    if let Some(path) = &a.scaling_json {
        outs.file(path, "--scaling-json")?;
    }
    if let Some(path) = &a.sensitivity_csv {
        outs.file(path, "--sensitivity-csv")?;
    }
    let (mut patch, dials) = load_with_dials(&a.patch)?;
    let replay = match (&a.data, &a.replay) {
        (Some(dir), Some(run)) => Some(replay(&mut patch, (dir, a.segments), run, &a.patch.over.sets)?),
        _ => None,
    };
    let pairs = charts::xy_pairs(&patch, &a.xy)?;
    if let Some(path) = &a.plot {
        match pairs.len() {
            0 => charts::check_size(
                path,
                charts::recording_size(a.layout, patch.pens.len()),
                &format!("{} pens on --layout {}", patch.pens.len(), a.layout.name()),
            )?,
            n => charts::check_size(path, charts::xy_size(n), &format!("{n} --xy plots"))?,
        }
    }
    let machine = build_machine(&patch, &a.patch, &dials)?;
    let scaling = a.scaling || a.scaling_json.is_some();
    let mut cfg = RunConfig { peaks: scaling, ..run_config(&patch, &a.run)? };
    if let Some(t) = replay {
        cfg.t_end = t.last().copied().unwrap_or(cfg.t_end);
        cfg.instants = Some(t.into());
    }
    let rep = a.rep_op().map_err(|e| {
        errln!("error: {e}");
        Exit(2)
    })?;
    let mut sensitivities = Vec::new();
    let result = match rep {
        Some(rep) => {
            if let Err(e) = cfg.validate_for(machine.program()) {
                errln!("error: {e}");
                return Err(Exit(2).into());
            }
            machine.rep_op(&cfg, &rep).map_err(|e| {
                match e {
                    patchboard_engine::RepOpError::Setting(..) | patchboard_engine::RepOpError::Unknown(_) => {
                        errln!("{e}")
                    }
                    _ => errln!("error: {e}"),
                }
                Exit(if matches!(e, patchboard_engine::RepOpError::Run(..)) { 1 } else { 2 })
            })?
        }
        None if !a.sensitivity.is_empty() => {
            let s = run_sensitive(&machine, &cfg, &a.sensitivity)?;
            sensitivities = s.sensitivities;
            s.run
        }
        None => run_machine(&machine, &cfg)?,
    };
    summary(&patch, &machine, &cfg, &result);
    if scaling {
        let report = scaling::report(&machine, &result, &describe(&patch));
        out!("{}", report.text());
        if let Some(path) = &a.scaling_json {
            write_scaling_json(path, &report)?;
            outln!("wrote {}", path.display());
        }
    }
    if let Some(path) = &a.csv {
        output::write_atomic(path, |w| result.recording.write_csv(w))?;
        outln!("wrote {} ({} samples)", path.display(), result.recording.t.len());
    }
    if let Some(path) = &a.sensitivity_csv {
        output::write_atomic(path, |w| patchboard_engine::write_sensitivities(&sensitivities, w))?;
        outln!("wrote {} (∂ of {} pens by {})", path.display(), result.recording.pens.len(), a.sensitivity.join(", "));
    }
    if let Some(path) = &a.plot {
        if pairs.is_empty() {
            let chart = charts::recording_chart(&result.recording, &describe(&patch), a.layout);
            let (w, h) = charts::recording_size(a.layout, result.recording.pens.len());
            charts::write(path, |f| chart.render(f, w, h))?;
        } else {
            let chart = charts::xy_chart(&result.recording, &describe(&patch), &pairs);
            let (w, h) = charts::xy_size(chart.plots.len());
            charts::write(path, |f| chart.render(f, w, h))?;
        }
        outln!("wrote {}", path.display());
    }
    Ok(if result.diverged.is_some() {
        1
    } else if result.halted && !result.overloads.is_empty() && a.run.halt_on_overload {
        3
    } else {
        0
    })
}

/// `patchboard draw`: the schematic of the patch, against the patch without its `--mod`s.
fn draw(a: &DrawArgs) -> anyhow::Result<u8> {
    crate::charts::format_of(&a.out)?;
    outputs(&a.patch).file(&a.out, "--out")?;
    let patch = load_patch(&a.patch)?;
    let base = if a.patch.over.mods.is_empty() {
        None
    } else {
        let mut plain = a.patch.clone();
        plain.over.mods.clear();
        Some(load_patch(&plain)?)
    };
    // Laid out before it is drawn, and the layout's crossing reduction grows faster than the
    // patch: a board past what any sheet shows is refused at once, not after minutes.
    const MAX_DRAWN: usize = 2000;
    if patch.components.len() > MAX_DRAWN {
        errln!(
            "error: {}: {} components, more than the {MAX_DRAWN} a schematic can show",
            a.patch.patch.display(),
            patch.components.len()
        );
        errln!("  help: draw the patch in parts (a patch per subsystem), or list it with `patchboard check`");
        return Err(Exit(2).into());
    }
    let started = std::time::Instant::now();
    let schematic = crate::draw::schematic(&patch, base.as_ref(), &describe(&patch));
    let layout = schematic.layout().map_err(|e| {
        errln!("error: {e}");
        Exit(2)
    })?;
    charts::write(&a.out, |f| schematic.render(f))?;
    outln!(
        "wrote {} ({} components, {} wires, {} layers, {} crossings, {} × {} px, {:.0} ms)",
        a.out.display(),
        layout.nodes.len(),
        layout.wires.len(),
        layout.layers,
        layout.crossings,
        layout.width,
        layout.height,
        started.elapsed().as_secs_f64() * 1e3
    );
    Ok(0)
}

fn summary(patch: &Patch, machine: &Machine, cfg: &RunConfig, r: &Run) {
    outln!("{}", describe(patch));
    outln!(
        "  {} components, {}; {} of problem time by {} ({}), {} steps{}, {} mode changes located",
        machine.component_count(),
        integrators(machine.program().state_count()),
        format_args!("{:.3} s", r.simulated),
        cfg.method,
        match cfg.method {
            Method::Rk4 => format!("dt = {} ms", cfg.dt * 1e3),
            Method::Dopri => format!("rtol = {:e}", cfg.rtol),
        },
        r.steps,
        match cfg.method {
            Method::Dopri => format!(" ({} rejected)", r.rejected),
            Method::Rk4 => String::new(),
        },
        r.events.len()
    );
    if r.steps > 0 {
        outln!("  steps taken: {:.3e} s … {:.3e} s", r.h_min, r.h_max);
    }
    if let Some((t, n)) = r.chattered {
        outln!(
            "  chattered from t = {t:.4} s: {n} step(s) finished without locating their mode changes (more than 64 in one step)"
        );
    }
    let rec = &r.recording;
    for i in 0..rec.pens.len() {
        let p = &rec.pens[i];
        let v = rec.physical(i);
        let (lo, hi) = v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
        outln!(
            "  pen {:<10} {:>12.4} … {:<12.4} {:<8} final {:.4}",
            p.id,
            lo + 0.0, // never `-0.0000`
            hi + 0.0,
            p.unit,
            v.last().copied().unwrap_or(f64::NAN) + 0.0
        );
    }
    if !rec.pens.is_empty() && rec.traces.iter().all(|t| t.iter().all(|&x| x == 0.0)) {
        outln!("  every pen stays at 0: is an IC or an input missing?");
    }
    if r.overloads.is_empty() {
        outln!("  overloads: none");
    } else {
        for o in r.overloads.iter().take(8) {
            outln!("  {o}");
        }
        if r.overloads.len() > 8 {
            outln!("  … and {} more amplifiers overloaded", r.overloads.len() - 8);
        }
    }
    if let Some(d) = &r.diverged {
        outln!(
            "  diverged at t = {:.4} s: {} reached {:e} machine units (the solution left every sane range)",
            d.t,
            d.component,
            d.value
        );
    } else if r.halted {
        outln!("  halted at t = {:.4} s on overload", r.simulated);
    }
}

fn pots(a: &PotsArgs) -> anyhow::Result<u8> {
    let patch = load_patch(&a.patch)?;
    // A patch that does not build (a bad expression among them) is a bad patch here as in
    // `check`, exit 2, not a pot out of tolerance.
    build_machine(&patch, &a.patch, &Vec::new())?;
    let beside = a.patch.patch.parent().map(|d| d.join("table2.yaml")).filter(|p| p.exists());
    let table = match a.table.clone().or(beside) {
        Some(path) => Some(PotTable::load(&path).map_err(|d| {
            errln!("{d}");
            Exit(2)
        })?),
        None => None,
    };
    let tol = table.as_ref().map_or(5e-4, |t| t.tolerance);
    let rows = potcheck::check(&patch, table.as_ref(), tol);
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&rows)?);
    } else {
        let f = |v: Option<f64>| v.map_or("—".to_string(), |v| format!("{v:.4}"));
        outln!("{}: pot settings against their expressions (Table I) and the published table", describe(&patch));
        outln!("tolerance ±{tol} (agreement of setting, computed and published values)\n");
        outln!(
            "{:<7} {:<58} {:>9} {:>9} {:>9}  {:<9} status",
            "pot",
            "expression",
            "computed",
            "setting",
            "published",
            "from"
        );
        for r in &rows {
            // The published number's place, shortened for the column; the JSON has it whole.
            let from = r.source.as_deref().map_or("—", |s| s.split(" (").next().unwrap_or(s));
            outln!(
                "{:<7} {:<58} {:>9} {:>9} {:>9}  {:<9} {}",
                r.pot,
                // A table column, not the place to read a long expression whole (the JSON has it).
                clip(r.expression.as_deref().unwrap_or("—"), 58),
                f(r.computed),
                f(r.setting),
                f(r.published),
                from,
                match r.difference {
                    Some(d) => format!("off by {d:+.4}"),
                    None => r.status.clone(),
                }
            );
            if let Some(reason) = r.reason.as_ref().filter(|_| !r.ok()) {
                outln!("        ↳ {}", clip(reason, 8 * QUOTE_LIMIT));
            }
        }
        let bad = rows.iter().filter(|r| !r.ok()).count();
        outln!("\n{} pots, {} ok, {} out of tolerance", rows.len(), rows.len() - bad, bad);
    }
    Ok(if rows.iter().all(|r| r.ok()) { 0 } else { 1 })
}

/// `run --data DIR --run NAME`: the run's inputs set on the patch as the recording set gives
/// them, and the patch's own values for that run (`runs:`, what a diagnosis fitted for it)
/// where no `--set` names them; the instants it was recorded at. With `segments`, the runs are
/// first cut as `diagnose --segments` cuts them.
fn replay(
    patch: &mut Patch,
    (dir, segments): (&std::path::Path, usize),
    name: &str,
    sets: &[String],
) -> anyhow::Result<Vec<f64>> {
    let mut set = patchboard_diagnose::RecordingSet::load(dir).map_err(|d| {
        errln!("{d}");
        Exit(2)
    })?;
    set.segments(segments).map_err(|m| {
        errln!("error: {m}");
        Exit(2)
    })?;
    let Some(run) = set.runs.iter().find(|r| r.name == name) else {
        let runs: Vec<&str> = set.runs.iter().map(|r| r.name.as_str()).collect();
        errln!("error: --run {name}: {} has no run `{name}`; its runs are {}", dir.display(), runs.join(", "));
        return Err(Exit(2).into());
    };
    for (input, value) in run.inputs() {
        if let Err(m) = patch.set_value(&input, value) {
            errln!("error: run `{name}` of {}: {m}", dir.display());
            return Err(Exit(2).into());
        }
    }
    let given = |input: &str| sets.iter().any(|s| s.split_once('=').is_some_and(|(n, _)| n.trim() == input));
    for (input, v) in patch.run_values(name).to_vec() {
        if !given(&input) {
            patch.set_value(&input, patchboard_patch::InputValue::Number(v)).map_err(anyhow::Error::msg)?;
        }
    }
    Ok(run.t.clone())
}

/// "1 integrator", "4 integrators".
fn integrators(n: usize) -> String {
    if n == 1 {
        "1 integrator".into()
    } else {
        format!("{n} integrators")
    }
}
