//! Hostile and careless use of the binary (issue 13): input files that are no files, outputs
//! through links, FIFOs and closed pipes, the same file twice, a kill mid-write, requests too
//! big to honour. Each case is one finding: a clear message and the documented exit code,
//! no panic, no hang, nothing lost or half-written.

use crate::support::root;
use std::io::Read;
use std::os::unix::fs::FileTypeExt;
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const OSC: &str = "examples/oscillator.yaml";

fn patchboard() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_patchboard"));
    c.current_dir(root());
    c
}

/// Runs the binary, killed (and the test failed) if it takes longer than 60 s: a hang is a
/// finding, not a stuck suite.
fn run(args: &[&str]) -> Output {
    let mut child = patchboard()
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary runs");
    let (mut out, mut err) = (child.stdout.take().unwrap(), child.stderr.take().unwrap());
    let reader = std::thread::spawn(move || {
        let mut v = Vec::new();
        out.read_to_end(&mut v).map(|_| v)
    });
    let err_reader = std::thread::spawn(move || {
        let mut v = Vec::new();
        err.read_to_end(&mut v).map(|_| v)
    });
    let started = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if started.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            panic!("{args:?} hangs");
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    Output { status, stdout: reader.join().unwrap().unwrap(), stderr: err_reader.join().unwrap().unwrap() }
}

/// The exit code and standard error, with no panic in it.
fn fails(args: &[&str], code: i32) -> String {
    let out = run(args);
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(code), "{args:?}\n{stderr}");
    assert!(!stderr.contains("panicked"), "{args:?}\n{stderr}");
    stderr
}

fn mkfifo(path: &Path) {
    let c = std::ffi::CString::new(path.to_str().unwrap()).unwrap();
    // SAFETY: a valid NUL-terminated path.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o644) }, 0, "mkfifo {}", path.display());
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn inputs_that_are_no_regular_files_are_refused_at_once() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("fifo.yaml");
    mkfifo(&fifo);
    let write = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    let osc = root().join(OSC);
    let body = "components:\n  c: {kind: constant, value: 0.5}\n";
    let cases = [
        (
            write("zb.yaml", &format!("base: /dev/zero\n{body}")),
            "zb.yaml:1:7: the base patch /dev/zero is not a regular file",
        ),
        (write("fb.yaml", &format!("base: fifo.yaml\n{body}")), "fb.yaml:1:7: the base patch "),
        (write("db.yaml", &format!("base: .\n{body}")), "db.yaml:1:7: the base patch "),
        (write("zp.yaml", &format!("parameters: /dev/zero\n{body}")), "zp.yaml:1:13: the parameter file /dev/zero"),
        (write("zm.yaml", &format!("mods: [fifo.yaml]\n{body}")), "zm.yaml:1:8: the mod "),
        (fifo.clone(), "fifo.yaml: the patch is not a regular file"),
    ];
    for (patch, says) in &cases {
        let stderr = fails(&["check", s(patch)], 2);
        assert!(stderr.contains(says), "{says}\n{stderr}");
    }
    for (args, says) in [
        (vec!["check", s(&osc), "--mod", "/dev/zero"], "the mod is not a regular file"),
        (vec!["check", s(&osc), "--mod", s(&fifo)], "the mod is not a regular file"),
        (vec!["check", s(&osc), "--mod", s(dir.path())], "the mod is a directory"),
        (vec!["pots", s(&osc), "--table", "/dev/zero"], "the pot table is not a regular file"),
        (vec!["pots", s(&osc), "--table", s(&fifo)], "the pot table is not a regular file"),
        (
            vec!["diagnose", "--data", s(&set(dir.path(), "zero", "/dev/zero")), "--patch", s(&osc)],
            "recordings.yaml:2:6: the recording /dev/zero is not a regular file",
        ),
        (
            vec!["diagnose", "--data", s(&set(dir.path(), "fifo", s(&fifo))), "--patch", s(&osc)],
            "is not a regular file (a device, a FIFO or a socket)",
        ),
        (vec!["diagnose", "--data", s(&fifo), "--patch", s(&osc)], "recordings.yaml"),
    ] {
        let stderr = fails(&args, 2);
        assert!(stderr.contains(says), "{args:?}: {stderr}");
    }
}

#[test]
fn a_file_that_cannot_be_read_is_named_without_a_line_it_does_not_have() {
    let dir = tempfile::tempdir().unwrap();
    let osc = root().join(OSC);
    let empty = dir.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    let missing = dir.path().join("missing.yaml");
    let stderr = fails(&["check", s(&missing)], 2);
    assert!(stderr.contains(&format!("{}: cannot read the patch", missing.display())), "{stderr}");
    // A directory named as a recording set that holds none: what a set is, and where it is told.
    let stderr = fails(&["diagnose", "--data", s(&empty), "--patch", s(&osc)], 2);
    let manifest = empty.join("recordings.yaml");
    assert!(stderr.contains(&format!("{}: cannot read the manifest", manifest.display())), "{stderr}");
    assert!(stderr.contains("a recording set is a directory holding recordings.yaml"), "{stderr}");
    let data = set(dir.path(), "one", "a.csv");
    let rows: String = (0..3).map(|k| format!("{},{}\n", 0.1 * k as f64, 1.0 - 0.1 * k as f64)).collect();
    std::fs::write(data.join("a.csv"), format!("t,x\n{rows}")).unwrap();
    let stderr = fails(&["diagnose", "--data", s(&data), "--patch", s(&osc)], 2);
    assert!(stderr.contains(&format!("{}: only 3 samples", data.join("a.csv").display())), "{stderr}");
    let rows: String = (0..20).map(|k| format!("{},{}\n", 0.1 * k as f64, 1.0 - 0.01 * k as f64)).collect();
    std::fs::write(data.join("a.csv"), format!("t,x\n{rows}")).unwrap();
    let nowhere = dir.path().join("no-catalogue");
    let stderr = fails(&["diagnose", "--data", s(&data), "--patch", s(&osc), "--catalogue", s(&nowhere)], 2);
    assert!(stderr.contains(&format!("{}: cannot read the catalogue directory", nowhere.display())), "{stderr}");
    assert!(!stderr.contains(":1:1"), "{stderr}");
}

/// A recording set in `dir/name` whose one run's `file:` is `file`.
fn set(dir: &Path, name: &str, file: &str) -> std::path::PathBuf {
    let d = dir.join(name);
    std::fs::create_dir(&d).unwrap();
    std::fs::write(d.join("recordings.yaml"), format!("runs:\n  - {{name: a, file: \"{file}\"}}\n")).unwrap();
    d
}

#[test]
fn pot_tables_are_read_as_strictly_as_patches() {
    let dir = tempfile::tempdir().unwrap();
    for (name, text, says) in [
        (
            "twice.yaml",
            "pots:\n  w1: {published: 0.3}\n  w1: {published: 0.4}\n".to_string(),
            "twice.yaml:3:3: the key `w1`",
        ),
        ("deep.yaml", format!("pots: {}\n", "[".repeat(100_000)), "nests more than 64 levels deep"),
        ("docs.yaml", "pots: {}\n---\npots: {}\n".to_string(), "a second YAML document"),
    ] {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        let stderr = fails(&["pots", OSC, "--table", s(&p)], 2);
        assert!(stderr.contains(says), "{name}: {stderr}");
    }
}

#[test]
fn empty_or_nul_filled_patches_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    for (name, bytes, says) in [
        ("empty.yaml", &b""[..], "empty.yaml:1:1: the patch has no components"),
        ("comments.yaml", b"# nothing but a comment\n", "the patch has no components"),
        ("nul.yaml", &[0u8; 4096][..], "nul.yaml:1:1: the patch holds a NUL byte"),
    ] {
        let p = dir.path().join(name);
        std::fs::write(&p, bytes).unwrap();
        for cmd in ["check", "run"] {
            let stderr = fails(&[cmd, s(&p)], 2);
            assert!(stderr.contains(says), "{cmd} {name}: {stderr}");
        }
    }
}

#[test]
fn a_csv_through_a_symlink_writes_the_target_and_keeps_the_link() {
    let dir = tempfile::tempdir().unwrap();
    let (link, target) = (dir.path().join("link.csv"), dir.path().join("data/target.csv"));
    std::fs::create_dir(dir.path().join("data")).unwrap();
    std::fs::write(&target, "old\n").unwrap();
    std::os::unix::fs::symlink("data/target.csv", &link).unwrap();
    let out = run(&["run", OSC, "--t-end", "1", "--csv", s(&link)]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink(), "the link is still a link");
    let text = std::fs::read_to_string(&target).unwrap();
    assert!(text.starts_with("t,x,y\n") && text.lines().count() == 102, "{}", &text[..40.min(text.len())]);
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2, "no temporary left");
}

#[test]
fn a_fifo_and_standard_output_are_written_in_place() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("pipe.csv");
    mkfifo(&fifo);
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    let out = run(&["run", OSC, "--t-end", "1", "--csv", s(&fifo)]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = reader.join().unwrap();
    assert!(text.starts_with("t,x,y\n") && text.lines().count() == 102);
    assert!(std::fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo(), "still a FIFO");
    // Standard output by its descriptor: the samples between the summary and the last line.
    let out = run(&["run", OSC, "--t-end", "1", "--csv", "/proc/self/fd/1"]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    let (before, after) = stdout.split_once("t,x,y\n").expect("the CSV on standard output");
    assert!(before.contains("overloads: none"), "{stdout}");
    assert_eq!(after.lines().count(), 102, "101 samples, then `wrote …`");
    assert!(after.ends_with("wrote /proc/self/fd/1 (101 samples)\n"), "{after}");
}

#[test]
fn write_errors_read_as_messages() {
    if !std::fs::metadata("/dev/full").is_ok_and(|m| m.file_type().is_char_device()) {
        return; // no /dev/full here
    }
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("chart.png");
    std::os::unix::fs::symlink("/dev/full", &png).unwrap();
    let stderr = fails(&["run", OSC, "--t-end", "1", "--plot", s(&png)], 1);
    assert!(stderr.contains("chart.png: No space left on device (os error 28)"), "{stderr}");
    assert!(!stderr.contains("Os {") && !stderr.contains("kind:"), "no Debug dump: {stderr}");
    let meta = std::fs::metadata("/dev/full").unwrap();
    assert!(meta.file_type().is_char_device(), "the device is left a device");
    // Printing to a full disk: exit 1 with a message, not a panic.
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
    let out = patchboard().arg("kinds").stdout(full).stderr(Stdio::piped()).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("cannot write to standard output: No space left on device"), "{stderr}");
}

#[test]
fn a_closed_pipe_does_not_stop_the_files() {
    let dir = tempfile::tempdir().unwrap();
    let (csv, png) = (dir.path().join("a.csv"), dir.path().join("a.png"));
    let mut child = patchboard()
        .args(["run", OSC, "--csv", s(&csv), "--plot", s(&png)])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // `| head -0`: the reader is gone before the first line
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "{:?}: {}", out.status, String::from_utf8_lossy(&out.stderr));
    assert_eq!(std::fs::read_to_string(&csv).unwrap().lines().count(), 1002);
    assert_eq!(&std::fs::read(&png).unwrap()[..4], b"\x89PNG");
}

#[test]
fn outputs_that_clash_are_refused_before_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let x = dir.path().join("x.png");
    let patch = dir.path().join("p.yaml");
    std::fs::copy(root().join(OSC), &patch).unwrap();
    let before = std::fs::read(&patch).unwrap();
    for (args, says) in [
        (vec!["run", s(&patch), "--csv", s(&x), "--plot", s(&x)], "--plot writes too"),
        (vec!["run", s(&patch), "--plot", s(&x), "--scaling-json", s(&x)], "--plot writes too"),
        (vec!["compare", s(&patch), s(&patch), "--csv", s(&x), "--plot", s(&x)], "--plot writes too"),
        (vec!["run", s(&patch), "--csv", s(&patch)], "a file the command reads"),
    ] {
        let stderr = fails(&args, 2);
        assert!(stderr.contains(says), "{args:?}: {stderr}");
    }
    assert_eq!(std::fs::read(&patch).unwrap(), before, "the patch is untouched");
    assert!(!x.exists());
}

#[test]
fn stale_temporaries_of_dead_processes_are_cleaned() {
    let dir = tempfile::tempdir().unwrap();
    // A process id that runs no process: past the kernel's limit.
    let dead = dir.path().join(".out.csv.4194305.tmp");
    let live = dir.path().join(format!(".out.csv.{}.tmp", std::process::id()));
    let other = dir.path().join(".notes.txt");
    for p in [&dead, &live, &other] {
        std::fs::write(p, "left behind").unwrap();
    }
    let csv = dir.path().join("out.csv");
    let out = run(&["run", OSC, "--t-end", "1", "--csv", s(&csv)]);
    assert!(out.status.success());
    assert!(!dead.exists(), "a dead process's temporary is removed");
    assert!(live.exists() && other.exists(), "a live one and a stranger are left alone");
}

#[test]
fn requests_too_large_to_honour_are_refused_with_the_setting() {
    let dir = tempfile::tempdir().unwrap();
    let many = dir.path().join("many-pens.yaml");
    let pens: String = (0..2000).map(|i| format!("  - {{id: p{i}, signal: c}}\n")).collect();
    std::fs::write(&many, format!("components:\n  c: {{kind: constant, value: 0.5}}\npens:\n{pens}")).unwrap();
    let png = dir.path().join("strips.png");
    let out = run(&["run", s(&many), "--layout", "strips", "--plot", s(&png)]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("2000 pens on --layout strips need a chart of 1400 × 520000 px"), "{stderr}");
    assert!(out.stdout.is_empty(), "refused before the run");
    let sh = dir.path().join("sh.yaml");
    std::fs::write(
        &sh,
        "components:\n  c: {kind: constant, value: 0.5}\n  s: {kind: sample_hold, input: c, period: 1e-8}\n",
    )
    .unwrap();
    for (args, says) in [
        (vec!["sweep", OSC, "--vary", "omega=1,2", "--jobs", "100000"], "give 1 to 256 worker threads"),
        (vec!["diagnose", "--data", ".", "--jobs", "0"], "give 1 to 256 worker threads"),
        (vec!["run", OSC, "--dt", "1e-300"], "dt = 1e-300 s would take"),
        (vec!["run", s(&sh), "--t-end", "10"], "a sample-hold's period of 1e-8 s lands 1.000e9 steps"),
    ] {
        let stderr = fails(&args, 2);
        assert!(stderr.contains(says), "{args:?}: {stderr}");
    }
}

#[test]
fn a_kill_during_synth_leaves_the_previous_set_whole() {
    let dir = tempfile::tempdir().unwrap();
    let runs = dir.path().join("runs.yaml");
    let set = dir.path().join("set");
    let manifest = |n: usize| {
        let runs: String = (0..n).map(|i| format!("  - {{name: r{i:02}, duration: 10}}\n")).collect();
        format!("channels: [x, y]\nruns:\n{runs}")
    };
    let synth = |seed: &str| {
        let mut c = patchboard();
        c.args(["synth", "--patch", OSC, "--runs", s(&runs), "--out", s(&set), "--rate", "1000", "--seed", seed]);
        c
    };
    std::fs::write(&runs, manifest(3)).unwrap();
    assert!(synth("1").output().unwrap().status.success());
    let old: Vec<(String, Vec<u8>)> = files(&set);
    assert_eq!(old.len(), 4, "three runs and the manifest");
    // A bigger set, killed as soon as its temporary directory appears: mid-write, or just
    // after the swap. Either way the directory is one whole set, the old or the new.
    std::fs::write(&runs, manifest(40)).unwrap();
    let mut child = synth("2").stdout(Stdio::null()).stderr(Stdio::null()).spawn().unwrap();
    let tmp = dir.path().join(format!(".set.tmp-{}", child.id()));
    let started = Instant::now();
    while !tmp.exists() && started.elapsed() < Duration::from_secs(60) && child.try_wait().unwrap().is_none() {
        std::thread::sleep(Duration::from_micros(200));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let now = files(&set);
    assert!(now == old || now.len() == 41, "the set is the old one or the whole new one: {} files", now.len());
    let loaded = patchboard_diagnose::RecordingSet::load(&set).unwrap_or_else(|d| panic!("{d}"));
    let rows = loaded.runs[0].t.len();
    assert!(rows > 9_000 && loaded.runs.iter().all(|r| r.t.len() == rows), "every run whole");
    // The next run cleans what the killed one left.
    assert!(synth("3").output().unwrap().status.success());
    let left: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(".set."))
        .collect();
    assert!(left.is_empty(), "temporaries left: {left:?}");
}

/// Every file of a directory, by name, with its bytes.
fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (e.file_name().to_string_lossy().into_owned(), std::fs::read(e.path()).unwrap())
        })
        .collect();
    v.sort();
    v
}

#[test]
fn an_out_directory_through_a_symlink_is_written_where_it_points() {
    let dir = tempfile::tempdir().unwrap();
    let runs = dir.path().join("runs.yaml");
    std::fs::write(&runs, "channels: [x]\nruns:\n  - {name: a, duration: 1}\n  - {name: b, duration: 1}\n").unwrap();
    let (real, link) = (dir.path().join("real"), dir.path().join("link"));
    std::fs::create_dir(&real).unwrap();
    std::os::unix::fs::symlink("real", &link).unwrap();
    let out = run(&["synth", "--patch", OSC, "--runs", s(&runs), "--out", s(&link)]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink(), "the link is still a link");
    assert_eq!(files(&real).len(), 3, "a.csv, b.csv and the manifest, where the link points");
    let set = patchboard_diagnose::RecordingSet::load(&link).unwrap_or_else(|d| panic!("{d}"));
    let patch = set.manifest.patch.expect("the set names its patch");
    assert_eq!(patch.canonicalize().unwrap(), root().join(OSC).canonicalize().unwrap());
}

#[test]
fn the_audit_after_the_fixes() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // A member that diverges is said so, and the command fails (exit 1), in compare and sweep.
    let grow = d.join("grow.yaml");
    std::fs::write(
        &grow,
        "inputs:\n  g: {default: 1}\ncomponents:\n  p: {kind: pot, input: x, expression: g}\n  n: {kind: inverter, input: p}\n  x: {kind: integrator, inputs: [n], ic: -0.1}\npens:\n  - {id: x, signal: x}\nrun: {t_end: 40, dt: 0.001, sample: 0.01}\n",
    )
    .unwrap();
    let out = run(&["compare", s(&grow), "examples/oscillator.yaml"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stdout).contains("run `grow` diverged at t = "));
    let out = run(&["sweep", s(&grow), "--vary", "g=0:1:3"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stdout).contains("member `g_1` diverged at t = "));
    // A hard link to the patch read is the patch: not written over.
    let (patch, link) = (d.join("osc.yaml"), d.join("link.yaml"));
    std::fs::copy(root().join("examples/oscillator.yaml"), &patch).unwrap();
    std::fs::hard_link(&patch, &link).unwrap();
    let e = fails(&["run", s(&link), "--csv", s(&patch)], 2);
    assert!(e.contains("that is a file the command reads"), "{e}");
    assert!(std::fs::read_to_string(&patch).unwrap().starts_with("patch: oscillator"));
    // A bad expression is a bad patch for `pots` as for `check` (exit 2), and a long one is
    // quoted clipped; so is a long `--set`.
    let long = d.join("long.yaml");
    let terms = vec!["0.001"; 5000].join("+");
    std::fs::write(
        &long,
        format!("components:\n  c: {{kind: constant, value: 1}}\n  p: {{kind: pot, input: c, expression: {terms}}}\n"),
    )
    .unwrap();
    let e = fails(&["pots", s(&long)], 2);
    assert!(e.contains("bad expression") && e.len() < 2000, "{} bytes: {}", e.len(), &e[..e.len().min(300)]);
    let huge = format!("omega={}", "[".repeat(100_000));
    let e = fails(&["run", "examples/oscillator.yaml", "--set", &huge], 2);
    assert!(e.len() < 2000, "{} bytes", e.len());
    // Repetitive operation within a stated count.
    let e = fails(&["run", "examples/oscillator.yaml", "--rep-op", "100000000", "--op-time", "1"], 2);
    assert!(e.contains("give 1 to 1000 repetitions"), "{e}");
    // A board too big to draw is refused before its layout.
    let big = d.join("big.yaml");
    let comps: String = (0..2500).map(|k| format!("  i{k}: {{kind: inverter, input: i{}}}\n", k.max(1) - 1)).collect();
    std::fs::write(
        &big,
        format!(
            "components:\n  c: {{kind: constant, value: 0.5}}\n  i0: {{kind: inverter, input: c}}\n{}",
            &comps[comps.find("  i1:").unwrap()..]
        ),
    )
    .unwrap();
    let started = Instant::now();
    let e = fails(&["draw", s(&big), "--out", s(&d.join("big.svg"))], 2);
    assert!(e.contains("more than the 2000 a schematic can show"), "{e}");
    assert!(started.elapsed() < Duration::from_secs(10));
    // A pen given twice to synth; two runs reading one file; a recording missing where it is named.
    let e = fails(
        &[
            "synth",
            "--patch",
            "patches/fig4-baseline.yaml",
            "--runs",
            "examples/diagnosis/runs.yaml",
            "--out",
            s(&d.join("set")),
            "--offset",
            "theta=1",
            "--offset",
            "theta=2",
        ],
        2,
    );
    assert!(e.contains("`theta` is given twice"), "{e}");
    let set = d.join("twice");
    std::fs::create_dir(&set).unwrap();
    let manifest = |runs: &str| std::fs::write(set.join("recordings.yaml"), format!("runs:\n{runs}")).unwrap();
    std::fs::write(set.join("a.csv"), "t,theta\n0,0\n0.1,1\n").unwrap();
    let report = d.join("dg");
    let diagnose = ["diagnose", "--data", s(&set), "--patch", "patches/fig4-baseline.yaml", "--out", s(&report)];
    manifest("  - {name: a, file: a.csv}\n  - {name: b, file: a.csv}\n");
    let e = fails(&diagnose, 2);
    assert!(e.contains("recordings.yaml:3:6: runs `a` and `b` read the same file `a.csv`"), "{e}");
    manifest("  - {name: a, file: a.csv}\n  - {name: c, file: gone.csv}\n");
    let e = fails(&diagnose, 2);
    assert!(e.contains("recordings.yaml:3:6: cannot read the recording"), "{e}");
}

/// Stopped by SIGTERM (a script's Ctrl-C) while its set is being written, `synth` removes its
/// temporary directory before it ends (exit 143), and the previous set stays whole.
#[test]
fn a_sigterm_mid_write_leaves_no_temporary() {
    let dir = tempfile::tempdir().unwrap();
    let runs = dir.path().join("runs.yaml");
    let set = dir.path().join("set");
    let manifest = |n: usize| {
        let runs: String = (0..n).map(|i| format!("  - {{name: r{i:02}, duration: 10}}\n")).collect();
        format!("channels: [x, y]\nruns:\n{runs}")
    };
    let synth = |seed: &str| {
        let mut c = patchboard();
        c.args(["synth", "--patch", OSC, "--runs", s(&runs), "--out", s(&set), "--rate", "1000", "--seed", seed]);
        c
    };
    std::fs::write(&runs, manifest(2)).unwrap();
    assert!(synth("1").output().unwrap().status.success());
    let old: Vec<(String, Vec<u8>)> = files(&set);
    std::fs::write(&runs, manifest(60)).unwrap();
    let mut child = synth("2").stdout(Stdio::null()).stderr(Stdio::null()).spawn().unwrap();
    let tmp = dir.path().join(format!(".set.tmp-{}", child.id()));
    let started = Instant::now();
    while !tmp.exists() && started.elapsed() < Duration::from_secs(60) && child.try_wait().unwrap().is_none() {
        std::thread::sleep(Duration::from_micros(200));
    }
    let pid = child.id() as libc::pid_t;
    // SAFETY: sending a signal to the child this test started.
    unsafe { libc::kill(pid, libc::SIGTERM) };
    let status = child.wait().unwrap();
    let left: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(left.is_empty(), "temporaries left: {left:?}");
    if status.success() {
        return; // it finished before the signal came: the new set is whole
    }
    assert_eq!(status.code(), Some(143), "{status:?}");
    let now = files(&set);
    assert!(now == old || now.len() == 61, "the set is the old one or the whole new one: {} files", now.len());
}
