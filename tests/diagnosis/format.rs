//! The recording-set format as a user writes it: pens and inputs of the patch, a recorded
//! column as a command, a late start, uneven samples; every mistake a located error.

use super::{causes, recordings, rig, run_diagnosis, three, value};
use crate::support::{patches, root};
use patchboard_diagnose::{Catalogue, Manifest, RecordingSet, SynthOptions};
use std::path::Path;

fn write(dir: &Path, name: &str, text: &str) {
    std::fs::write(dir.join(name), text).unwrap();
}

/// What loading and checking the set in `dir` against the baseline says.
fn load_error(dir: &Path) -> String {
    let set = match RecordingSet::load(dir) {
        Ok(s) => s,
        Err(d) => return d.to_string(),
    };
    let patch = crate::support::load(&patches().join("fig4-baseline.yaml"), &[], &[]);
    let m = patchboard_engine::Machine::build(&patch, &Default::default()).unwrap();
    set.check(&m)
        .and_then(|_| set.check_plausible(&m, 5e-4))
        .map(|_| "ok".to_string())
        .unwrap_or_else(|d| d.to_string())
}

#[test]
fn recordings_no_pen_could_have_made_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let manifest =
        "runs:\n  - name: a\n    file: a.csv\n    inputs: {speed_ratio: 1.0, theta0: {steps: [[0.5, 35.0]]}}\n";
    write(d, "recordings.yaml", manifest);
    let cases = [
        // A time column in ms: 8,000 s of simulation.
        (
            (0..81).map(|k| format!("{},{}\n", k * 100, k as f64 * 0.4)).collect::<String>(),
            "ends at t = 8000 s",
            "is `t` in seconds?",
        ),
        // A sensor not connected.
        (
            (0..81).map(|k| format!("{},0\n", k as f64 * 0.1)).collect(),
            "channel `theta` never changes",
            "leave the column out",
        ),
        // A value no pen of ±35° reads.
        (
            (0..81).map(|k| format!("{},{}\n", k as f64 * 0.1, if k == 40 { 1e20 } else { k as f64 * 0.4 })).collect(),
            "a.csv:42:1: `theta` reads 1e20, more than a thousand times its pen's full scale (35)",
            "units",
        ),
    ];
    for (rows, what, help) in cases {
        write(d, "a.csv", &format!("t,theta\n{rows}"));
        let e = load_error(d);
        assert!(e.contains(what) && e.contains(help), "{what}: {e}");
    }
}

#[test]
fn bad_recording_sets_are_located_errors() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let manifest = |file: &str, units: &str| {
        format!("units: {{{units}}}\nruns:\n  - name: a\n    file: {file}\n    inputs: {{speed_ratio: 1.0, theta0: {{steps: [[0.5, 35.0]]}}}}\n")
    };
    let rows: String = (0..20).map(|k| format!("{},{}\n", k as f64 * 0.1, k)).collect();
    let cases = [
        (
            "good.csv",
            format!("t,theta\n{rows}"),
            "theta: rad",
            "recordings.yaml:1:9: channel `theta` is in `rad`; the patch's pen `theta` reads `deg`",
        ),
        ("good.csv", format!("t,theta\n{rows}"), "t: ms", "the time column is in `ms`"),
        (
            "nan.csv",
            format!("t,theta\n{rows}2.0,NaN\n"),
            "",
            "nan.csv:22:1: `NaN` in column `theta` is not a finite number",
        ),
        ("back.csv", format!("t,theta\n{rows}1.0,3\n"), "", "back.csv:22:1: time goes back"),
        ("no_t.csv", format!("time,theta\n{rows}"), "", "no_t.csv:1:1: no `t` column among time, theta"),
        ("odd.csv", format!("t,speed\n{rows}"), "", "odd.csv:1:1: `speed` is no pen of the patch"),
        ("semi.csv", format!("t;theta\n{rows}"), "", "semi.csv:1:1: the columns are separated by semicolons"),
        (
            "twice.csv",
            format!("t,theta,theta\n{}", rows.replace('\n', ",1\n")),
            "",
            "twice.csv:1:1: column `theta` appears twice",
        ),
        ("empty.csv", String::new(), "", "empty.csv:1:1: the recording is empty"),
        (
            "ms.csv",
            format!("t,theta\n{}", (0..20).map(|k| format!("{},{k}\n", k * 100000)).collect::<String>()),
            "",
            "the time column is in seconds",
        ),
    ];
    for (file, csv, units, expected) in cases {
        write(d, file, &csv);
        write(d, "recordings.yaml", &manifest(file, units));
        let e = load_error(d);
        assert!(e.contains(expected), "{file}: {e}");
    }
    // A byte-order mark (as spreadsheets write) is read, not taken for part of `t`.
    write(d, "bom.csv", &format!("\u{feff}t,theta\n{rows}"));
    write(d, "recordings.yaml", &manifest("bom.csv", ""));
    assert_eq!(load_error(d), "ok");
    let manifests = [
        ("runs:\n  - name: a\n    inputs: {speed_ratio: 1.0}\n", "recordings.yaml:2:5: run `a` names no `file`"),
        ("runs:\n  - {name: a, file: x.csv}\n  - {name: a, file: y.csv}\n", "two runs are named `a`"),
        ("runs:\n  - {name: ../../x, file: x.csv}\n", "the run name `../../x` cannot name a file"),
        ("runs:\n  - {name: a, file: good.csv, inputs: {spead_ratio: 1}}\n", "did you mean `speed_ratio`?"),
        ("runs:\n  - {name: a, file: good.csv, inputs: {speed_ratio: {column: x}}}\n", "the file has none"),
        ("runs: []\n", "the manifest lists no runs"),
        ("run: []\n", "unknown key `run` in a manifest"),
    ];
    for (text, expected) in manifests {
        write(d, "recordings.yaml", text);
        let e = load_error(d);
        assert!(e.contains(expected), "{text}: {e}");
    }
}

#[test]
fn every_mistake_of_a_set_comes_back_at_once() {
    // One run's CSV cannot be read, another names a column no pen records, a third reads a
    // value no pen could: reading, checking against the patch and the plausibility check all
    // report, together.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let rows = |col: &str, spike: f64| -> String {
        let body: String =
            (0..40).map(|k| format!("{},{}\n", k as f64 * 0.1, if k == 20 { spike } else { k as f64 })).collect();
        format!("t,{col}\n{body}")
    };
    write(d, "bad.csv", &format!("{}0.05,3\n", rows("theta", 1.0)));
    write(d, "odd.csv", &rows("speed", 1.0));
    write(d, "big.csv", &rows("theta", 1e20));
    let run = |n: &str| format!("  - {{name: {n}, file: {n}.csv, inputs: {{speed_ratio: 1.0, theta0: 35}}}}\n");
    write(d, "recordings.yaml", &format!("runs:\n{}{}{}", run("bad"), run("odd"), run("big")));
    let (set, mut problems) = RecordingSet::read(d).unwrap();
    let patch = crate::support::load(&patches().join("fig4-baseline.yaml"), &[], &[]);
    let m = patchboard_engine::Machine::build(&patch, &Default::default()).unwrap();
    problems.extend(set.problems(&m, 5e-4));
    let text = problems.to_string();
    for expected in [
        "bad.csv:42:1: time goes back",
        "odd.csv:1:1: `speed` is no pen",
        "big.csv:22:1: `theta` reads 1e20",
        "3 errors",
    ] {
        assert!(text.contains(expected), "{expected:?} is missing from\n{text}");
    }
}

/// A malformed hypothesis mod is a located error when the catalogue is loaded.
#[test]
fn a_malformed_hypothesis_is_a_located_error() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(
        d,
        "no_neutral.yaml",
        "mod: x\nphysics: \"a\"\ninputs:\n  k: {default: 0, range: [0, 1]}\nset:\n  pot12: {setting: 0.4}\n",
    );
    write(
        d,
        "no_physics.yaml",
        "mod: y\ninputs:\n  k: {default: 0, range: [0, 1], neutral: 0}\nset:\n  pot12: {setting: 0.4}\n",
    );
    write(d, "no_params.yaml", "mod: z\nphysics: \"b\"\nset:\n  pot12: {setting: 0.4}\n");
    write(d, "bad_range.yaml", "mod: w\nphysics: \"c\"\ninputs:\n  k: {default: 0, range: [1, 0], neutral: 0}\n");
    // Two mistakes in one file, told at once.
    write(d, "both.yaml", "mod: v\ninputs:\n  k: {default: 0, range: [0, 1], neutral: 2}\n");
    let e = Catalogue::load(d).unwrap_err().to_string();
    for expected in [
        "no_neutral.yaml:4:3: run input `k` declares only one of `range` and `neutral`",
        "no_physics.yaml:1:1: a hypothesis needs `physics:`",
        "no_params.yaml:1:1: this mod frees no parameter",
        "bad_range.yaml:4:26: run input `k`: `range` must be [lo, hi] with lo < hi",
        "both.yaml:3:43: run input `k`: `neutral` 2 lies outside its range [0, 1]",
        "both.yaml:1:1: a hypothesis needs `physics:`",
    ] {
        assert!(e.contains(expected), "{expected}\n{e}");
    }
}

/// A helm order recorded as a column of the CSV is fed to the command input, linear between
/// samples; the hidden damping is found as with a written order.
#[test]
fn a_recorded_order_drives_the_command() {
    let order = "{ramp: [[0, 0], [1, 20], [2.5, 20], [3.5, -15], [6, -15]]}";
    let m = Manifest::parse(
        &format!("channels: [theta, theta_dot, p_l]\nruns:\n  - {{name: helm, duration: 6, inputs: {{theta0: {order}}}}}\n  - {{name: step, duration: 6, inputs: {{speed_ratio: 0.6, theta0: {{steps: [[0.5, 30]]}}}}}}\n"),
        Path::new("helm.yaml"),
    )
    .unwrap();
    let made = recordings(&["rate_damping"], &[("rd_c", 8.0e4)], &m, SynthOptions { noise: 0.01, seed: 21, ..rig() });
    // The order's samples become a column, and the manifest says to read it.
    let dir = tempfile::tempdir().unwrap();
    for (name, bytes) in made.files(None) {
        std::fs::write(dir.path().join(name), bytes).unwrap();
    }
    let helm = &made.runs[0];
    let f =
        patchboard_patch::TimeFunction::Ramp(vec![(0.0, 0.0), (1.0, 20.0), (2.5, 20.0), (3.5, -15.0), (6.0, -15.0)]);
    let csv = std::fs::read_to_string(dir.path().join("helm.csv")).unwrap();
    let mut lines = csv.lines();
    let mut out = format!("{},order\n", lines.next().unwrap());
    for (line, t) in lines.zip(&helm.t) {
        out.push_str(&format!("{line},{}\n", f.at(*t)));
    }
    write(dir.path(), "helm.csv", &out);
    let manifest = std::fs::read_to_string(dir.path().join("recordings.yaml")).unwrap();
    let manifest = manifest.replace(
        &format!("theta0: {}", "{ramp: [[0, 0], [1, 20], [2.5, 20], [3.5, -15], [6, -15]]}"),
        "theta0: {column: order}",
    );
    assert!(manifest.contains("{column: order}"), "{manifest}");
    write(dir.path(), "recordings.yaml", &manifest);
    let set = RecordingSet::load(dir.path()).unwrap_or_else(|d| panic!("{d}"));
    assert_eq!(set.runs[0].columns.keys().collect::<Vec<_>>(), ["order"]);
    let d = run_diagnosis(&set);
    assert_eq!(causes(&d), ["rate_damping"]);
    assert!((value(&d, "rate_damping") - 8.0e4).abs() < 8.0e3, "{}", value(&d, "rate_damping"));
}

/// A recorder started 2 s after the order, and samples at uneven instants: the simulation
/// starts at 0 and is compared where there are samples.
#[test]
fn a_late_start_and_uneven_samples() {
    let m = three(&[1.0, 0.6, 1.0], &["theta", "theta_dot", "p_l"]);
    let late = recordings(
        &["rate_damping"],
        &[("rd_c", 9.0e4)],
        &m,
        SynthOptions { noise: 0.01, start: 2.0, seed: 31, ..rig() },
    );
    assert!(late.runs.iter().all(|r| (r.t[0] - 2.0).abs() < 1e-12));
    let d = run_diagnosis(&late);
    assert_eq!(causes(&d), ["rate_damping"]);
    assert!((value(&d, "rate_damping") - 9.0e4).abs() < 9.0e3);
    // Every third sample dropped, and every seventh: uneven spacing.
    let mut uneven =
        recordings(&["rate_damping"], &[("rd_c", 9.0e4)], &m, SynthOptions { noise: 0.01, seed: 32, ..rig() });
    for r in &mut uneven.runs {
        let keep: Vec<usize> = (0..r.t.len()).filter(|k| k % 3 != 1 && k % 7 != 3).collect();
        r.t = keep.iter().map(|&k| r.t[k]).collect();
        for v in r.channels.values_mut() {
            *v = keep.iter().map(|&k| v[k]).collect();
        }
    }
    let d = run_diagnosis(&uneven);
    assert_eq!(causes(&d), ["rate_damping"]);
    assert!((value(&d, "rate_damping") - 9.0e4).abs() < 9.0e3);
}

fn patchboard(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_patchboard")).args(args).current_dir(root()).output().unwrap()
}

#[test]
fn the_command_line_walk_through_writes_the_report() {
    let dir = tempfile::tempdir().unwrap();
    let (data, out) = (dir.path().join("data"), dir.path().join("diag"));
    let synth = patchboard(&[
        "synth",
        "--patch",
        "patches/fig4-baseline.yaml",
        "--mod",
        "patches/hypotheses/rate_damping.yaml",
        "--set",
        "rd_c=60000",
        "--runs",
        "examples/diagnosis/runs.yaml",
        "--noise",
        "0.01",
        "--rate",
        "50",
        "--seed",
        "2",
        "--out",
        data.to_str().unwrap(),
    ]);
    assert!(synth.status.success(), "{}", String::from_utf8_lossy(&synth.stderr));
    // The set names its patch: no --patch needed.
    let diag = patchboard(&["diagnose", "--data", data.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&diag.stdout);
    assert!(diag.status.success(), "{stdout}\n{}", String::from_utf8_lossy(&diag.stderr));
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["verdict"], "discrepancy");
    assert_eq!(report["causes"][0]["id"], "rate_damping");
    let c = report["causes"][0]["params"]["c"].as_f64().unwrap();
    assert!((c - 6.0e4).abs() < 6.0e3, "{c}");
    for key in ["ambiguous_with", "ranking", "baseline", "extended", "gain", "minor", "nuisances", "simulations"] {
        assert!(!report[key].is_null(), "{key}");
    }
    assert!(report["ranking"][0]["delta_bic"].as_f64().unwrap() < -10.0);
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        md.find("## What was found").unwrap() < md.find("## Ranking").unwrap(),
        "the report leads with the finding"
    );
    for f in ["report.md", "extended.yaml", "ranking.png", "run-step35_v100.png"] {
        assert!(out.join(f).exists(), "{f}");
    }
    // The extended patch runs.
    let run = patchboard(&["run", out.join("extended.yaml").to_str().unwrap(), "--t-end", "2"]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    // Also when the report went to a directory that did not exist, named relative to where the
    // command ran: its paths are relative to the report, not to the working directory.
    let fresh = std::process::Command::new(env!("CARGO_BIN_EXE_patchboard"))
        .args(["diagnose", "--data", "data", "--out", "new/diag", "--patch"])
        .arg(root().join("patches/fig4-baseline.yaml"))
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(fresh.status.success(), "{}", String::from_utf8_lossy(&fresh.stderr));
    let run = patchboard(&["run", dir.path().join("new/diag/extended.yaml").to_str().unwrap(), "--t-end", "2"]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    // A units mismatch: exit 2, the file and line named, the report left as it was.
    let manifest = std::fs::read_to_string(data.join("recordings.yaml")).unwrap();
    std::fs::write(data.join("recordings.yaml"), format!("units: {{p_l: bar}}\n{manifest}")).unwrap();
    let bad = patchboard(&["diagnose", "--data", data.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(bad.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&bad.stderr);
    assert!(
        stderr.contains("recordings.yaml:1:9: channel `p_l` is in `bar`; the patch's pen `p_l` reads `psi`"),
        "{stderr}"
    );
    assert_eq!(std::fs::read_to_string(out.join("report.md")).unwrap(), md);
}
