//! `patchboard diagnose` and `patchboard synth`.

use crate::args::{DiagnoseArgs, SynthArgs};
use crate::commands::{load_patch, pot_mode};
use crate::output::write_atomic;
use crate::Exit;
use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use patchboard_diagnose::recordings::Manifest;
use patchboard_diagnose::simulate::Model;
use patchboard_diagnose::{report, symptoms, Options, RecordingSet, SynthOptions};
use std::collections::BTreeMap;

pub fn diagnose(a: &DiagnoseArgs) -> anyhow::Result<u8> {
    if let Some(n) = a.jobs {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n.max(1))
            .build_global()
            .context("cannot set the number of jobs")?;
    }
    let pa = a.over.on(&a.patch);
    let patch = load_patch(&pa)?;
    let set = RecordingSet::load(&a.data).map_err(|e| {
        eprintln!("{e}");
        Exit(2)
    })?;
    let catalogue =
        a.catalogue.clone().unwrap_or_else(|| a.patch.parent().unwrap_or(std::path::Path::new(".")).join("hypotheses"));
    if !catalogue.is_dir() {
        eprintln!(
            "error: the hypothesis catalogue {} is not a directory; name it with --catalogue DIR",
            catalogue.display()
        );
        return Err(Exit(2).into());
    }
    let bar = ProgressBar::new(1);
    bar.set_style(
        ProgressStyle::with_template("{spinner} fitting [{bar:30}] {pos}/{len} {msg} ({elapsed})")
            .expect("a valid template")
            .progress_chars("=> "),
    );
    let progress = |done: usize, total: usize, what: &str| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
        bar.set_message(what.to_string());
    };
    let opts = Options {
        catalogue: catalogue.clone(),
        pots: pot_mode(a.over.pots),
        threshold: 10.0,
        ambiguity: 6.0,
        progress: &progress,
    };
    let started = std::time::Instant::now();
    let d = patchboard_diagnose::diagnose(&patch, &set, &opts).context("the diagnosis failed")?;
    bar.finish_and_clear();

    let base_model = Model::new(&patch, &[], &catalogue, opts.pots)?;
    let ext_model = Model::new(&patch, &d.causes, &catalogue, opts.pots)?;
    let (base_pred, ext_pred) = report::predictions(&base_model, &ext_model, &set, &d)?;
    let analysed = symptoms::analyse(&set.runs, &base_pred, &d.baseline.offsets);
    let sentences = symptoms::describe(&analysed, &d.noise);

    std::fs::create_dir_all(&a.out).with_context(|| format!("cannot create {}", a.out.display()))?;
    let json = report::json(&d, &analysed, &sentences);
    write_atomic(&a.out.join("report.json"), |w| {
        writeln!(w, "{}", serde_json::to_string_pretty(&json).map_err(std::io::Error::other)?)
    })?;
    write_atomic(&a.out.join("report.md"), |w| w.write_all(report::markdown(&d, &set, &sentences).as_bytes()))?;
    let sources = report::Sources {
        title: patch.title.clone().unwrap_or_else(|| patch.name.clone()),
        patch: a.patch.clone(),
        mods: a.over.mods.clone(),
        catalogue,
    };
    write_atomic(&a.out.join("extended.yaml"), |w| {
        w.write_all(report::extended_yaml(&d, &sources, &a.out).as_bytes())
    })?;
    report::run_charts(&a.out, &set, &base_pred, &ext_pred, &d)?;

    println!("symptoms:");
    for s in &sentences {
        println!("  {s}");
    }
    println!("ranking (each hypothesis alone; ΔBIC against the patch as it is, held-out NRMSE):");
    println!(
        "  {:<24} {:>10} {:>9}   fitted",
        "patch as it is",
        "0.0",
        format!("{:.2} %", 100.0 * patchboard_diagnose::select::mean(&d.baseline_holdout))
    );
    for r in &d.ranking {
        let params: Vec<String> =
            r.hypothesis.params.iter().zip(&r.fit.values).map(|(p, v)| format!("{} = {v:.4e}", p.name)).collect();
        println!(
            "  {:<24} {:>10.1} {:>9}   {}",
            r.hypothesis.id,
            r.delta_bic,
            format!("{:.2} %", 100.0 * r.holdout_nrmse),
            params.join(", ")
        );
    }
    println!("verdict: {}", report::verdict_text(&d));
    println!(
        "diagnosed {} runs in {:.1} s; wrote {}/report.json, report.md, extended.yaml and charts",
        set.runs.len(),
        started.elapsed().as_secs_f64(),
        a.out.display()
    );
    Ok(0)
}

pub fn synth(a: &SynthArgs) -> anyhow::Result<u8> {
    let pa = a.over.on(&a.patch);
    let patch = load_patch(&pa)?;
    let text = std::fs::read_to_string(&a.runs).with_context(|| format!("cannot read {}", a.runs.display()))?;
    let manifest: Manifest = serde_yaml::from_str(&text).map_err(|e| {
        let line = e.location().map(|l| format!(":{}", l.line())).unwrap_or_default();
        eprintln!("error: {}{line}: bad run manifest: {e}", a.runs.display());
        Exit(2)
    })?;
    let mut offsets = BTreeMap::new();
    for o in &a.offsets {
        let Some((c, v)) = o.split_once('=') else {
            eprintln!("error: --offset {o}: write CH=V, e.g. --offset theta=0.5");
            return Err(Exit(2).into());
        };
        let v: f64 = v.trim().parse().map_err(|_| {
            eprintln!("error: --offset {o}: `{v}` is not a number");
            Exit(2)
        })?;
        offsets.insert(c.trim().to_string(), v);
    }
    if a.rate.is_nan() || a.rate <= 0.0 || a.noise.is_nan() || a.noise < 0.0 || a.lag.is_nan() || a.lag < 0.0 {
        eprintln!("error: --rate must be positive, --noise and --lag not negative");
        return Err(Exit(2).into());
    }
    let opts =
        SynthOptions { noise: a.noise, lag: a.lag, offsets, rate: a.rate, seed: a.seed, pots: pot_mode(a.over.pots) };
    let set = patchboard_diagnose::synth(&patch, &manifest, &opts)?;
    set.write(&a.out).with_context(|| format!("cannot write the recording set to {}", a.out.display()))?;
    println!(
        "wrote {} runs to {} ({} Hz, channels {})",
        set.runs.len(),
        a.out.display(),
        a.rate,
        set.channels().join(", ")
    );
    Ok(0)
}
