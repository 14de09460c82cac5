//! The binary as a user meets it: the README's main command, exit codes, no half-written files.

use crate::support::root;
use std::process::Command;

fn patchboard(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_patchboard")).args(args).current_dir(root()).output().expect("the binary runs")
}

#[test]
fn readme_main_command_writes_a_csv_and_a_chart() {
    let dir = tempfile::tempdir().unwrap();
    let (csv, png) = (dir.path().join("fig5.csv"), dir.path().join("fig5.png"));
    let out = patchboard(&[
        "run",
        "patches/fig4-baseline.yaml",
        "--csv",
        csv.to_str().unwrap(),
        "--plot",
        png.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}\n{}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.contains("overloads: none"), "{stdout}");
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.starts_with("t,theta,theta_dot,p_l,z,y,t_h\n"), "{}", &text[..60]);
    assert_eq!(text.lines().count(), 2002); // header + 0 … 20 s every 10 ms
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    assert!(bytes.len() > 20_000, "the chart has content: {} bytes", bytes.len());
}

#[test]
fn a_bad_patch_exits_2_names_the_place_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("out.csv");
    let out = patchboard(&["run", "tests/data/err/unknown_input.yaml", "--csv", csv.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("unknown_input.yaml:3:33: component `sum1`: input `int52`"), "{stderr}");
    assert!(stderr.contains("did you mean `int25`?"));
    assert!(!csv.exists());
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0, "no temporary left behind");
}

#[test]
fn bad_set_and_bad_run_settings_are_errors_not_panics() {
    let out = patchboard(&["run", "patches/fig4-baseline.yaml", "--set", "spead_ratio=0.5"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("did you mean `speed_ratio`?"));
    let out = patchboard(&["run", "patches/fig4-baseline.yaml", "--dt=-1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("dt must be in (0, t_end]"));
    let out = patchboard(&["run", "patches/fig4-baseline.yaml", "--set", "speed_ratio=1.2"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("component `pot_v`: pot computed setting 1.44 is outside [0, 1]")
    );
}

/// The program as communicated with the sign error of the written eq. 7 overloads at 0.24 s;
/// the pots as sent alone overload nothing, so the same flag lets that run finish (exit 0).
#[test]
fn halt_on_overload_stops_the_communicated_patch_early() {
    let eq7 = "patches/mods/eq7-as-written.yaml";
    let out = patchboard(&["run", "patches/fig4-as-communicated.yaml", "--mod", eq7, "--halt-on-overload"]);
    assert_eq!(out.status.code(), Some(3));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("halted at t = 0.2"), "{stdout}");
    let out = patchboard(&["run", "patches/fig4-as-communicated.yaml", "--halt-on-overload"]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stdout));
}

#[test]
fn check_prints_the_compiled_order() {
    let out = patchboard(&["check", "patches/fig4-baseline.yaml", "--mod", "patches/mods/fig10-viscous-damping.yaml"]);
    assert!(out.status.success());
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("fig10-viscous-damping"), "{stdout}");
    let pos = |id: &str| {
        stdout
            .lines()
            .position(|l| l.split_whitespace().nth(1) == Some(id))
            .unwrap_or_else(|| panic!("{id} in {stdout}"))
    };
    assert!(pos("sum_d") < pos("sq_d") && pos("sq_d") < pos("mul_q"), "valve flow in order");
    assert!(pos("int25") > pos("sum_acc"));
}

#[test]
fn a_name_only_a_mod_declares_is_answered_with_that_mod() {
    let mod_hint = "`a33` is declared by a mod: add `--mod patches/mods/fig10-viscous-damping.yaml`";
    let cases: [&[&str]; 3] = [
        &["run", "patches/fig4-baseline.yaml", "--set", "a33=0.1", "--t-end", "0.1"],
        &["run", "patches/fig4-baseline.yaml", "--rep-op", "2", "--op-time", "0.1", "--step", "a33=0.1,0.2"],
        &["sweep", "patches/fig4-baseline.yaml", "--vary", "a33=0:0.1:3", "--t-end", "0.1"],
    ];
    for args in cases {
        let out = patchboard(args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(mod_hint) && !stderr.contains("did you mean"), "{args:?}: {stderr}");
    }
    // A name stepped that nothing declares: no guess, and no word of a repetition (the name is
    // wrong for all of them).
    let out =
        patchboard(&["run", "patches/fig4-baseline.yaml", "--rep-op", "2", "--op-time", "0.1", "--step", "zz=1,2"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("`zz` is no run input, parameter or pot"), "{stderr}");
    assert!(!stderr.contains("did you mean") && !stderr.contains("repetition"), "{stderr}");
}

/// A command's standard output, once it has succeeded (else its output and errors, failing).
fn ok(o: std::process::Output) -> String {
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(o.status.success(), "{text}\n{}", String::from_utf8_lossy(&o.stderr));
    text
}

/// A column of a CSV the command line wrote or read, by its header.
fn column(path: &std::path::Path, name: &str) -> Vec<f64> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let at = lines.next().unwrap().split(',').position(|h| h == name).unwrap_or_else(|| panic!("no column {name}"));
    lines.map(|l| l.split(',').nth(at).unwrap().parse().unwrap()).collect()
}

/// The report.json a diagnosis wrote to `out`.
fn report(out: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap()
}

/// The extended patch reproduces the report: `run extended.yaml --data SET --run NAME` sets
/// the run's recorded inputs and the initial state the diagnosis read for it (`runs:`), and its
/// error against the recording is the report's validation error.
#[test]
fn the_extended_patch_replays_a_validation_run_as_the_report_scored_it() {
    let dir = tempfile::tempdir().unwrap();
    let (set, out) = (dir.path().join("set"), dir.path().join("diagnosis"));
    let (set_s, out_s) = (set.to_str().unwrap(), out.to_str().unwrap());
    ok(patchboard(&[
        "synth",
        "--patch",
        "examples/servo/motor.yaml",
        "--mod",
        "tests/data/servo/initial-speed.yaml",
        "--runs",
        "tests/data/servo/runs-initial-validated.yaml",
        "--out",
        set_s,
        "--rate",
        "200",
        "--noise",
        "0.005",
        "--seed",
        "14",
    ]));
    ok(patchboard(&[
        "diagnose",
        "--data",
        set_s,
        "--patch",
        "tests/data/servo/motor-initial.yaml",
        "--catalogue",
        "examples/servo/hypotheses",
        "--offsets",
        "none",
        "--drift",
        "off",
        "--out",
        out_s,
    ]));
    let extended = std::fs::read_to_string(out.join("extended.yaml")).unwrap();
    assert!(extended.contains("runs:\n") && extended.contains("\"check\": {w0: "), "{extended}");
    let csv = dir.path().join("check.csv");
    let ext = out.join("extended.yaml");
    ok(patchboard(&["run", ext.to_str().unwrap(), "--data", set_s, "--run", "check", "--csv", csv.to_str().unwrap()]));
    let report = report(&out);
    for (channel, full_scale) in [("current", 5.0), ("speed", 100.0)] {
        let (sim, rec) = (column(&csv, channel), column(&set.join("check.csv"), channel));
        assert_eq!(sim.len(), rec.len());
        let sse: f64 = sim.iter().zip(&rec).map(|(s, r)| ((s - r) / full_scale).powi(2)).sum();
        let rms = (sse / sim.len() as f64).sqrt();
        let reported =
            report["extended"]["holdout_nrmse"][channel].as_f64().unwrap_or_else(|| panic!("{}", report["extended"]));
        assert!((rms - reported).abs() < 1e-9 * reported.max(1e-3), "{channel}: replayed {rms}, reported {reported}");
    }
}

/// `calibrate` cuts long records into segments and holds one out: the held-out segment is not
/// fitted, its own starting levels are read from it, and the calibrated patch gives every
/// segment its own under `runs:`, which `run --segments` replays.
#[test]
fn calibrate_holds_a_segment_out_and_reads_its_starting_levels() {
    let dir = tempfile::tempdir().unwrap();
    let (set, cal) = (dir.path().join("set"), dir.path().join("calibrated.yaml"));
    let (set_s, cal_s) = (set.to_str().unwrap(), cal.to_str().unwrap());
    ok(patchboard(&[
        "synth",
        "--patch",
        "examples/tanks/tanks.yaml",
        "--runs",
        "examples/tanks/runs.yaml",
        "--out",
        set_s,
        "--rate",
        "0.25",
        "--noise",
        "0.005",
        "--seed",
        "5",
    ]));
    let said = ok(patchboard(&[
        "calibrate",
        "--data",
        set_s,
        "--patch",
        "tests/data/tanks/segments.yaml",
        "--segments",
        "2",
        "--validate",
        "val.2",
        "--offsets",
        "none",
        "--out",
        cal_s,
    ]));
    assert!(said.contains("val.2 was not fitted"), "{said}");
    let text = std::fs::read_to_string(&cal).unwrap();
    for run in ["est.1", "est.2", "val.1", "val.2"] {
        assert!(text.contains(&format!("\"{run}\": {{x1_0: ")), "{run}: {text}");
    }
    let csv = dir.path().join("val2.csv");
    let out = ok(patchboard(&[
        "run",
        cal_s,
        "--data",
        set_s,
        "--segments",
        "2",
        "--run",
        "val.2",
        "--csv",
        csv.to_str().unwrap(),
    ]));
    assert!(out.contains("wrote"), "{out}");
    let bad =
        patchboard(&["calibrate", "--data", set_s, "--patch", "tests/data/tanks/segments.yaml", "--validate", "nope"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("has no run `nope`"));
}

/// The extended patch reads as the rig did: the offsets and drifts the diagnosis fitted are in
/// it (a run input each, each run's own under `runs:`, added to the pen's signal), so
/// `run extended.yaml --data SET --run NAME` gives each fitted run's recording less its noise:
/// its error is the report's in-sample error, channel by channel.
#[test]
fn the_extended_patch_reads_with_the_offsets_and_drifts_the_report_fitted() {
    let dir = tempfile::tempdir().unwrap();
    let (set, out) = (dir.path().join("set"), dir.path().join("diagnosis"));
    let (set_s, out_s) = (set.to_str().unwrap(), out.to_str().unwrap());
    ok(patchboard(&[
        "synth",
        "--patch",
        "examples/servo/motor.yaml",
        "--mod",
        "tests/data/servo/coulomb.yaml",
        "--runs",
        "tests/data/servo/runs-validated.yaml",
        "--out",
        set_s,
        "--rate",
        "200",
        "--noise",
        "0.005",
        "--seed",
        "15",
        "--offset",
        "speed=4",
        "--offset-spread",
        "current=0.1",
        "--drift",
        "speed=2",
    ]));
    let catalogue = "examples/servo/hypotheses";
    let args =
        ["--patch", "examples/servo/motor.yaml", "--catalogue", catalogue, "--offsets", "per-run", "--drift", "on"];
    ok(patchboard(&[&["diagnose", "--data", set_s, "--out", out_s][..], &args[..]].concat()));
    let extended = std::fs::read_to_string(out.join("extended.yaml")).unwrap();
    assert!(extended.contains("offset_speed:") && extended.contains("drift_speed:"), "{extended}");
    let report = report(&out);
    let ext = out.join("extended.yaml");
    let runs = ["up_down", "reverse"];
    for run in runs {
        let csv = dir.path().join(format!("{run}.csv"));
        ok(patchboard(&["run", ext.to_str().unwrap(), "--data", set_s, "--run", run, "--csv", csv.to_str().unwrap()]));
    }
    for (channel, full_scale) in [("current", 5.0), ("speed", 100.0)] {
        let (mut sse, mut n) = (0.0, 0usize);
        for run in runs {
            let (sim, rec) = (
                column(&dir.path().join(format!("{run}.csv")), channel),
                column(&set.join(format!("{run}.csv")), channel),
            );
            assert_eq!(sim.len(), rec.len());
            sse += sim.iter().zip(&rec).map(|(s, r)| ((r - s) / full_scale).powi(2)).sum::<f64>();
            n += sim.len();
        }
        let replayed = (sse / n as f64).sqrt();
        let reported = report["extended"]["nrmse"][channel].as_f64().unwrap();
        assert!((replayed - reported).abs() < 1e-9, "{channel}: replayed {replayed}, reported {reported}");
    }
}

/// `run --sensitivity` writes ∂pen/∂p beside the run: for the spring–mass–damper, the columns
/// are the central differences of two whole runs at ζ ± 10⁻⁵; a name that is no number, or a
/// patch whose values the tangents do not follow, is refused with the reason and no file.
#[test]
fn run_writes_each_pens_sensitivity_and_refuses_what_it_cannot_differentiate() {
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let spring = "examples/textbook/spring-mass-damper.yaml";
    let out = patchboard(&["run", spring, "--sensitivity", "zeta", "--sensitivity-csv", &path("dz.csv")]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let header = std::fs::read_to_string(path("dz.csv")).unwrap().lines().next().unwrap().to_string();
    assert!(header.starts_with("t,d(x)/d(zeta)"), "{header}");
    let runs: Vec<Vec<f64>> = ["0.20001", "0.19999"]
        .iter()
        .map(|z| {
            let csv = path(&format!("x{z}.csv"));
            let out = patchboard(&["run", spring, "--set", &format!("zeta={z}"), "--csv", &csv]);
            assert!(out.status.success());
            column(std::path::Path::new(&csv), "x")
        })
        .collect();
    let tangent = column(&dir.path().join("dz.csv"), "d(x)/d(zeta)");
    let scale = tangent.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for ((d, a), b) in tangent.iter().zip(&runs[0]).zip(&runs[1]) {
        assert!((d - (a - b) / 2e-5).abs() < 1e-5 * scale, "{d} against {}", (a - b) / 2e-5);
    }
    for (args, says) in [
        (vec!["run", "examples/textbook/triangle.yaml", "--sensitivity", "rate"], "`peak` keeps a value"),
        (vec!["run", spring, "--sensitivity", "u"], "a command signal"),
        (vec!["run", spring, "--sensitivity", "zeat"], "did you mean `zeta`"),
    ] {
        let csv = path("refused.csv");
        let out = patchboard(&[&args[..], &["--sensitivity-csv", &csv]].concat());
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains(says), "{stderr}");
        assert!(!std::path::Path::new(&csv).exists());
    }
}

/// A patch of one's own with no `hypotheses/` beside it is diagnosed with the built-in lags
/// and its pots alone, and the command says so; a catalogue named and absent stays an error
/// (`tests/faults.rs`).
#[test]
fn a_patch_with_no_catalogue_beside_it_is_diagnosed_with_the_built_ins() {
    let dir = tempfile::tempdir().unwrap();
    let patch = dir.path().join("pendulum.yaml");
    std::fs::copy(root().join("examples/textbook/pendulum-driven.yaml"), &patch).unwrap();
    let out = dir.path().join("diag");
    let (p, o) = (patch.to_str().unwrap(), out.to_str().unwrap());
    let run = patchboard(&["diagnose", "--data", "tests/data/pendulum/none", "--patch", p, "--out", o]);
    let stdout = ok(run.clone());
    let stderr = String::from_utf8_lossy(&run.stderr);
    let beside = dir.path().join("hypotheses");
    assert!(stderr.contains(&format!("note: no catalogue at {}", beside.display())), "{stderr}");
    assert!(stdout.contains("verdict: Consistent"), "{stdout}");
    assert_eq!(report(&out)["verdict"], "consistent");
}
