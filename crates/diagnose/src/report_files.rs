//! The report a diagnosis writes, as a directory of files by name: `report.json`,
//! `report.md`, `extended.yaml` (and `extended-settings.yaml` when a pot dial or a parameter
//! must be set beside it) and the charts; which names are its own (only a directory of these
//! is replaced); and the summary a console prints. The command line writes the files; the
//! Python package hands out each.

use crate::charts;
use crate::diagnosis::Diagnosis;
use crate::extended::{extended, Sources};
use crate::fit::mean;
use crate::recordings::RecordingSet;
use crate::report;
use crate::reported::Reported;
use patchboard_patch::Patch;
use patchboard_plot::PlotError;
use std::path::Path;

/// Whether `name` is a file a diagnosis report writes.
pub fn owns(name: &str) -> bool {
    matches!(
        name,
        "report.json" | "report.md" | "extended.yaml" | "extended-settings.yaml" | "ranking.png" | "experiment.png"
    ) || (name.starts_with("run-") && name.ends_with(".png"))
}

/// `report.json` as written: pretty, with a final line break.
pub fn json_text(d: &Diagnosis, reported: &Reported, patch: &Patch) -> String {
    let json = report::json(d, &reported.symptoms, &reported.sentences, patch);
    serde_json::to_string_pretty(&json).expect("a JSON value prints") + "\n"
}

/// Every file of the report of `d` on `set` against `patch`, its paths written for the
/// directory `out` it will stand in.
pub fn files(
    d: &Diagnosis,
    set: &RecordingSet,
    patch: &Patch,
    reported: &Reported,
    sources: &Sources,
    out: &Path,
) -> Result<Vec<(String, Vec<u8>)>, PlotError> {
    let (ext, settings) = extended(d, sources, patch, out);
    let md = crate::markdown::markdown_left(d, set, &reported.sentences, &reported.left, patch);
    let mut files: Vec<(String, Vec<u8>)> = vec![
        ("report.json".into(), json_text(d, reported, patch).into_bytes()),
        ("report.md".into(), md.into_bytes()),
        ("extended.yaml".into(), ext.into_bytes()),
    ];
    if let Some(s) = settings {
        files.push(("extended-settings.yaml".into(), s.into_bytes()));
    }
    let r = reported;
    files.extend(charts::charts(set, &r.base, &r.extended, d, &r.scales, &r.units)?);
    debug_assert!(files.iter().all(|(name, _)| owns(name)), "a report file this module does not own");
    Ok(files)
}

/// What a console prints of the diagnosis: the symptoms, the ranking (each hypothesis alone:
/// ΔBIC against the patch as it is, the held-out error, the fitted values) and the verdict.
pub fn summary(d: &Diagnosis, reported: &Reported, patch: &Patch) -> String {
    let mut s = String::from("symptoms:\n");
    for line in &reported.sentences {
        s.push_str(&format!("  {line}\n"));
    }
    s.push_str("ranking (each hypothesis alone; ΔBIC against the patch as it is, held-out error):\n");
    let held_out = format!("{:.2} %", 100.0 * mean(&d.baseline_holdout));
    s.push_str(&format!("  {:<24} {:>10} {:>9}   fitted\n", "patch as it is", "0.0", held_out));
    for r in &d.ranking {
        let params: Vec<String> = r
            .hypothesis
            .params
            .iter()
            .zip(&r.fit.values)
            .map(|(p, v)| {
                format!("{} = {}{}", p.symbol, report::sig(*v), if p.on_end(*v) { " (range end)" } else { "" })
            })
            .collect();
        let held_out = format!("{:.2} %", 100.0 * r.holdout);
        s.push_str(&format!(
            "  {:<24} {:>10.1} {:>9}   {}\n",
            r.hypothesis.id,
            r.delta_bic,
            held_out,
            params.join(", ")
        ));
    }
    for (h, why) in &d.refused {
        s.push_str(&format!("  (the patch refused {h} {why}; its fit kept to the rest of its range)\n"));
    }
    // The verdict's first sentence on its line, each further one on a line of its own.
    let sentences = report::verdict_sentences(d, patch);
    s.push_str(&format!("verdict: {}\n", sentences[0]));
    for more in &sentences[1..] {
        s.push_str(&format!("  {more}\n"));
    }
    s
}
